#pragma once
// Time integration of the body's equations of motion coupled with an aerodynamic model:
//  * "heun": the Euler predictor-corrector of Liang & Sun (ESM §S3.1, second order), written
//    on the stepping protocol so a time-marching flow solver can sit behind it: predict
//    x*(t_{n+1}) = x_n + h f(t_n, x_n, L_n), advance the flow along the predicted path to get
//    L*, correct x_{n+1} = x_n + h/2 [f(t_n, x_n, L_n) + f(t_{n+1}, x*, L*)]; with
//    corrector_passes > 1 the flow step is rejected and redone along the corrected path;
//  * "rk4": classical Runge-Kutta for stateless (quasi-steady) models.
// Besides the body state it carries two quadratures used by trim and the checks:
// ∫ C_Eb F_A dt (earth-axis aerodynamic impulse) and ∫ pitch dt.
#include <functional>
#include <iosfwd>
#include <string>

#include "flight/aero.hpp"

namespace flapsim::flight {

enum class Integrator { Heun, RK4 };

struct SimOptions {
  Integrator integrator = Integrator::RK4;
  double dt = 0.01;            // c/U
  int corrector_passes = 1;    // heun only
};

class Simulator {
 public:
  Simulator(const Insect& ins, AeroModel& aero, SimOptions o);
  void start(double t0, const BodyState& x0);
  void step();                                        // free flight over one dt
  // One dt along a prescribed body motion (tethered runs, disturbance ramps): the state follows
  // motion(t); the aerodynamic model still advances (and the quadratures accumulate).
  void step_prescribed(const std::function<BodyState(double)>& motion);

  double t() const { return t_; }
  long steps() const { return n_; }
  const BodyState& state() const { return x_; }
  const Loads& loads() const { return L_; }
  Vec3 impulse_E() const { return q_.head<3>(); }
  double pitch_integral() const { return q_(3); }
  void reset_quadratures() { q_.setZero(); }
  const SimOptions& options() const { return o_; }
  // Checkpoint: time, step count, state, loads, quadratures, then the aerodynamic model's own
  // state (AeroModel::save). restore() continues bit for bit where save() left.
  void save(std::ostream& out) const;
  void restore(std::istream& in);
  // The time held by a save() record that starts at byte `at` of `blob` (NaN if it is short).
  static double saved_time(const std::string& blob, std::size_t at);

 private:
  using Ext = Eigen::Matrix<double, 17, 1>;
  Ext f(double t, const Ext& y, const Loads& L) const;
  Ext ext(const BodyState& x) const;
  const Insect& ins_;
  AeroModel& aero_;
  SimOptions o_;
  double t_ = 0;
  long n_ = 0;
  BodyState x_;
  Loads L_;
  Eigen::Vector4d q_ = Eigen::Vector4d::Zero();
};

}  // namespace flapsim::flight
