// Golden figures (CTest label `regression`, run by scripts/nightly): small end-to-end runs of
// the flow, overset and flight paths whose figures are compared with tests/data/golden.json.
// Not a verification (the verify tests compare with analytic and published values): a change
// here means the numerics changed. Checks: "equal" within a relative tolerance (results: any
// scheme or solver change moves them far beyond round-off between machines, ~1e-10), and
// "at_most" (cost figures: iterations to converge, pseudo-iterations per step — docs/conventions.md
// "Lessons": more of them is a regression even if each got faster). After an intended change,
// rerun with FLAPSIM_GOLDEN_UPDATE=1 to write the new values and commit them with the change.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "common/case.hpp"
#include "common/files.hpp"
#include "common/json.hpp"
#include "tests/flapsim_cli.hpp"

namespace fs = std::filesystem;
using flapsim::Case;
using flapsim::Json;

namespace {

const fs::path kOut = fs::path(FLAPSIM_BINARY_DIR) / "test-out" / "regression";
const fs::path kGolden = fs::path(FLAPSIM_SOURCE_DIR) / "tests" / "data" / "golden.json";

// Runs `flapsim <cmd> CASE --out DIR` on `base` with keys replaced (TOML text of a [set]
// table); returns the run's summary.json.
Json run(const std::string& cmd, const std::string& base, const std::string& set, const std::string& name) {
  fs::create_directories(kOut);
  fs::path file = fs::path(FLAPSIM_SOURCE_DIR) / base;
  if (!set.empty()) {
    const Case c = Case::load(file);
    const Case s = Case::from_string("[set]\n" + set, name);
    file = kOut / (name + ".toml");
    std::ofstream(file) << c.with(s.root().raw_table("set"), name).dump();
  }
  const fs::path out = kOut / name;
  fs::remove_all(out);
  const auto r = flapsim::tests::run_flapsim(cmd + " " + file.string() + " --out " + out.string() + " --threads 2");
  EXPECT_LE(r.code, 1) << r.err;   // 1: not converged by design (a fixed iteration count)
  EXPECT_GE(r.code, 0) << r.err;
  return Json::parse(flapsim::read_file(out / "summary.json"));
}

double value(const Json& j, const std::string& path) {
  const Json* c = j.at_path(path);
  if (!c) throw std::runtime_error("no " + path + " in the summary");
  return c->number();
}

struct Figure {
  std::string name, check;   // check: "equal" (relative tolerance) or "at_most" (value ≤ golden·(1 + tolerance))
  double tolerance, value;
};

void compare(const std::vector<Figure>& figs) {
  Json golden = fs::exists(kGolden) ? Json::parse(flapsim::read_file(kGolden)) : Json::object();
  if (std::getenv("FLAPSIM_GOLDEN_UPDATE")) {
    Json& f = golden["figures"];
    for (const auto& x : figs) {
      Json e = Json::object();
      e["value"] = x.value;
      e["check"] = x.check;
      e["tolerance"] = x.tolerance;
      f[x.name] = e;
    }
    flapsim::atomic_write(kGolden, golden.dump() + "\n");
    GTEST_SKIP() << "golden figures written to " << kGolden;
  }
  const Json* f = golden.find("figures");
  ASSERT_TRUE(f) << kGolden << " has no figures: run once with FLAPSIM_GOLDEN_UPDATE=1";
  for (const auto& x : figs) {
    const Json* g = f->find(x.name);
    ASSERT_TRUE(g) << x.name << " not in " << kGolden;
    const double ref = g->find("value")->number();
    if (x.check == "at_most")
      EXPECT_LE(x.value, ref * (1 + x.tolerance)) << x.name << ": " << x.value << " against golden " << ref;
    else
      EXPECT_NEAR(x.value, ref, x.tolerance * std::max(1e-300, std::fabs(ref))) << x.name << ": golden " << ref;
  }
}

}  // namespace

TEST(GoldenRegression, FlowCavitySteadyAndUnsteady) {
  const Json s = run("run", "cases/verify/cavity-re100.toml", "\"grid.points\" = [33, 33, 2]\n\"grid.hi\" = [1.0, 1.0, 0.03125]\n\"output.checkpoint_every\" = 0\n", "cavity33");
  const Json u = run("run", "cases/verify/cavity-re100.toml",
                     "\"grid.points\" = [33, 33, 2]\n\"grid.hi\" = [1.0, 1.0, 0.03125]\n\"output.checkpoint_every\" = 0\n"
                     "\"time.mode\" = \"unsteady\"\n\"time.dt\" = 0.05\n\"time.steps\" = 10\n\"solver.tolerance\" = 1e-6\n\"solver.divergence\" = 1e-6\n\"solver.max_iterations\" = 2000\n",
                     "cavity33-unsteady");
  compare({{"cavity33.iterations", "at_most", 0.10, value(s, "results.iterations")},
           {"cavity33.u_min", "equal", 1e-6, value(s, "results.probes.centerline-u.u_min")},
           {"cavity33.v_max", "equal", 1e-6, value(s, "results.probes.centerline-v.v_max")},
           {"cavity33-unsteady.pseudo_iterations_per_step", "at_most", 0.10, value(u, "results.pseudo_iterations_per_step")},
           {"cavity33-unsteady.u_min", "equal", 1e-6, value(u, "results.probes.centerline-u.u_min")}});
}

// The FAS multigrid's cycles to the case tolerance (docs/numerics.md "Multigrid"): a change that
// slows its convergence fails here. 65² slabs at Re 100 and 1000, the 33³ cubic cavity.
TEST(GoldenRegression, FlowCavityMultigridCycles) {
  const std::string mg = "\"solver.multigrid\" = 8\n\"solver.sweeps\" = 1\n\"output.checkpoint_every\" = 0\n";
  const std::string slab65 = "\"grid.points\" = [65, 65, 2]\n\"grid.hi\" = [1.0, 1.0, 0.015625]\n";
  const Json a = run("run", "cases/verify/cavity-re100.toml", slab65 + mg, "cavity65-mg");
  const Json b = run("run", "cases/verify/cavity-re1000.toml", slab65 + mg, "cavity65-re1000-mg");
  const Json c = run("run", "cases/verify/cavity3d-re100.toml", mg, "cavity3d33-mg");
  compare({{"cavity65-mg.cycles", "at_most", 0.10, value(a, "results.iterations")},
           {"cavity65-re1000-mg.cycles", "at_most", 0.10, value(b, "results.iterations")},
           {"cavity3d33-mg.cycles", "at_most", 0.10, value(c, "results.iterations")}});
}

TEST(GoldenRegression, OversetCylinderAfterAFixedNumberOfIterations) {
  const Json s = run("run", "cases/verify/cylinder-overset-re20.toml", "\"solver.max_iterations\" = 300\n", "cylinder300");
  compare({{"cylinder300.cd", "equal", 1e-6, value(s, "loads.total.cf[0]")},
           {"cylinder300.residual", "equal", 1e-4, value(s, "results.residual")},
           {"cylinder300.receivers", "equal", 0.0, value(s, "results.receivers")}});
}

TEST(GoldenRegression, FlightQuasiSteadyTrim) {
  const Json s = run("trim", "cases/hawkmoth/hover-qs.toml", "", "hawkmoth-trim");
  compare({{"hawkmoth-trim.alpha_d_deg", "equal", 1e-6, value(s, "trim.alpha_d_deg")},
           {"hawkmoth-trim.phi_mean_deg", "equal", 1e-6, value(s, "trim.phi_mean_deg")},
           {"hawkmoth-trim.iterations", "at_most", 0.0, value(s, "trim.iterations")}});
}

// The tethered hover's cost (issue 11's golden iteration counts): one wingbeat of the shipped
// hover-g1 from rest, at its own stopping rule (load_tolerance 0.01, cap 60). A change that
// slows the pseudo-time convergence raises the iterations per step and fails here. The wingbeat's
// vertical force is compared at 1e-3 (relative), not round-off: the load rule stops each step at
// a data-dependent count, so a round-off change can move a stop by an iteration; a round-off
// change through capped steps moved this wingbeat's mean by 2e-4 (docs/performance.md: 1.1381 →
// 1.1379 W). The figure pins the code's answer (a regression, not a verification: the hover's
// lift is compared with the supplement in docs/coupling.md, where it falls short).
TEST(GoldenRegression, HawkmothHoverWingbeatPseudoIterations) {
  const Json s = run("run", "cases/hawkmoth/hover-g1.toml",
                     "\"flight.wingbeats\" = 1\n\"output.field_phases\" = []\n\"output.checkpoint_every\" = 0\n", "hover-g1-wb1");
  compare({{"hover-g1-wb1.pseudo_iterations_per_step", "at_most", 0.10, value(s, "results.pseudo_iterations_per_step")},
           {"hover-g1-wb1.steps_not_converged", "at_most", 0.0, value(s, "results.steps_not_converged")},
           {"hover-g1-wb1.vertical_force_over_weight", "equal", 1e-3, value(s, "results.wingbeats[0].vertical_force_over_weight")}});
}
