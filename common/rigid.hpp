#pragma once
// One rigid motion of a frame F (a block, a wing, the body) relative to a parent frame P
// (docs/numerics.md §2.3, §9.1):
//   x = X0 + R x̂        (x̂ in F's axes, x in P's),
// with the velocity V0 and acceleration A0 of F's origin and F's angular velocity Ω and
// acceleration Ω̇, all in P's axes. graph/, flow/ and flight/ share this one type; kernels take
// its plain numbers. Motions chain outwards: compose(body → earth, wing → body) = wing → earth.
#include <array>

namespace flapsim {

using Array3 = std::array<double, 3>;
using Matrix33 = std::array<Array3, 3>;   // row-major: R[row][column]

inline Array3 cross(const Array3& a, const Array3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double dot(const Array3& a, const Array3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

struct RigidMotion {
  Array3 X0{0, 0, 0}, V0{0, 0, 0}, A0{0, 0, 0};
  Matrix33 R{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  Array3 omega{0, 0, 0}, omega_dot{0, 0, 0};

  Array3 rotate(const Array3& v) const {   // R v
    return {R[0][0] * v[0] + R[0][1] * v[1] + R[0][2] * v[2], R[1][0] * v[0] + R[1][1] * v[1] + R[1][2] * v[2],
            R[2][0] * v[0] + R[2][1] * v[1] + R[2][2] * v[2]};
  }
  Array3 rotate_back(const Array3& v) const {   // Rᵀ v
    return {R[0][0] * v[0] + R[1][0] * v[1] + R[2][0] * v[2], R[0][1] * v[0] + R[1][1] * v[1] + R[2][1] * v[2],
            R[0][2] * v[0] + R[1][2] * v[1] + R[2][2] * v[2]};
  }
  Array3 apply(const Array3& xh) const {   // x = X0 + R x̂
    const Array3 r = rotate(xh);
    return {X0[0] + r[0], X0[1] + r[1], X0[2] + r[2]};
  }
  Array3 to_local(const Array3& x) const {   // x̂ = Rᵀ(x − X0)
    return rotate_back({x[0] - X0[0], x[1] - X0[1], x[2] - X0[2]});
  }
  Array3 velocity(const Array3& x) const {   // V0 + Ω × (x − X0), x in P
    const Array3 w = cross(omega, {x[0] - X0[0], x[1] - X0[1], x[2] - X0[2]});
    return {V0[0] + w[0], V0[1] + w[1], V0[2] + w[2]};
  }
  Array3 acceleration(const Array3& x) const {   // A0 + Ω̇ × r + Ω × (Ω × r), r = x − X0
    const Array3 r{x[0] - X0[0], x[1] - X0[1], x[2] - X0[2]};
    const Array3 a = cross(omega_dot, r), c = cross(omega, cross(omega, r));
    return {A0[0] + a[0] + c[0], A0[1] + a[1] + c[1], A0[2] + a[2] + c[2]};
  }
  bool moving() const {
    for (int c = 0; c < 3; ++c)
      if (V0[c] != 0 || A0[c] != 0 || omega[c] != 0 || omega_dot[c] != 0) return true;
    return false;
  }
};

// outer: P → Q, inner: F → P; the result F → Q (x_Q = outer.apply(inner.apply(x̂))):
//   R = Ro Ri, X0 = Xo + Ro Xi, Ω = Ωo + Ro Ωi, V0 = Vo + Ωo × r + Ro Vi (r = Ro Xi),
//   A0 = Ao + Ω̇o × r + Ωo × (Ωo × r) + 2 Ωo × Ro Vi + Ro Ai, Ω̇ = Ω̇o + Ro Ω̇i + Ωo × Ro Ωi.
RigidMotion compose(const RigidMotion& outer, const RigidMotion& inner);

inline RigidMotion compose(const RigidMotion& outer, const RigidMotion& inner) {
  RigidMotion m;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) m.R[a][b] = outer.R[a][0] * inner.R[0][b] + outer.R[a][1] * inner.R[1][b] + outer.R[a][2] * inner.R[2][b];
  const Array3 r = outer.rotate(inner.X0), vi = outer.rotate(inner.V0), ai = outer.rotate(inner.A0);
  const Array3 wi = outer.rotate(inner.omega), wdi = outer.rotate(inner.omega_dot);
  const Array3 wr = cross(outer.omega, r), wdr = cross(outer.omega_dot, r), wwr = cross(outer.omega, wr);
  const Array3 wvi = cross(outer.omega, vi), wwi = cross(outer.omega, wi);
  for (int c = 0; c < 3; ++c) {
    m.X0[c] = outer.X0[c] + r[c];
    m.V0[c] = outer.V0[c] + wr[c] + vi[c];
    m.A0[c] = outer.A0[c] + wdr[c] + wwr[c] + 2 * wvi[c] + ai[c];
    m.omega[c] = outer.omega[c] + wi[c];
    m.omega_dot[c] = outer.omega_dot[c] + wdi[c] + wwi[c];
  }
  return m;
}

}  // namespace flapsim
