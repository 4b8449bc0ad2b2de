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
};
// Metric vector S^d (3 components) and its time metric S^d_t of one direction.
struct Metric {
  const double* sx; const double* sy; const double* sz; const double* st;
  Metric shift(long o) const { return {sx + o, sy + o, sz + o, st + o}; }
};
// ΔE⁺ and ΔE⁻ of one row of faces.
struct FaceDiff {
  Q4w plus, minus;
  FaceDiff shift(long o) const { return {plus.shift(o), minus.shift(o)}; }
};

struct FdsParams {
  double beta = 10.0;     // artificial compressibility
  double kappa = 1.0 / 3; // 1/3: third-order upwind-biased; -1: second-order fully upwind
  double entropy = 0.0;   // entropy fix on the shear eigenvalue U: |U| >= entropy·ρ(A)
};

// A x for the flux Jacobian A = [[0, β Sᵀ], [S, U I + u Sᵀ]] (docs/numerics.md §3.2).
template <class V>
inline void jac_apply(V beta, V sx, V sy, V sz, V U, V u, V v, V w,
                      V xp, V xu, V xv, V xw, V& yp, V& yu, V& yv, V& yw) {
  V sd = sx * xu + sy * xv + sz * xw;
  yp = beta * sd;
  yu = sx * xp + U * xu + u * sd;
  yv = sy * xp + U * xv + v * sd;
  yw = sz * xp + U * xw + w * sd;
}

// ΔE± on n consecutive faces between positions L and L+s (R = L.shift(s)).
template <class Arch>
void flux_fds_face(Arch, Q4 qL, Q4 qR, Metric mL, Metric mR, FaceDiff out, std::size_t n,
                   const FdsParams& prm) {
  simd_for<Arch>(n, [&](auto tag, std::size_t i) {
    using V = decltype(tag);
    const V half(0.5), beta(prm.beta), ent(prm.entropy);
    V sx = half * (v::load<V>(mL.sx + i) + v::load<V>(mR.sx + i));
    V sy = half * (v::load<V>(mL.sy + i) + v::load<V>(mR.sy + i));
    V sz = half * (v::load<V>(mL.sz + i) + v::load<V>(mR.sz + i));
    V st = half * (v::load<V>(mL.st + i) + v::load<V>(mR.st + i));
    V pl = v::load<V>(qL.p + i), ul = v::load<V>(qL.u + i), vl = v::load<V>(qL.v + i), wl = v::load<V>(qL.w + i);
    V pr = v::load<V>(qR.p + i), ur = v::load<V>(qR.u + i), vr = v::load<V>(qR.v + i), wr = v::load<V>(qR.w + i);
    V ub = half * (ul + ur), vb = half * (vl + vr), wb = half * (wl + wr);
    V dp = pr - pl, du = ur - ul, dv = vr - vl, dw = wr - wl;
    V U = st + sx * ub + sy * vb + sz * wb;
    V k2 = sx * sx + sy * sy + sz * sz;
    V h = U - half * st;                         // eigenvalues U, h ± c (§3.3)
    V c = v::sqrt(h * h + beta * k2);
    V m0 = U, mp = h + c, mm = h - c;
    V f0 = v::max(v::abs(m0), ent * (v::abs(h) + c)), fp = v::abs(mp), fm = v::abs(mm);
    V d0 = (m0 - mp) * (m0 - mm), dpp = (mp - m0) * (mp - mm), dmm = (mm - m0) * (mm - mp);
    V g0 = f0 / d0, gp = fp / dpp, gm = fm / dmm;
    V a2 = g0 + gp + gm;
    V a1 = -(g0 * (mp + mm) + gp * (m0 + mm) + gm * (m0 + mp));
    V a0 = g0 * mp * mm + gp * m0 * mm + gm * m0 * mp;
    V ap, au, av, aw, bp, bu, bv, bw;            // A Δq and A² Δq
    jac_apply(beta, sx, sy, sz, U, ub, vb, wb, dp, du, dv, dw, ap, au, av, aw);
    jac_apply(beta, sx, sy, sz, U, ub, vb, wb, ap, au, av, aw, bp, bu, bv, bw);
    V xp = a0 * dp + a1 * ap + a2 * bp;          // |A| Δq
    V xu = a0 * du + a1 * au + a2 * bu;
    V xv = a0 * dv + a1 * av + a2 * bv;
    V xw = a0 * dw + a1 * aw + a2 * bw;
    v::store(out.plus.p + i, half * (ap + xp));  v::store(out.minus.p + i, half * (ap - xp));
    v::store(out.plus.u + i, half * (au + xu));  v::store(out.minus.u + i, half * (au - xu));
    v::store(out.plus.v + i, half * (av + xv));  v::store(out.minus.v + i, half * (av - xv));
    v::store(out.plus.w + i, half * (aw + xw));  v::store(out.minus.w + i, half * (aw - xw));
  });
}

// Adds the node residual R_m of one direction on n consecutive nodes. q and m point at the
// nodes, s is the stride along the direction; fa, fb, fc are the face rows m−3/2, m−1/2, m+1/2
// and fd the row m+3/2 (ΔE⁺ is read from fa..fc, ΔE⁻ from fb..fd).
template <class Arch>
void flux_fds_node(Arch, Q4 q, Metric m, long s, FaceDiff fa, FaceDiff fb, FaceDiff fc, FaceDiff fd,
                   Q4w res, std::size_t n, const FdsParams& prm) {
  const double c3d = 0.25 * (1.0 - prm.kappa);
  simd_for<Arch>(n, [&](auto tag, std::size_t i) {
    using V = decltype(tag);
    const V half(0.5), beta(prm.beta), c3(c3d), two(2.0);
    auto node_flux = [&](long o, V& ep, V& eu, V& ev, V& ew) {   // E at node m+o
      V sx = v::load<V>(m.sx + i + o), sy = v::load<V>(m.sy + i + o), sz = v::load<V>(m.sz + i + o);
      V p = v::load<V>(q.p + i + o), u = v::load<V>(q.u + i + o), vv = v::load<V>(q.v + i + o), w = v::load<V>(q.w + i + o);
      V th = sx * u + sy * vv + sz * w;
      V U = v::load<V>(m.st + i + o) + th;
      ep = beta * th; eu = u * U + sx * p; ev = vv * U + sy * p; ew = w * U + sz * p;
    };
    V ep1, eu1, ev1, ew1, ep0, eu0, ev0, ew0;
    node_flux(s, ep1, eu1, ev1, ew1);
    node_flux(-s, ep0, eu0, ev0, ew0);
    V G = half * (v::load<V>(m.st + i + s) - v::load<V>(m.st + i - s));
    auto diss = [&](const double* a, const double* b, const double* c, const double* bm,
                    const double* cm, const double* dm) {
      return c3 * (two * (v::load<V>(b + i) + v::load<V>(cm + i)) - v::load<V>(a + i) - v::load<V>(c + i)
                   - v::load<V>(bm + i) - v::load<V>(dm + i));
    };
    V rp = half * (ep1 - ep0) + diss(fa.plus.p, fb.plus.p, fc.plus.p, fb.minus.p, fc.minus.p, fd.minus.p);
    V ru = half * (eu1 - eu0) - v::load<V>(q.u + i) * G + diss(fa.plus.u, fb.plus.u, fc.plus.u, fb.minus.u, fc.minus.u, fd.minus.u);
    V rv = half * (ev1 - ev0) - v::load<V>(q.v + i) * G + diss(fa.plus.v, fb.plus.v, fc.plus.v, fb.minus.v, fc.minus.v, fd.minus.v);
    V rw = half * (ew1 - ew0) - v::load<V>(q.w + i) * G + diss(fa.plus.w, fb.plus.w, fc.plus.w, fb.minus.w, fc.minus.w, fd.minus.w);
    v::store(res.p + i, v::load<V>(res.p + i) + rp);
    v::store(res.u + i, v::load<V>(res.u + i) + ru);
    v::store(res.v + i, v::load<V>(res.v + i) + rv);
    v::store(res.w + i, v::load<V>(res.w + i) + rw);
  });
}

}  // namespace flapsim::kernels
