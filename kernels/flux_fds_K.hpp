#pragma once
// Inviscid flux of the artificial-compressibility system by flux-difference splitting
// (Rogers & Kwak 1990), in scaled metrics S = ∇ξ/J and S_t = ξ_t/J (docs/numerics.md §2-4):
//   E(q) = [β S·u ,  u U + S_x p ,  v U + S_y p ,  w U + S_z p],   U = S_t + S·u
// Face split ΔE±_{i+1/2} = ½(A ± |A|)(q_{i+1} − q_i) at the arithmetic mean state (exact Roe
// property, §3.6) with |A| = α0 I + α1 A + α2 A² (Lagrange–Sylvester, §3.5): branch-free SIMD.
// Node residual of the κ-scheme (§4.2, κ = 1/3 third order) as a difference of face fluxes:
//   R_m = ½(E_{m+1} − E_{m−1}) + c3 [−ΔE⁺_{m−3/2} + 2ΔE⁺_{m−1/2} − ΔE⁺_{m+1/2}
//                                    − ΔE⁻_{m−1/2} + 2ΔE⁻_{m+1/2} − ΔE⁻_{m+3/2}],  c3 = (1−κ)/4
// minus u_m G_m with G_m = ½(S_t,m+1 − S_t,m−1): the discrete GCL defect of rigidly rotating
// grids (§8.3), so uniform flow stays uniform on moving grids.
// flux_fds_face(_low) and flux_fds_node run whole SIMD batches past n (simd_for_padded): the
// rows they write need round_up(n, W) entries (kernels::Layout and the face rows leave room).
#include <cstddef>

#include "kernels/ac_jacobian_K.hpp"

namespace flapsim::kernels {

// ΔE⁺ and ΔE⁻ of one row of faces.
struct FaceDiff {
  Q4w plus, minus;
  FaceDiff shift(long o) const { return {plus.shift(o), minus.shift(o)}; }
};

struct FdsParams {
  double beta = 10.0;     // artificial compressibility
  double kappa = 1.0 / 3; // 1/3: third-order upwind-biased; -1: second-order fully upwind
  double entropy = 0.0;   // entropy fix on the shear eigenvalue U: |U| >= entropy·ρ(A)
  // Low-dissipation upwinding (docs/numerics.md, "Low-dissipation convection"): > 0 selects |A|
  // with the face-normal velocity's damping from the flow-speed Jacobian A_d,
  // β_d = min(β, max(|ū|², U²/|S|², floor²)), this value the floor (U units); 0: |A|.
  double low_floor = 0.0;
  double low_scale = 1.0;   // and its momentum rows × this (1: the κ-scheme's h³ term; < 1 towards κ → 1)
  int order = 3;            // 3: the κ-scheme; 5: plus flux_fds_node5 where its six faces are real
};

// ΔE± on n consecutive faces between positions L and L+s (R = L.shift(s)).
// Low-dissipation variant (docs/numerics.md, "Low-dissipation convection"):
//   ΔE± = ½(A Δq ± E D Δq),  D = |A| − γ/k² [0; S][0; S]ᵀ,  γ = n̂ᵀ|A|n̂ − n̂ᵀ|A_d|n̂,  E = diag(1, ε, ε, ε),
// A_d the AC Jacobian with β_d = min(β, max(|ū|², U²/k², floor²)) in place of β. |A| damps the
// face-normal velocity at ≈ √β|S| whatever the flow speed (the tangential components at |U|
// already); D takes that one entry from A_d, whose eigenvalues U, h ± c_d scale with the flow,
// and keeps every other entry of |A| — the continuity row's pressure smoothing and all the
// couplings — so walls, fringes and the LU-SGS operator (which keeps |A| ≥ D) see the fds scheme.
// ε = low_scale scales the momentum rows of the κ = 1/3 scheme's dissipation, (1/12) ε δ⁴ (its central
// part is 4th order); the continuity row stays whole, or the pseudo-iteration loses its pressure coupling.
template <class Arch>
void flux_fds_face_low(Arch, Q4 qL, Q4 qR, Metric mL, Metric mR, FaceDiff out, std::size_t n, const FdsParams& prm) {
  simd_for_padded<Arch>(n, [&](auto tag, std::size_t i) {
    using V = decltype(tag);
    const V half(0.5), beta(prm.beta), ent(prm.entropy), floor2(prm.low_floor * prm.low_floor);
    const Dir<V> S = Dir<V>::mean(mL, mR, i);
    const State<V> ql = State<V>::load(qL, i), qr = State<V>::load(qR, i);
    const V ub = half * (ql.u + qr.u), vb = half * (ql.v + qr.v), wb = half * (ql.w + qr.w);
    const V k2 = S.norm2(), th = S.sx * ub + S.sy * vb + S.sz * wb;
    const AcJacobian<V> A(beta, S, ub, vb, wb, ent);                                          // at q̄ (§3.6)
    const AcJacobian<V> Ad(low_beta(beta, floor2, A.U, k2, ub, vb, wb), S, ub, vb, wb, ent);  // A_d
    const V gam = v::max(normal_damping(A, th, k2) - normal_damping(Ad, th, k2), V(0.0)) / (k2 + V(1e-300));
    const State<V> dq = qr - ql;
    const State<V> adq = A.apply(dq), aadq = A.apply(adq);                 // A Δq, A² Δq
    const State<V> absdq = A.abs_apply(dq, adq, aadq);                      // |A| Δq
    const V g = gam * (S.sx * dq.u + S.sy * dq.v + S.sz * dq.w);            // γ/k² (S·Δu)
    const V eps(prm.low_scale);
    const State<V> ddq{absdq.p, eps * (absdq.u - g * S.sx), eps * (absdq.v - g * S.sy), eps * (absdq.w - g * S.sz)};   // D Δq, momentum rows × ε
    (half * (adq + ddq)).store(out.plus, i);    // ΔE⁺ = ½(A + ED) Δq
    (half * (adq - ddq)).store(out.minus, i);   // ΔE⁻ = ½(A − ED) Δq
  });
}

template <class Arch>
void flux_fds_face(Arch arch, Q4 qL, Q4 qR, Metric mL, Metric mR, FaceDiff out, std::size_t n,
                   const FdsParams& prm) {
  if (prm.low_floor > 0) return flux_fds_face_low(arch, qL, qR, mL, mR, out, n, prm);
  simd_for_padded<Arch>(n, [&](auto tag, std::size_t i) {
    using V = decltype(tag);
    const V half(0.5), beta(prm.beta), ent(prm.entropy);
    const Dir<V> S = Dir<V>::mean(mL, mR, i);
    const State<V> ql = State<V>::load(qL, i), qr = State<V>::load(qR, i);
    const AcJacobian<V> A(beta, S, half * (ql.u + qr.u), half * (ql.v + qr.v), half * (ql.w + qr.w), ent);   // at q̄ (§3.6)
    const State<V> dq = qr - ql;
    const State<V> adq = A.apply(dq), aadq = A.apply(adq);   // A Δq, A² Δq
    const State<V> absdq = A.abs_apply(dq, adq, aadq);        // |A| Δq
    (half * (adq + absdq)).store(out.plus, i);    // ΔE⁺ = ½(A + |A|) Δq
    (half * (adq - absdq)).store(out.minus, i);   // ΔE⁻ = ½(A − |A|) Δq
  });
}

// Adds the node residual R_m of one direction on n consecutive nodes. q and m point at the
// nodes, s is the stride along the direction; fa, fb, fc are the face rows m−3/2, m−1/2, m+1/2
// and fd the row m+3/2 (ΔE⁺ is read from fa..fc, ΔE⁻ from fb..fd).
template <class Arch>
void flux_fds_node(Arch, Q4 q, Metric m, long s, FaceDiff fa, FaceDiff fb, FaceDiff fc, FaceDiff fd,
                   Q4w res, std::size_t n, const FdsParams& prm) {
  const double c3d = 0.25 * (1.0 - prm.kappa);
  simd_for_padded<Arch>(n, [&](auto tag, std::size_t i) {
    using V = decltype(tag);
    const V half(0.5), beta(prm.beta), c3(c3d), two(2.0);
    auto E = [&](long o) { return ac_flux(beta, Dir<V>::load(m.shift(o), i), State<V>::load(q.shift(o), i)); };   // E at node m+o
    const State<V> E1 = E(s), E0 = E(-s);
    const V G = half * (v::load<V>(m.st + i + s) - v::load<V>(m.st + i - s));
    // c3 [2(ΔE⁺_{m−1/2} + ΔE⁻_{m+1/2}) − ΔE⁺_{m−3/2} − ΔE⁺_{m+1/2} − ΔE⁻_{m−1/2} − ΔE⁻_{m+3/2}] of one
    // variable, its six face values loaded where it is summed (all 24 at once spill registers)
    auto diss = [&](double* Q4w::*c) {
      return c3 * (two * (v::load<V>(fb.plus.*c + i) + v::load<V>(fc.minus.*c + i)) - v::load<V>(fa.plus.*c + i) -
                   v::load<V>(fc.plus.*c + i) - v::load<V>(fb.minus.*c + i) - v::load<V>(fd.minus.*c + i));
    };
    // per component: which of the products meeting in one sum is fused into an FMA depends on
    // the order they are evaluated in, which this spelling keeps (kernels/state_K.hpp)
    const State<V> R{half * (E1.p - E0.p) + diss(&Q4w::p),
                     half * (E1.u - E0.u) - v::load<V>(q.u + i) * G + diss(&Q4w::u),
                     half * (E1.v - E0.v) - v::load<V>(q.v + i) * G + diss(&Q4w::v),
                     half * (E1.w - E0.w) - v::load<V>(q.w + i) * G + diss(&Q4w::w)};
    (State<V>::load(res, i) + R).store(res, i);
  });
}

// Fifth-order upwind-biased residual (docs/numerics.md, "Fifth-order upwinding") as a correction
// added to the κ-scheme's node residual above: in flux-difference form the 5th-order scheme is
//   R_m = ½(E_{m+1} − E_{m−1}) + Σ_f w⁺_f ΔE⁺_f + Σ_f w⁻_f ΔE⁻_f,
//   w⁺ = (2, −13, 17, −3, −3)/60 on faces m−5/2 … m+3/2, w⁻ = (−3, −3, 17, −13, 2)/60 on m−3/2 … m+5/2
// (for a > 0 the classical (−2, 15, −60, 20, 30, −3)/60 stencil; w⁻ its mirror), so the
// correction is Σ (w − w_κ) ΔE± with the κ-scheme's w_κ = c3 (−1, 2, −1). Only face differences
// enter: a uniform flow stays exact on any grid, as with the κ-scheme. f[0..5] are the face rows
// m−5/2 … m+5/2; keep (null: all 1) weighs the correction per node, 0 where the stencil would
// read a node it must not (an overset hole): there the κ-scheme stays.
template <class Arch>
void flux_fds_node5(Arch, const FaceDiff f[6], Q4w res, std::size_t n, const FdsParams& prm, const double* keep = nullptr) {
  const double c3 = 0.25 * (1.0 - prm.kappa), k = 1.0 / 60.0;
  // weights of ΔE⁺ on f[0..4] and of ΔE⁻ on f[1..5], 5th order minus the κ-scheme's
  const double wp[5] = {2 * k, -13 * k + c3, 17 * k - 2 * c3, -3 * k + c3, -3 * k};
  const double wm[5] = {-3 * k, -3 * k + c3, 17 * k - 2 * c3, -13 * k + c3, 2 * k};
  simd_for<Arch>(n, [&](auto tag, std::size_t i) {
    using V = decltype(tag);
    const V kp = keep ? v::load<V>(keep + i) : V(1.0);
    auto corr = [&](double* Q4w::*c) {
      V r(0.0);
      for (int t = 0; t < 5; ++t) r = r + V(wp[t]) * v::load<V>(f[t].plus.*c + i) + V(wm[t]) * v::load<V>(f[t + 1].minus.*c + i);
      v::store(res.*c + i, v::load<V>(res.*c + i) + kp * r);
    };
    corr(&Q4w::p); corr(&Q4w::u); corr(&Q4w::v); corr(&Q4w::w);
  });
}

}  // namespace flapsim::kernels
