// The order of the coupled flow-flight step (issue 10, "Show"): the Euler predictor-corrector of
// Liang & Sun (ESM §S3.1) is second order, so the body's state after a stretch of free flight
// through the flow solver converges with an observed order near 2 as Δt halves.
// The hawkmoth on grid system 1, free from rest (body at the hover attitude, still air), half a
// wingbeat at T/20, T/40, T/80 and T/160 (multiples of 20: the kinematics' breakpoints fall on
// steps), 160 pseudo-iterations in every step whatever the residual (tolerance 1e-12 is never
// met). The pseudo-time error is checked to sit below the time-step error: T/20 at 320 pseudo-
// iterations moves the end state by less than a tenth of the T/40 - T/80 difference. Bound:
// p >= 1.7 on u, w, q and θ (the issue's) on both triples, (T/20, T/40, T/80) and (T/40, T/80,
// T/160). Measured 24 Dec (docs/coupling.md "Coupling order"): the coarse triple passes (2.93,
// 3.37, 1.74, 4.51), the fine one does not (u −0.62, w 1.20, q 2.45, θ −1.60: T/160 leaves the
// trend by 7e-4 rad in θ whatever the iterations) — an open defect of the coupled step below
// T/80, which this test reports until it is found. About 35 minutes on two cores: nightly.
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
  const State4 s20 = fly(20, 160), s40 = fly(40, 160), s80 = fly(80, 160), s160 = fly(160, 160), s20b = fly(20, 320);
  const char* names[4] = {"u", "w", "q", "theta"};
  for (int k = 0; k < 4; ++k) {
    const double e1 = std::abs(s20[k] - s40[k]), e2 = std::abs(s40[k] - s80[k]), e3 = std::abs(s80[k] - s160[k]);
    const double ep = std::abs(s20b[k] - s20[k]);
    const double p_coarse = std::log2(e1 / e2), p_fine = std::log2(e2 / e3);
    std::printf("%s: T/20 %.8e T/40 %.8e T/80 %.8e T/160 %.8e  orders %.3f (20-40-80) %.3f (40-80-160)  pseudo (T/20 at 320 its) %.3e\n",
                names[k], s20[k], s40[k], s80[k], s160[k], p_coarse, p_fine, ep);
    EXPECT_LT(ep, 0.1 * e2) << names[k] << ": the pseudo-time error is not below the time-step error";
    EXPECT_GE(p_coarse, 1.7) << names[k] << " (T/20, T/40, T/80)";
    EXPECT_GE(p_fine, 1.7) << names[k] << " (T/40, T/80, T/160)";
  }
}
