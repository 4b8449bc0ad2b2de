#pragma once
// Small rigid-body helpers shared by the flight layer: skew matrices, elementary rotations,
// quaternion <-> Euler angles (3-2-1), all in the frames of docs/conventions.md (z down).
#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "common/rigid.hpp"

namespace flapsim::flight {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;   // body -> earth, scalar first (w, x, y, z)

constexpr double kPi = 3.14159265358979323846;
constexpr double deg = kPi / 180.0;

// [a]x b = a x b
inline Mat3 skew(const Vec3& a) {
  Mat3 s;
  s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return s;
}

// Eigen -> common/rigid.hpp's plain arrays (the flight layer computes in Eigen).
inline Array3 to_array(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
inline Matrix33 to_array(const Mat3& m) {
  Matrix33 r;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) r[std::size_t(a)][std::size_t(b)] = m(a, b);
  return r;
}

inline Mat3 rot_x(double a) { return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix(); }
inline Mat3 rot_y(double a) { return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }
inline Mat3 rot_z(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }

struct Euler {
  double roll = 0, pitch = 0, yaw = 0;   // phi, theta, psi (rad), C_Eb = Rz(yaw) Ry(pitch) Rx(roll)
};

// docs/flight.md §3: phi = atan2(2(q0q1+q2q3), 1-2(q1²+q2²)), theta = asin(2(q0q2-q1q3)), ...
inline Euler euler_angles(const Quat& q) {
  double q0 = q.w(), q1 = q.x(), q2 = q.y(), q3 = q.z();
  Euler e;
  e.roll = std::atan2(2 * (q0 * q1 + q2 * q3), 1 - 2 * (q1 * q1 + q2 * q2));
  e.pitch = std::asin(std::clamp(2 * (q0 * q2 - q1 * q3), -1.0, 1.0));
  e.yaw = std::atan2(2 * (q0 * q3 + q1 * q2), 1 - 2 * (q2 * q2 + q3 * q3));
  return e;
}

inline Quat quat_from_euler(const Euler& e) {
  return Quat(Eigen::AngleAxisd(e.yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(e.pitch, Vec3::UnitY()) *
              Eigen::AngleAxisd(e.roll, Vec3::UnitX()));
}

// q̇ = ½ q ⊗ (0, ω)   (ω in body axes)
inline Eigen::Vector4d quat_rate(const Quat& q, const Vec3& w) {
  Quat d = q * Quat(0, w.x(), w.y(), w.z());
  return 0.5 * Eigen::Vector4d(d.w(), d.x(), d.y(), d.z());
}

}  // namespace flapsim::flight
