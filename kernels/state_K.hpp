#pragma once
// The kernel vocabulary (docs/numerics.md "Kernel vocabulary"): the state q = (p, u, v, w) and
// one direction's metrics (S, S_t) as values over one SIMD batch (V = an xsimd batch, or double
// in the scalar twins), and the pointer bundles they are loaded from and stored to.
// Arithmetic is component-wise. Bits: under -ffp-contract=fast GCC fuses a product into the
// addition it feeds, and where two products meet in one addition it fuses the one evaluated
// first; the operands of an overloaded operator are evaluated right to left, a braced list left
// to right, builtin doubles left to right. So the operators below serve sums in which at most one
// product meets each addition, or whose products are named values computed before (acc + ½(y +
// r x) with y = A x declared first); a sum of several products is spelled per component, in the
// order the kernels always had (AcJacobian::abs_apply, flux_fds_node's R). Checked by an A/B run
// against the four-line spelling, bit for bit (docs/numerics.md "Kernel vocabulary").
#include <cstddef>

#include "kernels/simd.hpp"

namespace flapsim::kernels {

// Pointers to the four variables p, u, v, w at one position.
struct Q4 {
  const double* p; const double* u; const double* v; const double* w;
  Q4 shift(long o) const { return {p + o, u + o, v + o, w + o}; }
};
struct Q4w {
  double* p; double* u; double* v; double* w;
  Q4w shift(long o) const { return {p + o, u + o, v + o, w + o}; }
  operator Q4() const { return {p, u, v, w}; }
};
// Metric vector S^d (3 components) and its time metric S^d_t of one direction.
struct Metric {
  const double* sx; const double* sy; const double* sz; const double* st;
  Metric shift(long o) const { return {sx + o, sy + o, sz + o, st + o}; }
};

// The same four in single precision: the block LU-SGS's line buffers (kernels/lusgs_K.hpp).
struct Q4f {
  const float* p; const float* u; const float* v; const float* w;
};
struct Q4fw {
  float* p; float* u; float* v; float* w;
  operator Q4f() const { return {p, u, v, w}; }
};

// q = (p, u, v, w) at one batch of nodes (loaded from any of the pointer bundles above).
template <class V>
struct State {
  V p, u, v, w;
  template <class P>
  static State load(P q, std::size_t i) {
    return {v::load<V>(q.p + i), v::load<V>(q.u + i), v::load<V>(q.v + i), v::load<V>(q.w + i)};
  }
  template <class P>
  void store(P q, std::size_t i) const {
    v::store(q.p + i, p); v::store(q.u + i, u); v::store(q.v + i, v); v::store(q.w + i, w);
  }
};
template <class V> inline State<V> operator+(const State<V>& a, const State<V>& b) {
  return {a.p + b.p, a.u + b.u, a.v + b.v, a.w + b.w};
}
template <class V> inline State<V> operator-(const State<V>& a, const State<V>& b) {
  return {a.p - b.p, a.u - b.u, a.v - b.v, a.w - b.w};
}
template <class V> inline State<V> operator*(const V& s, const State<V>& a) {
  return {s * a.p, s * a.u, s * a.v, s * a.w};
}

// S = (S_x, S_y, S_z) and S_t of one direction at one batch of nodes.
template <class V>
struct Dir {
  V sx, sy, sz, st;
  static Dir load(Metric m, std::size_t i) {
    return {v::load<V>(m.sx + i), v::load<V>(m.sy + i), v::load<V>(m.sz + i), v::load<V>(m.st + i)};
  }
  // Face metrics S_{i+1/2} = ½(S_i + S_{i+1}) (docs/numerics.md §3.6).
  static Dir mean(Metric a, Metric b, std::size_t i) {
    const V half(0.5);
    return {half * (v::load<V>(a.sx + i) + v::load<V>(b.sx + i)), half * (v::load<V>(a.sy + i) + v::load<V>(b.sy + i)),
            half * (v::load<V>(a.sz + i) + v::load<V>(b.sz + i)), half * (v::load<V>(a.st + i) + v::load<V>(b.st + i))};
  }
  V dot(V x, V y, V z) const { return sx * x + sy * y + sz * z; }   // θ = S·u
  V norm2() const { return sx * sx + sy * sy + sz * sz; }           // k² = |S|²
  // U = S_t + S·u, summed left to right ((S_t + S_x u) + S_y v) + S_z w: the order of the
  // Jacobian kernels (the flux E sums S_t + θ instead, kernels/ac_jacobian_K.hpp ac_flux).
  V contravariant(V x, V y, V z) const { return st + sx * x + sy * y + sz * z; }
};

}  // namespace flapsim::kernels
