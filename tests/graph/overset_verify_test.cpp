// Moving overset grids in the multi-block solver (graph/multiblock.hpp).
#include <cmath>

#include <gtest/gtest.h>

#include "graph/multiblock.hpp"
#include "meshgen/boxes.hpp"
#include "flow/verification_blocks.hpp"

using namespace flapsim;
using namespace flapsim::graph;
using namespace flapsim::flow;

namespace {

// A curved body grid (no wall: every face an overset face) rotating and translating inside a
// stretched Cartesian background.
MultiBlockSetup moving_pair(int threads) {
  MultiBlockSetup s;
  s.blocks.push_back(background_block({25, 23, 21}, {-3, -3, -3}, {3, 3, 3}, 0.6, false));
  meshgen::BoxSpec bs;
  bs.n = {17, 15, 13};
  bs.lo = {-1, -0.8, -0.7};
  bs.hi = {1.2, 0.9, 0.8};
  bs.cluster = {0.8, 0.5, 0.3};
  bs.wave = 0.06;
  s.blocks.push_back(make_block(meshgen::box(bs, "body"), {}, "test"));
  PrescribedMotion m;
  m.velocity = {0.3, -0.2, 0.1};
  m.omega = {0.4, 0.7, -1.1};
  m.center = {0.1, 0.0, -0.1};
  s.motion = {MotionLaw{}, [m](double t) { return m.at(t); }};
  s.faces = {OversetFaces{}, OversetFaces{true, true, true, true, true, true}};
  s.prm.re = 100;
  s.prm.beta = 10;
  s.threads = threads;
  return s;
}

}  // namespace

// Free-stream preservation across moving overset grids: uniform flow stays uniform to
// round-off: <= 1e-10 (issue 5 "Show"). It holds because each block preserves it (conservative
// metrics + GCL correction, docs/numerics.md §8.3) and trilinear interpolation reproduces a
// constant exactly (the weights sum to one).
TEST(OversetVerify, FreeStreamPreservedWithRotatingTranslatingBodyGridInBackground) {
  MultiBlockSolver s(moving_pair(2));
  const std::array<double, 3> u{1.0, 0.5, -0.25};
  s.set_field([&](double, double, double) { return std::array<double, 4>{0.3, u[0], u[1], u[2]}; });
  PseudoControl pc;
  pc.max_iterations = 4;
  pc.min_iterations = 4;
  double worst = 0;
  for (int n = 0; n < 5; ++n) {
    s.step(0.05, pc);
    EXPECT_GT(s.connectivity().stats().receivers, 0);
    for (const Block& b : s.blocks())
      for (int k = 0; k < b.L.nk; ++k)
        for (int j = 0; j < b.L.nj; ++j)
          for (int i = 0; i < b.L.ni; ++i) {
            long o = b.L.at(i, j, k);
            worst = std::max({worst, std::fabs(b.q[0][o] - 0.3), std::fabs(b.q[1][o] - u[0]), std::fabs(b.q[2][o] - u[1]),
                              std::fabs(b.q[3][o] - u[2])});
          }
  }
  EXPECT_LE(worst, 1e-10);
}

// The flow graph's result is the same for 1 and 2 threads, bit for bit (exchange values
// included): each sweep has a fixed partition, gathers precede scatters into the same block,
// and the norms are summed in block order.
TEST(OversetGraph, PseudoIterationsIdenticalForOneAndTwoThreads) {
  std::vector<std::vector<double>> result[2];
  double norms[2] = {0, 0};
  for (int t = 0; t < 2; ++t) {
    MultiBlockSetup su;
    su.blocks.push_back(background_block({41, 41, 5}, {-3, -3, 0}, {3, 3, 0.4}, 0.8, true));
    su.blocks.push_back(cylinder_block(49, 17, 5, 0.5, 1.6, 0, 0.4));
    su.faces = {OversetFaces{}, OversetFaces{false, false, false, true, false, false}};
    su.overset.hole_margin = 0.1;
    su.prm.re = 50;
    su.prm.beta = 10;
    su.far.u = {1, 0, 0};
    PseudoControl pc;
    pc.max_iterations = 3;
    pc.min_iterations = 3;
    su.threads = t + 1;
    const double omega = 0.5;
    su.motion = {MotionLaw{}, [omega](double tt) {
                   PrescribedMotion m;
                   m.omega = {0, 0, omega};
                   m.velocity = {0.1, 0, 0};
                   return m.at(tt);
                 }};
    MultiBlockSolver s(std::move(su));
    s.set_field([](double x, double y, double) {
      return std::array<double, 4>{0.1 * std::sin(x), 1 - std::exp(-x * x - y * y), 0.2 * std::cos(y), 0.0};
    });
    for (int n = 0; n < 3; ++n) s.step(0.1, pc);
    kernels::ResNorms r = s.pseudo_iteration(TimeTerm{});
    norms[t] = r.sum_m;
    for (const Block& b : s.blocks())
      for (int c = 0; c < 4; ++c) result[t].emplace_back(b.q[c], b.q[c] + b.L.size);
    EXPECT_GT(s.connectivity().stats().holes, 0);
  }
  EXPECT_EQ(norms[0], norms[1]);
  ASSERT_EQ(result[0].size(), result[1].size());
  for (std::size_t a = 0; a < result[0].size(); ++a)
    for (std::size_t o = 0; o < result[0][a].size(); ++o) ASSERT_EQ(result[0][a][o], result[1][a][o]) << a << " " << o;
}
