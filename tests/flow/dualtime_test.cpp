// The dual-time core's divergence diagnostic (flow/dualtime.hpp) on a multi-block system: the
// message names the block, cell, variable and pseudo-iteration where the run went bad.
#include <cmath>
#include <regex>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "common/error.hpp"
#include "graph/multiblock.hpp"
#include "flow/verification_blocks.hpp"

using namespace flapsim;
using namespace flapsim::flow;
using namespace flapsim::graph;

namespace {

bool any_nonfinite(const Block& b) {
  for (int c = 0; c < 4; ++c)
    for (long o = 0; o < b.L.size; ++o)
      if (!std::isfinite(b.q[c][o])) return true;
  return false;
}

}  // namespace

// A cylinder O-grid in a background, steady: a NaN put into one field node of the cylinder
// (block 1) spreads through its LU-SGS sweep and, by the exchange that follows the background's
// sweep in the same pseudo-iteration, into the background's receivers only (block 0, scanned
// first). The run must stop at pseudo-iteration 1 naming the cylinder and a cell it solves whose
// named variable is non-finite, not the background receiver that merely copied the NaN.
TEST(DualTime, MultiBlockDivergenceNamesBlockCellVariableAndIteration) {
  MultiBlockSetup su;
  su.blocks.push_back(background_block({25, 25, 5}, {-3, -3, 0}, {3, 3, 0.4}, 0.8, true));
  su.blocks.push_back(cylinder_block(33, 9, 5, 0.5, 1.6, 0, 0.4));
  su.faces = {OversetFaces{}, OversetFaces{false, false, false, true, false, false}};
  su.overset.hole_margin = 0.1;
  su.prm.re = 50;
  su.far.u = {1, 0, 0};
  su.threads = 1;
  MultiBlockSolver s(std::move(su));
  s.set_field([](double, double, double) { return std::array<double, 4>{0.0, 1.0, 0.0, 0.0}; });
  Block& cyl = s.blocks()[1];
  const std::string name = cyl.name;
  ASSERT_NE(name, s.blocks()[0].name);
  cyl.q[2][cyl.L.at(10, 4, 2)] = std::nan("");   // v at a field node between wall and overset face

  PseudoControl pc;
  pc.max_iterations = 5;
  try {
    s.solve_steady(pc);
    FAIL() << "a NaN in the field did not stop the run";
  } catch (const RunError& e) {
    const std::string m = e.what();
    std::smatch g;
    ASSERT_TRUE(std::regex_search(m, g, std::regex(R"(steady iteration, pseudo-iteration 1: block (\S+), cell \((\d+), (\d+), (\d+)\), variable ([puvw]))")))
        << m;
    EXPECT_EQ(g[1].str(), name) << m;
    // The background's receivers got the NaN too, so naming the cylinder is a choice the
    // diagnostic made, not the scan order.
    EXPECT_TRUE(any_nonfinite(s.blocks()[0])) << "the NaN did not reach block 0: the test does not discriminate";
    const long o = cyl.L.at(std::stoi(g[2]), std::stoi(g[3]), std::stoi(g[4]));
    const int c = int(std::string("puvw").find(g[5].str()));
    EXPECT_FALSE(std::isfinite(cyl.q[c][o])) << m;
    EXPECT_EQ(cyl.iblank[std::size_t(o)], ib_field) << "the named cell is not one the block solves: " << m;
  }
}

// The ranked residual list behind output.worst_nodes (flow::rank_residuals): residuals planted
// at three solved nodes of two blocks and at a receiver and a hole come back as the three solved
// ones, worst first by each equation, scaled by J (|J R_mom|, |J R_p|/β), with the receivers and
// holes of their neighbourhood counted and each block's sum of squares.
TEST(DualTime, ResidualRankingNamesTheWorstSolvedNodes) {
  std::vector<Block> bl;
  bl.push_back(background_block({9, 9, 9}, {-1, -1, -1}, {1, 1, 1}, 0.5, false));
  bl.push_back(background_block({7, 7, 7}, {-1, -1, -1}, {1, 1, 1}, 0.5, false));
  for (Block& b : bl) {
    b.iblank.assign(std::size_t(b.L.size), 1);
    for (int c = 0; c < 4; ++c) std::fill(b.res[c], b.res[c] + b.L.size, 0.0);
  }
  const double beta = 2.0;
  Block& b0 = bl[0];
  Block& b1 = bl[1];
  const long rec = b0.L.at(4, 4, 5), hole = b0.L.at(2, 2, 2);
  b0.iblank[std::size_t(rec)] = -1;
  b0.iblank[std::size_t(hole)] = 0;
  auto plant = [](Block& b, long o, double p, double u, double v, double w) {
    const double s = b.geo[1][o];   // R as the residual stores it: 1/J times the value per volume
    b.res[0][o] = p * s; b.res[1][o] = u * s; b.res[2][o] = v * s; b.res[3][o] = w * s;
  };
  plant(b0, rec, 100, 100, 100, 100);      // not solved: left out however large
  plant(b0, hole, 100, 100, 100, 100);
  plant(b0, b0.L.at(4, 4, 4), 2.0, 3, 0, -4);   // next to the receiver: |J R_mom| 5, |∇·u| 1
  plant(b1, b1.L.at(3, 3, 3), -8.0, 0, 2, 0);   // |J R_mom| 2, |∇·u| 4
  plant(b0, b0.L.at(6, 6, 6), 1.0, 0, 0, 1);    // |J R_mom| 1, |∇·u| 0.5, nothing near
  const ResidualRanking rr = rank_residuals(bl, beta, 3);
  ASSERT_EQ(rr.by_momentum.size(), 3u);
  ASSERT_EQ(rr.by_divergence.size(), 3u);
  const auto& m = rr.by_momentum;
  EXPECT_EQ(std::tie(m[0].block, m[0].i, m[0].j, m[0].k), std::make_tuple(0, 4, 4, 4));
  EXPECT_EQ(std::tie(m[1].block, m[1].i, m[1].j, m[1].k), std::make_tuple(1, 3, 3, 3));
  EXPECT_EQ(std::tie(m[2].block, m[2].i, m[2].j, m[2].k), std::make_tuple(0, 6, 6, 6));
  EXPECT_NEAR(m[0].mom, 5.0, 1e-12);   // round-off of J·(1/J)
  EXPECT_NEAR(m[0].div, 1.0, 1e-12);
  EXPECT_NEAR(m[0].r[3], -4.0, 1e-12);
  EXPECT_EQ(m[0].receivers, 1);
  EXPECT_EQ(m[2].receivers + m[2].holes, 0);
  const auto& d = rr.by_divergence;
  EXPECT_EQ(std::tie(d[0].block, d[0].i, d[0].j, d[0].k), std::make_tuple(1, 3, 3, 3));
  EXPECT_NEAR(d[0].div, 4.0, 1e-12);
  EXPECT_NEAR(d[0].r[0], -4.0, 1e-12);
  EXPECT_NEAR(rr.block_sum_m[0], 25.0 + 1.0, 1e-10);
  EXPECT_NEAR(rr.block_sum_m[1], 4.0, 1e-10);
  EXPECT_NEAR(rr.block_sum_p[0], 1.0 + 0.25, 1e-10);
  // the solved nodes: the 9³ box's interior less the receiver and the hole (a box's faces are set)
  const double solved0 = double(b0.hi[0] - b0.lo[0]) * (b0.hi[1] - b0.lo[1]) * (b0.hi[2] - b0.lo[2]) - 2;
  EXPECT_EQ(rr.block_points[0], solved0);
}

// The loads' stopping rule (PseudoControl::monitor): for values converging geometrically,
// m_k = m_∞ + a ρ^k, the estimate is the change still to come from W − 1 iterations back,
// |a| ρ^(k−W+1) (conservative by ρ^(1−W)); it needs 2W changes (infinite before) and is
// infinite while the changes do not shrink (an oscillation of constant amplitude never
// converges). Two components: the slower one decides once the faster has died out.
TEST(MonitorTrack, TheChangeStillToComeOfAGeometricSeriesIsItsTail) {
  MonitorTrack mt;
  const int W = MonitorTrack::W;
  const double rho_slow = 0.8, rho_fast = 0.3;
  for (int k = 0; k < 40; ++k) {
    const double fast = -2.0 * std::pow(rho_fast, k);
    const double est = mt.update({1.5 + fast, -0.7 + 0.3 * std::pow(rho_slow, k)});
    if (k < 2 * W) {
      EXPECT_TRUE(std::isinf(est)) << k;
      continue;
    }
    // Both windows (changes d_(k−2W+1) … d_k) hold the slow component's changes alone from
    // k = 2W + 4 on (its change 0.06·0.8^(j−1) exceeds the fast one's 1.4·0.3^(j−1) from j = 5).
    if (k < 2 * W + 4) continue;
    const double tail = 0.3 * std::pow(rho_slow, k - W + 1);
    EXPECT_NEAR(est, tail, 1e-9 * tail) << k;
  }
  MonitorTrack osc;
  double est = 0;
  for (int k = 0; k < 30; ++k) est = osc.update({k % 2 ? 1.0 : -1.0});
  EXPECT_TRUE(std::isinf(est));
}
