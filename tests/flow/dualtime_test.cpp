// The dual-time core's divergence diagnostic (flow/dualtime.hpp) on a multi-block system: the
// message names the block, cell, variable and pseudo-iteration where the run went bad.
#include <cmath>
#include <regex>
#include <string>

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
