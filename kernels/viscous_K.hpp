#pragma once
// Viscous terms in Laplacian form (docs/numerics.md §3.1, §5), second-order central:
//   V(φ) = (1/Re) Σ_l Σ_m δ_l( a^{lm} δ_m φ ),   a^{lm} = g^{lm}/J = J S^l·S^m
// diagonal terms compact with face coefficients ½(a_m + a_{m±1}), cross terms central of
// central: ¼[a^{lm}_{+l}(φ_{+l+m} − φ_{+l−m}) − a^{lm}_{−l}(φ_{−l+m} − φ_{−l−m})].
// Subtracted from the residual of u, v, w (R = Σ δ(E − E_v)). Whole SIMD batches past n
// (simd_for_padded): the residual row needs round_up(n, W) entries (kernels::Layout leaves room).
#include <cstddef>

#include "kernels/flux_fds_K.hpp"

namespace flapsim::kernels {

// a^{lm} at the nodes: a[0..2] = a11, a22, a33; a[3] = a12, a[4] = a13, a[5] = a23.
struct ViscCoef {
  const double* a[6];
  ViscCoef shift(long o) const { ViscCoef c = *this; for (auto& p : c.a) p += o; return c; }
  const double* lm(int l, int m) const {
    if (l == m) return a[l];
    int s = l + m;   // (0,1)->1, (0,2)->2, (1,2)->3
    return a[s == 1 ? 3 : s == 2 ? 4 : 5];
  }
};

// res_{u,v,w} −= (1/Re) V(u, v, w) on n consecutive nodes; the three components share every
// coefficient load. Directions with act[d] == false (one point, periodic: no variation) are
// skipped, their terms being exactly zero.
template <class Arch>
void viscous_node(Arch, Q4 q, ViscCoef c, const long s[3], const bool act[3], Q4w res, std::size_t n,
                  double inv_re) {
  const double* f[3] = {q.u, q.v, q.w};
  simd_for_padded<Arch>(n, [&](auto tag, std::size_t i) {
    using V = decltype(tag);
    const V half(0.5), quarter(0.25);
    V f0[3], acc[3];
    for (int k = 0; k < 3; ++k) { f0[k] = v::load<V>(f[k] + i); acc[k] = V(0.0); }
    for (int l = 0; l < 3; ++l) {
      if (!act[l]) continue;
      const long sl = s[l];
      V a0 = v::load<V>(c.a[l] + i);
      V ap = half * (a0 + v::load<V>(c.a[l] + i + sl)), am = half * (a0 + v::load<V>(c.a[l] + i - sl));
      for (int k = 0; k < 3; ++k)
        acc[k] = acc[k] + ap * (v::load<V>(f[k] + i + sl) - f0[k]) - am * (f0[k] - v::load<V>(f[k] + i - sl));
      for (int m = 0; m < 3; ++m) {
        if (m == l || !act[m]) continue;
        const long sm = s[m];
        const double* alm = c.lm(l, m);
        V cp = quarter * v::load<V>(alm + i + sl), cm = quarter * v::load<V>(alm + i - sl);
        for (int k = 0; k < 3; ++k) {
          const double* g = f[k] + i;
          acc[k] = acc[k] + cp * (v::load<V>(g + sl + sm) - v::load<V>(g + sl - sm)) -
                   cm * (v::load<V>(g - sl + sm) - v::load<V>(g - sl - sm));
        }
      }
    }
    const V r(inv_re);
    v::store(res.u + i, v::load<V>(res.u + i) - r * acc[0]);
    v::store(res.v + i, v::load<V>(res.v + i) - r * acc[1]);
    v::store(res.w + i, v::load<V>(res.w + i) - r * acc[2]);
  });
}

}  // namespace flapsim::kernels
