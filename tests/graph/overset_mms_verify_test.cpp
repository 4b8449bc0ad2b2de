// Steady manufactured solution on an overset pair: a curved, stretched body block, rotated
// against the axes, overlapping a stretched Cartesian background; the body's two outer node
// layers are receivers interpolated from the background every pseudo-iteration.
// Tolerance (issue 5 "Show"): observed L2 order >= 1.8 on the field nodes of both blocks,
// from the two finer of three grid pairs. Design order 2: the scheme is 2nd order at
// boundaries and trilinear interpolation is 2nd order (docs/numerics.md §10.3).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "graph/multiblock.hpp"
#include "meshgen/boxes.hpp"
#include "tests/flow/manufactured_solution.hpp"
#include "flow/verification_blocks.hpp"

using namespace flapsim;
using namespace flapsim::graph;
using namespace flapsim::flow;

namespace {
using testing_mms::exact;
using testing_mms::forcing;

struct Errors {
  double l2[4] = {0, 0, 0, 0};
  long receivers = 0;
};

Errors solve(int n, double re) {
  MultiBlockSetup s;
  s.blocks.push_back(background_block({n, n, n}, {0.1, 0.2, 0.3}, {1.1, 1.2, 1.3}, 0.3, false));
  meshgen::BoxSpec bs;
  bs.n = {n, n, n};   // half the size: about twice as fine
  bs.lo = {-0.25, -0.25, -0.25};
  bs.hi = {0.25, 0.25, 0.25};
  bs.cluster = {0.4, 0.3, 0.0};
  bs.wave = 0.04;
  s.blocks.push_back(make_block(meshgen::box(bs, "body"), {}, "mms"));
  PrescribedMotion rot;   // a fixed rotation about (1, 1, 1) by 0.4 rad, centred in the background
  const double a = 0.4 / std::sqrt(3.0);
  rot.omega = {a, a, a};
  RigidMotion placed = rot.at(1.0);
  placed.omega = {0, 0, 0};
  placed.X0 = {0.62, 0.68, 0.8};
  s.motion = {MotionLaw{}, [placed](double) { return placed; }};
  s.faces = {OversetFaces{}, OversetFaces{true, true, true, true, true, true}};
  s.prm.re = re;
  s.prm.beta = 10;
  s.threads = 2;
  MultiBlockSolver m(std::move(s));
  m.set_field(exact);
  m.set_source([&](double x, double y, double z) { return forcing(x, y, z, re); });
  PseudoControl pc;
  pc.max_iterations = 20000;
  pc.tolerance = 1e-10;
  pc.tol_div = 1e-9;
  auto rep = m.solve_steady(pc);
  EXPECT_TRUE(rep.converged) << "n = " << n << ": residual " << rep.res << " after " << rep.iterations;
  Errors e;
  e.receivers = m.connectivity().stats().receivers;
  long cnt = 0;
  for (const Block& B : m.blocks())
    for (int k = B.lo[2]; k < B.hi[2]; ++k)
      for (int j = B.lo[1]; j < B.hi[1]; ++j)
        for (int i = B.lo[0]; i < B.hi[0]; ++i) {
          long o = B.L.at(i, j, k);
          if (B.iblank[std::size_t(o)] != ib_field) continue;
          auto ex = exact(B.x[0][o], B.x[1][o], B.x[2][o]);
          for (int c = 0; c < 4; ++c) e.l2[c] += std::pow(B.q[c][o] - ex[std::size_t(c)], 2);
          ++cnt;
        }
  for (double& v : e.l2) v = std::sqrt(v / double(cnt));
  std::printf("n = %d: %d pseudo-iterations, %ld receivers\n", n, rep.iterations, e.receivers);
  return e;
}
}  // namespace

TEST(OversetVerify, ManufacturedSolutionSecondOrderAcrossTheInterface) {
  const double re = 10.0;
  const int n[3] = {9, 17, 33};
  Errors e[3];
  for (int g = 0; g < 3; ++g) e[g] = solve(n[g], re);
  const char* names[4] = {"p", "u", "v", "w"};
  for (int c = 0; c < 4; ++c) {
    double o1 = std::log2(e[0].l2[c] / e[1].l2[c]), o2 = std::log2(e[1].l2[c] / e[2].l2[c]);
    std::printf("%s: L2 %.3e %.3e %.3e  order %.2f %.2f\n", names[c], e[0].l2[c], e[1].l2[c], e[2].l2[c], o1, o2);
    EXPECT_GE(o2, 1.8) << names[c];
  }
}
