#pragma once
// Rigid-motion update of a block (docs/numerics.md §2.3): x = X0 + R x̂, S^d = R Ŝ^d (the metric
// vectors rotate, J is constant), grid velocity w = V0 + Ω × (x − X0) from the analytic motion,
// S^d_t = −w·S^d.
#include <cstddef>

#include "kernels/simd.hpp"

namespace flapsim::kernels {

// xb[3]: block-frame coordinates; Sb[9]: block-frame metrics (3d + c); R[9]: rotation, row-major
// (R[3r + c]); X0, V0, omega: origin, its velocity, angular velocity (common/rigid.hpp's
// RigidMotion, as plain numbers); x[3]: out; S[12]: out (4d + c: S_x, S_y, S_z, S_t per direction).
template <class Arch>
void rigid_motion(Arch, const double* const xb[3], const double* const Sb[9], const double* R_, const double* X0_,
                  const double* V0_, const double* omega_, double* const x[3], double* const S[12], std::size_t n) {
  struct {
    double R[3][3], X0[3], V0[3], omega[3];
  } T;   // a local copy: the outputs cannot alias it
  for (int a = 0; a < 3; ++a) {
    for (int c = 0; c < 3; ++c) T.R[a][c] = R_[3 * a + c];
    T.X0[a] = X0_[a];
    T.V0[a] = V0_[a];
    T.omega[a] = omega_[a];
  }
  simd_for<Arch>(n, [&](auto tag, std::size_t i) {
    using V = decltype(tag);
    auto rot = [&](int c, V a, V b, V cc) { return V(T.R[c][0]) * a + V(T.R[c][1]) * b + V(T.R[c][2]) * cc; };
    V px = v::load<V>(xb[0] + i), py = v::load<V>(xb[1] + i), pz = v::load<V>(xb[2] + i);
    V rx = rot(0, px, py, pz), ry = rot(1, px, py, pz), rz = rot(2, px, py, pz);   // x − X0
    v::store(x[0] + i, V(T.X0[0]) + rx);
    v::store(x[1] + i, V(T.X0[1]) + ry);
    v::store(x[2] + i, V(T.X0[2]) + rz);
    const V ox(T.omega[0]), oy(T.omega[1]), oz(T.omega[2]);
    V wx = V(T.V0[0]) + oy * rz - oz * ry, wy = V(T.V0[1]) + oz * rx - ox * rz, wz = V(T.V0[2]) + ox * ry - oy * rx;
    for (int d = 0; d < 3; ++d) {
      V a = v::load<V>(Sb[3 * d] + i), b = v::load<V>(Sb[3 * d + 1] + i), c = v::load<V>(Sb[3 * d + 2] + i);
      V sx = rot(0, a, b, c), sy = rot(1, a, b, c), sz = rot(2, a, b, c);
      v::store(S[4 * d] + i, sx);
      v::store(S[4 * d + 1] + i, sy);
      v::store(S[4 * d + 2] + i, sz);
      v::store(S[4 * d + 3] + i, V(0.0) - (wx * sx + wy * sy + wz * sz));
    }
  });
}

}  // namespace flapsim::kernels
