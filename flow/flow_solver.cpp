#include "flow/flow_solver.hpp"

#include <cmath>
#include <sstream>

#include "common/error.hpp"

namespace flapsim::flow {

bool PrescribedMotion::moving() const {
  for (int c = 0; c < 3; ++c)
    if (velocity[c] != 0 || omega[c] != 0) return true;
  return false;
}

RigidMotion PrescribedMotion::at(double t) const {
  RigidMotion s;
  for (int c = 0; c < 3; ++c) { s.X0[c] = center[c] + velocity[c] * t; s.V0[c] = velocity[c]; s.omega[c] = omega[c]; }
  double w = std::sqrt(omega[0] * omega[0] + omega[1] * omega[1] + omega[2] * omega[2]);
  if (w > 0) {   // Rodrigues: R = I + sinθ K + (1 − cosθ) K², θ = |Ω| t
    double k[3] = {omega[0] / w, omega[1] / w, omega[2] / w}, th = w * t;
    double K[3][3] = {{0, -k[2], k[1]}, {k[2], 0, -k[0]}, {-k[1], k[0], 0}};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        double k2 = 0;
        for (int c = 0; c < 3; ++c) k2 += K[a][c] * K[c][b];
        s.R[a][b] = (a == b ? 1.0 : 0.0) + std::sin(th) * K[a][b] + (1 - std::cos(th)) * k2;
      }
  }
  return s;
}

FlowSolver::FlowSolver(Block b, FlowParams prm, FarState far, PrescribedMotion motion, int threads)
    : b_(std::move(b)), prm_(prm), far_(far), motion_(motion), threads_(std::max(1, threads)),
      arena_(std::make_unique<tbb::task_arena>(threads_)) {
  apply_motion(b_, motion_.at(0.0));
}

void FlowSolver::set_uniform(double p, const std::array<double, 3>& u) {
  set_field([&](double, double, double) { return std::array<double, 4>{p, u[0], u[1], u[2]}; });
}

void FlowSolver::set_field(const std::function<std::array<double, 4>(double, double, double)>& f) {
  for (long o = 0; o < b_.L.size; ++o) {
    auto v = f(b_.x[0][o], b_.x[1][o], b_.x[2][o]);
    for (int c = 0; c < 4; ++c) b_.q[c][o] = b_.qn[c][o] = b_.qnm1[c][o] = v[std::size_t(c)];
  }
  apply_bcs(b_, prm_, far_);
  b_.qn = b_.q;
  b_.qnm1 = b_.q;
}

void FlowSolver::set_source(const std::function<std::array<double, 4>(double, double, double)>& f) {
  b_.src = kernels::FieldSet(b_.L, 4);
  b_.has_source = true;
  for (long o = 0; o < b_.L.size; ++o) {
    auto v = f(b_.x[0][o], b_.x[1][o], b_.x[2][o]);
    for (int c = 0; c < 4; ++c) b_.src[c][o] = v[std::size_t(c)] * b_.geo[1][o];   // scaled by 1/J
  }
}

kernels::ResNorms FlowSolver::pseudo_iteration(const TimeTerm& tt) {
  kernels::ResNorms r;
  arena_->execute([&] {
    r = residual<kernels::arch>(b_, prm_, tt);
    lusgs_update(b_, prm_, tt);
    apply_bcs(b_, prm_, far_);
  });
  return r;
}

static double solved_points(const Block& b) {
  return double(b.hi[0] - b.lo[0]) * (b.hi[1] - b.lo[1]) * (b.hi[2] - b.lo[2]);
}

static PseudoReport iterate(FlowSolver& s, const TimeTerm& tt, const PseudoControl& pc,
                            const std::function<bool(int, const PseudoReport&)>& on_iter,
                            const std::string& where, double res0 = 0.0) {
  PseudoReport rep;
  const double np = std::max(1.0, solved_points(s.block()));
  for (int it = 1; it <= pc.max_iterations; ++it) {
    kernels::ResNorms r = s.pseudo_iteration(tt);
    rep.iterations = it;
    rep.res = std::sqrt(r.sum_m / np);
    rep.div = r.max_p / s.params().beta;
    if (it == 1) rep.res0 = res0 > 0 ? res0 : rep.res;
    if (!std::isfinite(rep.res) || !std::isfinite(rep.div) || rep.res > 1e8 * std::max(rep.res0, 1e-300) + 1e8) {
      s.check_finite(where + ", pseudo-iteration " + std::to_string(it));
      std::ostringstream o;
      o << "diverged at " << where << ", pseudo-iteration " << it << ": block " << s.block().name << ", "
        << s.worst_residual() << ", RMS momentum residual " << rep.res << " (started at " << rep.res0 << ")";
      throw RunError(o.str());
    }
    rep.converged = it >= pc.min_iterations && rep.res <= pc.tolerance * rep.res0 && rep.div <= pc.tol_div;
    if (on_iter && !on_iter(it, rep)) break;
    if (rep.converged) break;
  }
  s.check_finite(where);
  return rep;
}

PseudoReport FlowSolver::solve_steady(const PseudoControl& pc, const std::function<bool(int, const PseudoReport&)>& on_iter,
                                      double res0) {
  return iterate(*this, TimeTerm{}, pc, on_iter, "steady iteration", res0);
}

PseudoReport FlowSolver::step(double dt, const PseudoControl& pc) {
  b_.qnm1 = b_.qn;
  b_.qn = b_.q;
  TimeTerm tt;
  if (n_ == 0) tt = {1.0 / dt, 1.0 / dt, 0.0};                     // BDF1 start-up
  else {                                                            // variable-step BDF2 (§6.1)
    double w = dt / dt_prev_;
    tt = {(1 + 2 * w) / (1 + w) / dt, (1 + w) / dt, w * w / (1 + w) / dt};
  }
  t_ += dt;
  arena_->execute([&] {
    apply_motion(b_, motion_.at(t_));
    apply_bcs(b_, prm_, far_);
  });
  PseudoReport r = iterate(*this, tt, pc, {}, "step " + std::to_string(n_ + 1));
  dt_prev_ = dt;
  ++n_;
  return r;
}

std::array<double, 2> FlowSolver::dt_over_dtau(double dt) const {
  // Δτ = CFL/(J Σ r_d) (kernels/dualtime_K.hpp)
  double lo = 1e300, hi = 0;
  const auto& L = b_.L;
  for (int k = b_.lo[2]; k < b_.hi[2]; ++k)
    for (int j = b_.lo[1]; j < b_.hi[1]; ++j)
      for (int i = b_.lo[0]; i < b_.hi[0]; ++i) {
        long o = L.at(i, j, k);
        double ratio = dt * b_.geo[0][o] * (b_.r[0][o] + b_.r[1][o] + b_.r[2][o]) / prm_.cfl;
        lo = std::min(lo, ratio); hi = std::max(hi, ratio);
      }
  return {lo, hi};
}

std::string FlowSolver::worst_residual() const {
  static const char* names[4] = {"p", "u", "v", "w"};
  const auto& L = b_.L;
  double worst = -1;
  int wi = 0, wj = 0, wk = 0, wc = 0;
  for (int k = b_.lo[2]; k < b_.hi[2]; ++k)
    for (int j = b_.lo[1]; j < b_.hi[1]; ++j)
      for (int i = b_.lo[0]; i < b_.hi[0]; ++i)
        for (int c = 0; c < 4; ++c) {
          long o = L.at(i, j, k);
          double v = std::fabs(b_.res[c][o] * b_.geo[0][o]);
          if (!(v <= worst)) { worst = v; wi = i; wj = j; wk = k; wc = c; }
        }
  std::ostringstream o;
  o << "cell (" << wi << ", " << wj << ", " << wk << "), variable " << names[wc] << " (residual " << worst
    << ", value " << b_.q[wc][L.at(wi, wj, wk)] << ")";
  return o.str();
}

void FlowSolver::check_finite(const std::string& where) const {
  static const char* names[4] = {"p", "u", "v", "w"};
  const auto& L = b_.L;
  for (int k = 0; k < L.nk; ++k)
    for (int j = 0; j < L.nj; ++j)
      for (int i = 0; i < L.ni; ++i)
        for (int c = 0; c < 4; ++c) {
          double v = b_.q[c][L.at(i, j, k)];
          if (!std::isfinite(v)) {
            std::ostringstream o;
            o << "diverged at " << where << ": block " << b_.name << ", cell (" << i << ", " << j << ", " << k
              << "), variable " << names[c] << " = " << v;
            throw RunError(o.str());
          }
        }
}

}  // namespace flapsim::flow
