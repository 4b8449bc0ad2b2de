// The order of the coupled flow-flight step (issue 10, "Show"): the Euler predictor-corrector of
// Liang & Sun (ESM §S3.1) is second order, so the body's state after one free wingbeat through
// the flow solver converges with an observed order near 2 as Δt halves, once every step is
// converged in pseudo-time.
// The hawkmoth free from rest (body at the hover attitude, still air), the wings started from
// rest over a quarter wingbeat (flight.start_ramp = 0.25: the impulsive start's load spike left a
// Δt-dependent pitch-rate impulse in the first steps, docs/coupling.md "Coupling order"), one
// wingbeat at T/40, T/80 and T/160 (multiples of 20: the kinematics' breakpoints fall on steps).
// Every step stops on the loads (solver.load_tolerance = 1e-4 of the weight, cap 400; the
// residual rule off): at a fixed 100 iterations the T/160 level's own pseudo-time error was a
// third of the T/80 - T/160 difference and the orders failed. On a coarse grid (wing 31x26x20,
// background 53³, 2.6x fewer points than grid system 1): the order is a property of the time
// step, and at 1e-4 grid system 1 costs ~400 iterations per step (1.5 h for T/160 alone).
// The pseudo-time error is sized at the finest level: T/160 at 3e-4 differs from T/160 at 1e-4 by
// less than a tenth of the T/80 - T/160 difference (so the 1e-4 level's own error, if it falls
// with the tolerance, is smaller still). Bound: p >= 1.7 on u, w, q and θ (the issue's).
// Measured 24 Dec (one thread per run): T/40 158, T/80 248, T/160 300 iterations per step;
// second order to t/T = 0.45 (u 2.54, q 2.22, θ 2.18), then T/160 parts over the ventral reversal
// and the end-state orders are u -0.41, w -1.24, q -3.95, θ -1.31 (the 3e-4 check passes at 0.07):
// fails, docs/coupling.md "Converged steps, on a coarse grid". About 1.5 h on two cores: nightly.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>

#include "common/files.hpp"
#include "common/json.hpp"
#include "tests/flapsim_cli.hpp"

using namespace flapsim;
namespace fs = std::filesystem;

namespace {

using State4 = std::array<double, 4>;   // u, w, q, θ at the end

State4 fly(int steps, const std::string& tolerance) {
  const fs::path out = fs::path(FLAPSIM_BINARY_DIR) / "test-out" / "coupling-order" / ("s" + std::to_string(steps) + "-t" + tolerance);
  const auto r = tests::run_flapsim(
      "run " + (fs::path(FLAPSIM_SOURCE_DIR) / "cases/hawkmoth/hover-g1.toml").string() + " --threads 2 --out " + out.string() +
      " --set 'flight.mode=\"free\"' --set 'flight.start=\"initial\"' --set 'flight.integrator=\"heun\"'"
      " --set flight.wingbeats=1 --set flight.start_ramp=0.25 --set flight.steps_per_wingbeat=" + std::to_string(steps) +
      " --set 'mesh.wing.dims=[31,26,20]' --set mesh.wing.first_layer=0.003 --set mesh.wing.edge_spacing=0.008"
      " --set 'mesh.background.dims=[53,53,53]' --set mesh.wing.root_extension=1.3"
      " --set solver.tolerance=1e-12 --set solver.max_iterations=400 --set solver.min_iterations=10 --set solver.load_tolerance=" + tolerance);
  EXPECT_EQ(r.code, 0) << r.err;
  const Json s = Json::parse(read_file(out / "summary.json"));
  const Json* res = s.find("results");
  return {res->find("u")->number(), res->find("w")->number(), res->find("q")->number(), res->find("pitch")->number()};
}

}  // namespace

TEST(CouplingOrderNightly, FreeFlightThroughTheFlowIsSecondOrderInTheTimeStep) {
  const State4 s40 = fly(40, "1e-4"), s80 = fly(80, "1e-4"), s160 = fly(160, "1e-4"), s160b = fly(160, "3e-4");
  const char* names[4] = {"u", "w", "q", "theta"};
  for (int k = 0; k < 4; ++k) {
    const double e1 = std::abs(s40[k] - s80[k]), e2 = std::abs(s80[k] - s160[k]);
    const double ep = std::abs(s160b[k] - s160[k]);
    const double p = std::log2(e1 / e2);
    std::printf("%s: T/40 %.8e T/80 %.8e T/160 %.8e  order %.3f  pseudo (T/160 at 3e-4) %.3e\n", names[k], s40[k], s80[k],
                s160[k], p, ep);
    EXPECT_LT(ep, 0.1 * e2) << names[k] << ": the pseudo-time error is not below the time-step error";
    EXPECT_GE(p, 1.7) << names[k];
  }
}
