// The pressure outlet ("outflow", flow/bc.cpp; docs/numerics.md, "Outlet"): what it does to the
// boundary nodes, node by node, against its formula.
#include <cmath>

#include <gtest/gtest.h>

#include "flow/bc.hpp"
#include "meshgen/boxes.hpp"

using namespace flapsim;
using namespace flapsim::flow;

TEST(OutflowBc, VelocityExtrapolatedPressureFarFieldWhereFlowLeavesAndDrawsFluidInWhereItEnters) {
  // Outlets on both x faces of a box (outward normals −x and +x), u changing sign along y so
  // both faces have leaving and entering nodes. Every node: u, v, w copied from the first
  // interior node. Leaving (u·n >= 0): p = p∞. Entering: p = p∞ − ½(u·n)².
  meshgen::BoxSpec bs;
  bs.n = {9, 7, 2};
  bs.lo = {0, -1, 0};
  bs.hi = {2, 1, 0.1};
  std::array<FaceBc, 6> bc;
  bc[0].type = bc[1].type = bc_kind("outflow");
  bc[4].type = bc[5].type = bc_kind("periodic");
  Block b = make_block(meshgen::box(bs, "outlet"), bc, "outflow-test");
  EXPECT_EQ(b.lo[0], 1);                  // the outlet's nodes are set, not solved
  EXPECT_EQ(b.hi[0], b.L.ni - 1);
  EXPECT_EQ(b.pin, -1);                   // it holds the pressure level
  auto field = [](int c, double x, double y) {
    switch (c) {
      case 0: return 1.0 + x * y;
      case 1: return std::cos(2.0 * y) * (1.0 + 0.1 * x) - 0.2;   // changes sign along y
      case 2: return 0.3 + 0.2 * x;
      default: return 0.1 - 0.05 * y;
    }
  };
  for (long o = 0; o < b.L.size; ++o)
    for (int c = 0; c < 4; ++c) b.q[c][o] = field(c, b.x[0][o], b.x[1][o]);
  const FarState far{0.25, {0.2, -0.1, 0.05}};
  FlowParams prm;
  apply_bcs(b, prm, far);
  int leaving = 0, entering = 0;
  for (int side = 0; side < 2; ++side) {
    const int i = side == 0 ? 0 : b.L.ni - 1, ii = side == 0 ? 1 : b.L.ni - 2;
    const double nx = side == 0 ? -1.0 : 1.0;
    for (int j = 0; j < b.L.nj; ++j) {
      const long o = b.L.at(i, j, 0), oi = b.L.at(ii, j, 0);
      const double xi = b.x[0][oi], y = b.x[1][oi];
      const double u = field(1, xi, y);
      EXPECT_EQ(b.q[1][o], u);
      EXPECT_EQ(b.q[2][o], field(2, xi, y));
      EXPECT_EQ(b.q[3][o], field(3, xi, y));
      if (u * nx >= 0) {
        ++leaving;
        EXPECT_EQ(b.q[0][o], far.p);
      } else {
        ++entering;
        EXPECT_NEAR(b.q[0][o], far.p - 0.5 * u * u, 1e-15);
      }
    }
  }
  // the field above puts leaving and entering nodes on each face (a check of the set-up)
  EXPECT_GE(leaving, 4);
  EXPECT_GE(entering, 4);
}

TEST(OutflowBc, UniformStreamThroughTheOutletIsLeftAlone) {
  // A uniform stream leaving at p∞ is a solution the outlet must not disturb: every boundary
  // node keeps exactly the stream's value.
  meshgen::BoxSpec bs;
  bs.n = {7, 7, 2};
  std::array<FaceBc, 6> bc;
  bc[1].type = bc_kind("outflow");
  bc[4].type = bc[5].type = bc_kind("periodic");
  Block b = make_block(meshgen::box(bs, "stream"), bc, "outflow-test");
  const FarState far{0.5, {1.0, 0.2, 0.0}};
  for (long o = 0; o < b.L.size; ++o) {
    b.q[0][o] = far.p;
    for (int c = 0; c < 3; ++c) b.q[1 + c][o] = far.u[std::size_t(c)];
  }
  FlowParams prm;
  apply_bcs(b, prm, far);
  for (int j = 0; j < b.L.nj; ++j) {
    const long o = b.L.at(b.L.ni - 1, j, 0);
    EXPECT_EQ(b.q[0][o], far.p);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(b.q[1 + c][o], far.u[std::size_t(c)]);
  }
}
