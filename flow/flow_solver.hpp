#pragma once
// Single-block dual-time flow solver: a block, its boundary conditions and rigid motion, the
// pseudo-time loop (residual → LU-SGS → boundary conditions) and the BDF2 physical steps.
#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <tbb/task_arena.h>

#include "flow/bc.hpp"
#include "flow/block.hpp"
#include "flow/sweeps.hpp"

namespace flapsim::flow {

// Constant translation and rotation of the block about `center` (block frame, c units).
struct PrescribedMotion {
  std::array<double, 3> velocity{0, 0, 0}, omega{0, 0, 0}, center{0, 0, 0};
  bool moving() const;
  RigidMotion at(double t) const;
};

struct PseudoControl {
  int max_iterations = 50;     // per physical step (unsteady) or in total (steady)
  int min_iterations = 1;
  double tolerance = 1e-3;     // momentum residual drop relative to the step's first iterate
  double tol_div = 1e-3;       // max |∇·u| at convergence
};

struct PseudoReport {
  int iterations = 0;
  bool converged = false;
  double res0 = 0, res = 0, div = 0;   // RMS |J R_mom| first and last, max |∇·u| last
};

class FlowSolver {
 public:
  FlowSolver(Block b, FlowParams prm, FarState far, PrescribedMotion motion, int threads);

  Block& block() { return b_; }
  const Block& block() const { return b_; }
  const FlowParams& params() const { return prm_; }
  double time() const { return t_; }
  long step_index() const { return n_; }

  void set_uniform(double p, const std::array<double, 3>& u);
  // Sets q (and both time levels) from f(x, y, z) -> {p, u, v, w} at every node incl. ghosts.
  void set_field(const std::function<std::array<double, 4>(double, double, double)>& f);
  void set_source(const std::function<std::array<double, 4>(double, double, double)>& f);   // per unit volume

  kernels::ResNorms pseudo_iteration(const TimeTerm& tt);
  // Steady: pseudo-iterations until converged; on_iter(iteration, report) after each.
  // res0: reference residual of the relative tolerance (0: the first iterate's; a restart
  // passes the original run's so it stops where a continuous run would).
  PseudoReport solve_steady(const PseudoControl& pc,
                            const std::function<bool(int, const PseudoReport&)>& on_iter = {},
                            double res0 = 0.0);
  // One physical step of size dt (BDF1 for the first step, BDF2 after).
  PseudoReport step(double dt, const PseudoControl& pc);

  // Range of Δt/Δτ over the solved nodes at the current iterate (the dual-time ratio).
  std::array<double, 2> dt_over_dtau(double dt) const;
  // Throws RunError naming block, cell and variable of the first non-finite value.
  void check_finite(const std::string& where) const;
  // "cell (i, j, k), variable v" of the largest |J R| over the solved nodes.
  std::string worst_residual() const;

  // Restart state: time level n, time, steady iteration count; q and qn are in the block.
  void restore(long n, double t, double dt_prev) { n_ = n; t_ = t; dt_prev_ = dt_prev; apply_motion(b_, motion_.at(t_)); }
  double dt_prev() const { return dt_prev_; }
  int threads() const { return threads_; }

 private:
  Block b_;
  FlowParams prm_;
  FarState far_;
  PrescribedMotion motion_;
  int threads_;
  std::unique_ptr<tbb::task_arena> arena_;
  double t_ = 0.0, dt_prev_ = 0.0;
  long n_ = 0;
};

}  // namespace flapsim::flow
