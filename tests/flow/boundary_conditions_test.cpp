// Boundary conditions the verification cases do not cover: symmetry planes, the O-grid cut and
// the axis (collapsed pole lines of a spherical O-grid).
#include <cmath>

#include <gtest/gtest.h>

#include "common/error.hpp"
#include "flow/bc.hpp"
#include "flow/flow_solver.hpp"
#include "flow/verification_blocks.hpp"
#include "meshgen/boxes.hpp"

using namespace flapsim;
using namespace flapsim::flow;

namespace {
FlowSolver cavity(Bc zface, int nk) {
  meshgen::BoxSpec bs;
  bs.n = {17, 17, nk};
  bs.hi = {1, 1, 0.1};
  std::array<FaceBc, 6> bc;
  for (auto& f : bc) f.type = bc_kind("wall");
  bc[3].slip = {1, 0, 0};
  bc[4].type = bc[5].type = zface;
  FlowParams prm;
  prm.re = 50;
  FlowSolver s(make_block(meshgen::box(bs, "c"), bc, "bc-test"), prm, FarState{}, PrescribedMotion{}, 1);
  s.set_uniform(0, {0, 0, 0});
  PseudoControl pc;
  pc.max_iterations = 20000;
  pc.tolerance = 1e-11;
  pc.tol_div = 1e-11;
  EXPECT_TRUE(s.solve_steady(pc).converged);
  return s;
}
}  // namespace

TEST(BoundaryConditions, SymmetryPlanesKeepATwoDimensionalFlowEqualToThePeriodicSlab) {
  // A 2-D flow between two symmetry planes has no z-variation, so its steady state must equal
  // the periodic slab's (same in-plane stencil), with w = 0, to the convergence level. (During
  // the iterations the planes differ: the LU-SGS chunks split the slab along z.)
  FlowSolver sym = cavity(bc_kind("symmetry"), 3), per = cavity(bc_kind("periodic"), 2);
  const Block &a = sym.block(), &b = per.block();
  double du = 0, w = 0;
  for (int k = 0; k < a.L.nk; ++k)
    for (int j = 0; j < 17; ++j)
      for (int i = 0; i < 17; ++i) {
        du = std::max(du, std::fabs(a.q[1][a.L.at(i, j, k)] - b.q[1][b.L.at(i, j, 0)]));
        w = std::max(w, std::fabs(a.q[3][a.L.at(i, j, k)]));
      }
  EXPECT_LE(du, 1e-8);
  EXPECT_LE(w, 1e-8);
  EXPECT_GT(std::fabs(b.q[1][b.L.at(8, 8, 0)]), 0.05);   // a real flow developed
}

TEST(BoundaryConditions, OGridCutPreservesUniformFlowOnAnAnnulus) {
  // i wraps around an annulus (the last point repeats the first: zero period vector), j is
  // radial with Dirichlet faces, k a periodic slab: uniform flow must stay uniform.
  const int ni = 33, nj = 9;
  kernels::GridPoints g("annulus", ni, nj, 2);
  const double pi = std::acos(-1.0);
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        double th = -2 * pi * i / (ni - 1), r = 0.5 + 1.5 * std::pow(double(j) / (nj - 1), 1.3);
        if (i == ni - 1) th = 0;   // exactly the first point
        g.set(i, j, k, {r * std::cos(th), r * std::sin(th), 0.1 * k});
      }
  std::array<FaceBc, 6> bc;
  bc[0].type = bc[1].type = bc_kind("periodic");
  bc[4].type = bc[5].type = bc_kind("periodic");
  FlowParams prm;
  FlowSolver s(make_block(g, bc, "annulus"), prm, FarState{}, PrescribedMotion{}, 2);
  EXPECT_EQ(s.block().L.ni, ni - 1);
  s.set_uniform(0.2, {1.0, -0.5, 0.0});
  PseudoControl pc;
  pc.max_iterations = 20;
  pc.tolerance = 1e-30;
  s.solve_steady(pc);
  const Block& b = s.block();
  double dev = 0;
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < ni - 1; ++i) {
      long o = b.L.at(i, j, 0);
      dev = std::max({dev, std::fabs(b.q[0][o] - 0.2), std::fabs(b.q[1][o] - 1.0), std::fabs(b.q[2][o] + 0.5)});
    }
  EXPECT_LE(dev, 1e-12);
}

namespace {
meshgen::SphereSpec small_sphere() {
  meshgen::SphereSpec ss;
  ss.ni = 17; ss.nj = 9; ss.nk = 13;
  ss.first_layer = 0.05;
  ss.outer_radius = 2.0;
  return ss;
}
}  // namespace

TEST(AxisBoundary, PoleFacesGetTheLimitsOfTheDegenerateMetrics) {
  // Spherical O-grid with axis faces at k = 0, nk − 1: 1/J = J = a^{lm} = 0 and S^j = S^k = 0
  // on the poles, S^i (the only area vector that survives) finite; the poles are not solved.
  const auto ss = small_sphere();
  Block b = sphere_block(ss, false);
  EXPECT_EQ(b.ring[4], 0);
  EXPECT_EQ(b.ring[5], 0);
  EXPECT_EQ(b.lo[2], 1);
  EXPECT_EQ(b.hi[2], ss.nk - 1);   // solved k in [1, nk − 1)
  for (int k : {0, ss.nk - 1})
    for (int j = 0; j < b.L.nj; ++j)
      for (int i = -2; i < b.L.ni + 2; ++i) {
        const long o = b.L.at(i, j, k);
        for (int c = 0; c < 8; ++c) EXPECT_EQ(b.geo[c][o], 0.0) << i << " " << j << " " << k;
        for (int c = 0; c < 3; ++c) { EXPECT_EQ(b.Sb[3 + c][o], 0.0); EXPECT_EQ(b.Sb[6 + c][o], 0.0); }
        double si = 0;
        for (int c = 0; c < 3; ++c) si += b.Sb[c][o] * b.Sb[c][o];
        EXPECT_GT(si, 0.0);
      }
  for (long o = 0; o < b.L.size; ++o)
    for (int c = 0; c < 8; ++c) ASSERT_TRUE(std::isfinite(b.geo[c][o]));
  // Without the axis BC the collapsed poles are refused (1/J = 0), and an axis face must collapse.
  std::array<FaceBc, 6> bc;
  bc[0].type = bc[1].type = bc_kind("periodic");
  EXPECT_THROW(make_block(meshgen::sphere(ss), bc, "t"), InputError);
  bc[2].type = bc_kind("axis");
  bc[4].type = bc[5].type = bc_kind("axis");
  EXPECT_THROW(make_block(meshgen::sphere(ss), bc, "t"), InputError);
}

TEST(AxisBoundary, AxisNodesTakeTheMeanOfTheFirstInteriorRing) {
  // q = a quadratic field: each pole node must equal the mean over i of the k = 1 (or nk − 2)
  // ring at the same j, which for the linear part is the exact value at the ring's centre
  // (within O(ρ²) of the axis value). At the wall-axis corner the velocity keeps its no-slip
  // value and only p is averaged.
  Block b = sphere_block(small_sphere(), true);
  auto f = [](int c, double x, double y, double z) { return 0.3 * c + 1.0 + 0.7 * x - 0.4 * y + 0.9 * z + 0.2 * (y * y + z * z); };
  for (long o = 0; o < b.L.size; ++o)
    for (int c = 0; c < 4; ++c) b.q[c][o] = f(c, b.x[0][o], b.x[1][o], b.x[2][o]);
  FlowParams prm;
  apply_bcs(b, prm, FarState{});
  const auto& L = b.L;
  for (int side = 0; side < 2; ++side) {
    const int k = side == 0 ? 0 : L.nk - 1, kin = side == 0 ? 1 : L.nk - 2;
    for (int j = 1; j < L.nj; ++j) {
      for (int c = 0; c < 4; ++c) {
        double m = 0, rho2 = 0;
        for (int i = 0; i < L.ni; ++i) {
          const long o = L.at(i, j, kin);
          m += f(c, b.x[0][o], b.x[1][o], b.x[2][o]);
          rho2 = b.x[1][o] * b.x[1][o] + b.x[2][o] * b.x[2][o];
        }
        m /= L.ni;
        const long oa = L.at(0, j, k);
        // the mean of the ring differs from the linear part at its centre by the quadratic term
        const long o1 = L.at(0, j, kin);
        EXPECT_NEAR(m, f(c, b.x[0][o1], 0, 0) + 0.2 * rho2, 1e-12);
        for (int i = 0; i < L.ni; ++i) EXPECT_NEAR(b.q[c][L.at(i, j, k)], m, 1e-14);
        EXPECT_NEAR(b.q[c][oa], f(c, b.x[0][oa], 0, 0), 0.5 * rho2 + 1.0 * std::fabs(b.x[0][o1] - b.x[0][oa]));
      }
    }
    double pw = 0;
    for (int i = 0; i < L.ni; ++i) pw += b.q[0][L.at(i, 0, kin)] / L.ni;
    EXPECT_NEAR(b.q[0][L.at(3, 0, k)], pw, 1e-14);                       // p from the wall ring
    for (int c = 1; c < 4; ++c) EXPECT_EQ(b.q[c][L.at(3, 0, k)], 0.0);   // no-slip at the corner
  }
}
