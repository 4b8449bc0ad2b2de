#pragma once
// LU-SGS implicit pseudo-time operator (Yoon & Jameson 1988; Yoon & Kwak 1991 for AC),
// docs/numerics.md §7.4, matrix-free:  (D + L) D⁻¹ (D + U) Δq = −R*
//   Ã±_d = ½(A_d ± r_d I),  r_d = ρ(A_d) + 2 J|S^d|²/Re   (evaluated at the neighbour node)
//   D = (1 + 1/CFL) Σ_d r_d  [+ b0 (1/J)/Δt on the momentum rows]      (Δτ = CFL/(J Σ r))
//   forward:  Δq*_i = D⁻¹ [ −R*_i + Σ_d Ã⁺_d Δq*_{i−1_d} ]
//   backward: Δq_i  = Δq*_i − D⁻¹ Σ_d Ã⁻_d Δq_{i+1_d}
// Vectorisation: in the k-outer, j-middle, i-inner sweep the j- and k-neighbour terms of a
// whole i-line are known before the line starts, so they are SIMD over i (lusgs_neighbour);
// only the i-recurrence is scalar (lusgs_line_forward / _backward).
// Every kernel here runs whole SIMD batches over round_up(n, W) nodes (simd_for_padded; W of its
// precision, 16 float lanes for the block split on AVX-512): the line buffers it writes (acc, the
// recurrence coefficients, D⁻¹) need that many entries, and its field reads run into the line's
// ghosts and padding (kernels/field.hpp); the extra lanes are never read.
#include <cstddef>

#include "kernels/ac_jacobian_K.hpp"

namespace flapsim::kernels {

struct LusgsDiag {
  const double* r[3];   // r_d per node
  const double* vol;    // 1/J
  double dfac;          // 1 + 1/CFL
  double tfac;          // b0/Δt of the momentum rows (0 for steady)
};

// acc += ½ (A_nb Δq_nb + sign · r_nb Δq_nb) on n consecutive nodes (nb pointers already at
// the neighbour of each node).
template <class Arch>
void lusgs_neighbour(Arch, double sign, Q4 q_nb, Metric m_nb, const double* r_nb, Q4 dq_nb,
                     double beta, Q4w acc, std::size_t n) {
  simd_for_padded<Arch>(n, [&](auto tag, std::size_t i) {
    using V = decltype(tag);
    const V half(0.5), sg(sign);
    const AcMatrix<V> A(V(beta), Dir<V>::load(m_nb, i), v::load<V>(q_nb.u + i), v::load<V>(q_nb.v + i), v::load<V>(q_nb.w + i));
    const State<V> x = State<V>::load(dq_nb, i), y = A.apply(x);
    const V rs = sg * v::load<V>(r_nb + i);
    (State<V>::load(acc, i) + half * (y + rs * x)).store(acc, i);
  });
}

// The i-recurrence of one line, dq_i = b_i + M_i dq_{i−s} (s = +1 forward, −1 backward), with
//   forward:  b = D⁻¹ acc,        M = ½ D⁻¹ (A_{i−1} + r_{i−1} I)
//   backward: b = dq*_i − D⁻¹ acc, M = −½ D⁻¹ (A_{i+1} − r_{i+1} I)
// The coefficients are independent across i, so they are computed SIMD (lusgs_line_coeffs);
// what stays scalar is a 4×4 mat-vec per node, whose dependency chain is four FMAs deep
// instead of the whole Jacobian product.
template <class T>
struct LineCoeffsT {
  T* m[16];   // M row-major, one line buffer per entry
  T* b[4];
};
using LineCoeffs = LineCoeffsT<double>;   // the scalar split's
using LineCoeffsF = LineCoeffsT<float>;   // the block split's (single precision, below)

template <class Arch>
void lusgs_line_coeffs(Arch, int s, Q4 q, Metric mi, const LusgsDiag& d, Q4 acc, Q4 dq, double beta,
                       const LineCoeffs& c, std::size_t n) {
  const long nb = -s;   // offset of the neighbour the recurrence couples to
  simd_for_padded<Arch>(n, [&](auto tag, std::size_t i) {
    using V = decltype(tag);
    const V half(0.5 * s), b(beta), dfac(d.dfac), tfac(d.tfac), one(1.0), sg(s > 0 ? 1.0 : -1.0);
    V D = dfac * (v::load<V>(d.r[0] + i) + v::load<V>(d.r[1] + i) + v::load<V>(d.r[2] + i));
    V ip = one / D, im = one / (D + tfac * v::load<V>(d.vol + i));
    const AcMatrix<V> A(b, Dir<V>::load(mi.shift(nb), i), v::load<V>(q.u + i + nb), v::load<V>(q.v + i + nb), v::load<V>(q.w + i + nb));
    const V sx = A.sx, sy = A.sy, sz = A.sz, u = A.u, vv = A.vv, w = A.w;
    V r = sg * v::load<V>(d.r[0] + i + nb);
    V hp = half * ip, hm = half * im;
    V Ur = A.U + r;
    // rows of ½ s D⁻¹ (A + s r I), A = [[0, β Sᵀ], [S, U I + u Sᵀ]]
    v::store(c.m[0] + i, hp * r);        v::store(c.m[1] + i, hp * b * sx);  v::store(c.m[2] + i, hp * b * sy);  v::store(c.m[3] + i, hp * b * sz);
    v::store(c.m[4] + i, hm * sx);       v::store(c.m[5] + i, hm * (Ur + u * sx)); v::store(c.m[6] + i, hm * u * sy); v::store(c.m[7] + i, hm * u * sz);
    v::store(c.m[8] + i, hm * sy);       v::store(c.m[9] + i, hm * vv * sx); v::store(c.m[10] + i, hm * (Ur + vv * sy)); v::store(c.m[11] + i, hm * vv * sz);
    v::store(c.m[12] + i, hm * sz);      v::store(c.m[13] + i, hm * w * sx); v::store(c.m[14] + i, hm * w * sy); v::store(c.m[15] + i, hm * (Ur + w * sz));
    V ap = ip * v::load<V>(acc.p + i), au = im * v::load<V>(acc.u + i), av = im * v::load<V>(acc.v + i), aw = im * v::load<V>(acc.w + i);
    if (s > 0) {
      v::store(c.b[0] + i, ap); v::store(c.b[1] + i, au); v::store(c.b[2] + i, av); v::store(c.b[3] + i, aw);
    } else {
      v::store(c.b[0] + i, v::load<V>(dq.p + i) - ap); v::store(c.b[1] + i, v::load<V>(dq.u + i) - au);
      v::store(c.b[2] + i, v::load<V>(dq.v + i) - av); v::store(c.b[3] + i, v::load<V>(dq.w + i) - aw);
    }
  });
}

// dq_i = b_i + M_i dq_{i−s} along the line (scalar: the recurrence, in double whatever the
// coefficients' precision). dq just outside the line (i = −1 forward, i = n backward) must be
// zero or a legitimately lagged value.
template <class T>
inline void lusgs_line_solve(int s, const LineCoeffsT<T>& c, Q4w dq, std::size_t n) {
  const long N = long(n);
  double xp = dq.p[s > 0 ? -1 : N], xu = dq.u[s > 0 ? -1 : N], xv = dq.v[s > 0 ? -1 : N], xw = dq.w[s > 0 ? -1 : N];
  for (long t = 0; t < N; ++t) {
    const long i = s > 0 ? t : N - 1 - t;
    T const* const* m = c.m;
    double yp = c.b[0][i] + m[0][i] * xp + m[1][i] * xu + m[2][i] * xv + m[3][i] * xw;
    double yu = c.b[1][i] + m[4][i] * xp + m[5][i] * xu + m[6][i] * xv + m[7][i] * xw;
    double yv = c.b[2][i] + m[8][i] * xp + m[9][i] * xu + m[10][i] * xv + m[11][i] * xw;
    double yw = c.b[3][i] + m[12][i] * xp + m[13][i] * xu + m[14][i] * xv + m[15][i] * xw;
    dq.p[i] = xp = yp; dq.u[i] = xu = yu; dq.v[i] = xv = yv; dq.w[i] = xw = yw;
  }
}


// ---- Block LU-SGS: the flux-Jacobian split instead of the spectral-radius split -------------
// The scalar split ½(A ± r I) puts ρ(A) = |h| + c on the diagonal of every field, so the
// convected (vortical) fields, whose own eigenvalue is U, are relaxed as if they travelled at
// the pseudo-sound speed: their pseudo-time step is (|U|/(|h|+c)) too small and convergence
// slows with sqrt(β) (measured in docs/numerics.md). The block form splits by eigenvalue sign,
//   Â±_d = ½(A_d ± |A_d|) ± ν_d I,   ν_d = ½(r_d − ρ_d) = J|S^d|²/Re   (viscous part of r_d)
//   D   = Σ_d (|A_d| + 2ν_d I) + (1/CFL) Σ_d r_d I  [+ b0 (1/J)/Δt on the momentum rows]
// which is the diagonal block of the first-order upwind Jacobian (docs/numerics.md §7.1 with node
// Jacobians, §7.4); D is a 4×4 block per node, inverted in the line coefficients.
// These kernels compute in single precision over float lanes (simd_for_padded<Arch, float>: twice
// the lanes of the double kernels), the double fields read converted, the line buffers float: the
// operator only preconditions the double residual (docs/numerics.md "The implicit operator").

// |A|, its coefficients and the split matrix ½(s A + |A|) + σ I are AcJacobian
// (kernels/ac_jacobian_K.hpp), the same the right-hand side's flux uses.

// ν = ½(r − ρ) = J|S|²/Re, the viscous part of r (kernels/dualtime_K.hpp), bounded below by 0
// so that the left-hand side stays a diffusion even for Re < 0 (an anti-diffusive test case).
template <class V>
inline V viscous_part(V r, V rho) { return v::max(V(0.0), V(0.5) * (r - rho)); }

// m⁻¹ of a row-major 4×4 by the adjugate over 2×2 sub-determinants (branch-free; D is
// non-singular: its eigenvalues have positive real part, each |A_d| ≥ 0 plus Σr/CFL > 0).
template <class V>
inline void inverse4(const V m[16], V inv[16]) {
  V s0 = m[0] * m[5] - m[4] * m[1], s1 = m[0] * m[6] - m[4] * m[2], s2 = m[0] * m[7] - m[4] * m[3];
  V s3 = m[1] * m[6] - m[5] * m[2], s4 = m[1] * m[7] - m[5] * m[3], s5 = m[2] * m[7] - m[6] * m[3];
  V c5 = m[10] * m[15] - m[14] * m[11], c4 = m[9] * m[15] - m[13] * m[11], c3 = m[9] * m[14] - m[13] * m[10];
  V c2 = m[8] * m[15] - m[12] * m[11], c1 = m[8] * m[14] - m[12] * m[10], c0 = m[8] * m[13] - m[12] * m[9];
  V id = V(1.0) / (s0 * c5 - s1 * c4 + s2 * c3 + s3 * c2 - s4 * c1 + s5 * c0);
  inv[0] = (m[5] * c5 - m[6] * c4 + m[7] * c3) * id;    inv[1] = (-m[1] * c5 + m[2] * c4 - m[3] * c3) * id;
  inv[2] = (m[13] * s5 - m[14] * s4 + m[15] * s3) * id; inv[3] = (-m[9] * s5 + m[10] * s4 - m[11] * s3) * id;
  inv[4] = (-m[4] * c5 + m[6] * c2 - m[7] * c1) * id;   inv[5] = (m[0] * c5 - m[2] * c2 + m[3] * c1) * id;
  inv[6] = (-m[12] * s5 + m[14] * s2 - m[15] * s1) * id; inv[7] = (m[8] * s5 - m[10] * s2 + m[11] * s1) * id;
  inv[8] = (m[4] * c4 - m[5] * c2 + m[7] * c0) * id;    inv[9] = (-m[0] * c4 + m[1] * c2 - m[3] * c0) * id;
  inv[10] = (m[12] * s4 - m[13] * s2 + m[15] * s0) * id; inv[11] = (-m[8] * s4 + m[9] * s2 - m[11] * s0) * id;
  inv[12] = (-m[4] * c3 + m[5] * c1 - m[6] * c0) * id;  inv[13] = (m[0] * c3 - m[1] * c1 + m[2] * c0) * id;
  inv[14] = (-m[12] * s3 + m[13] * s1 - m[14] * s0) * id; inv[15] = (m[8] * s3 - m[9] * s1 + m[10] * s0) * id;
}

// The coefficients of one direction's Jacobian at each node (Sylvester's a0, a1, a2 and ρ, with
// the entropy bound): D⁻¹, the neighbour products and the line recurrences each need the
// Jacobian of every node in every direction, nine constructions per node (a square root and
// three divisions each) for three distinct ones. They are computed once per pseudo-iteration
// (lusgs_block_jacobian_coeffs, in the first forward sweep) and read by the other kernels.
struct JacCoeffs {
  float* a[4];   // a0, a1, a2, ρ
  JacCoeffs shift(long o) const { return {{a[0] + o, a[1] + o, a[2] + o, a[3] + o}}; }
};

template <class V>
inline AcJacobian<V> jacobian_from(V beta, const Dir<V>& S, V u, V vv, V w, const JacCoeffs& c, std::size_t i) {
  return AcJacobian<V>(beta, S, u, vv, w, v::load<V>(c.a[0] + i), v::load<V>(c.a[1] + i), v::load<V>(c.a[2] + i), v::load<V>(c.a[3] + i));
}

template <class Arch>
void lusgs_block_jacobian_coeffs(Arch, Q4 q, Metric m, double beta, double entropy, JacCoeffs out, std::size_t n) {
  simd_for_padded<Arch, float>(n, [&](auto tag, std::size_t i) {
    using V = decltype(tag);
    const AcJacobian<V> a(V(beta), Dir<V>::load(m, i), v::load<V>(q.u + i), v::load<V>(q.v + i), v::load<V>(q.w + i), V(entropy));
    v::store(out.a[0] + i, a.a0); v::store(out.a[1] + i, a.a1); v::store(out.a[2] + i, a.a2); v::store(out.a[3] + i, a.rho);
  });
}

// acc += w Â^sign_nb Δq_nb,  Â^sign = ½(A_nb + sign |A_nb|) + sign ν_nb I,  on n consecutive
// nodes (nb pointers, the Jacobian coefficients jc_nb included, already at the neighbour of each
// node); w = ±1.
template <class Arch>
void lusgs_block_neighbour(Arch, double sign, double weight, Q4 q_nb, Metric m_nb, const double* r_nb, JacCoeffs jc_nb, Q4 dq_nb,
                           double beta, Q4fw acc, std::size_t n) {
  simd_for_padded<Arch, float>(n, [&](auto tag, std::size_t i) {
    using V = decltype(tag);
    const V sg(sign), wt(weight);
    AcJacobian<V> a = jacobian_from(V(beta), Dir<V>::load(m_nb, i), v::load<V>(q_nb.u + i), v::load<V>(q_nb.v + i),
                                    v::load<V>(q_nb.w + i), jc_nb, i);   // not const: see kernels/ac_jacobian_K.hpp AcJacobian
    const State<V> x = State<V>::load(dq_nb, i), y = a.split_apply(sg, x);
    const V nu = sg * viscous_part(v::load<V>(r_nb + i), a.rho);
    (State<V>::load(acc, i) + wt * (y + nu * x)).store(acc, i);
  });
}

struct BlockDiag {
  Metric m[3];          // metrics of the three directions at the nodes
  const double* r[3];   // r_d per node
  JacCoeffs jc[3];      // the Jacobian coefficients of the three directions at the nodes (i: also at i = −1 and n)
  double active[3];     // 1 for a direction with variation, 0 otherwise (no Jacobian)
  const double* vol;    // 1/J
  double inv_cfl;       // 1/CFL
  double tfac;          // b0/Δt of the momentum rows (0 for steady)
  // solver.viscous_diagonal = "face": a^dd = J|S^d|² at the nodes (kernels/viscous_K.hpp ViscCoef)
  // and the strides along the three directions; face_inv_re = 1/Re, 0 for the node form
  const double* avisc[3] = {nullptr, nullptr, nullptr};
  long stride[3] = {1, 0, 0};
  double face_inv_re = 0;
};

// The residual's viscous diagonal along one direction, −∂V/∂φ_m of kernels/viscous_K.hpp:
// (a_{m−1/2} + a_{m+1/2})/Re with face coefficients a_{m±1/2} = ½(a_m + a_{m±1}). The node form
// of the LHS, 2ν = 2a_m/Re, is smaller where a changes quickly along the direction (stretched
// cells, the rounded trailing edge of a wing grid); the difference is what "face" adds.
template <class V>
inline V viscous_face_excess(const double* a, long s, double inv_re) {
  const V face = V(0.5 * inv_re) * (v::load<V>(a - s) + V(2.0) * v::load<V>(a) + v::load<V>(a + s));
  return v::max(V(0.0), face - V(2.0 * inv_re) * v::load<V>(a));
}

// D⁻¹ of n consecutive nodes into 16 line arrays (row-major): computed once per pseudo-iteration
// and reused by every sweep (D depends on q^m only). D = Σ_d (2·½|A_d| + 2ν_d) + (1/CFL) Σ r_d
// + (b0/Δt)/J on the momentum rows. The low-dissipation convection's D ≤ |A| keeps this operator.
template <class Arch>
void lusgs_block_diag_inverse(Arch, Q4 q, const BlockDiag& d, double beta, float* const dinv[16], std::size_t n) {
  simd_for_padded<Arch, float>(n, [&](auto tag, std::size_t i) {
    using V = decltype(tag);
    const V b(beta), zero(0.0);
    V u = v::load<V>(q.u + i), vv = v::load<V>(q.v + i), w = v::load<V>(q.w + i);
    V D[16], Di[16], t[16];
    V diag = V(d.inv_cfl) * (v::load<V>(d.r[0] + i) + v::load<V>(d.r[1] + i) + v::load<V>(d.r[2] + i));
    for (int e = 0; e < 16; ++e) D[e] = zero;
    for (int dir = 0; dir < 3; ++dir) {
      if (d.active[dir] == 0.0) continue;
      AcJacobian<V> a = jacobian_from(b, Dir<V>::load(d.m[dir], i), u, vv, w, d.jc[dir], i);
      a.split_matrix(zero, zero, t);   // ½|A_d|
      for (int e = 0; e < 16; ++e) D[e] = D[e] + t[e] + t[e];
      diag = diag + V(2.0) * viscous_part(v::load<V>(d.r[dir] + i), a.rho);
    }
    V tm = V(d.tfac) * v::load<V>(d.vol + i);
    if (d.face_inv_re != 0.0)   // the momentum rows only: the viscous terms act on u, v, w
      for (int dir = 0; dir < 3; ++dir)
        if (d.active[dir] != 0.0) tm = tm + viscous_face_excess<V>(d.avisc[dir] + i, d.stride[dir], d.face_inv_re);
    D[0] = D[0] + diag; D[5] = D[5] + diag + tm; D[10] = D[10] + diag + tm; D[15] = D[15] + diag + tm;
    inverse4(D, Di);
    for (int e = 0; e < 16; ++e) v::store(dinv[e] + i, Di[e]);
  });
}

// Recurrence coefficients of one line for block LU-SGS, dq_i = b_i + M_i dq_{i−s}:
//   forward (s = +1):  M = D⁻¹ Â⁺_{i−1},  backward (s = −1): M = −D⁻¹ Â⁻_{i+1},
//   i.e. M = D⁻¹ [½(s A + |A|) + ν I]_{i−s} (i-direction terms of d);
//   b = D⁻¹ acc, or b = dq*_i − D⁻¹ acc for the LU-SGS backward sweep (from_dq).
template <class Arch>
void lusgs_block_line_coeffs(Arch, int s, bool from_dq, Q4 q, const BlockDiag& d, const float* const dinv[16], Q4f acc,
                             Q4 dq, double beta, const LineCoeffsF& c, std::size_t n) {
  const long nb = -s;
  simd_for_padded<Arch, float>(n, [&](auto tag, std::size_t i) {
    using V = decltype(tag);
    V Di[16], B[16];
    for (int e = 0; e < 16; ++e) Di[e] = v::load<V>(dinv[e] + i);
    AcJacobian<V> a = jacobian_from(V(beta), Dir<V>::load(d.m[0].shift(nb), i), v::load<V>(q.u + i + nb), v::load<V>(q.v + i + nb),
                                    v::load<V>(q.w + i + nb), d.jc[0].shift(nb), i);
    const V act(d.active[0]);
    a.split_matrix(V(double(s)), viscous_part(v::load<V>(d.r[0] + i + nb), a.rho), B);
    for (int r = 0; r < 4; ++r)
      for (int col = 0; col < 4; ++col)
        v::store(c.m[4 * r + col] + i, act * (Di[4 * r] * B[col] + Di[4 * r + 1] * B[4 + col] + Di[4 * r + 2] * B[8 + col] + Di[4 * r + 3] * B[12 + col]));
    V x[4] = {v::load<V>(acc.p + i), v::load<V>(acc.u + i), v::load<V>(acc.v + i), v::load<V>(acc.w + i)};
    const double* dqs[4] = {dq.p, dq.u, dq.v, dq.w};
    for (int r = 0; r < 4; ++r) {
      V y = Di[4 * r] * x[0] + Di[4 * r + 1] * x[1] + Di[4 * r + 2] * x[2] + Di[4 * r + 3] * x[3];
      v::store(c.b[r] + i, from_dq ? v::load<V>(dqs[r] + i) - y : y);
    }
  });
}

}  // namespace flapsim::kernels
