#pragma once
// The steady manufactured solution shared by the single-block and overset order tests: a
// solenoidal velocity and a pressure, smooth and non-trivial in all three directions, and the
// forcing f = (u·∇)u + ∇p − (1/Re)∇²u that makes it exact (continuity source 0: ∇·u = 0).
#include <array>
#include <cmath>

namespace flapsim::testing_mms {

inline const double PI = std::acos(-1.0);
inline double sn(double x) { return std::sin(PI * x); }
inline double cs(double x) { return std::cos(PI * x); }

inline std::array<double, 4> exact(double x, double y, double z) {
  return {0.5 * sn(x + 0.3) * sn(y) * cs(z), sn(x) * cs(y) * cs(z), cs(x) * sn(y) * cs(z), -2 * cs(x) * cs(y) * sn(z)};
}

inline std::array<double, 4> forcing(double x, double y, double z, double re) {
  auto e = exact(x, y, z);
  double u = e[1], v = e[2], w = e[3];
  double ux = PI * cs(x) * cs(y) * cs(z), uy = -PI * sn(x) * sn(y) * cs(z), uz = -PI * sn(x) * cs(y) * sn(z);
  double vx = -PI * sn(x) * sn(y) * cs(z), vy = PI * cs(x) * cs(y) * cs(z), vz = -PI * cs(x) * sn(y) * sn(z);
  double wx = 2 * PI * sn(x) * cs(y) * sn(z), wy = 2 * PI * cs(x) * sn(y) * sn(z), wz = -2 * PI * cs(x) * cs(y) * cs(z);
  double px = 0.5 * PI * cs(x + 0.3) * sn(y) * cs(z), py = 0.5 * PI * sn(x + 0.3) * cs(y) * cs(z),
         pz = -0.5 * PI * sn(x + 0.3) * sn(y) * sn(z);
  double lap = -3 * PI * PI;   // every velocity component is an eigenfunction of ∇²
  return {0.0, u * ux + v * uy + w * uz + px - lap * u / re, u * vx + v * vy + w * vz + py - lap * v / re,
          u * wx + v * wy + w * wz + pz - lap * w / re};
}

}  // namespace flapsim::testing_mms
