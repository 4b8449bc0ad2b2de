#pragma once
// Wing kinematics relative to the body: angle laws (Liang & Sun harmonic stroke + flip rotation,
// Liu-style Fourier series, periodic tabulated spline) and the wing pose they give (rotation
// wing -> body, angular velocity and acceleration relative to the body, all analytic).
//
// Angles (docs/flight.md §4.2): phi = positional (stroke) angle, positive rearward, measured
// from the lateral axis in the stroke plane; theta = deviation, positive above the stroke plane;
// psi = feathering, positive leading edge up (psi = alpha in the downstroke).
// Time is non-dimensional (c/U) inside the flight layer.
#include <memory>
#include <string>
#include <vector>

#include "flight/rigid.hpp"

namespace flapsim::flight {

struct Angle {
  double v = 0, d = 0, dd = 0;   // value (rad), rate, acceleration (per c/U)
};
struct StrokeAngles {
  Angle phi, theta, psi;
};

class AngleLaw {
 public:
  virtual ~AngleLaw() = default;
  virtual StrokeAngles at(double t) const = 0;
  virtual double period() const = 0;
  // Times within [0, T) where the law is not smooth (flip window edges): steps should land on them.
  virtual std::vector<double> breakpoints() const { return {}; }
};

// Liang & Sun 2013 eqs 2.3-2.5: phi = phi_mean + ½Phi cos(2πt/T); psi = alpha_d in the downstroke,
// pi - alpha_u in the upstroke, and a flip of duration dt_r centred on each reversal
// (symmetric rotation, docs/flight.md §4.1): psi̇ = (Δψ/Δt_r)(1 - cos 2πs).
class LiangSunLaw : public AngleLaw {
 public:
  struct Params {
    double T = 1;              // wingbeat period (c/U)
    double Phi = 0;            // stroke amplitude (rad)
    double phi_mean = 0;       // mean stroke angle (rad)
    double alpha_d = 0, alpha_u = 0;   // translational angles of attack (rad)
    double dt_r = 0.3;         // flip duration (fraction of T)
    double advance = 0;        // flip advance (fraction of T; > 0 rotates early)
    double phase = 0;          // phase lead of the whole motion (fraction of T), e.g. hind wings
  };
  explicit LiangSunLaw(Params p) : p_(p) {}
  StrokeAngles at(double t) const override;
  double period() const override { return p_.T; }
  std::vector<double> breakpoints() const override;
  Params& params() { return p_; }
  const Params& params() const { return p_; }

 private:
  Params p_;
};

// X(t) = a0 + Σ_k [a_k cos(2πk t/T) + b_k sin(2πk t/T)] for each angle (Liu's hawkmoth form;
// a0 without the ½ of FLUSI's convention). Coefficient vectors are [a0, a1, b1, a2, b2, ...] (rad).
// `phase` leads the whole motion by that fraction of T (X evaluated at t + phase T), e.g. hind wings.
class FourierLaw : public AngleLaw {
 public:
  FourierLaw(double T, std::vector<double> phi, std::vector<double> theta, std::vector<double> psi,
             double phase = 0);
  StrokeAngles at(double t) const override;
  double period() const override { return T_; }

 private:
  double T_;
  std::vector<double> c_[3];
  double phase_ = 0;
};

// A periodic cubic spline through tabulated angles over one period (t/T from 0 to 1, last row
// equal to the first).
class TableLaw : public AngleLaw {
 public:
  // tt: t/T, strictly increasing from 0 to 1; angles in rad; periodicity is checked by the reader.
  TableLaw(double T, std::vector<double> tt, std::vector<double> phi, std::vector<double> theta,
           std::vector<double> psi);
  StrokeAngles at(double t) const override;
  double period() const override { return T_; }
  std::vector<double> breakpoints() const override;

 private:
  struct Spline {
    std::vector<double> y, m;   // values and second derivatives at the knots
  };
  Angle eval(const Spline& s, double t) const;
  double T_;
  std::vector<double> x_;
  Spline s_[3];
};

// The wings' start from rest (flight.start_ramp, docs/flight.md §4.4): over 0 <= t < t_r every
// angle goes from its value at t = 0 to the law's, X = X(0) + w(s) (X(t) - X(0)), s = t/t_r,
// w = s³(10 - 15 s + 6 s²): rate and acceleration zero at t = 0 and continuous at t_r. The law's
// own angles at t >= t_r or for t_r = 0 (an impulsive start).
StrokeAngles ramp_from_rest(const AngleLaw& law, double t, double t_r);

// Wing frame relative to the body at one time.
struct WingPose {
  Mat3 C;        // wing -> body (columns: x_w span, y_w normal, z_w chord to TE)
  Vec3 Omega;    // angular velocity of the wing relative to the body (body axes, U/c)
  Vec3 dOmega;   // its time derivative in the body frame
};

// docs/flight.md §4.2: C_bw = R_y(-beta) R_z(phi) R_x(-theta) R_y(psi) B for the right wing;
// the left wing is the mirror image P C P, P = diag(1,-1,1).
WingPose wing_pose(const StrokeAngles& a, double beta, bool left);

}  // namespace flapsim::flight
