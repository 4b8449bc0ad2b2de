// The order of the coupled flow-flight step (issue 10, "Show"): the Euler predictor-corrector of
// Liang & Sun (ESM §S3.1) is second order, so the body's state after one free wingbeat through
// the flow solver converges with an observed order near 2 as Δt halves.
// The hawkmoth on grid system 1, free from rest (body at the hover attitude, still air), the
// wings started from rest over a quarter wingbeat (flight.start_ramp = 0.25: the impulsive
// start's load spike is a singularity that no time step resolves and that left a Δt-dependent
// pitch-rate impulse in the first steps, docs/coupling.md "Coupling order"), one wingbeat at
// T/40, T/80 and T/160 (multiples of 20: the kinematics' breakpoints fall on steps), 100
// pseudo-iterations in every step whatever the residual (tolerance 1e-12 is never met). The
// pseudo-time error is checked where it is largest, at the finest level: T/160 at 200
// pseudo-iterations moves the end state by less than a tenth of the T/80 - T/160 difference (at
// T/40 the check passed with room to spare while T/160's own error was a third of the difference:
// docs/coupling.md). Bound: p >= 1.7 on u, w, q and θ (the issue's). Measured 24 Dec: orders u 2.66,
// w -2.97, q 0.96, θ -2.78, the T/160 level's pseudo-time error 0.33 of the difference after the
// ventral reversal — fails until the finest steps converge. About an hour on two cores: nightly.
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

State4 fly(int steps, int iterations) {
  const fs::path out = fs::path(FLAPSIM_BINARY_DIR) / "test-out" / "coupling-order" /
                       ("s" + std::to_string(steps) + "-i" + std::to_string(iterations));
  const std::string it = std::to_string(iterations);
  const auto r = tests::run_flapsim(
      "run " + (fs::path(FLAPSIM_SOURCE_DIR) / "cases/hawkmoth/hover-g1.toml").string() + " --threads 2 --out " + out.string() +
      " --set 'flight.mode=\"free\"' --set 'flight.start=\"initial\"' --set 'flight.integrator=\"heun\"'"
      " --set flight.wingbeats=1 --set flight.start_ramp=0.25 --set flight.steps_per_wingbeat=" + std::to_string(steps) +
      " --set solver.tolerance=1e-12 --set solver.max_iterations=" + it + " --set solver.min_iterations=" + it);
  EXPECT_EQ(r.code, 0) << r.err;
  const Json s = Json::parse(read_file(out / "summary.json"));
  const Json* res = s.find("results");
  return {res->find("u")->number(), res->find("w")->number(), res->find("q")->number(), res->find("pitch")->number()};
}

}  // namespace

TEST(CouplingOrderNightly, FreeFlightThroughTheFlowIsSecondOrderInTheTimeStep) {
  const State4 s40 = fly(40, 100), s80 = fly(80, 100), s160 = fly(160, 100), s160b = fly(160, 200);
  const char* names[4] = {"u", "w", "q", "theta"};
  for (int k = 0; k < 4; ++k) {
    const double e1 = std::abs(s40[k] - s80[k]), e2 = std::abs(s80[k] - s160[k]);
    const double ep = std::abs(s160b[k] - s160[k]);
    const double p = std::log2(e1 / e2);
    std::printf("%s: T/40 %.8e T/80 %.8e T/160 %.8e  order %.3f  pseudo (T/160 at 200 its) %.3e\n", names[k], s40[k], s80[k],
                s160[k], p, ep);
    EXPECT_LT(ep, 0.1 * e2) << names[k] << ": the pseudo-time error is not below the time-step error";
    EXPECT_GE(p, 1.7) << names[k];
  }
}
