// Convergence of the implicit pseudo-time operator (graph/lusgs.cpp, docs/numerics.md "The
// implicit operator"): regression budgets on small cases, and the operator changes only the
// path, never the converged answer. Iteration counts are deterministic for a given chunk count
// (thread-count independent, FlowRun.ResultsIndependentOfThreadCount); the budgets carry a
// margin of about 25% over the measured count for rounding differences between SIMD widths and
// compilers, and each sits well below what the scalar-split LU-SGS needs, so reverting the block
// split fails them.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "common/case.hpp"
#include "common/files.hpp"
#include "run/flow_case.hpp"
#include "tests/flow/benchmark_box.hpp"

using namespace flapsim;
using namespace flapsim::graph;
using namespace flapsim::flow;
using namespace flapsim::run;

namespace {

// cases/verify/cavity-re100.toml on 33×33 (slab thickness one cell of the uniform grid).
FlowCase cavity33(const std::string& implicit, int sweeps = 1) {
  const Case base = Case::load(std::string(FLAPSIM_SOURCE_DIR) + "/cases/verify/cavity-re100.toml");
  const Case set = Case::from_string("[set]\n\"grid.points\" = [33, 33, 2]\n\"grid.hi\" = [1.0, 1.0, 0.03125]\n\"solver.implicit\" = \"" +
                                         implicit + "\"\n\"solver.sweeps\" = " + std::to_string(sweeps) + "\n",
                                     "cavity33");
  Case c = base.with(set.root().raw_table("set"), "cavity33");
  return read_flow_case(c);
}

struct Steady {
  PseudoReport rep;
  Block b;
};

Steady solve(const FlowCase& fc, int threads = 2) {
  FlowSolver s(make_block(fc.grid, fc.bc, fc.file), fc.prm, fc.far, fc.motion, threads);
  s.set_uniform(fc.p0, fc.u0);
  PseudoReport r = s.solve_steady(fc.pc);
  return {r, s.block()};
}

}  // namespace

// Measured (block split, 2 chunks): 803 iterations; the scalar split needs 1709.
TEST(LusgsConvergence, Cavity33Re100BlockSplitWithin1000Iterations) {
  Steady st = solve(cavity33("block-lu-sgs"));
  std::printf("cavity 33 Re 100, block LU-SGS: %d iterations\n", st.rep.iterations);
  EXPECT_TRUE(st.rep.converged);
  EXPECT_LE(st.rep.iterations, 1000);
}

// Only the right-hand side defines the converged state (docs/numerics.md §6.2): both splits stop at
// a 1e-7 momentum residual drop and |∇·u| ≤ 1e-6, so they may differ by about the remaining
// error of the iteration (measured 9e-8 in u, 1.1e-6 in p): bounds ten times that, far below
// the 1e-2 of the Ghia comparison and far above round-off.
TEST(LusgsConvergence, BlockAndScalarSplitsReachTheSameSteadyState) {
  Steady a = solve(cavity33("block-lu-sgs")), b = solve(cavity33("lu-sgs"));
  ASSERT_TRUE(a.rep.converged);
  ASSERT_TRUE(b.rep.converged);
  EXPECT_LT(a.rep.iterations, b.rep.iterations);
  const auto& L = a.b.L;
  double du = 0, dp = 0;
  for (int j = a.b.lo[1]; j < a.b.hi[1]; ++j)
    for (int i = a.b.lo[0]; i < a.b.hi[0]; ++i) {
      long o = L.at(i, j, 0);
      for (int c = 1; c < 4; ++c) du = std::max(du, std::fabs(a.b.q[c][o] - b.b.q[c][o]));
      dp = std::max(dp, std::fabs(a.b.q[0][o] - b.b.q[0][o]));
    }
  std::printf("block vs scalar split: max |du| %.2e, max |dp| %.2e (%d vs %d iterations)\n", du, dp, a.rep.iterations,
              b.rep.iterations);
  EXPECT_LE(du, 1e-6);
  EXPECT_LE(dp, 1e-5);
}

// Three symmetric block Gauss–Seidel sweeps per pseudo-iteration (solver.sweeps = 3): measured
// 253 iterations (one sweep: 803).
TEST(LusgsConvergence, Cavity33Re100ThreeSweepsWithin320Iterations) {
  Steady st = solve(cavity33("block-lu-sgs", 3));
  std::printf("cavity 33 Re 100, block LU-SGS, 3 sweeps: %d iterations\n", st.rep.iterations);
  EXPECT_TRUE(st.rep.converged);
  EXPECT_LE(st.rep.iterations, 320);
}

// The extra sweeps stay inside the fixed chunks, so the result is bitwise independent of the
// thread count (as FlowRun.ResultsIndependentOfThreadCount for one sweep).
TEST(LusgsConvergence, SweepsResultIndependentOfThreadCount) {
  FlowCase fc = cavity33("block-lu-sgs", 3);
  fc.pc.max_iterations = 40;
  Steady a = solve(fc, 1), b = solve(fc, 2);
  EXPECT_EQ(a.rep.res, b.rep.res);
  for (int c = 0; c < 4; ++c)
    for (long o = 0; o < a.b.L.size; ++o) ASSERT_EQ(a.b.q[c][o], b.b.q[c][o]) << "variable " << c << ", offset " << o;
}

// One physical step (BDF2, Δt = 0.02) of the BM_PhysicalStep flow on 32³: a curved clustered box,
// moving lid and wall, far field, Re 1000, β = 100 (the unsteady choice, docs/numerics.md "Choice of
// β"), stopping at a 1e-3 momentum drop and max|∇·u| ≤ 1e-3. Measured 16–19 pseudo-iterations
// per step over 4 steps; the scalar split does not converge within 50 (its momentum diagonal
// carries the pseudo-sound speed sqrt(β)|S|, which slows the vortical fields).
TEST(LusgsConvergence, PhysicalStepBeta100Within24PseudoIterations) {
  FlowParams prm;
  prm.re = 1000;
  prm.beta = 100;
  const FarState far = tests::benchmark_far();
  FlowSolver s(tests::benchmark_box({32, 32, 32}, "step"), prm, far, PrescribedMotion{}, 2);
  s.set_uniform(0.0, far.u);
  PseudoControl pc;
  pc.max_iterations = 50;
  pc.tolerance = 1e-3;
  pc.tol_div = 1e-3;
  for (int k = 1; k <= 4; ++k) {
    PseudoReport r = s.step(0.02, pc);
    std::printf("step %d: %d pseudo-iterations\n", k, r.iterations);
    EXPECT_TRUE(r.converged) << "step " << k;
    EXPECT_LE(r.iterations, 24) << "step " << k;
  }
}
