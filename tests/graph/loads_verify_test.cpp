// Wall loads (graph/loads.hpp) against exact integrals on a cylinder O-grid (radius 0.5,
// length 0.4, 97 azimuthal points, symmetry end planes, so the wall is the lateral surface):
//  - uniform pressure: zero force (closed periodic surface; round-off, 1e-12);
//  - p = x: F = −∮ p n dA = −V e_x with V = π r² L (Gauss); 2nd-order metrics on a 96-gon:
//    within 0.5 %;
//  - potential vortex u_θ = 1/r: the wall shear torque M_z = −4π L/Re (τ_rθ = μ r ∂_r(u_θ/r));
//    one-sided 2nd-order wall gradients on a stretched radial grid: within 2 %.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "flow/loads.hpp"
#include "flow/verification_blocks.hpp"

using namespace flapsim;
using namespace flapsim::flow;

namespace {
Block cylinder() { return cylinder_block(97, 41, 5, 0.5, 1.5, 0.0, 0.4, true); }

void set(Block& b, double (*f)(double, double, int)) {
  for (long o = 0; o < b.L.size; ++o)
    for (int c = 0; c < 4; ++c) b.q[c][o] = f(b.x[0][o], b.x[1][o], c);
}
}  // namespace

TEST(LoadsVerify, CylinderPressureAndShearMatchExactIntegrals) {
  const double pi = std::numbers::pi, r = 0.5, len = 0.4, re = 50;
  Block b = cylinder();
  set(b, [](double, double, int c) { return c == 0 ? 2.0 : 0.0; });
  Loads l = wall_loads(b, re, {0, 0, 0});
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(l.force[c], 0.0, 1e-12);

  set(b, [](double x, double, int c) { return c == 0 ? x : 0.0; });
  l = wall_loads(b, re, {0, 0, 0});
  EXPECT_NEAR(l.force[0], -pi * r * r * len, 0.005 * pi * r * r * len);
  EXPECT_NEAR(l.force[1], 0.0, 1e-12);

  set(b, [](double x, double y, int c) {
    double r2 = x * x + y * y;
    return c == 1 ? -y / r2 : c == 2 ? x / r2 : 0.0;
  });
  l = wall_loads(b, re, {0, 0, 0});
  const double mz = -4 * pi * len / re;
  EXPECT_NEAR(l.moment[2], mz, 0.02 * std::fabs(mz));
  EXPECT_NEAR(l.force_v[0], 0.0, 1e-3 * std::fabs(mz));
  EXPECT_DOUBLE_EQ(l.power, 0.0);   // the wall is at rest
}
