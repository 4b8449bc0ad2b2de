// N-wing equations of motion: the 6x6 solve against the longitudinal scalar form, and the
// conservation laws with no air and no gravity.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "flight/eom.hpp"
#include "flight/simulator.hpp"
#include "tests/flight/helpers.hpp"

using namespace flapsim;
using namespace flapsim::flight;

// docs/flight.md §2.7, derived independently of the vector form: for symmetric wings and an
// in-plane state the longitudinal accelerations solve a 3x3 system; the lateral ones vanish.
TEST(Eom, SixBySixSolveMatchesTheLongitudinalScalarForm) {
  Insect h = fixtures::insect("hawkmoth");
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-0.5, 0.5);
  for (int k = 0; k < 20; ++k) {
    double t = (k + 0.3) / 20 * h.T, th = U(rng);
    BodyState s;
    s.v = Vec3(U(rng), 0, U(rng));
    s.w = Vec3(0, U(rng), 0);
    s.q = quat_from_euler({0, th, 0});
    Load aero;
    aero.F = Vec3(U(rng), 0, U(rng));
    aero.M = Vec3(0, U(rng), 0);
    Accel a = accelerations(h, t, s, aero);
    // s, ṡ, s̈, I_yy, İ_yy, ḣ_y from the per-wing quantities.
    Vec3 s1 = Vec3::Zero(), sd = Vec3::Zero(), sdd = Vec3::Zero();
    double dIyy = 0, dhy = 0;
    for (const auto& w : wing_inertia(h, t)) {
      s1 += w.m * w.r;
      sd += w.m * w.rd;
      sdd += w.m * w.rdd;
      Mat3 Jd = skew(w.Om) * w.J - w.J * skew(w.Om);
      dIyy += Jd(1, 1) + w.m * (2 * w.r.dot(w.rd) - 2 * w.r.y() * w.rd.y());
      dhy += (Jd * w.Om + w.J * w.dOm + w.m * w.r.cross(w.rdd)).y();
    }
    const double m = h.mass(), g = h.g, q = s.w.y(), u = s.v.x(), w = s.v.z();
    const double Iyy = inertia_about_O(h, t)(1, 1);
    Eigen::Matrix3d A;
    Eigen::Vector3d b;
    A << m, 0, s1.z(), 0, m, -s1.x(), s1.z(), -s1.x(), Iyy;
    b << aero.F.x() - m * g * std::sin(th) - m * q * w + q * q * s1.x() - 2 * q * sd.z() - sdd.x(),
        aero.F.z() + m * g * std::cos(th) + m * q * u + q * q * s1.z() + 2 * q * sd.x() - sdd.z(),
        aero.M.y() - g * (s1.z() * std::sin(th) + s1.x() * std::cos(th)) - dIyy * q - dhy - s1.z() * q * w -
            s1.x() * q * u;
    Eigen::Vector3d x = A.lu().solve(b);
    EXPECT_NEAR(a.dv.x(), x(0), 1e-12);
    EXPECT_NEAR(a.dv.z(), x(1), 1e-12);
    EXPECT_NEAR(a.dw.y(), x(2), 1e-12);
    EXPECT_NEAR(a.dv.y(), 0, 1e-13);
    EXPECT_NEAR(a.dw.x(), 0, 1e-13);
    EXPECT_NEAR(a.dw.z(), 0, 1e-13);
  }
}

// docs/flight.md §2.4, the expanded 6x6 form with İ_O, h, ḣ written out, against the
// per-body residual used by accelerations(), at random 3-D states of the four-winged insect
// (no symmetry to hide a lateral term). Both are exact: 1e-12 relative.
TEST(Eom, ResidualFormMatchesTheExpandedSixBySixFormInThreeDimensions) {
  Insect ins = fixtures::four_wings();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-0.5, 0.5);
  for (int k = 0; k < 20; ++k) {
    const double t = (k + 0.41) / 20 * ins.T;
    BodyState s;
    s.v = Vec3(U(rng), U(rng), U(rng));
    s.w = Vec3(U(rng), U(rng), U(rng));
    s.q = quat_from_euler({U(rng), U(rng), U(rng)});
    Load aero;
    aero.F = Vec3(U(rng), U(rng), U(rng));
    aero.M = Vec3(U(rng), U(rng), U(rng));
    Vec3 s1 = Vec3::Zero(), sd = Vec3::Zero(), sdd = Vec3::Zero(), h = Vec3::Zero(), hd = Vec3::Zero();
    Mat3 Id = Mat3::Zero();
    for (const auto& w : wing_inertia(ins, t)) {
      s1 += w.m * w.r;
      sd += w.m * w.rd;
      sdd += w.m * w.rdd;
      const Mat3 Jd = skew(w.Om) * w.J - w.J * skew(w.Om);
      Id += Jd + w.m * (2 * w.r.dot(w.rd) * Mat3::Identity() - w.rd * w.r.transpose() - w.r * w.rd.transpose());
      h += w.J * w.Om + w.m * w.r.cross(w.rd);
      hd += Jd * w.Om + w.J * w.dOm + w.m * w.r.cross(w.rdd);
    }
    const Mat3 IO = inertia_about_O(ins, t);
    const Vec3 gb = s.C_Eb().transpose() * Vec3(0, 0, ins.g), v = s.v, om = s.w;
    const double m = ins.mass();
    Eigen::Matrix<double, 6, 6> A;
    A << m * Mat3::Identity(), -skew(s1), skew(s1), IO;
    Eigen::Matrix<double, 6, 1> b;
    b << aero.F + m * gb - m * om.cross(v) - om.cross(om.cross(s1)) - 2 * om.cross(sd) - sdd,
        aero.M + s1.cross(gb) - s1.cross(om.cross(v)) - Id * om - om.cross(IO * om) - hd - om.cross(h);
    Eigen::Matrix<double, 6, 1> x = A.lu().solve(b);
    Accel a = accelerations(ins, t, s, aero);
    EXPECT_LT((a.dv - x.head<3>()).norm(), 1e-12 * (1 + x.norm()));
    EXPECT_LT((a.dw - x.tail<3>()).norm(), 1e-12 * (1 + x.norm()));
  }
}

// Body state with zero total momentum and angular momentum about O at time t (the whole insect
// at rest): solve the spatial-inertia system for (v, ω) against the wings' relative momentum.
static BodyState at_rest(const Insect& ins, double t) {
  Vec3 s1 = Vec3::Zero(), sd = Vec3::Zero(), hrel = Vec3::Zero();
  for (const auto& w : wing_inertia(ins, t)) {
    s1 += w.m * w.r;
    sd += w.m * w.rd;
    hrel += w.J * w.Om + w.m * w.r.cross(w.rd);
  }
  Eigen::Matrix<double, 6, 6> A;
  A << ins.mass() * Mat3::Identity(), -skew(s1), skew(s1), inertia_about_O(ins, t);
  Eigen::Matrix<double, 6, 1> b;
  b << -sd, -hrel;
  Eigen::Matrix<double, 6, 1> x = A.lu().solve(b);
  BodyState s;
  s.v = x.head<3>();
  s.w = x.tail<3>();
  return s;
}

// Scale of the wings' relative momentum and angular momentum over a cycle (the size of what
// is being conserved).
static std::pair<double, double> wing_momentum_scale(const Insect& ins) {
  double P = 0, H = 0;
  for (int i = 0; i < 100; ++i) {
    Vec3 sd = Vec3::Zero(), h = Vec3::Zero();
    for (const auto& w : wing_inertia(ins, i * ins.T / 100)) {
      sd += w.m * w.rd;
      h += w.J * w.Om + w.m * w.r.cross(w.rd);
    }
    P = std::max(P, sd.norm());
    H = std::max(H, h.norm());
  }
  return {P, H};
}

// Aerodynamics and gravity off, flapping insect released: linear and angular momentum of body +
// wings conserved to 1e-10 relative over 10 wingbeats, and the system CM stays put (the
// "falling cat": the body still moves). RK4 at T/1600 with the flip edges on step boundaries.
static void check_conservation(Insect ins, bool zero_momentum) {
  ins.g = 0;
  NoAero air(ins.wings.size());
  Simulator sim(ins, air, {Integrator::RK4, ins.T / 1600, 1});
  BodyState s0 = zero_momentum ? at_rest(ins, 0) : BodyState{};
  sim.start(0, s0);
  Momentum M0 = momentum(ins, 0, s0);
  Vec3 cm0 = system_cm(ins, 0, s0);
  auto [Ps, Hs] = wing_momentum_scale(ins);
  double dP = 0, dH = 0, dcm = 0, body_motion = 0;
  for (int n = 0; n < 16000; ++n) {
    sim.step();
    Momentum M = momentum(ins, sim.t(), sim.state());
    dP = std::max(dP, (M.P - M0.P).norm());
    dH = std::max(dH, (M.H - M0.H).norm());
    Vec3 cm_expected = cm0 + M0.P / ins.mass() * sim.t();
    dcm = std::max(dcm, (system_cm(ins, sim.t(), sim.state()) - cm_expected).norm());
    body_motion = std::max(body_motion, sim.state().x.norm());
  }
  EXPECT_LT(dP / Ps, 1e-10);
  EXPECT_LT(dH / Hs, 1e-10);
  EXPECT_LT(dcm / ins.wings[0].plan.R, 1e-10);
  EXPECT_GT(body_motion, 1e-3);   // the body does move
  if (zero_momentum) {
    EXPECT_LT(M0.P.norm() / Ps, 1e-12);
  }
}

TEST(EomVerify, NoAirNoGravityConservesMomentumAndKeepsTheCentreOfMass) {
  check_conservation(fixtures::insect("hawkmoth"), true);
  check_conservation(fixtures::insect("dronefly"), false);
  check_conservation(fixtures::four_wings(), false);
}

// Energy theorem (docs/flight.md §2.10 f): with no air and no gravity the kinetic energy of
// body + wings changes by the work of the wing hinges, P = Σ τ_i·Ω_i, with the hinge couple from
// each wing's Euler equation about its CM, τ_i = J α_w + ω_w×(J ω_w) + d_i × m_i a_i
// (d_i = root -> wing CM). One hawkmoth wingbeat, RK4 and Simpson's rule at T/1600 with the flip
// edges on even step boundaries: the two sides agree to 1e-8 of the energy swing.
TEST(EomVerify, KineticEnergyChangesByTheHingeWork) {
  Insect ins = fixtures::insect("hawkmoth");
  ins.g = 0;
  NoAero air(ins.wings.size());
  const int n = 1600;
  Simulator sim(ins, air, {Integrator::RK4, ins.T / n, 1});
  sim.start(0, BodyState{});
  auto power = [&](double t, const BodyState& s) {
    Accel a = accelerations(ins, t, s, Load{});
    const Vec3 aO = a.dv + s.w.cross(s.v);
    double P = 0;
    const auto wi = wing_inertia(ins, t);
    for (std::size_t i = 0; i < wi.size(); ++i) {
      const auto& k = wi[i];
      const Vec3 ai = aO + a.dw.cross(k.r) + s.w.cross(s.w.cross(k.r)) + 2 * s.w.cross(k.rd) + k.rdd;
      const Vec3 ww = s.w + k.Om, aw = a.dw + k.dOm + s.w.cross(k.Om);
      const Vec3 d = k.r - ins.wings[i].hinge;
      const Vec3 tau = k.J * aw + ww.cross(k.J * ww) + d.cross(k.m * ai);
      P += tau.dot(k.Om);
    }
    return P;
  };
  const double E0 = kinetic_energy(ins, 0, sim.state());
  double work = 0, swing = 0, worst = 0, p_prev = power(0, sim.state()), p_mid = 0;
  for (int k = 1; k <= n; ++k) {
    sim.step();
    const double p = power(sim.t(), sim.state());
    if (k % 2 == 1) {
      p_mid = p;
    } else {
      work += ins.T / n / 3 * (p_prev + 4 * p_mid + p);   // Simpson over two steps
      p_prev = p;
      const double dE = kinetic_energy(ins, sim.t(), sim.state()) - E0;
      swing = std::max(swing, std::abs(dE));
      worst = std::max(worst, std::abs(dE - work));
    }
  }
  EXPECT_GT(swing, 0);
  EXPECT_LT(worst, 1e-8 * swing);
}

// Wings fixed (constant angles), torque- and force-free: energy and angular momentum are
// conserved; spin about the intermediate principal axis (about the system CM) is unstable,
// about the largest and smallest stable (Euler's rigid-body equations).
TEST(EomVerify, FixedWingsTorqueFreeBodyConservesEnergyAndSpinsStablyOnlyAboutExtremeAxes) {
  Insect ins = fixtures::insect("hawkmoth");
  ins.g = 0;
  auto fixed = std::make_shared<FourierLaw>(ins.T, std::vector<double>{0.4}, std::vector<double>{0.1},
                                            std::vector<double>{0.8});
  for (auto& w : ins.wings) w.law = fixed;
  // Inertia about the system CM c = s/m.
  Vec3 s1 = Vec3::Zero();
  for (const auto& w : wing_inertia(ins, 0)) s1 += w.m * w.r;
  const double m = ins.mass();
  const Vec3 c = s1 / m;
  const Mat3 Ic = inertia_about_O(ins, 0) - m * (c.squaredNorm() * Mat3::Identity() - c * c.transpose());
  Eigen::SelfAdjointEigenSolver<Mat3> es(Ic);
  NoAero air(ins.wings.size());
  for (int axis = 0; axis < 3; ++axis) {
    const Vec3 e = es.eigenvectors().col(axis);
    const Vec3 e2 = es.eigenvectors().col((axis + 1) % 3);
    const double spin = 0.05;
    BodyState s0;
    s0.w = spin * (e + 1e-4 * e2);
    s0.v = -s0.w.cross(c);   // the system CM at rest
    const double spin_period = 2 * kPi / spin, dt = spin_period / 400;
    Simulator sim(ins, air, {Integrator::RK4, dt, 1});
    sim.start(0, s0);
    const double E0 = kinetic_energy(ins, 0, s0);
    const Vec3 H0 = momentum(ins, 0, s0).H;
    double dev = 0, dE = 0, dH = 0;
    for (int n = 0; n < 400 * 40; ++n) {
      sim.step();
      const auto& s = sim.state();
      dev = std::max(dev, 1 - std::abs(s.w.normalized().dot(e)));
      dE = std::max(dE, std::abs(kinetic_energy(ins, sim.t(), s) - E0) / E0);
      dH = std::max(dH, (momentum(ins, sim.t(), s).H - H0).norm() / H0.norm());
    }
    // RK4 at 400 steps per spin period: energy and momentum drift ~1e-12; 1e-9 is the bound.
    EXPECT_LT(dE, 1e-9) << "axis " << axis;
    EXPECT_LT(dH, 1e-9) << "axis " << axis;
    // A 1e-4 tilt: about a stable axis it stays below ~1e-2 even with two nearly equal moments
    // (1 - cos < 1e-4); about the intermediate axis it grows exponentially and flips over.
    if (axis == 1) {
      EXPECT_GT(dev, 0.5) << "intermediate axis did not tumble";
    } else {
      EXPECT_LT(dev, 1e-4) << "axis " << axis;
    }
  }
}

// Liang & Sun eq. 2.6: (u_E, v_E, w_E) from (u, v, w) and the Euler angles. Their printed 2.6b
// has cos φ sin ψ where the rotation matrix gives cos φ cos ψ (a typo); the matrix form is used.
TEST(Eom, EarthVelocityFollowsEquation26AndEulerAnglesRoundTrip) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1.2, 1.2);
  for (int k = 0; k < 50; ++k) {
    Euler e{U(rng), U(rng), 2 * U(rng)};
    BodyState s;
    s.q = quat_from_euler(e);
    s.v = Vec3(U(rng), U(rng), U(rng));
    const double u = s.v.x(), v = s.v.y(), w = s.v.z();
    const double sf = std::sin(e.roll), cf = std::cos(e.roll), st = std::sin(e.pitch), ct = std::cos(e.pitch);
    const double sp = std::sin(e.yaw), cp = std::cos(e.yaw);
    const Vec3 vE = s.v_E();
    EXPECT_NEAR(vE.x(), u * ct * cp + v * (st * sf * cp - cf * sp) + w * (st * cf * cp + sf * sp), 1e-14);
    EXPECT_NEAR(vE.y(), u * ct * sp + v * (st * sf * sp + cf * cp) + w * (st * cf * sp - sf * cp), 1e-14);
    EXPECT_NEAR(vE.z(), -u * st + v * sf * ct + w * cf * ct, 1e-14);
    Euler b = euler_angles(s.q);
    EXPECT_NEAR(b.roll, e.roll, 1e-12);
    EXPECT_NEAR(b.pitch, e.pitch, 1e-12);
    EXPECT_NEAR(std::remainder(b.yaw - e.yaw, 2 * kPi), 0, 1e-12);
  }
}
