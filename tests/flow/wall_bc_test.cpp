// The no-slip wall ("wall", flow/bc.cpp; docs/numerics.md §9.1) node by node: the velocity is the
// wall's (rigid motion plus slip), the pressure satisfies the normal momentum relation.
#include <cmath>

#include <gtest/gtest.h>

#include "flow/bc.hpp"
#include "meshgen/boxes.hpp"

using namespace flapsim;
using namespace flapsim::flow;

namespace {
Block wall_box() {
  meshgen::BoxSpec bs;
  bs.n = {9, 11, 2};
  bs.lo = {-1, 0, 0};
  bs.hi = {1, 1, 0.1};
  std::array<FaceBc, 6> bc;
  bc[2].type = bc_kind("wall");          // y = 0
  bc[2].slip = {1.0, 0.0, 0.25};
  bc[4].type = bc[5].type = bc_kind("periodic");
  return make_block(meshgen::box(bs, "wall"), bc, "wall-test");
}
}  // namespace

TEST(WallBc, VelocityIsTheRotatingWallsPlusItsSlip) {
  // Block translating with V0 and spinning with Ω about z: u = V0 + Ω×x + slip at every wall node.
  Block b = wall_box();
  RigidMotion m;
  m.V0 = {0.3, -0.2, 0.0};
  m.omega = {0.0, 0.0, 0.5};
  apply_motion(b, m);
  for (long o = 0; o < b.L.size; ++o)
    for (int c = 0; c < 4; ++c) b.q[c][o] = 0.7 + 0.1 * c;
  FlowParams prm;
  apply_bcs(b, prm, FarState{});
  for (int i = 0; i < b.L.ni; ++i) {
    const long o = b.L.at(i, 0, 0);
    const double x = b.x[0][o], y = b.x[1][o];
    EXPECT_NEAR(y, 0.0, 1e-15);
    EXPECT_NEAR(b.q[1][o], 0.3 - 0.5 * y + 1.0, 1e-14);
    EXPECT_NEAR(b.q[2][o], -0.2 + 0.5 * x, 1e-14);
    EXPECT_NEAR(b.q[3][o], 0.25, 1e-14);
  }
}

TEST(WallBc, PressureSatisfiesTheNormalMomentumRelationOfAnAcceleratingWall) {
  // Wall accelerating with a = (0, 2, 0): at the wall ∂p/∂n = −a·n, here ∂p/∂y = −2. An interior
  // p = c(x) − 2y + 0.5y² has that gradient at y = 0, and the one-sided second-order difference
  // the BC uses is exact for quadratics, so the wall node must get p = c(x) to rounding.
  Block b = wall_box();
  RigidMotion m;
  m.A0 = {0.0, 2.0, 0.0};
  apply_motion(b, m);
  auto c = [](double x) { return 0.4 + 0.3 * x; };
  for (long o = 0; o < b.L.size; ++o) {
    const double x = b.x[0][o], y = b.x[1][o];
    b.q[0][o] = c(x) - 2.0 * y + 0.5 * y * y + 9.0 * (y == 0.0);   // the wall value is overwritten
    for (int k = 1; k < 4; ++k) b.q[k][o] = 0.0;
  }
  FlowParams prm;
  apply_bcs(b, prm, FarState{});
  for (int i = 0; i < b.L.ni; ++i) {
    const long o = b.L.at(i, 0, 0);
    EXPECT_NEAR(b.q[0][o], c(b.x[0][o]), 1e-13) << "i = " << i;
  }
  // and at rest the wall pressure is the zero-normal-gradient extrapolation (4p₁ − p₂)/3
  Block r = wall_box();
  for (long o = 0; o < r.L.size; ++o) r.q[0][o] = 1.0 + r.x[1][o] * r.x[1][o];
  apply_bcs(r, prm, FarState{});
  const double h = 0.1;
  EXPECT_NEAR(r.q[0][r.L.at(4, 0, 0)], (4 * (1 + h * h) - (1 + 4 * h * h)) / 3, 1e-14);
}
