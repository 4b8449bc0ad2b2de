#pragma once
// The dual-time core (docs/numerics.md, "Dual time"), shared by the single-block FlowSolver and
// graph/'s MultiBlockSolver: a system of one or more blocks steps in physical time with BDF1/BDF2
// and converges each step in pseudo time. The core owns the time levels (n, t, Δt of the last
// step, q → qⁿ → qⁿ⁻¹), the BDF coefficients, the pseudo-iteration loop and the divergence
// diagnostic; a solver supplies one pseudo-iteration of its system and the move to a new time.
#include <array>
#include <functional>
#include <span>
#include <string>

#include "flow/block.hpp"
#include "flow/sweeps.hpp"

namespace flapsim::flow {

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

// Called after each pseudo-iteration with its number and report; false stops the loop.
using PseudoCallback = std::function<bool(int, const PseudoReport&)>;

// Time term of physical step n + 1 of size dt after a step of size dt_prev: BDF1 for the first
// step of a run (n = 0), variable-step BDF2 after (numerics.md §6.1).
TimeTerm bdf_time_term(long n, double dt, double dt_prev);

// Sets q of every node (ghosts included) from f(x, y, z) -> {p, u, v, w}.
void fill_field(Block& b, const std::function<std::array<double, 4>(double, double, double)>& f);
// Source per unit volume from f(x, y, z), stored scaled by 1/J (manufactured solutions).
void fill_source(Block& b, const std::function<std::array<double, 4>(double, double, double)>& f);

class DualTimeSolver {
 public:
  virtual ~DualTimeSolver() = default;

  const FlowParams& params() const { return prm_; }
  double time() const { return t_; }
  long step_index() const { return n_; }
  double dt_prev() const { return dt_prev_; }

  // One pseudo-iteration of the whole system (residual, implicit sweep, boundary conditions and
  // exchanges of every block); the residual norms summed over its field nodes.
  virtual kernels::ResNorms pseudo_iteration(const TimeTerm& tt) = 0;
  // Steady: pseudo-iterations until converged; on_iter(iteration, report) after each.
  // res0: reference residual of the relative tolerance (0: the first iterate's; a restart
  // passes the original run's so it stops where a continuous run would).
  PseudoReport solve_steady(const PseudoControl& pc, const PseudoCallback& on_iter = {}, double res0 = 0.0);
  // One physical step of size dt (BDF1 for the first step, BDF2 after).
  PseudoReport step(double dt, const PseudoControl& pc);
  // Wall-clock seconds spent in step() and the number of steps taken by this object.
  double step_seconds() const { return step_seconds_; }
  long steps_taken() const { return steps_taken_; }

  // Throws RunError naming block, cell and variable of the first non-finite value (blocks in
  // system order, nodes the block solves before overset receivers and holes, which only copy
  // another block's values; `where` says when: step and pseudo-iteration).
  void check_finite(const std::string& where) const;
  // "block b, cell (i, j, k), variable v (residual, value)" of the largest |J R| over the field
  // nodes of every block.
  std::string worst_residual() const;

 protected:
  explicit DualTimeSolver(const FlowParams& prm) : prm_(prm) {}
  // The blocks of the system in a fixed order.
  virtual std::span<Block> system_blocks() = 0;
  virtual std::span<const Block> system_blocks() const = 0;
  // Brings the system to time t at the start of a physical step, after the time levels have
  // been shifted: block motion, connectivity, exchanges, boundary conditions.
  virtual void advance_to(double t) = 0;

  FlowParams prm_;
  double t_ = 0.0, dt_prev_ = 0.0;   // time of q, size of the last step
  long n_ = 0;                       // time level of q

 private:
  double step_seconds_ = 0.0;
  long steps_taken_ = 0;
  PseudoReport converge(const TimeTerm& tt, const PseudoControl& pc, const PseudoCallback& on_iter,
                        const std::string& where, double res0);
};

}  // namespace flapsim::flow
