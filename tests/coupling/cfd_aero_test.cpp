// The flow solver as flight's aerodynamic model (coupling/cfd_aero.hpp): the stepping protocol
// on the hawkmoth g1 grids, three pseudo-iterations per step (a protocol test, not a flow one).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <sstream>

#include "common/files.hpp"
#include "coupling/cfd_aero.hpp"
#include "flight/eom.hpp"
#include "flight/flight_case.hpp"
#include "../run/run_fixture.hpp"

namespace flapsim::coupling {
namespace {

namespace fs = std::filesystem;

Case g1(const std::string& mode) {
  std::string s = read_file(fs::path(FLAPSIM_SOURCE_DIR) / "cases/hawkmoth/hover-g1.toml");
  s.replace(s.find("max_iterations = 60"), 19, "max_iterations = 3");
  s.replace(s.find("mode = \"tethered\""), 17, "mode = \"" + mode + "\"");
  return Case::from_string(s, (fs::path(FLAPSIM_SOURCE_DIR) / "cases/hawkmoth/hover-g1.toml").string());
}

flight::BodyPath path(double t0, double h, const flight::BodyState& x0, double u1) {
  flight::BodyState x1 = x0;
  x1.v.x() = u1;
  x1.x.x() = x0.x.x() + 0.5 * h * (x0.v.x() + u1);
  return {t0, t0 + h, x0, x1};
}

void expect_same(const flight::Loads& a, const flight::Loads& b) {
  for (std::size_t w = 0; w < a.wings.size(); ++w)
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(a.wings[w].F(k), b.wings[w].F(k)) << "wing " << w << " F" << k;
      EXPECT_EQ(a.wings[w].M(k), b.wings[w].M(k)) << "wing " << w << " M" << k;
    }
}

// A body held still along its path gives the tethered run's loads: two steps of the case's Δt = T/100
// against run_hover's history of the same case (its CX … Cn columns, written to 10 digits).
TEST(CfdAero, HeldBodyGivesTheTetheredRunsLoads) {
  Case c = g1("tethered");
  CfdAero aero(c, 2);
  Case c2 = g1("tethered");
  HoverCase hc = read_hover_case(c2);
  const double h = hc.dt;
  hc.steps = 2;
  hc.fields_at.clear();
  hc.fields_cycle = 0;
  run::RunSetup rs = tests::test_run("cfd-aero-held", 2);
  ASSERT_EQ(run_hover(std::move(hc), rs), 0);
  const std::string hist = read_file(rs.out / "history.csv");
  flight::BodyState x0;
  aero.start(0.0, x0);
  flight::Loads L;
  for (int n = 0; n < 2; ++n) {
    L = aero.advance({n * h, (n + 1) * h, x0, x0});
    aero.commit();
  }
  // the last history row's total CX..Cn (after step, t, pseudo_iterations, residual,
  // residual_drop, divergence, receivers, orphans, reentered, phase)
  std::vector<double> row;
  {
    std::istringstream in(hist.substr(hist.rfind('\n', hist.size() - 2) + 1));
    std::string cell;
    while (std::getline(in, cell, ',')) row.push_back(std::stod(cell));
  }
  ASSERT_GE(row.size(), 16u);
  const flight::Load T = L.total();
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(T.F(k), row[10 + std::size_t(k)], 1e-9 * std::max(1.0, std::abs(T.F(k)))) << k;
    EXPECT_NEAR(T.M(k), row[13 + std::size_t(k)], 1e-9 * std::max(1.0, std::abs(T.M(k)))) << k;
  }
}

// reject() puts the flow back where commit() left it: advancing along one path, rejecting, then
// along another gives the loads of advancing along the other at once, bit for bit; and a model
// restored from save() continues as the one that saved.
TEST(CfdAero, RejectAndRestoreReturnToTheCommittedFlow) {
  Case c1 = g1("free"), c2 = g1("free");
  CfdAero a(c1, 2), b(c2, 2);
  flight::BodyState x0;
  const double h = 5.376951833533285 / 200;
  a.start(0.0, x0);
  b.start(0.0, x0);
  a.advance(path(0.0, h, x0, 0.0));
  a.commit();
  b.advance(path(0.0, h, x0, 0.0));
  b.commit();
  const flight::BodyPath p1 = path(h, h, x0, 0.05), p2 = path(h, h, x0, -0.05);
  a.advance(p1);
  const long rejected = a.last_report().iterations;
  a.reject();
  const flight::Loads La = a.advance(p2);
  const flight::Loads Lb = b.advance(p2);
  expect_same(La, Lb);
  // save after the commit of p2, restore into a fresh model, take the same next step
  a.commit();
  b.commit();
  // the step's cost counts every advance of it, the rejected one too
  EXPECT_EQ(b.step_iterations(), b.last_report().iterations);
  EXPECT_EQ(a.step_iterations(), rejected + a.last_report().iterations);
  EXPECT_GT(rejected, 0);
  std::stringstream ck;
  a.save(ck);
  Case c3 = g1("free");
  CfdAero r(c3, 2);
  r.restore(ck);
  const flight::BodyPath p3 = path(2 * h, h, p2.x1, 0.02);
  expect_same(r.advance(p3), a.advance(p3));
}

// Free flight through the flow solver (`flapsim run`, aero.model = "cfd", flight.mode = "free"):
// four steps in one run, and two steps then a restart for the other two, give the same history
// byte for byte (the flight checkpoint carries the body state and the flow, CfdAero::save).
TEST(CfdAero, FreeFlightRestartContinuesBitForBit) {
  const fs::path dir = tests::out_dir("cfd-free");
  const std::string base = "run " + (fs::path(FLAPSIM_SOURCE_DIR) / "cases/hawkmoth/hover-g1.toml").string() +
                           " --threads 2 --set 'flight.mode=\"free\"' --set 'flight.start=\"initial\"' --set 'flight.integrator=\"heun\"'"
                           " --set solver.max_iterations=3 --set flight.output_every=1";
  auto run = [&](const std::string& args) {
    const std::string cmd = std::string(FLAPSIM_BINARY_DIR) + "/flapsim " + args + " > /dev/null 2>&1";
    return std::system(cmd.c_str());
  };
  ASSERT_EQ(run(base + " --set flight.wingbeats=0.04 --out " + (dir / "a").string()), 0);
  ASSERT_EQ(run(base + " --set flight.wingbeats=0.02 --out " + (dir / "b").string()), 0);
  ASSERT_EQ(run(base + " --set flight.wingbeats=0.04 --out " + (dir / "b").string() + " --restart " + (dir / "b").string()), 0);
  const std::string ha = read_file(dir / "a" / "history.csv"), hb = read_file(dir / "b" / "history.csv");
  EXPECT_EQ(std::count(ha.begin(), ha.end(), '\n'), 6);   // header, t = 0 and four steps
  EXPECT_EQ(ha, hb);
  // the last column: each step's pseudo-iterations (one flow advance per step, along the
  // predicted path: the cap's 3)
  const std::string header = ha.substr(0, ha.find('\n'));
  EXPECT_EQ(header.substr(header.rfind(',') + 1), "pseudo_iterations");
  const std::string last = ha.substr(ha.rfind('\n', ha.size() - 2) + 1);
  EXPECT_EQ(std::stod(last.substr(last.rfind(',') + 1)), 3.0);
}

}  // namespace
}  // namespace flapsim::coupling

namespace flapsim::coupling {
namespace {

// The wings follow the flight layer's insect (what a trim changes), not a copy made when the
// model was built: 5° more mean stroke angle φ̄ on the followed insect moves the right wing
// grid's nodes to where wing_frame of the changed insect puts them (1e-12 c), and a model built
// without it keeps the case's kinematics. (The first CFD trim flew with the case's kinematics
// whatever the iterates said: its residual did not respond to the angles.)
TEST(CfdAero, WingsFollowTheFlightInsectsKinematics) {
  Case c = g1("free");
  flight::Insect ins = flight::read_flight_case(c).insect;
  CfdAero followed(c, 2, &ins);
  Case c2 = g1("free");
  CfdAero own(c2, 2);
  const flight::BodyState x0;
  flight::Insect::Trim k = ins.trim_params();
  k.phi_mean += 5 * flight::deg;
  ins.set_trim_params(k);
  followed.start(0.0, x0);
  own.start(0.0, x0);
  const flow::Block& bf = followed.solver().blocks()[0];
  const flow::Block& bo = own.solver().blocks()[0];
  ASSERT_EQ(bf.name, "wing_right");
  const RigidMotion m = flight::wing_frame(ins.wings[0], 0.0, flight::body_frame(x0));
  double moved = 0, err = 0;
  for (long n = 0; n < bf.L.size; n += 97) {
    const Array3 xh{bf.xb[0][n], bf.xb[1][n], bf.xb[2][n]};
    const Array3 xe = m.apply(xh);
    for (int d = 0; d < 3; ++d) {
      err = std::max(err, std::abs(bf.x[d][n] - xe[std::size_t(d)]));
      moved = std::max(moved, std::abs(bf.x[d][n] - bo.x[d][n]));
    }
  }
  EXPECT_LT(err, 1e-12);
  EXPECT_GT(moved, 0.05);   // 5° of stroke at the root's 0.4 c already moves nodes by 0.03 c; the tip by 0.25 c
}

}  // namespace
}  // namespace flapsim::coupling
