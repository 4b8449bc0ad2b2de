// The order of the coupled flow-flight step (issue 10, "Show"): the Euler predictor-corrector of
// Liang & Sun (ESM §S3.1) is second order, so the body's state after a stretch of free flight
// through the flow solver, at Δt, Δt/2 and Δt/4, converges with an observed order near 2.
// The hawkmoth on grid system 1, free from rest (body at the hover attitude, still air), half a
// wingbeat at T/20, T/40 and T/80 (multiples of 20: the kinematics' breakpoints fall on steps),
// 160 pseudo-iterations in every step whatever the residual (tolerance 1e-12 is never met).
// The pseudo-time error is checked to sit below the time-step error: T/20 at 320 pseudo-
// iterations moves the end state by less than a tenth of the T/40 - T/80 difference, so the
// differences measure the time step. (At 60 pseudo-iterations and T/40 ... T/160 it did not:
// docs/coupling.md "Coupling order".) Bound: p >= 1.7 on u, w, q and θ (the issue's). About
// 20 minutes on two cores: label nightly.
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
      " --set flight.wingbeats=0.5 --set flight.steps_per_wingbeat=" + std::to_string(steps) +
      " --set solver.tolerance=1e-12 --set solver.max_iterations=" + it + " --set solver.min_iterations=" + it);
  EXPECT_EQ(r.code, 0) << r.err;
  const Json s = Json::parse(read_file(out / "summary.json"));
  const Json* res = s.find("results");
  return {res->find("u")->number(), res->find("w")->number(), res->find("q")->number(), res->find("pitch")->number()};
}

}  // namespace

TEST(CouplingOrderNightly, FreeFlightThroughTheFlowIsSecondOrderInTheTimeStep) {
  const State4 a = fly(20, 160), b = fly(40, 160), c = fly(80, 160), a2 = fly(20, 320);
  const char* names[4] = {"u", "w", "q", "theta"};
  for (int k = 0; k < 4; ++k) {
    const double e1 = std::abs(a[k] - b[k]), e2 = std::abs(b[k] - c[k]), ep = std::abs(a2[k] - a[k]);
    const double p = std::log2(e1 / e2);
    std::printf("%s: T/20 %.8e  T/40 %.8e  T/80 %.8e  |20-40| %.3e  |40-80| %.3e  order %.3f  pseudo (T/20 at 320 its) %.3e\n",
                names[k], a[k], b[k], c[k], e1, e2, p, ep);
    EXPECT_LT(ep, 0.1 * e2) << names[k] << ": the pseudo-time error is not below the time-step error";
    EXPECT_GE(p, 1.7) << names[k];
  }
}
