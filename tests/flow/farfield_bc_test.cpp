// The characteristic far field ("farfield", flow/bc.cpp; docs/numerics.md §9.4) node by node, on
// a static face: with λ± = Θ ± √(Θ² + β) from the interior normal velocity Θ, the outgoing
// invariant p + λ₊u_n keeps the interior's value and the incoming one p + λ₋u_n the far
// field's; the shear invariant t·u − t·u_up (p + Θu_n)/(β + Θ²) is carried from the upwind
// state (far field where flow enters, interior where it leaves).
#include <cmath>

#include <gtest/gtest.h>

#include "flow/bc.hpp"
#include "meshgen/boxes.hpp"

using namespace flapsim;
using namespace flapsim::flow;

TEST(FarfieldBc, BoundaryNodesCarryTheCharacteristicInvariants) {
  meshgen::BoxSpec bs;
  bs.n = {7, 9, 2};
  bs.lo = {0, -1, 0};
  bs.hi = {1, 1, 0.1};
  std::array<FaceBc, 6> bc;
  bc[1].type = bc_kind("farfield");      // x = 1, outward normal +x
  bc[4].type = bc[5].type = bc_kind("periodic");
  Block b = make_block(meshgen::box(bs, "far"), bc, "farfield-test");
  auto field = [](int c, double x, double y) {
    switch (c) {
      case 0: return 0.2 + 0.5 * x * y;
      case 1: return 0.8 * y + 0.1 * x;   // leaves for y > 0, enters for y < 0
      case 2: return 0.3 - 0.2 * y;
      default: return 0.05 * x;
    }
  };
  for (long o = 0; o < b.L.size; ++o)
    for (int c = 0; c < 4; ++c) b.q[c][o] = field(c, b.x[0][o], b.x[1][o]);
  FlowParams prm;
  prm.beta = 5.0;
  const FarState far{-0.1, {0.4, 0.1, -0.2}};
  apply_bcs(b, prm, far);
  int in = 0, out = 0;
  for (int j = 0; j < b.L.nj; ++j) {
    const long o = b.L.at(b.L.ni - 1, j, 0), oi = b.L.at(b.L.ni - 2, j, 0);
    const double xi = b.x[0][oi], y = b.x[1][oi];
    const double pi = field(0, xi, y), th = field(1, xi, y);
    const double c = std::sqrt(th * th + prm.beta), lp = th + c, lm = th - c;
    const double pb = b.q[0][o], unb = b.q[1][o];
    EXPECT_NEAR(pb + lp * unb, pi + lp * th, 1e-13);
    EXPECT_NEAR(pb + lm * unb, far.p + lm * far.u[0], 1e-13);
    const bool inflow = th < 0;
    (inflow ? in : out)++;
    const double pu = inflow ? far.p : pi, unu = inflow ? far.u[0] : th;
    const double tu[2] = {inflow ? far.u[1] : field(2, xi, y), inflow ? far.u[2] : field(3, xi, y)};
    const double k = prm.beta + th * th;
    for (int t = 0; t < 2; ++t)
      EXPECT_NEAR(b.q[2 + t][o] - tu[t] * (pb + th * unb) / k, tu[t] - tu[t] * (pu + th * unu) / k, 1e-13);
  }
  EXPECT_GE(in, 3);
  EXPECT_GE(out, 3);
}

TEST(FarfieldBc, TheFarFieldStreamItselfIsLeftAlone) {
  // Interior equal to the far field, entering and leaving alike: the boundary takes it exactly.
  for (double ux : {0.6, -0.6}) {
    meshgen::BoxSpec bs;
    bs.n = {7, 7, 2};
    std::array<FaceBc, 6> bc;
    bc[1].type = bc_kind("farfield");
    bc[4].type = bc[5].type = bc_kind("periodic");
    Block b = make_block(meshgen::box(bs, "far"), bc, "farfield-test");
    const FarState far{0.3, {ux, 0.2, -0.1}};
    for (long o = 0; o < b.L.size; ++o) {
      b.q[0][o] = far.p;
      for (int c = 0; c < 3; ++c) b.q[1 + c][o] = far.u[std::size_t(c)];
    }
    apply_bcs(b, FlowParams{}, far);
    for (int j = 0; j < b.L.nj; ++j)
      for (int c = 0; c < 4; ++c)
        EXPECT_NEAR(b.q[c][b.L.at(b.L.ni - 1, j, 0)], c == 0 ? far.p : far.u[std::size_t(c - 1)], 1e-14);
  }
}
