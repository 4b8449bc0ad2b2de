// One whole pseudo-iteration (residual, LU-SGS, boundary conditions) on an n³ curved block,
// BDF2 and viscous terms active: BM_PseudoIteration/<n>/<threads> with ns_per_point; and one
// physical step to convergence, BM_PhysicalStep/<n>/<threads>/<beta>, with the pseudo-iterations
// per step (counter pseudo_iterations, the regression figure: docs/numerics.md) and the steps
// that hit the 50-iteration cap. <threads> is the solver's own thread count (its task_arena).
#include <benchmark/benchmark.h>

#include <chrono>
#include <map>

#include <tbb/task_arena.h>
#include <memory>

#include "flow/flow_solver.hpp"
#include "meshgen/boxes.hpp"

using namespace flapsim;
using namespace flapsim::flow;

namespace {

std::unique_ptr<FlowSolver> make_solver(int n, int threads, double beta = 10.0, Implicit implicit = Implicit::block_lusgs,
                                        double low_floor = 0.0, int order = 3) {
  meshgen::BoxSpec bs;
  bs.n = {n, n, n};
  bs.cluster = {0.5, 0.5, 0.5};
  bs.wave = 0.04;
  std::array<FaceBc, 6> bc;
  for (auto& f : bc) f.type = bc_kind("farfield");
  bc[2].type = bc_kind("wall");
  bc[3].type = bc_kind("wall");
  bc[3].slip = {1, 0, 0};
  FlowParams prm;
  prm.re = 1000;
  prm.beta = beta;
  prm.implicit = implicit;
  prm.low_floor = low_floor;   // > 0: flow.convection = "low-dissipation"
  prm.upwind_order = order;    // flow.upwind_order
  FarState far;
  far.u = {0.2, 0.0, 0.1};
  auto s = std::make_unique<FlowSolver>(make_block(meshgen::box(bs, "bench"), bc, "bench"), prm, far, PrescribedMotion{}, threads);
  s->set_uniform(0.0, far.u);
  return s;
}

// The same with flow.convection = "low-dissipation" (floor 0.5): BM_PseudoIterationLowDissipation/<n>/<threads>;
// with flow.upwind_order = 5 as well: BM_PseudoIterationFifthOrder/<n>/<threads>.
void pseudo_iteration(benchmark::State& st, double low_floor, int order = 3) {
  const int n = int(st.range(0)), threads = int(st.range(1));
  auto s = make_solver(n, threads, 10.0, Implicit::block_lusgs, low_floor, order);
  PseudoControl warm;
  warm.max_iterations = 2;
  s->step(0.02, warm);   // BDF2-ready state with a developing flow
  const TimeTerm tt{1.5 / 0.02, 2.0 / 0.02, 0.5 / 0.02};
  for (auto _ : st) benchmark::DoNotOptimize(s->pseudo_iteration(tt));
  const double pts = double(n) * n * n;
  st.counters["ns_per_point"] = benchmark::Counter(pts * double(st.iterations()) * 1e-9,
                                                   benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  st.counters["threads"] = threads;
}
void BM_PseudoIteration(benchmark::State& st) { pseudo_iteration(st, 0.0); }
void BM_PseudoIterationLowDissipation(benchmark::State& st) { pseudo_iteration(st, 0.5); }
void BM_PseudoIterationFifthOrder(benchmark::State& st) { pseudo_iteration(st, 0.5, 5); }

void BM_PhysicalStep(benchmark::State& st) {
  const int n = int(st.range(0)), threads = int(st.range(1));
  auto s = make_solver(n, threads, double(st.range(2)));
  PseudoControl pc;   // the unsteady defaults of a case file
  pc.max_iterations = 50;
  pc.tolerance = 1e-3;
  pc.tol_div = 1e-3;
  double its = 0, capped = 0;
  for (auto _ : st) {
    PseudoReport r = s->step(0.02, pc);
    its += r.iterations;
    capped += r.converged ? 0 : 1;
  }
  st.counters["pseudo_iterations"] = its / double(st.iterations());
  st.counters["steps_not_converged"] = capped;
  st.counters["threads"] = threads;
}

// Where a pseudo-iteration's time goes: residual (convection + viscous + BDF + radii), LU-SGS
// sweeps and update, boundary conditions; ns per point each, on <threads> threads, for the
// block split (<block> = 1, the default) and the scalar split (0).
void BM_PseudoIterationPhases(benchmark::State& st) {
  const int n = int(st.range(0)), threads = int(st.range(1));
  auto s = make_solver(n, threads, 10.0, st.range(2) ? Implicit::block_lusgs : Implicit::lusgs);
  PseudoControl warm;
  warm.max_iterations = 2;
  s->step(0.02, warm);
  const TimeTerm tt{1.5 / 0.02, 2.0 / 0.02, 0.5 / 0.02};
  Block& b = s->block();
  tbb::task_arena arena(threads);
  double t_res = 0, t_lu = 0, t_bc = 0;
  using clk = std::chrono::steady_clock;
  for (auto _ : st) {
    arena.execute([&] {
      auto t0 = clk::now();
      residual<kernels::arch>(b, s->params(), tt);
      auto t1 = clk::now();
      lusgs_update(b, s->params(), tt);
      auto t2 = clk::now();
      apply_bcs(b, s->params(), FarState{0.0, {0.2, 0.0, 0.1}});
      auto t3 = clk::now();
      t_res += std::chrono::duration<double>(t1 - t0).count();
      t_lu += std::chrono::duration<double>(t2 - t1).count();
      t_bc += std::chrono::duration<double>(t3 - t2).count();
    });
  }
  const double pts = double(n) * n * n * double(st.iterations());
  st.counters["residual_ns_per_point"] = 1e9 * t_res / pts;
  st.counters["lusgs_ns_per_point"] = 1e9 * t_lu / pts;
  st.counters["bcs_ns_per_point"] = 1e9 * t_bc / pts;
}

}  // namespace

BENCHMARK(BM_PseudoIterationPhases)->ArgsProduct({{32, 63, 64, 66, 128}, {1, 2}, {1, 0}})->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_PseudoIteration)->ArgsProduct({{64, 128}, {1, 2}})->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_PseudoIterationLowDissipation)->ArgsProduct({{64, 128}, {1, 2}})->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_PseudoIterationFifthOrder)->ArgsProduct({{64, 128}, {1, 2}})->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_PhysicalStep)->ArgsProduct({{64}, {1, 2}, {10, 100}})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(4);
