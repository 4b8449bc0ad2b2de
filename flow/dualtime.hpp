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
#include <vector>

#include "flow/block.hpp"
#include "flow/sweeps.hpp"

namespace flapsim::flow {

// How a steady solve or a physical step converges (solver.method): pseudo-time iteration with
// the implicit sweep, or a Jacobian-free Newton–Krylov solve preconditioned by that sweep
// (flow/newton_krylov.cpp, docs/numerics.md "Newton–Krylov").
enum class PseudoMethod { pseudo_time, newton_krylov };
// Pseudo-time CFL of the Newton–Krylov solve: switched evolution relaxation (CFL₀ r₀/r, capped)
// or the case's CFL throughout.
enum class CflLaw { ser, constant };

struct NewtonKrylovControl {
  int krylov = 30;             // Krylov dimension of restarted FGMRES (solver.krylov)
  int restarts = 1;            // GMRES cycles per Newton step (solver.krylov_restarts)
  double linear_tol = 0.1;     // linear residual drop per Newton step, η (solver.linear_tolerance)
  double cfl_max = 1e6;        // SER cap (solver.cfl_max)
  CflLaw law = CflLaw::ser;    // solver.cfl_law
};

struct PseudoControl {
  int max_iterations = 50;     // per physical step (unsteady) or in total (steady); Newton steps for newton-krylov
  int min_iterations = 1;
  double tolerance = 1e-3;     // momentum residual drop relative to the step's first iterate
  double tol_div = 1e-3;       // max |∇·u| at convergence
  PseudoMethod method = PseudoMethod::pseudo_time;
  NewtonKrylovControl nk;
  // A second stopping rule, on what the run is for (an insect's loads over its weight:
  // solver.load_tolerance, docs/numerics.md "Stopping on the loads"): monitor() gives the
  // quantities after every iteration, and the step is done once the change still to come in each,
  // extrapolated from its last changes as a geometric series (MonitorTrack), is below monitor_tol.
  // 0 or no monitor: off.
  std::function<std::vector<double>()> monitor;
  double monitor_tol = 0;
};

struct PseudoReport {
  int iterations = 0;          // pseudo-iterations, or Newton steps
  bool converged = false;
  double res0 = 0, res = 0, div = 0;   // RMS |J R_mom| first and last, max |∇·u| last
  // Newton–Krylov counts (pseudo-time: evaluations = preconditioner = iterations, linear = 0):
  // residual evaluations (Krylov products included), preconditioner sweeps, Krylov iterations,
  // and the pseudo-time CFL of the last Newton step.
  long evaluations = 0, preconditioner = 0, linear = 0;
  double cfl = 0;
  double monitor_change = 0;   // the monitor's extrapolated remaining change (0: no monitor)
};

// The monitor rule's memory over one step's iterations. With d_k = max_i |m_i^k − m_i^(k−1)|, its
// envelope e_k = max(d_(k−W+1) … d_k) over W = 6 iterations and the contraction
// ρ = (e_k/e_(k−W))^(1/W), the change still to come is estimated as e_k ρ/(1 − ρ): for a
// geometric series it is the tail from W − 1 iterations back (conservative by ρ^(1−W)), and a dip
// of one change does not fake convergence. Infinite until 2W changes are known, or while ρ >= 1.
// docs/numerics.md "Stopping on the loads" gives its measured accuracy on the hover.
struct MonitorTrack {
  static constexpr int W = 6;
  std::vector<double> last;      // the previous values
  std::vector<double> changes;   // d_1 … d_k
  double update(const std::vector<double>& m);
};

// β of a dual-time run whose case sets none (docs/numerics.md, "Choice of β"), in the case's
// reference units (U, L): the pressure mode of wavelength 2πL relaxes in pseudo time as fast as
// the physical-time term b0/Δt damps the momentum at β = b0² L²/(2Δt²) (b0 = 3/2, BDF2); at most
// (CFL U)²/3, which keeps the vortical modes' pseudo-time CFL, CFL U/√β, at √3 or more; never
// below the steady default 10 U², which keeps the pseudo-sound speed apart from the flow's.
inline constexpr double kSteadyBeta = 10.0;
inline double unsteady_beta(double dt, double cfl) {
  constexpr double b0 = 1.5;
  const double balance = b0 * b0 / (2.0 * dt * dt), cap = cfl * cfl / 3.0;
  const double b = balance < cap ? balance : cap;
  return b > kSteadyBeta ? b : kSteadyBeta;
}

// The stopping rule after pseudo-iteration (or Newton step) `it` (docs/numerics.md "Dual time").
inline bool stopping_rule_met(const PseudoControl& pc, int it, const PseudoReport& r) {
  if (it < pc.min_iterations) return false;
  if (r.res <= pc.tolerance * r.res0 && r.div <= pc.tol_div) return true;
  return pc.monitor_tol > 0 && pc.monitor && r.monitor_change < pc.monitor_tol;
}

// One solved node's residual after a pseudo-iteration, for locating a convergence floor
// (rank_residuals): |J R_mom| (U²/c) and |J R_p|/β (|∇·u|, U/c), where the node sits among the
// others: overset receivers and holes, and nodes a boundary row sets, in its 3×3×3 neighbourhood.
struct NodeResidual {
  int block = 0, i = 0, j = 0, k = 0;
  double mom = 0, div = 0;
  double r[4] = {0, 0, 0, 0};   // J R_p/β, J R_u, J R_v, J R_w (signed: a slit's two copies compared)
  int receivers = 0, holes = 0, set = 0;
};
struct ResidualRanking {
  std::vector<NodeResidual> by_momentum, by_divergence;   // the worst first
  std::vector<double> block_sum_m, block_sum_p;           // Σ |J R_mom|², Σ (|J R_p|/β)² per block
  std::vector<double> block_points;                       // solved nodes per block
};
// The `count` worst solved nodes of the blocks by each equation, from b.res as the last
// residual evaluation left it (the residual at the start of the last pseudo-iteration).
ResidualRanking rank_residuals(std::span<const Block> blocks, double beta, std::size_t count);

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

  // The Jacobian-free product of the Newton–Krylov solve at the current q (flow/newton_krylov.cpp):
  // A z = (Σ_d r_d / cfl) z + (R*(q + ε z) − R*(q))/ε over the unknowns, the solved nodes of
  // every block (system order; per block p of every node, then u, v, w; nodes k, j, i order).
  // q is left as it was (its boundary rows and receivers from system_constraints).
  std::vector<double> jacobian_free_product(const TimeTerm& tt, double cfl, const std::vector<double>& z);

  // Throws RunError naming block, cell and variable of the first non-finite value (blocks in
  // system order, nodes the block solves before overset receivers and holes, which only copy
  // another block's values; `where` says when: step and pseudo-iteration).
  void check_finite(const std::string& where) const;
  // "block b, cell (i, j, k), variable v (residual, value)" of the largest |J R| over the field
  // nodes of every block.
  std::string worst_residual() const;
  ResidualRanking rank_residuals(std::size_t count) const { return flow::rank_residuals(system_blocks(), prm_.beta, count); }

 protected:
  explicit DualTimeSolver(const FlowParams& prm) : prm_(prm) {}
  // The blocks of the system in a fixed order.
  virtual std::span<Block> system_blocks() = 0;
  virtual std::span<const Block> system_blocks() const = 0;
  // Brings the system to time t at the start of a physical step, after the time levels have
  // been shifted: block motion, connectivity, exchanges, boundary conditions.
  virtual void advance_to(double t) = 0;

  // The pieces of a pseudo-iteration as separate maps over the whole system, for the
  // Newton–Krylov solve (flow/newton_krylov.cpp); each runs in the solver's task arena.
  // R* and the spectral radii of every block at the current q (norms summed in block order).
  virtual kernels::ResNorms system_residual(const TimeTerm& tt) = 0;
  // Everything that is not a solved node, from the solved nodes: boundary conditions, ghosts and
  // (overset) the exchange, receivers ← donors. After it, q is a function of the solved nodes.
  virtual void system_constraints() = 0;
  // b.dq from b.res on every block: the implicit sweep with parameters prm (lusgs_solve).
  virtual void system_precondition(const FlowParams& prm, const TimeTerm& tt) = 0;
  // Runs f in the solver's task arena (the Krylov vector operations).
  virtual void in_arena(const std::function<void()>& f) = 0;

  FlowParams prm_;
  double t_ = 0.0, dt_prev_ = 0.0;   // time of q, size of the last step
  long n_ = 0;                       // time level of q

 private:
  class Newton;
  double step_seconds_ = 0.0;
  long steps_taken_ = 0;
  PseudoReport converge(const TimeTerm& tt, const PseudoControl& pc, const PseudoCallback& on_iter,
                        const std::string& where, double res0);
  // pc.method = newton_krylov (flow/newton_krylov.cpp).
  PseudoReport converge_newton(const TimeTerm& tt, const PseudoControl& pc, const PseudoCallback& on_iter,
                               const std::string& where, double res0);
  // Throws DivergedError (diverged at `where`) for a non-finite or blown-up residual.
  void check_divergence(const PseudoReport& rep, const std::string& where) const;
  // After iteration `it` of either method: the divergence check, the stopping rule into
  // rep.converged, the callback; true stops the loop.
  // mt: the monitor's memory over this step (updated here when pc has a monitor).
  bool iteration_done(int it, PseudoReport& rep, const PseudoControl& pc, const PseudoCallback& on_iter, const std::string& where,
                      MonitorTrack& mt) const;
};

}  // namespace flapsim::flow
