// The convective residual's order of accuracy in a periodic direction (flow.upwind_order, issue
// 14): a smooth one-dimensional field q(x) on a periodic box, R of the exact nodal values against
// the exact flux derivative. The κ = 1/3 scheme's truncation error falls as h³, the fifth-order
// correction's as h⁵ (kernels/flux_fds_K.hpp, docs/numerics.md "Fifth-order upwinding"), along i
// (the line pass), along j (the ring of face rows) and along k (the plane march's ring of face
// planes, flow/residual.cpp `March`, its slabs' first planes included). Bounds: 0.2 below the design order, the
// observed order on 16 → 32 → 64 nodes per period being within 0.1 of it once h is small.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "flow/flow_solver.hpp"
#include "flow/bc.hpp"
#include "flow/sweeps.hpp"
#include "run/flow_case.hpp"
#include "tests/run/periodic_box.hpp"

using namespace flapsim;
using namespace flapsim::flow;

namespace {
const double PI = std::acos(-1.0);

// q(s) along the varying coordinate s; (p, u, v, w) with u the velocity along s.
std::array<double, 4> field(double s) { return {0.3 * std::sin(s), 1.0 + 0.5 * std::sin(s), 0.2 * std::cos(2 * s), 0.1}; }
// dE/ds of the flux along s, E = [β u, u² + p, u v, u w] (inviscid, static grid)
std::array<double, 4> flux_derivative(double s, double beta) {
  const double p1 = 0.3 * std::cos(s), u = 1.0 + 0.5 * std::sin(s), u1 = 0.5 * std::cos(s), v = 0.2 * std::cos(2 * s),
               v1 = -0.4 * std::sin(2 * s), w = 0.1;
  return {beta * u1, 2 * u * u1 + p1, u1 * v + u * v1, u1 * w};
}

// The state slots of the field's (p, u along s, v, w): u goes to the velocity along direction d.
std::array<int, 4> slots(int d) { return d == 0 ? std::array<int, 4>{0, 1, 2, 3} : d == 1 ? std::array<int, 4>{0, 2, 1, 3} : std::array<int, 4>{0, 3, 1, 2}; }

// Largest |J R − dE/ds| over the nodes, n nodes per period along direction d (0: x, 1: y, 2: z).
double truncation(int n, int d, int order) {
  const int ni = d == 0 ? n + 1 : 2, nj = d == 1 ? n + 1 : 2, nk = d == 2 ? n + 1 : 2;
  const double h = 2 * PI / n;
  Case c = Case::from_string(tests::periodic_box("order", ni, nj, nk, d == 0 ? 2 * PI : h, d == 1 ? 2 * PI : h, d == 2 ? 2 * PI : h), "order.toml");
  const run::FlowCase fc = run::read_flow_case(c);
  FlowParams prm;
  prm.re = 1e300;   // inviscid: only the convective residual
  prm.beta = 10;
  prm.upwind_order = order;
  FlowSolver s(make_block(fc.grid, fc.bc, "order"), prm, FarState{}, PrescribedMotion{}, 1);
  const std::array<int, 4> sl = slots(d);
  s.set_field([&](double x, double y, double z) {
    const auto q = field(d == 0 ? x : d == 1 ? y : z);
    std::array<double, 4> out{};
    for (int v = 0; v < 4; ++v) out[std::size_t(sl[std::size_t(v)])] = q[std::size_t(v)];   // u along the varying direction
    return out;
  });
  Block& B = s.block();
  apply_bcs(B, prm, FarState{});
  residual<kernels::arch>(B, prm, TimeTerm{});
  double e = 0;
  for (int k = 0; k < B.L.nk; ++k)
    for (int j = 0; j < B.L.nj; ++j)
      for (int i = 0; i < B.L.ni; ++i) {
        const long o = B.L.at(i, j, k);
        const auto ex = flux_derivative(B.x[std::size_t(d)][o], prm.beta);
        for (int v = 0; v < 4; ++v) e = std::max(e, std::fabs(B.res[sl[std::size_t(v)]][o] * B.geo[0][o] - ex[std::size_t(v)]));
      }
  return e;
}

void expect_order(int d, int order) {
  double e[3];
  const int n[3] = {16, 32, 64};
  for (int g = 0; g < 3; ++g) e[g] = truncation(n[g], d, order);
  const double o1 = std::log2(e[0] / e[1]), o2 = std::log2(e[1] / e[2]);
  std::printf("direction %d, upwind_order %d: max error %.3e %.3e %.3e, observed order %.2f %.2f\n", d, order, e[0], e[1], e[2], o1, o2);
  EXPECT_GE(o2, order - 0.2);
}
}  // namespace

TEST(UpwindOrder, KappaSchemeIsThirdOrderAlongIJAndK) {
  expect_order(0, 3);
  expect_order(1, 3);
  expect_order(2, 3);
}

TEST(UpwindOrder, FifthOrderCorrectionIsFifthOrderAlongIJAndK) {
  expect_order(0, 5);
  expect_order(1, 5);
  expect_order(2, 5);
}

// Beside an overset hole the fifth-order stencil would read the hole's stale values: there the
// correction is dropped and the κ-scheme stays (flow/residual.cpp five_weights). A hole of stale
// values (1e6) two receiver layers away along i: the first solved node beside the fringe gets
// exactly the κ-scheme's residual, a node four further in the fifth-order one (they differ).
TEST(UpwindOrder, NodeBesideAHoleFringeKeepsTheKappaScheme) {
  auto residual_with_hole = [](int order) {
    const int n = 32;
    const double h = 2 * PI / n;
    Case c = Case::from_string(tests::periodic_box("hole", n + 1, 2, 2, 2 * PI, h, h), "hole.toml");
    const run::FlowCase fc = run::read_flow_case(c);
    FlowParams prm;
    prm.re = 1e300;
    prm.beta = 10;
    prm.upwind_order = order;
    FlowSolver s(make_block(fc.grid, fc.bc, "hole"), prm, FarState{}, PrescribedMotion{}, 1);
    s.set_field([&](double x, double, double) { return field(x); });
    Block& B = s.block();
    apply_bcs(B, prm, FarState{});
    B.iblank.assign(std::size_t(B.L.size), 1);
    for (int i = 10; i <= 14; ++i) {   // hole 10..12, receivers 13, 14, first solved node 15
      const long o = B.L.at(i, 0, 0);
      B.iblank[std::size_t(o)] = i <= 12 ? 0 : -1;
      if (i <= 12)
        for (int v = 0; v < 4; ++v) B.q[v][o] = 1e6;
    }
    residual<kernels::arch>(B, prm, TimeTerm{});
    return std::array<double, 2>{B.res[1][B.L.at(15, 0, 0)], B.res[1][B.L.at(19, 0, 0)]};
  };
  const auto k3 = residual_with_hole(3), k5 = residual_with_hole(5);
  EXPECT_EQ(k5[0], k3[0]);             // beside the fringe: the κ-scheme, no stale value read
  EXPECT_GT(std::fabs(k5[1] - k3[1]), 1e-8);   // further in: the fifth-order correction
  EXPECT_LT(std::fabs(k5[1] - k3[1]), 1e-3);
}
