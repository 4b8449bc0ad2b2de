// The residual's plane march (flow/residual.cpp): the block is cut into slabs of k planes, one
// task each, their number set by the threads of the arena. A face at a slab's edge is computed
// by both slabs from the same data, and every node's terms are summed in one order, so R* and the
// spectral radii must not change by a bit with the slab count. A curved, stretched 8 × 8 × 41 block
// (the benchmark's box: far field, walls, a sliding wall), the fifth-order convection on, a
// BDF2 term, a non-uniform flow: slabs 2 (one thread) against 5 (four threads).
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include "flow/flow_solver.hpp"
#include "flow/sweeps.hpp"
#include "tests/flow/benchmark_box.hpp"

using namespace flapsim;
using namespace flapsim::flow;

TEST(ResidualMarch, SlabCountChangesNoBit) {
  FlowParams prm;
  prm.re = 1000;
  prm.beta = 10;
  prm.upwind_order = 5;
  const FarState far = tests::benchmark_far();
  FlowSolver s(tests::benchmark_box({8, 8, 41}, "march"), prm, far, PrescribedMotion{}, 1);
  s.set_field([](double x, double y, double z) {
    return std::array<double, 4>{0.1 * std::sin(3 * x + z), 0.2 + 0.1 * std::cos(2 * y), 0.05 * std::sin(4 * z), 0.1 * x * y};
  });
  Block& b = s.block();
  apply_bcs(b, prm, far);
  for (int c = 0; c < 4; ++c)   // time levels apart from q, so the BDF2 term is not zero
    for (long o = 0; o < long(b.L.size); ++o) {
      b.qn[c][o] = 0.9 * b.q[c][o];
      b.qnm1[c][o] = 0.8 * b.q[c][o];
    }
  const TimeTerm tt{1.5 / 0.02, 2.0 / 0.02, 0.5 / 0.02};
  auto run = [&](int threads) {
    std::vector<double> out;
    tbb::task_arena(threads).execute([&] { residual<kernels::arch>(b, prm, tt); });
    for (int k = 0; k < b.L.nk; ++k)
      for (int j = 0; j < b.L.nj; ++j)
        for (int i = 0; i < b.L.ni; ++i) {
          const long o = b.L.at(i, j, k);
          for (int c = 0; c < 4; ++c) out.push_back(b.res[c][o]);
          for (int d = 0; d < 3; ++d) out.push_back(b.r[d][o]);
        }
    return out;
  };
  const std::vector<double> two = run(1), five = run(4);
  ASSERT_EQ(two.size(), five.size());
  double largest = 0;
  for (double x : two) largest = std::max(largest, std::fabs(x));
  EXPECT_GT(largest, 1e-3);   // a residual that is there to compare
  std::size_t differ = 0;
  for (std::size_t e = 0; e < two.size(); ++e) differ += std::memcmp(&two[e], &five[e], sizeof(double)) != 0;
  EXPECT_EQ(differ, 0u);
}
