#include "flight/trim.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "common/error.hpp"
#include "common/progress.hpp"
#include "flight/stability.hpp"

namespace flapsim::flight {

Period fly_period(const Insect& ins, AeroModel& aero, const SimOptions& o, int steps, const BodyState& x0, bool record) {
  SimOptions so = o;
  so.dt = ins.T / steps;
  Simulator sim(ins, aero, so);
  sim.start(0, x0);
  Period p;
  auto keep = [&] {
    p.t.push_back(sim.t());
    p.x.push_back(sim.state());
    p.loads.push_back(sim.loads());
  };
  if (record) keep();
  for (int n = 0; n < steps; ++n) {
    stop_if_interrupted();
    sim.step();
    if (record) keep();
  }
  p.x1 = sim.state();
  p.impulse_E = sim.impulse_E();
  p.mean_pitch = sim.pitch_integral() / ins.T;
  return p;
}

Eigen::Matrix<double, 8, 1> state8(const BodyState& x) {
  Euler e = euler_angles(x.q);
  Eigen::Matrix<double, 8, 1> s;
  s << x.v, x.w, e.roll, e.pitch;
  return s;
}

BodyState from_state8(const Eigen::Matrix<double, 8, 1>& s) {
  BodyState x;
  x.v = s.head<3>();
  x.w = s.segment<3>(3);
  x.q = quat_from_euler({s(6), s(7), 0});
  return x;
}

BodyState shifted(const BodyState& x, const State8& d) {
  const State8 s = state8(x) + d;
  BodyState y = from_state8(s);
  y.q = quat_from_euler({s(6), s(7), euler_angles(x.q).yaw});
  y.x = x.x;
  return y;
}

double ramp_weight(int i, int n) { return n > 0 ? 0.5 * (1 - std::cos(kPi * i / n)) : 1.0; }

void WarmStart::save(const Simulator& s) {
  std::ostringstream o(std::ios::binary);
  s.save(o);
  sim = o.str();
}

void WarmStart::restore(Simulator& s) const {
  std::istringstream in(sim, std::ios::binary);
  s.restore(in);
}

WarmStart spin_up(const Insect& ins, AeroModel& aero, const SimOptions& o, int steps, const BodyState& hold,
                  int wingbeats, int ramp_steps) {
  SimOptions so = o;
  so.dt = ins.T / steps;
  Simulator sim(ins, aero, so);
  sim.start(0, hold);
  Progress prog("spin-up");
  const long total = long(wingbeats) * steps;
  WarmStart w;
  for (long n = 1; n <= total - ramp_steps; ++n) {
    stop_if_interrupted();
    sim.step_prescribed([&](double) { return hold; });
    prog.update(double(n), double(total - ramp_steps), "t/T " + format_number(sim.t() / ins.T, "%.3f"));
  }
  w.save(sim);
  w.path.assign(std::size_t(ramp_steps) + 1, hold);
  w.kin = ins.trim_params();
  return w;
}

Period fly_warm(Insect& ins, AeroModel& aero, const SimOptions& o, int steps, WarmStart& w, const BodyState& target) {
  SimOptions so = o;
  so.dt = ins.T / steps;
  Simulator sim(ins, aero, so);
  w.restore(sim);
  const int nr = int(w.path.size()) - 1;
  const State8 d = state8(target) - state8(w.path.back());
  const Insect::Trim k1 = ins.trim_params(), k0 = w.kin;
  for (int i = 1; i <= nr; ++i) {
    const double s = ramp_weight(i, nr);
    const BodyState xi = shifted(w.path[std::size_t(i)], s * d);
    ins.set_trim_params({k0.alpha_d + s * (k1.alpha_d - k0.alpha_d), k0.alpha_u + s * (k1.alpha_u - k0.alpha_u),
                         k0.phi_mean + s * (k1.phi_mean - k0.phi_mean)});
    sim.step_prescribed([&](double) { return xi; });
  }
  ins.set_trim_params(k1);
  w.kin = k1;
  sim.reset_quadratures();
  Period p;
  auto keep = [&] {
    p.t.push_back(sim.t());
    p.x.push_back(sim.state());
    p.loads.push_back(sim.loads());
  };
  keep();
  Progress prog("wingbeat");
  for (int n = 1; n <= steps; ++n) {
    stop_if_interrupted();
    if (n == steps - nr + 1) {   // the next evaluation's start
      w.save(sim);
      w.path.clear();
      w.path.push_back(sim.state());
    }
    sim.step();
    keep();
    if (n > steps - nr) w.path.push_back(sim.state());
    prog.update(double(n), double(steps), "t/T " + format_number(sim.t() / ins.T, "%.3f"));
  }
  p.x1 = sim.state();
  p.impulse_E = sim.impulse_E();
  p.mean_pitch = sim.pitch_integral() / ins.T;
  return p;
}

// docs/flight.md §6.1: a mean force of the weight W over one wingbeat changes a velocity by gT
// and the mean velocity (the drift) by gT/2; a mean moment W c changes q by m g c T / I_yy and θ
// by half that times T. The mean pitch is an attitude, not an imbalance: in degrees.
Eigen::Matrix<double, 7, 1> residual_scale(const Insect& ins) {
  const double gT = ins.g * ins.T, qT = ins.mass() * ins.g * ins.T / ins.I_body(1, 1);   // lengths in c
  Eigen::Matrix<double, 7, 1> s;
  s << gT, gT, qT, 0.5 * qT * ins.T, 0.5 * gT, 0.5 * gT, deg;
  return s;
}

namespace {

using Vec7 = Eigen::Matrix<double, 7, 1>;
using Mat7 = Eigen::Matrix<double, 7, 7>;

// The shooting residual of a wingbeat p flown from x0, z's state: periodic u, w, q, θ, no mean
// drift, zero mean pitch (trim.hpp), each component divided by residual_scale(ins).
Vec7 period_residual(const Period& p, const BodyState& x0, const Vec7& z, const Insect& ins) {
  Vec7 r;
  r << p.x1.v.x() - z(0), p.x1.v.z() - z(1), p.x1.w.y() - z(2), euler_angles(p.x1.q).pitch - z(3),
      (p.x1.x.x() - x0.x.x()) / ins.T, (p.x1.x.z() - x0.x.z()) / ins.T, p.mean_pitch;
  return r.cwiseQuotient(residual_scale(ins));
}

struct Shooting {
  Insect& ins;
  AeroModel& aero;
  const SimOptions& o;
  int steps;
  int periods = 0;

  BodyState state(const Vec7& z) const {
    BodyState x;
    x.v = Vec3(z(0), 0, z(1));
    x.w = Vec3(0, z(2), 0);
    x.q = quat_from_euler({0, z(3), 0});
    return x;
  }
  Vec7 residual(const Vec7& z) {
    ins.set_trim_params({z(4), z(5), z(6)});
    const BodyState x0 = state(z);
    ++periods;
    return period_residual(fly_period(ins, aero, o, steps, x0), x0, z, ins);
  }
  Mat7 jacobian(const Vec7& z, const Vec7& r0, double h) {
    Mat7 J;
    for (int j = 0; j < 7; ++j) {
      Vec7 zp = z;
      zp(j) += h;
      J.col(j) = (residual(zp) - r0) / h;
    }
    return J;
  }
};

// Tethered start: α_d, α_u, φ̄ such that the cycle-mean loads on the fixed body (plus the wing
// weight moment) balance: mean X = 0, mean Z = -m g, mean M = g mean s_x. Runs on the stepping
// protocol (tethered_mean), so a time-marching model can do it too.
void tethered_trim(Insect& ins, AeroModel& aero, const SimOptions& o, int steps, Progress& prog) {
  auto res = [&](const Eigen::Vector3d& k) {
    ins.set_trim_params({k(0), k(1), k(2)});
    Load L = tethered_mean(ins, aero, o, steps, Vec3::Zero(), Vec3::Zero());
    double sx = 0;   // cycle mean of the wings' first moment s_x (moves with φ̄)
    for (int n = 0; n < steps; ++n)
      for (const auto& w : wing_inertia(ins, n * ins.T / steps)) sx += w.m * w.r.x() / steps;
    return Eigen::Vector3d(L.F.x(), L.F.z() + ins.mass() * ins.g, L.M.y() - ins.g * sx);
  };
  Insect::Trim k0 = ins.trim_params();
  Eigen::Vector3d k(k0.alpha_d, k0.alpha_u, k0.phi_mean);
  for (int it = 0; it < 20; ++it) {
    Eigen::Vector3d r = res(k);
    prog.update(double(it), 20.0, "tethered start, residual " + format_number(r.cwiseAbs().maxCoeff()));
    if (r.cwiseAbs().maxCoeff() < 1e-10) break;
    Eigen::Matrix3d J;
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d kp = k;
      kp(j) += 1e-6;
      J.col(j) = (res(kp) - r) / 1e-6;
    }
    Eigen::Vector3d dk = J.colPivHouseholderQr().solve(-r);
    const double cap = 10 * deg;   // keep the angles in range while far from the solution
    if (dk.cwiseAbs().maxCoeff() > cap) dk *= cap / dk.cwiseAbs().maxCoeff();
    k += dk;
  }
  ins.set_trim_params({k(0), k(1), k(2)});
}

}  // namespace

Eigen::MatrixXd monodromy(const Insect& ins, AeroModel& aero, const SimOptions& o, int steps, const BodyState& x0,
                          double delta) {
  const Eigen::Matrix<double, 8, 1> s0 = state8(x0);
  Eigen::MatrixXd M(8, 8);
  for (int j = 0; j < 8; ++j) {
    Eigen::Matrix<double, 8, 1> sp = s0, sm = s0;
    sp(j) += delta;
    sm(j) -= delta;
    M.col(j) = (state8(fly_period(ins, aero, o, steps, from_state8(sp)).x1) -
                state8(fly_period(ins, aero, o, steps, from_state8(sm)).x1)) / (2 * delta);
  }
  return M;
}

namespace {

// A time-marching model (docs/flight.md §6.5): every evaluation is one wingbeat continued from
// the previous one's end (the flow is never restarted from rest), so the residual carries a little
// of the history of the iterates; Broyden from the stateless model's Jacobian, without line
// search (an evaluation costs a wingbeat of flow), the step capped instead.
TrimResult trim_warm(Insect& ins, AeroModel& aero, const SimOptions& o, int steps, const TrimOptions& to) {
  if (!to.jacobian || to.jacobian->stateful())
    throw RunError("the trim of a time-marching model ('" + aero.name() + "') needs a stateless model for its Jacobian");
  const int nr = std::max(1, int(std::lround(to.ramp * steps)));
  Progress prog("trim");
  Shooting qs{ins, *to.jacobian, o, steps};
  Insect::Trim k = ins.trim_params();
  Vec7 z;
  z << 0, 0, 0, 0, k.alpha_d, k.alpha_u, k.phi_mean;
  if (to.seeded) z.head<4>() << to.seed.v.x(), to.seed.v.z(), to.seed.w.y(), euler_angles(to.seed.q).pitch;
  Mat7 J = qs.jacobian(z, qs.residual(z), to.fd_step);
  ins.set_trim_params({z(4), z(5), z(6)});
  BodyState hold = qs.state(z);
  hold.v.setZero();
  hold.w.setZero();
  TrimResult out;
  out.warm = spin_up(ins, aero, o, steps, hold, to.spin_up, nr);
  double flown = to.spin_up - double(nr) / steps;   // the spin-up stops where the first ramp begins
  Vec7 zp = Vec7::Zero(), rp = Vec7::Zero(), zb = z, rb = Vec7::Zero();
  double best = std::numeric_limits<double>::infinity();   // the smallest max |R| so far (at zb)
  // Step caps: velocities 0.05 U, rate 0.05 U/c, angles to.max_step.
  Vec7 cap;
  cap << 0.05, 0.05, 0.05, to.max_step, to.max_step, to.max_step, to.max_step;
  for (int it = 0; it < to.max_iterations; ++it) {
    ins.set_trim_params({z(4), z(5), z(6)});
    out.orbit = fly_warm(ins, aero, o, steps, out.warm, qs.state(z));
    flown += 1 + double(nr) / steps;
    const Vec7 r = period_residual(out.orbit, out.orbit.x.front(), z, ins);
    out.iterates.push_back(z);
    out.residuals.push_back(r);
    const double rn = r.cwiseAbs().maxCoeff();
    out.history.push_back(rn);
    out.iterations = it + 1;
    prog.update(double(it + 1), double(to.max_iterations),
                "residual " + format_number(rn) + ", alpha_d " + format_number(z(4) / deg, "%.2f") + ", alpha_u " +
                    format_number(z(5) / deg, "%.2f") + ", phi_mean " + format_number(z(6) / deg, "%.2f") + " deg, " +
                    format_number(flown, "%.1f") + " wingbeats flown; R = [" + [&] {
                      std::string c;
                      for (int i = 0; i < 7; ++i) c += (i ? " " : "") + format_number(r(i), "%.2e");
                      return c;
                    }() + "]", true);
    if (!r.allFinite()) break;
    Vec7 zc = z, rc = r;   // where the next step starts
    if (it > 0) {
      const Vec7 s = z - zp, y = r - rp;   // Broyden's update with the step taken
      J += (y - J * s) * s.transpose() / s.squaredNorm();
      // A step that grew the residual (the secant model led off, or the flow's scatter misled
      // it): the next step from the best iterate, with what this one taught the Jacobian. (A
      // fresh stateless Jacobian there instead forgets Broyden's corrections: from a Jacobian 30 %
      // off the shooting then cycled, Trim.WarmStartedBroydenFromAWrongJacobianFindsTheDirectTrim.)
      if (rn > best) {
        zc = zb;
        rc = rb;
      }
    }
    if (rn < best) {
      best = rn;
      zb = z;
      rb = r;
    }
    if (rn < to.tolerance) {
      out.converged = true;
      break;
    }
    if (interrupt_requested()) break;
    Vec7 dz = J.colPivHouseholderQr().solve(-rc);
    const double over = dz.cwiseQuotient(cap).cwiseAbs().maxCoeff();
    if (over > 1) dz /= over;
    zp = zc;
    rp = rc;
    z = zc + dz;
  }
  const Vec7 zt = out.iterates.back();   // the state the recorded wingbeat started from
  ins.set_trim_params({zt(4), zt(5), zt(6)});
  out.kin = ins.trim_params();
  out.x0 = qs.state(zt);
  out.residual = out.history.back();
  out.periods = int(std::ceil(flown));
  return out;
}

}  // namespace

Eigen::MatrixXd monodromy_warm(Insect& ins, AeroModel& aero, const SimOptions& o, int steps, const WarmStart& w,
                               const BodyState& x0, double delta) {
  auto end_state = [&](const State8& d) {
    WarmStart c = w;
    return state8(fly_warm(ins, aero, o, steps, c, shifted(x0, d)).x1);
  };
  const State8 ref = end_state(State8::Zero());
  Eigen::MatrixXd M(8, 8);
  for (int j = 0; j < 8; ++j) M.col(j) = (end_state(delta * State8::Unit(j)) - ref) / delta;
  return M;
}

TrimResult trim(Insect& ins, AeroModel& aero, const SimOptions& o, int steps, const TrimOptions& to) {
  if (!ins.has_liang_sun()) throw RunError("trim adjusts alpha_d, alpha_u, phi_mean: no wing follows the Liang & Sun law");
  if (aero.stateful()) return trim_warm(ins, aero, o, steps, to);
  Progress prog("trim");
  if (to.tethered_start && !to.seeded) tethered_trim(ins, aero, o, steps, prog);
  Shooting sh{ins, aero, o, steps};
  Insect::Trim k = ins.trim_params();
  Vec7 z;
  z << 0, 0, 0, 0, k.alpha_d, k.alpha_u, k.phi_mean;
  if (to.seeded) z.head<4>() << to.seed.v.x(), to.seed.v.z(), to.seed.w.y(), euler_angles(to.seed.q).pitch;
  Vec7 r = sh.residual(z);
  TrimResult out;
  Mat7 J;
  bool fresh = false, have_J = false;   // the Jacobian is built when the first step needs it
  for (int it = 0; it < to.max_iterations; ++it) {
    double rn = r.cwiseAbs().maxCoeff();
    out.history.push_back(rn);
    prog.update(double(it), double(to.max_iterations), "residual " + format_number(rn) + ", " + std::to_string(sh.periods) + " wingbeats flown");
    if (rn < to.tolerance) {
      out.converged = true;
      break;
    }
    out.iterations = it + 1;
    if (!have_J) {
      J = sh.jacobian(z, r, to.fd_step);
      fresh = have_J = true;
    }
    Vec7 dz = J.colPivHouseholderQr().solve(-r);
    // Backtracking on the residual norm; Broyden's update with the step actually taken.
    double lam = 1;
    Vec7 zn, rnw;
    bool ok = false;
    for (int ls = 0; ls < 6; ++ls, lam *= 0.5) {
      zn = z + lam * dz;
      rnw = sh.residual(zn);
      if (rnw.allFinite() && rnw.norm() < (1 - 1e-4 * lam) * r.norm()) {
        ok = true;
        break;
      }
    }
    if (!ok) {
      if (fresh) break;   // even a fresh Jacobian gives no descent
      J = sh.jacobian(z, r, to.fd_step);
      fresh = true;
      continue;
    }
    Vec7 s = zn - z, y = rnw - r;
    J += (y - J * s) * s.transpose() / s.squaredNorm();
    fresh = false;
    z = zn;
    r = rnw;
  }
  out.residual = r.cwiseAbs().maxCoeff();
  if (!out.converged && out.residual < to.tolerance) out.converged = true;
  ins.set_trim_params({z(4), z(5), z(6)});
  out.kin = ins.trim_params();
  out.x0 = sh.state(z);
  out.orbit = fly_period(ins, aero, o, steps, out.x0, true);
  out.periods = sh.periods + 1;
  if (out.converged) {
    out.monodromy = monodromy(ins, aero, o, steps, out.x0, 1e-6);
    out.multipliers = Eigen::EigenSolver<Eigen::MatrixXd>(out.monodromy).eigenvalues();
    out.periods += 16;
  }
  return out;
}

}  // namespace flapsim::flight
