#pragma once
// Dual time stepping (docs/numerics.md §6): BDF2 physical-time term and the per-direction
// spectral radii that set the local pseudo-time step and the LU-SGS diagonal.
#include <cstddef>

#include "kernels/flux_fds_K.hpp"

namespace flapsim::kernels {

// Physical-time term of momentum, §6.1: res += (1/J)(b0 q − b1 qⁿ + b2 qⁿ⁻¹), with the b's
// already divided by Δt (BDF2: 3/2, 2, 1/2; BDF1: 1, 1, 0). Whole SIMD batches past n, as
// viscous_node. spectral_node and the norms below stay exact: r is read in the ghost layer at
// an O cut, and the norms must see the n nodes only.
template <class Arch>
void bdf_node(Arch, Q4 q, Q4 qn, Q4 qnm1, const double* vol, double b0, double b1, double b2,
              Q4w res, std::size_t n) {
  simd_for_padded<Arch>(n, [&](auto tag, std::size_t i) {
    using V = decltype(tag);
    const V c0(b0), c1(b1), c2(b2);
    V vl = v::load<V>(vol + i);
    auto term = [&](const double* a, const double* an, const double* am) {
      return vl * (c0 * v::load<V>(a + i) - c1 * v::load<V>(an + i) + c2 * v::load<V>(am + i));
    };
    v::store(res.u + i, v::load<V>(res.u + i) + term(q.u, qn.u, qnm1.u));
    v::store(res.v + i, v::load<V>(res.v + i) + term(q.v, qn.v, qnm1.v));
    v::store(res.w + i, v::load<V>(res.w + i) + term(q.w, qn.w, qnm1.w));
  });
}

// r_d = ρ(A_d) + 2 J |S^d|² / Re  (scaled spectral radius plus viscous part, §6.3, §7.4):
// ρ = |h| + sqrt(h² + β|S|²), h = U − S_t/2. The local pseudo step is Δτ = CFL/(J Σ_d r_d).
template <class Arch>
void spectral_node(Arch, Q4 q, Metric m, const double* jac, double beta, double inv_re,
                   double* r, std::size_t n) {
  simd_for<Arch>(n, [&](auto tag, std::size_t i) {
    using V = decltype(tag);
    const V b(beta), two_re(2.0 * inv_re);
    const Dir<V> S = Dir<V>::load(m, i);
    const V k2 = S.norm2();
    const AcEigen<V> e(S.contravariant(v::load<V>(q.u + i), v::load<V>(q.v + i), v::load<V>(q.w + i)), S.st, b, k2);
    v::store(r + i, e.rho() + two_re * v::load<V>(jac + i) * k2);
  });
}

// Continuity and momentum residual norms of one run of nodes (for convergence and output):
// sums of squares of J·R (the pseudo-time rate of p, u, v, w) and the maxima.
struct ResNorms {
  double sum_p = 0, sum_m = 0, max_p = 0, max_m = 0;
  void add(const ResNorms& o) {
    sum_p += o.sum_p; sum_m += o.sum_m;
    max_p = max_p > o.max_p ? max_p : o.max_p;
    max_m = max_m > o.max_m ? max_m : o.max_m;
  }
};

template <class Arch>
ResNorms residual_norms(Arch, Q4 res, const double* jac, std::size_t n) {
  using VA = vec_t<Arch>;
  VA sp(0.0), sm(0.0), mp(0.0), mm(0.0);
  ResNorms tail;
  simd_for<Arch>(n, [&](auto tag, std::size_t i) {
    using V = decltype(tag);
    V j = v::load<V>(jac + i);
    V p = j * v::load<V>(res.p + i), u = j * v::load<V>(res.u + i), vv = j * v::load<V>(res.v + i), w = j * v::load<V>(res.w + i);
    V m2 = u * u + vv * vv + w * w;
    if constexpr (std::is_same_v<V, VA>) {
      sp = sp + p * p; sm = sm + m2; mp = v::max(mp, v::abs(p)); mm = v::max(mm, m2);
    } else {
      tail.sum_p += p * p; tail.sum_m += m2;
      tail.max_p = std::max(tail.max_p, std::fabs(p)); tail.max_m = std::max(tail.max_m, m2);
    }
  });
  ResNorms r{v::hsum(sp), v::hsum(sm), v::hmax(mp), v::hmax(mm)};
  r.add(tail);
  return r;   // max_m is the maximum of |J R_mom|² (sqrt taken by the caller)
}

}  // namespace flapsim::kernels
