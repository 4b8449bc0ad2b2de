// Jacobian-free Newton–Krylov solve of a steady state or of one physical step, with
// pseudo-transient continuation (ΨNK; docs/numerics.md "Newton–Krylov"). Each Newton step solves
//   (V/Δτ + ∂R*/∂q) Δq = −R*(q)
// on the solved nodes of every block by restarted FGMRES, right-preconditioned by the implicit
// sweep (lusgs_solve, a linear map from b.res to b.dq), with the Jacobian-free product
//   A z = (Σ_d r_d / CFL) z + (R*(q + ε z) − R*(q)) / ε,
// where (1/J)/Δτ = Σ_d r_d / CFL is the local pseudo-time term of the residual's scaling (the
// same term the sweep's diagonal carries). R* includes the BDF term, so one physical step is a
// Newton solve of the unsteady residual. The unknowns are the solved nodes only: every other
// node (boundary rows, ghosts, overset receivers) is set from them by system_constraints before
// each evaluation, which eliminates the identity rows q_r − Σ w q_donor = 0 of the fringe exactly,
// so the product includes the exchange and the same code serves one block and many. The rows
// are scaled by J (the Krylov solve minimises |J R*|, the norm of the convergence test).
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <tbb/parallel_for.h>

#include "common/error.hpp"
#include "flow/dualtime.hpp"
#include "kernels/krylov_K.hpp"

namespace flapsim::flow {

using kernels::aligned_vector;

namespace {

// The solved nodes of the system and the layout of a Krylov vector over them: per block, its
// nodes' values variable-major (p of every node, then u, v, w), blocks in system order.
struct Unknowns {
  std::vector<std::vector<long>> at;   // per block: storage offsets of the solved nodes
  std::vector<std::size_t> base;       // per block: index of its first value
  std::size_t size = 0;

  explicit Unknowns(std::span<const Block> blocks) {
    for (const Block& b : blocks) {
      std::vector<long>& a = at.emplace_back();
      for (int k = b.lo[2]; k < b.hi[2]; ++k)
        for (int j = b.lo[1]; j < b.hi[1]; ++j)
          for (int i = b.lo[0]; i < b.hi[0]; ++i) {
            const long o = b.L.at(i, j, k);
            if (b.solved_node(o)) a.push_back(o);
          }
      base.push_back(size);
      size += 4 * a.size();
    }
  }
  double nodes() const { return double(size / 4); }
};

// Fixed chunks of a vector: reductions sum the chunks' partial sums in chunk order, so every
// result is independent of the thread count.
constexpr std::size_t chunk = 4096;

class VectorOps {
 public:
  explicit VectorOps(std::size_t n) : n_(n), slots_((n + chunk - 1) / chunk) {}
  template <class F>
  void each(F&& f) const {   // f(begin, length) per chunk
    tbb::parallel_for(std::size_t(0), slots_.size(), [&](std::size_t c) { f(c * chunk, std::min(chunk, n_ - c * chunk)); });
  }
  double dot(const aligned_vector& a, const aligned_vector& b) {
    tbb::parallel_for(std::size_t(0), slots_.size(), [&](std::size_t c) {
      const std::size_t s = c * chunk;
      slots_[c] = kernels::dot_run(kernels::arch{}, a.data() + s, b.data() + s, std::min(chunk, n_ - s));
    });
    double t = 0;
    for (double s : slots_) t += s;
    return t;
  }
  double norm(const aligned_vector& a) { return std::sqrt(dot(a, a)); }
  void axpy(double alpha, const aligned_vector& x, aligned_vector& y) const {
    each([&](std::size_t s, std::size_t len) { kernels::axpy_run(kernels::arch{}, alpha, x.data() + s, y.data() + s, len); });
  }
  void scale(double alpha, const aligned_vector& x, aligned_vector& y) const {
    each([&](std::size_t s, std::size_t len) { kernels::scale_run(kernels::arch{}, alpha, x.data() + s, y.data() + s, len); });
  }

 private:
  std::size_t n_;
  std::vector<double> slots_;
};

// Field set f of every block at the solved nodes → a vector, times w per unknown if given.
void gather(std::span<Block> blocks, const Unknowns& u, kernels::FieldSet Block::*f, aligned_vector& out,
            const aligned_vector* w = nullptr) {
  for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
    const Block& b = blocks[bi];
    const auto& at = u.at[bi];
    const std::size_t nb = at.size();
    for (int c = 0; c < 4; ++c) {
      const double* src = (b.*f)[c];
      const std::size_t o0 = u.base[bi] + std::size_t(c) * nb;
      tbb::parallel_for(std::size_t(0), (nb + chunk - 1) / chunk, [&](std::size_t ch) {
        for (std::size_t m = ch * chunk; m < std::min(nb, (ch + 1) * chunk); ++m)
          out[o0 + m] = w ? (*w)[o0 + m] * src[at[m]] : src[at[m]];
      });
    }
  }
}

// f = base + α x / w at the solved nodes (base a vector or zero, w per unknown or one).
void scatter(std::span<Block> blocks, const Unknowns& u, kernels::FieldSet Block::*f, const aligned_vector* base, double alpha,
             const aligned_vector& x, const aligned_vector* w = nullptr) {
  for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
    Block& b = blocks[bi];
    const auto& at = u.at[bi];
    const std::size_t nb = at.size();
    for (int c = 0; c < 4; ++c) {
      double* dst = (b.*f)[c];
      const std::size_t o0 = u.base[bi] + std::size_t(c) * nb;
      tbb::parallel_for(std::size_t(0), (nb + chunk - 1) / chunk, [&](std::size_t ch) {
        for (std::size_t m = ch * chunk; m < std::min(nb, (ch + 1) * chunk); ++m)
          dst[at[m]] = (base ? (*base)[o0 + m] : 0.0) + alpha * (w ? x[o0 + m] / (*w)[o0 + m] : x[o0 + m]);
      });
    }
  }
}

}  // namespace

// The Newton system of the solver's blocks: the unknowns, the residual at the Newton iterate
// (f0), and the Jacobian-free product and the preconditioner at it.
class DualTimeSolver::Newton {
 public:
  Newton(DualTimeSolver& s, const TimeTerm& tt)
      : s_(s), tt_(tt), blocks_(s.system_blocks()), u(blocks_), n(u.size), ops(n), f0(n), q0(n), rs(n), f1(n), jw(n), pp_(s.prm_) {
    for (const Block& b : blocks_) {
      qsave_.emplace_back(b.q);
      rsave_.emplace_back(b.r);
    }
    // The rows are scaled by J: F = J R* is the pseudo-time rate the convergence test measures,
    // so GMRES minimises that norm, not one weighted by the cell volumes 1/J (on an overset
    // insect system they span many decades, from the wing's wall cells to the background's far
    // field, and R* would leave the near-wall rows out of the minimisation). A node with J = 0
    // (a pole of an axis face) keeps weight 1.
    for (std::size_t bi = 0; bi < blocks_.size(); ++bi) {
      const auto& a = u.at[bi];
      for (std::size_t k = 0; k < a.size(); ++k) {
        const double j = blocks_[bi].geo[0][a[k]];
        for (int c = 0; c < 4; ++c) jw[u.base[bi] + std::size_t(c) * a.size() + k] = j > 0 ? j : 1.0;
      }
    }
  }

  // J R* at the current q into f0 (and R* into b.res, b.r); its norms.
  kernels::ResNorms evaluate() {
    kernels::ResNorms r;
    s_.in_arena([&] {
      s_.system_constraints();
      r = s_.system_residual(tt_);
      gather(blocks_, u, &Block::res, f0, &jw);
    });
    ++evaluations;
    return r;
  }

  // The current q becomes the Newton iterate, with pseudo-time CFL cfl: q and the radii saved,
  // the pseudo-time term Σ r_d / CFL per unknown.
  void set_iterate(double cfl) {
    pp_.cfl = cfl;
    for (std::size_t bi = 0; bi < blocks_.size(); ++bi) {
      for (int c = 0; c < 4; ++c) std::copy_n(blocks_[bi].q[c], blocks_[bi].L.size, qsave_[bi][c]);
      for (int c = 0; c < 3; ++c) std::copy_n(blocks_[bi].r[c], blocks_[bi].L.size, rsave_[bi][c]);
    }
    s_.in_arena([&] {
      gather(blocks_, u, &Block::q, q0);
      for (std::size_t bi = 0; bi < blocks_.size(); ++bi) {
        const Block& b = blocks_[bi];
        const auto& a = u.at[bi];
        for (std::size_t k = 0; k < a.size(); ++k) {
          const long o = a[k];
          const double t = (b.r[0][o] + b.r[1][o] + b.r[2][o]) / cfl;
          for (int c = 0; c < 4; ++c) {
            const std::size_t e = u.base[bi] + std::size_t(c) * a.size() + k;
            rs[e] = jw[e] * t;
          }
        }
      }
    });
    q_rms_ = std::sqrt(dot(q0, q0) / double(std::max<std::size_t>(n, 1)));
  }

  // Back to the Newton iterate (a rejected step).
  void restore() {
    for (std::size_t bi = 0; bi < blocks_.size(); ++bi)
      for (int c = 0; c < 4; ++c) std::copy_n(qsave_[bi][c], blocks_[bi].L.size, blocks_[bi].q[c]);
  }

  // z = P⁻¹ v of the J-scaled rows: the sweep solves M Δq = −res, so res = −v/J gives Δq = M⁻¹ v/J.
  void precondition(const aligned_vector& v, aligned_vector& z) {
    s_.in_arena([&] {
      scatter(blocks_, u, &Block::res, nullptr, -1.0, v, &jw);
      s_.system_precondition(pp_, tt_);
      gather(blocks_, u, &Block::dq, z);
    });
    ++sweeps;
  }

  // out = J A z, Jacobian-free; q and the radii are the Newton iterate's again after.
  void product(const aligned_vector& z, aligned_vector& out) {
    const double z_rms = std::sqrt(dot(z, z) / double(std::max<std::size_t>(n, 1)));
    if (z_rms == 0) { std::fill(out.begin(), out.end(), 0.0); return; }
    // ε: √ε_mach relative to the size of q (Knoll & Keyes 2004, §2.2, per unknown)
    const double eps = std::sqrt(std::numeric_limits<double>::epsilon()) * (1.0 + q_rms_) / z_rms;
    s_.in_arena([&] {
      scatter(blocks_, u, &Block::q, &q0, eps, z);
      s_.system_constraints();
      s_.system_residual(tt_);
      gather(blocks_, u, &Block::res, f1, &jw);
      for (std::size_t bi = 0; bi < blocks_.size(); ++bi) {
        for (int c = 0; c < 4; ++c) std::copy_n(qsave_[bi][c], blocks_[bi].L.size, blocks_[bi].q[c]);
        for (int c = 0; c < 3; ++c) std::copy_n(rsave_[bi][c], blocks_[bi].L.size, blocks_[bi].r[c]);
      }
      ops.each([&](std::size_t b, std::size_t len) {
        kernels::jfnk_product_run(kernels::arch{}, rs.data() + b, z.data() + b, f1.data() + b, f0.data() + b, 1.0 / eps,
                                  out.data() + b, len);
      });
    });
    ++evaluations;
  }

  // q of the solved nodes = Newton iterate + x.
  void update(const aligned_vector& x) {
    s_.in_arena([&] { scatter(blocks_, u, &Block::q, &q0, 1.0, x); });
  }

  double dot(const aligned_vector& a, const aligned_vector& b) {
    double d = 0;
    s_.in_arena([&] { d = ops.dot(a, b); });
    return d;
  }

 private:
  DualTimeSolver& s_;
  TimeTerm tt_;
  std::span<Block> blocks_;

 public:
  const Unknowns u;
  const std::size_t n;
  VectorOps ops;
  aligned_vector f0, q0, rs, f1;   // J R* at the iterate, q there, J Σ r_d / CFL, J R* perturbed
  aligned_vector jw;               // J per unknown: the row scaling
  long evaluations = 0, sweeps = 0;

 private:
  FlowParams pp_;   // the preconditioner's parameters: the Newton step's CFL
  double q_rms_ = 0;
  std::vector<kernels::FieldSet> qsave_, rsave_;   // per block: q and the spectral radii at the Newton iterate
};

std::vector<double> DualTimeSolver::jacobian_free_product(const TimeTerm& tt, double cfl, const std::vector<double>& z) {
  Newton nw(*this, tt);
  if (z.size() != nw.n) throw RunError("jacobian_free_product: direction of " + std::to_string(z.size()) + " values, system has " + std::to_string(nw.n));
  nw.evaluate();
  nw.set_iterate(cfl);
  aligned_vector zz(z.begin(), z.end()), out(nw.n);
  nw.product(zz, out);
  for (std::size_t e = 0; e < nw.n; ++e) out[e] /= nw.jw[e];   // the rows of R*
  return {out.begin(), out.end()};
}

PseudoReport DualTimeSolver::converge_newton(const TimeTerm& tt, const PseudoControl& pc, const PseudoCallback& on_iter,
                                             const std::string& where, double res0) {
  const NewtonKrylovControl& nk = pc.nk;
  Newton nw(*this, tt);
  const std::size_t n = nw.n;
  const double np = std::max(1.0, nw.u.nodes());
  const int m = nk.krylov;
  VectorOps& ops = nw.ops;
  aligned_vector& f0 = nw.f0;
  aligned_vector w(n), x(n);
  std::vector<aligned_vector> V(std::size_t(m + 1), aligned_vector(n)), Z(static_cast<std::size_t>(m), aligned_vector(n));
  PseudoReport rep;
  MonitorTrack mt;
  auto dot = [&](const aligned_vector& a, const aligned_vector& b) { return nw.dot(a, b); };
  auto at = [&] { return where + ", Newton step " + std::to_string(rep.iterations); };
  auto evaluate = [&] {
    const kernels::ResNorms r = nw.evaluate();
    rep.res = std::sqrt(r.sum_m / np);
    rep.div = r.max_p / prm_.beta;
  };
  auto precondition = [&](const aligned_vector& v, aligned_vector& z) { nw.precondition(v, z); };
  auto product = [&](const aligned_vector& z, aligned_vector& out) { nw.product(z, out); };
  evaluate();
  rep.res0 = res0 > 0 ? res0 : rep.res;
  check_divergence(rep, where + ", Newton step 0");

  double cut = 1.0;       // CFL reduction after a rejected step
  for (int it = 1; it <= pc.max_iterations; ++it) {
    rep.iterations = it;
    const double law = nk.law == CflLaw::ser ? prm_.cfl * rep.res0 / std::max(rep.res, 1e-300) : prm_.cfl;
    rep.cfl = std::clamp(law, prm_.cfl, nk.cfl_max) * cut;
    nw.set_iterate(rep.cfl);

    // FGMRES(m) on A x = −f0 from x = 0, right-preconditioned (Saad 1993), `restarts` cycles.
    std::fill(x.begin(), x.end(), 0.0);
    const double fnorm = std::sqrt(dot(f0, f0));
    double rnorm = fnorm;
    if (fnorm > 0) in_arena([&] { ops.scale(-1.0 / fnorm, f0, V[0]); });   // else x = 0: nothing to solve
    for (int cycle = 0; cycle < nk.restarts && rnorm > nk.linear_tol * fnorm; ++cycle) {
      std::vector<std::vector<double>> H(std::size_t(m + 1), std::vector<double>(std::size_t(m), 0.0));
      std::vector<double> g(std::size_t(m + 1), 0.0), cs(std::size_t(m), 0.0), sn(std::size_t(m), 0.0);
      g[0] = rnorm;
      int k = 0;
      for (; k < m && rnorm > nk.linear_tol * fnorm; ++k) {
        precondition(V[std::size_t(k)], Z[std::size_t(k)]);
        product(Z[std::size_t(k)], w);
        ++rep.linear;
        in_arena([&] {
          for (int i = 0; i <= k; ++i) {   // modified Gram–Schmidt
            H[std::size_t(i)][std::size_t(k)] = ops.dot(w, V[std::size_t(i)]);
            ops.axpy(-H[std::size_t(i)][std::size_t(k)], V[std::size_t(i)], w);
          }
          const double h = ops.norm(w);
          H[std::size_t(k + 1)][std::size_t(k)] = h;
          if (h > 0) ops.scale(1.0 / h, w, V[std::size_t(k + 1)]);
        });
        for (int i = 0; i < k; ++i) {   // the earlier rotations on the new column
          const double a = H[std::size_t(i)][std::size_t(k)], b = H[std::size_t(i + 1)][std::size_t(k)];
          H[std::size_t(i)][std::size_t(k)] = cs[std::size_t(i)] * a + sn[std::size_t(i)] * b;
          H[std::size_t(i + 1)][std::size_t(k)] = -sn[std::size_t(i)] * a + cs[std::size_t(i)] * b;
        }
        const double a = H[std::size_t(k)][std::size_t(k)], b = H[std::size_t(k + 1)][std::size_t(k)];
        const double r = std::hypot(a, b);
        cs[std::size_t(k)] = r > 0 ? a / r : 1.0;
        sn[std::size_t(k)] = r > 0 ? b / r : 0.0;
        H[std::size_t(k)][std::size_t(k)] = r;
        H[std::size_t(k + 1)][std::size_t(k)] = 0.0;
        g[std::size_t(k + 1)] = -sn[std::size_t(k)] * g[std::size_t(k)];
        g[std::size_t(k)] *= cs[std::size_t(k)];
        rnorm = std::fabs(g[std::size_t(k + 1)]);
        if (b == 0) { ++k; break; }   // happy breakdown: the Krylov space holds the solution
      }
      std::vector<double> y(std::size_t(k), 0.0);   // back substitution of the rotated H y = g
      for (int i = k - 1; i >= 0; --i) {
        double s = g[std::size_t(i)];
        for (int j = i + 1; j < k; ++j) s -= H[std::size_t(i)][std::size_t(j)] * y[std::size_t(j)];
        y[std::size_t(i)] = H[std::size_t(i)][std::size_t(i)] != 0 ? s / H[std::size_t(i)][std::size_t(i)] : 0.0;
      }
      in_arena([&] {
        for (int i = 0; i < k; ++i) ops.axpy(y[std::size_t(i)], Z[std::size_t(i)], x);
      });
      if (cycle + 1 < nk.restarts && rnorm > nk.linear_tol * fnorm) {   // restart from the true residual −f0 − A x
        product(x, w);
        in_arena([&] {
          ops.axpy(1.0, f0, w);
          rnorm = ops.norm(w);
          ops.scale(-1.0 / rnorm, w, V[0]);
        });
      }
    }

    // Update the solved nodes; a step that raises the residual tenfold (or to a non-finite one)
    // is taken back and the CFL halved.
    const double res_before = rep.res;
    nw.update(x);
    evaluate();
    rep.evaluations = nw.evaluations;
    rep.preconditioner = nw.sweeps;
    if (!std::isfinite(rep.res) || !std::isfinite(rep.div) || rep.res > 10.0 * res_before) {
      if (rep.cfl > prm_.cfl * 1e-3) {
        nw.restore();
        evaluate();
        cut *= 0.5;
        continue;
      }
    }
    if (iteration_done(it, rep, pc, on_iter, at(), mt)) break;
  }
  check_finite(at());
  return rep;
}

}  // namespace flapsim::flow
