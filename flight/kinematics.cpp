#include "flight/kinematics.hpp"

#include <algorithm>
#include <cmath>

namespace flapsim::flight {

static double wrap01(double x) {
  double f = x - std::floor(x);
  return f >= 1.0 ? 0.0 : f;
}

// ---------------------------------------------------------------------------------------------
StrokeAngles ramp_from_rest(const AngleLaw& law, double t, double t_r) {
  const StrokeAngles a = law.at(t);
  if (!(t < t_r) || t < 0) return a;
  const double s = t / t_r;
  const double w = s * s * s * (10 - 15 * s + 6 * s * s);
  const double dw = 30 * s * s * (1 - s) * (1 - s) / t_r;
  const double ddw = 60 * s * (1 - s) * (1 - 2 * s) / (t_r * t_r);
  const StrokeAngles a0 = law.at(0);
  // X = X0 + w ΔX: Ẋ = ẇ ΔX + w Ẋ_law, Ẍ = ẅ ΔX + 2ẇ Ẋ_law + w Ẍ_law.
  auto blend = [&](const Angle& x, const Angle& x0) {
    const double dx = x.v - x0.v;
    return Angle{x0.v + w * dx, dw * dx + w * x.d, ddw * dx + 2 * dw * x.d + w * x.dd};
  };
  return {blend(a.phi, a0.phi), blend(a.theta, a0.theta), blend(a.psi, a0.psi)};
}

// ---------------------------------------------------------------------------------------------
StrokeAngles LiangSunLaw::at(double t) const {
  const double T = p_.T, w = 2 * kPi / T;
  const double tp = t + p_.phase * T;
  StrokeAngles a;
  // eq. 2.3
  a.phi.v = p_.phi_mean + 0.5 * p_.Phi * std::cos(w * tp);
  a.phi.d = -0.5 * p_.Phi * w * std::sin(w * tp);
  a.phi.dd = -0.5 * p_.Phi * w * w * std::cos(w * tp);
  // eqs 2.4-2.5 with symmetric rotation about each reversal (pronation at kT, supination at
  // (k+½)T), shifted earlier by `advance`.
  const double dpsi = kPi - p_.alpha_d - p_.alpha_u;     // flip amplitude
  const double Dr = p_.dt_r * T;
  const double tau = wrap01(tp / T + p_.advance) * T;     // time within the cycle
  auto flip = [&](double s, double sign, double base) {
    a.psi.v = base + sign * dpsi * (s - std::sin(2 * kPi * s) / (2 * kPi));
    a.psi.d = sign * dpsi / Dr * (1 - std::cos(2 * kPi * s));
    a.psi.dd = sign * 2 * kPi * dpsi / (Dr * Dr) * std::sin(2 * kPi * s);
  };
  if (tau < 0.5 * Dr)
    flip((tau + 0.5 * Dr) / Dr, -1, kPi - p_.alpha_u);            // pronation, 2nd half
  else if (tau >= T - 0.5 * Dr)
    flip((tau - (T - 0.5 * Dr)) / Dr, -1, kPi - p_.alpha_u);      // pronation, 1st half
  else if (std::abs(tau - 0.5 * T) <= 0.5 * Dr)
    flip((tau - 0.5 * T + 0.5 * Dr) / Dr, +1, p_.alpha_d);        // supination
  else
    a.psi.v = tau < 0.5 * T ? p_.alpha_d : kPi - p_.alpha_u;      // translation
  return a;
}

std::vector<double> LiangSunLaw::breakpoints() const {
  const double T = p_.T, h = 0.5 * p_.dt_r;
  std::vector<double> b;
  for (double c : {0.0, 0.5})
    for (double e : {-h, h}) b.push_back(wrap01(c + e - p_.advance - p_.phase) * T);
  std::sort(b.begin(), b.end());
  return b;
}

// ---------------------------------------------------------------------------------------------
FourierLaw::FourierLaw(double T, std::vector<double> phi, std::vector<double> theta, std::vector<double> psi,
                       double phase)
    : T_(T), c_{std::move(phi), std::move(theta), std::move(psi)}, phase_(phase) {}

StrokeAngles FourierLaw::at(double t) const {
  if (phase_ != 0) t += phase_ * T_;
  Angle out[3];
  const double w = 2 * kPi / T_;
  for (int j = 0; j < 3; ++j) {
    const auto& c = c_[j];
    if (c.empty()) continue;
    out[j].v = c[0];
    for (std::size_t k = 1; 2 * k - 1 < c.size(); ++k) {
      double a = c[2 * k - 1], b = 2 * k < c.size() ? c[2 * k] : 0.0, wk = w * double(k);
      double co = std::cos(wk * t), si = std::sin(wk * t);
      out[j].v += a * co + b * si;
      out[j].d += wk * (-a * si + b * co);
      out[j].dd += -wk * wk * (a * co + b * si);
    }
  }
  return {out[0], out[1], out[2]};
}

// ---------------------------------------------------------------------------------------------
// Periodic cubic spline: second derivatives M_i from the cyclic system
// h_{i-1} M_{i-1} + 2(h_{i-1}+h_i) M_i + h_i M_{i+1} = 6[(y_{i+1}-y_i)/h_i - (y_i-y_{i-1})/h_{i-1}].
TableLaw::TableLaw(double T, std::vector<double> tt, std::vector<double> phi, std::vector<double> theta,
                   std::vector<double> psi)
    : T_(T), x_(std::move(tt)) {
  const std::size_t n = x_.size() - 1;   // knots 0..n-1 are distinct, knot n = knot 0 + period
  std::vector<double>* ys[3] = {&phi, &theta, &psi};
  for (int j = 0; j < 3; ++j) {
    const auto& y = *ys[j];
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(long(n), long(n));
    Eigen::VectorXd r = Eigen::VectorXd::Zero(long(n));
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t im = (i + n - 1) % n, ip = (i + 1) % n;
      double hm = x_[im + 1] - x_[im], hp = x_[i + 1] - x_[i];
      A(long(i), long(im)) += hm;
      A(long(i), long(i)) += 2 * (hm + hp);
      A(long(i), long(ip)) += hp;
      r(long(i)) = 6 * ((y[ip] - y[i]) / hp - (y[i] - y[im]) / hm);
    }
    Eigen::VectorXd M = A.partialPivLu().solve(r);
    s_[j].y.assign(y.begin(), y.begin() + long(n));
    s_[j].y.push_back(y[0]);
    s_[j].m.assign(M.data(), M.data() + n);
    s_[j].m.push_back(M(0));
  }
}

Angle TableLaw::eval(const Spline& s, double t) const {
  double x = wrap01(t / T_);
  std::size_t i = std::size_t(std::upper_bound(x_.begin(), x_.end(), x) - x_.begin());
  i = std::clamp<std::size_t>(i, 1, x_.size() - 1) - 1;
  double h = x_[i + 1] - x_[i], A = (x_[i + 1] - x) / h, B = (x - x_[i]) / h;
  Angle a;
  a.v = A * s.y[i] + B * s.y[i + 1] + ((A * A * A - A) * s.m[i] + (B * B * B - B) * s.m[i + 1]) * h * h / 6;
  a.d = ((s.y[i + 1] - s.y[i]) / h - (3 * A * A - 1) / 6 * h * s.m[i] + (3 * B * B - 1) / 6 * h * s.m[i + 1]) / T_;
  a.dd = (A * s.m[i] + B * s.m[i + 1]) / (T_ * T_);
  return a;
}

StrokeAngles TableLaw::at(double t) const { return {eval(s_[0], t), eval(s_[1], t), eval(s_[2], t)}; }

std::vector<double> TableLaw::breakpoints() const {
  std::vector<double> b;
  for (std::size_t i = 0; i + 1 < x_.size(); ++i) b.push_back(x_[i] * T_);
  return b;
}

// ---------------------------------------------------------------------------------------------
WingPose wing_pose(const StrokeAngles& a, double beta, bool left) {
  static const Mat3 B = (Mat3() << 0, 0, -1, 1, 0, 0, 0, -1, 0).finished();
  const Mat3 Cbs = rot_y(-beta);
  const Mat3 Rz = rot_z(a.phi.v), Rx = rot_x(-a.theta.v);
  const Vec3 e3 = Vec3::UnitZ(), u1 = Rz * Vec3::UnitX(), u2 = Rz * Rx * Vec3::UnitY();
  // Ω_s = φ̇ e3 − θ̇ u1 + ψ̇ u2;  Ω̇_s adds the rates of u1 = (φ̇e3)×u1 and u2 = (φ̇e3 − θ̇u1)×u2.
  const Vec3 w12 = a.phi.d * e3 - a.theta.d * u1;
  Vec3 Om = w12 + a.psi.d * u2;
  Vec3 dOm = a.phi.dd * e3 - a.theta.dd * u1 + a.psi.dd * u2 - a.theta.d * (a.phi.d * e3).cross(u1) +
             a.psi.d * w12.cross(u2);
  WingPose p;
  p.C = Cbs * Rz * Rx * rot_y(a.psi.v) * B;
  p.Omega = Cbs * Om;
  p.dOmega = Cbs * dOm;
  if (left) {
    // Mirror in the x-z plane: C_L = P C_R P; an angular velocity is a pseudo-vector, Ω_L = -P Ω_R.
    const Eigen::DiagonalMatrix<double, 3> P(1, -1, 1);
    p.C = P * p.C * P;
    p.Omega = -(P * p.Omega);
    p.dOmega = -(P * p.dOmega);
  }
  return p;
}

}  // namespace flapsim::flight
