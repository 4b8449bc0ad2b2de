#pragma once
// The artificial-compressibility flux E, its Jacobian A, the eigenvalues of A, |A| and the split
// ½(A ± |A|): the one place the flux-difference splitting (kernels/flux_fds_K.hpp), the spectral
// radii (kernels/dualtime_K.hpp) and both LU-SGS splits (kernels/lusgs_K.hpp) take them from
// (docs/numerics.md §3, "Kernel vocabulary"). Scaled metrics S = ∇ξ/J, S_t = ξ_t/J; θ = S·u,
// U = S_t + θ.
#include "kernels/state_K.hpp"

namespace flapsim::kernels {

// E(q) = [β θ, u U + S_x p, v U + S_y p, w U + S_z p]  (§3.1)
template <class V>
inline State<V> ac_flux(V beta, const Dir<V>& S, const State<V>& q) {
  V th = S.dot(q.u, q.v, q.w);
  V U = S.st + th;
  return {beta * th, q.u * U + S.sx * q.p, q.v * U + S.sy * q.p, q.w * U + S.sz * q.p};
}

// y = A x for the flux Jacobian A = ∂E/∂q = [[0, β Sᵀ], [S, U I + u Sᵀ]] at the velocity
// (u, v, w)  (§3.2)
template <class V>
inline State<V> ac_apply(V beta, V sx, V sy, V sz, V U, V u, V vv, V w, const State<V>& x) {
  V sd = sx * x.u + sy * x.v + sz * x.w;
  return {beta * sd, sx * x.p + U * x.u + u * sd, sy * x.p + U * x.v + vv * sd, sz * x.p + U * x.w + w * sd};
}

// A of one direction at one state (the scalar LU-SGS split needs no more).
template <class V>
struct AcMatrix {
  V beta, sx, sy, sz, U, u, vv, w;
  AcMatrix(V b, const Dir<V>& S, V u_, V v_, V w_)
      : beta(b), sx(S.sx), sy(S.sy), sz(S.sz), U(S.contravariant(u_, v_, w_)), u(u_), vv(v_), w(w_) {}
  State<V> apply(const State<V>& x) const { return ac_apply(beta, sx, sy, sz, U, u, vv, w, x); }   // A x
};

// The eigenvalues of A are U (double) and h ± c with h = U − S_t/2, c = sqrt(h² + β|S|²); the
// spectral radius is ρ(A) = |h| + c  (§3.3).
template <class V>
struct AcEigen {
  V h, c;
  AcEigen(V U, V st, V beta, V k2) : h(U - V(0.5) * st), c(v::sqrt(h * h + beta * k2)) {}
  V rho() const { return v::abs(h) + c; }
};

// |A| = α0 I + α1 A + α2 A² over the eigenvalues U, h ± c (Lagrange–Sylvester, §3.5), with the
// entropy bound |U| ≥ δ ρ(A) on the double eigenvalue; also returns ρ = |h| + c.
template <class V>
inline void sylvester_coeffs(V U, V h, V c, V ent, V& a0, V& a1, V& a2, V& rho) {
  V mp = h + c, mm = h - c;
  rho = v::abs(h) + c;
  V f0 = v::max(v::abs(U), ent * rho), fp = v::abs(mp), fm = v::abs(mm);
  V g0 = f0 / ((U - mp) * (U - mm)), gp = fp / ((mp - U) * (mp - mm)), gm = fm / ((mm - U) * (mm - mp));
  a2 = g0 + gp + gm;
  a1 = -(g0 * (mp + mm) + gp * (U + mm) + gm * (U + mp));
  a0 = g0 * mp * mm + gp * U * mm + gm * U * mp;
}

// A of one direction at one state with its |A| coefficients: all the flux-difference splitting
// and the block LU-SGS need of the Jacobian. A struct of its own (not built on AcMatrix) with U
// summed in the constructor body: so GCC fuses the same products as the kernels always did
// (derived from AcMatrix, or as a const local in the block LU-SGS kernels, the last bits of
// the block sweep's D⁻¹ R changed; state_K.hpp on why).
template <class V>
struct AcJacobian {
  V beta, sx, sy, sz, U, u, vv, w, a0, a1, a2, rho;
  AcJacobian(V b, const Dir<V>& S, V u_, V v_, V w_, V ent) : AcJacobian(b, S.sx, S.sy, S.sz, S.st, u_, v_, w_, ent) {}
  AcJacobian(V b, V sx_, V sy_, V sz_, V st, V u_, V v_, V w_, V ent) : beta(b), sx(sx_), sy(sy_), sz(sz_), u(u_), vv(v_), w(w_) {
    U = st + sx * u + sy * vv + sz * w;
    AcEigen<V> e(U, st, beta, sx * sx + sy * sy + sz * sz);
    sylvester_coeffs(U, e.h, e.c, ent, a0, a1, a2, rho);
  }
  // From coefficients computed before (kernels/lusgs_K.hpp JacCoeffs): U as above, no eigenvalues.
  AcJacobian(V b, const Dir<V>& S, V u_, V v_, V w_, V a0_, V a1_, V a2_, V rho_)
      : beta(b), sx(S.sx), sy(S.sy), sz(S.sz), u(u_), vv(v_), w(w_), a0(a0_), a1(a1_), a2(a2_), rho(rho_) {
    U = S.st + sx * u + sy * vv + sz * w;
  }
  State<V> apply(const State<V>& x) const { return ac_apply(beta, sx, sy, sz, U, u, vv, w, x); }   // A x
  // |A| x from x, A x and A² x (per component: three products meet in one sum)
  State<V> abs_apply(const State<V>& x, const State<V>& ax, const State<V>& aax) const {
    return {a0 * x.p + a1 * ax.p + a2 * aax.p, a0 * x.u + a1 * ax.u + a2 * aax.u,
            a0 * x.v + a1 * ax.v + a2 * aax.v, a0 * x.w + a1 * ax.w + a2 * aax.w};
  }
  // y = ½(A x + s |A| x), s = ±1: the split ½(A ± |A|)  (§3.5, §4.1)
  State<V> split_apply(V s, const State<V>& x) const {
    const State<V> a = apply(x), aa = apply(a);
    return V(0.5) * (a + s * abs_apply(x, a, aa));
  }
  // m (row-major 4×4) = ½(s' A + |A|) + σ I in closed form, with θ = S·u, k² = |S|² and
  //   A² = [[β k², β(U + θ) Sᵀ], [U S + k² u, β S Sᵀ + U² I + (2U + θ) u Sᵀ]]
  void split_matrix(V sa, V sigma, V m[16]) const {
    const V h(0.5);
    const V s[3] = {sx, sy, sz}, q[3] = {u, vv, w};
    V th = sx * u + sy * vv + sz * w, k2 = sx * sx + sy * sy + sz * sz;
    V cpm = h * beta * (sa + a1 + a2 * (U + th));       // p row:  × S_n
    V cmp = h * (sa + a1 + a2 * U), cmk = h * a2 * k2;   // p column: × S_m, × u_m
    V cd = h * (a0 + (sa + a1) * U + a2 * U * U) + sigma, cus = h * (sa + a1 + a2 * (V(2.0) * U + th)), css = h * a2 * beta;
    m[0] = h * (a0 + a2 * beta * k2) + sigma;
    for (int r = 0; r < 3; ++r) {
      m[1 + r] = cpm * s[r];
      m[4 * (1 + r)] = cmp * s[r] + cmk * q[r];
      for (int c = 0; c < 3; ++c) m[4 * (1 + r) + 1 + c] = cus * q[r] * s[c] + css * s[r] * s[c] + (r == c ? cd : V(0.0));
    }
  }
};

// The low-dissipation upwinding (docs/numerics.md, "Low-dissipation convection"): |A| with the
// damping of the face-normal velocity taken from the Jacobian whose pseudo-compressibility is
// the flow's, β_d = min(β, max(|u|², U²/|S|², floor²)) (k² = |S|² = 0 on a collapsed face).
template <class V>
inline V low_beta(V beta, V floor2, V U, V k2, V u, V vv, V w) {
  return v::min(beta, v::max(v::max(u * u + vv * vv + w * w, U * U / (k2 + V(1e-300))), floor2));
}

// n̂ᵀ|A|_uu n̂, n̂ = S/|S|: the damping |A| gives the face-normal velocity, from the Sylvester form
// with n̂ᵀ(A²)_uu n̂ = U² + (2U + θ)θ + β k², θ = S·u  (1-D static: (β k² + 2U²)/c ≈ √β |S|)
template <class V>
inline V normal_damping(const AcJacobian<V>& a, V th, V k2) {
  return a.a0 + a.a1 * (a.U + th) + a.a2 * (a.U * a.U + (V(2.0) * a.U + th) * th + a.beta * k2);
}

}  // namespace flapsim::kernels
