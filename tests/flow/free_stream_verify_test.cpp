// Free-stream preservation on a curved grid moving rigidly (rotation + translation):
// uniform flow must stay uniform to round-off. Tolerance 1e-12 (issue 2 "Show"); it holds
// because the metrics are in conservative form (Σ δ S = 0) and the GCL defect of rotating
// grids is removed from the momentum residual (docs/numerics.md §2.2, §8.3).
#include <cmath>

#include <gtest/gtest.h>

#include "flow/flow_solver.hpp"
#include "tests/flow/free_stream.hpp"
#include "meshgen/boxes.hpp"

using namespace flapsim;
using namespace flapsim::flow;

TEST(FreeStreamVerify, UniformFlowStaysUniformOnRotatingTranslatingCurvedGrid) {
  meshgen::BoxSpec bs;
  bs.n = {21, 17, 15};
  bs.lo = {-1, -0.8, -0.7};
  bs.hi = {1.2, 0.9, 0.8};
  bs.cluster = {0.8, 0.5, 0.3};
  bs.wave = 0.06;
  std::array<FaceBc, 6> bc;   // Dirichlet: boundary nodes hold the free stream
  Block b = make_block(meshgen::box(bs, "curved"), bc, "free-stream");
  FlowParams prm;
  prm.re = 100;
  prm.beta = 10;
  PrescribedMotion m;
  m.velocity = {0.3, -0.2, 0.1};
  m.omega = {0.4, 0.7, -1.1};
  m.center = {0.1, 0.0, -0.1};
  const auto d = test::free_stream_drift(std::move(b), prm, m, 0.3, {1.0, 0.5, -0.25}, 6);
  EXPECT_LE(d.worst, 1e-12);
  EXPECT_GT(d.travelled, 0.05);   // the grid did move: a node far from the centre travelled
}

TEST(FreeStreamVerify, WithoutGclCorrectionRotationWouldNotPreserve) {
  // Guards the test above against passing vacuously: the GCL defect G = Σ δ S_t is O(h²) but
  // not zero on this grid, so the correction is doing work.
  meshgen::BoxSpec bs;
  bs.n = {21, 17, 15};
  bs.wave = 0.06;
  bs.cluster = {0.8, 0.5, 0.3};
  std::array<FaceBc, 6> bc;
  Block b = make_block(meshgen::box(bs, "curved"), bc, "gcl");
  PrescribedMotion m;
  m.omega = {0.4, 0.7, -1.1};
  apply_motion(b, m.at(0.3));
  double gmax = 0;
  for (int k = 1; k < b.L.nk - 1; ++k)
    for (int j = 1; j < b.L.nj - 1; ++j)
      for (int i = 1; i < b.L.ni - 1; ++i) {
        long o = b.L.at(i, j, k);
        double g = 0;
        for (int d = 0; d < 3; ++d) g += 0.5 * (b.S[4 * d + 3][o + b.L.stride(d)] - b.S[4 * d + 3][o - b.L.stride(d)]);
        gmax = std::max(gmax, std::fabs(g * b.geo[0][o]));
      }
  EXPECT_GT(gmax, 1e-6);
}
