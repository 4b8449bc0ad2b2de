// Wing kinematics: the Liang & Sun flip law, the Fourier and tabulated laws, and the analytic
// wing angular velocity and acceleration against high-order finite differences.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "flight/kinematics.hpp"
#include "tests/flight/helpers.hpp"

using namespace flapsim;
using namespace flapsim::flight;

static LiangSunLaw::Params ls_params() {
  LiangSunLaw::Params p;
  p.T = 6.0;
  p.Phi = 114.4 * deg;
  p.phi_mean = 9.6 * deg;
  p.alpha_d = 47.9 * deg;
  p.alpha_u = 40.1 * deg;
  p.dt_r = 0.3;
  return p;
}

TEST(LiangSunLaw, TranslationAnglesAndMidFlipValues) {
  LiangSunLaw law(ls_params());
  const auto& p = law.params();
  // Mid-downstroke and mid-upstroke: constant angle of attack, stroke angle at its mean.
  EXPECT_NEAR(law.at(0.25 * p.T).psi.v, p.alpha_d, 1e-14);
  EXPECT_NEAR(law.at(0.75 * p.T).psi.v, kPi - p.alpha_u, 1e-14);
  EXPECT_NEAR(law.at(0.25 * p.T).phi.v, p.phi_mean, 1e-12);
  EXPECT_NEAR(law.at(0).phi.v, p.phi_mean + 0.5 * p.Phi, 1e-14);   // dorsal reversal at t = 0
  // At each reversal the flip is half done, at its fastest, with zero acceleration (§4.1).
  for (double t : {0.0, 0.5 * p.T, p.T}) {
    auto a = law.at(t);
    EXPECT_NEAR(a.psi.v, 0.5 * kPi + 0.5 * (p.alpha_d - p.alpha_u), 1e-12) << t;
    EXPECT_NEAR(std::abs(a.psi.d), 2 * (kPi - p.alpha_d - p.alpha_u) / (p.dt_r * p.T), 1e-12) << t;
    EXPECT_NEAR(a.psi.dd, 0, 1e-9) << t;
  }
}

TEST(LiangSunLaw, FeatheringAndItsRateAreContinuousAtWindowEdges) {
  LiangSunLaw law(ls_params());
  auto bps = law.breakpoints();
  ASSERT_EQ(bps.size(), 4u);
  for (double b : bps) {
    auto l = law.at(b - 1e-9), r = law.at(b + 1e-9);
    EXPECT_NEAR(l.psi.v, r.psi.v, 1e-8) << b;
    EXPECT_NEAR(l.psi.d, r.psi.d, 1e-7) << b;
  }
}

// 6th-order central differences of f at t with step h.
template <class F>
static auto d6(F f, double t, double h) {
  using R = decltype(f(t));
  R d = (-f(t - 3 * h) + 9 * f(t - 2 * h) - 45 * f(t - h) + 45 * f(t + h) - 9 * f(t + 2 * h) + f(t + 3 * h)) /
        (60 * h);
  return d;
}

static Vec3 vee(const Mat3& W) { return Vec3(W(2, 1), W(0, 2), W(1, 0)); }

// Ω = vee(Ċ Cᵀ) and Ω̇ = dΩ/dt by finite differences, for every law, both sides, a tilted stroke
// plane and non-zero deviation. Tolerance 1e-8 relative: 6th-order differences at h = 1e-3
// leave ~1e-12 truncation and ~1e-13 round-off, so 1e-8 only fails for a wrong formula.
static void check_pose_derivatives(const AngleLaw& law, double beta) {
  const double h = 1e-3;
  auto bps = law.breakpoints();
  for (bool left : {false, true}) {
    for (int i = 0; i < 40; ++i) {
      double t = (i + 0.37) / 40.0 * law.period();
      bool near = false;
      for (double b : bps) near |= std::abs(std::remainder(t - b, law.period())) < 4 * h;
      if (near) continue;
      auto pose = [&](double s) { return wing_pose(law.at(s), beta, left); };
      WingPose p = pose(t);
      Mat3 Cd = d6([&](double s) -> Mat3 { return pose(s).C; }, t, h);
      Vec3 Om_fd = vee(Cd * p.C.transpose());
      Vec3 dOm_fd = d6([&](double s) -> Vec3 { return pose(s).Omega; }, t, h);
      double so = 1 + p.Omega.norm(), sd = 1 + p.dOmega.norm();
      EXPECT_LT((Om_fd - p.Omega).norm() / so, 1e-8) << "t=" << t << " left=" << left;
      EXPECT_LT((dOm_fd - p.dOmega).norm() / sd, 1e-8) << "t=" << t << " left=" << left;
      EXPECT_LT((p.C.transpose() * p.C - Mat3::Identity()).norm(), 1e-14);
      EXPECT_NEAR(p.C.determinant(), 1.0, 1e-14);
    }
  }
}

TEST(WingPose, AnalyticAngularVelocityAndAccelerationMatchFiniteDifferences) {
  check_pose_derivatives(LiangSunLaw(ls_params()), 0.2);
  FourierLaw f(5.0, {0.1, 0.9, 0.2, 0.05, -0.03}, {0.05, 0.1, -0.08, 0.02}, {1.5, 0.1, -0.7, 0.1, 0.05, 0.02, 0.01});
  check_pose_derivatives(f, -0.3);
}

// The start from rest (flight.start_ramp): at t = 0 the law's pose with zero rate and
// acceleration; inside the ramp the rates are the derivatives of the blended angles (6th-order
// differences, tolerance as above); value, rate and acceleration continuous at t_r, the law's
// own angles after it.
TEST(RampFromRest, StartsAtRestWithConsistentRatesAndJoinsTheLawSmoothly) {
  LiangSunLaw law(ls_params());
  const double tr = 0.3 * law.period(), h = 1e-3;
  const StrokeAngles a0 = ramp_from_rest(law, 0, tr), l0 = law.at(0);
  for (auto [a, l] : {std::pair{a0.phi, l0.phi}, {a0.theta, l0.theta}, {a0.psi, l0.psi}}) {
    EXPECT_EQ(a.v, l.v);
    EXPECT_EQ(a.d, 0.0);
    EXPECT_EQ(a.dd, 0.0);
  }
  EXPECT_GT(std::abs(l0.psi.d), 1.0);   // the law itself starts mid-flip, at its fastest rotation
  auto get = [](const StrokeAngles& a, int k) { return k == 0 ? a.phi : k == 1 ? a.theta : a.psi; };
  for (int i = 1; i < 10; ++i) {
    const double t = (i + 0.13) / 10 * tr;
    for (int k = 0; k < 3; ++k) {
      const Angle a = get(ramp_from_rest(law, t, tr), k);
      const double d = d6([&](double s) { return get(ramp_from_rest(law, s, tr), k).v; }, t, h);
      const double dd = d6([&](double s) { return get(ramp_from_rest(law, s, tr), k).d; }, t, h);
      EXPECT_NEAR(a.d, d, 1e-8 * (1 + std::abs(a.d))) << "t=" << t << " angle " << k;
      EXPECT_NEAR(a.dd, dd, 1e-8 * (1 + std::abs(a.dd))) << "t=" << t << " angle " << k;
    }
  }
  for (int k = 0; k < 3; ++k) {
    const Angle l = get(ramp_from_rest(law, tr - 1e-9, tr), k), r = get(ramp_from_rest(law, tr + 1e-9, tr), k);
    EXPECT_NEAR(l.v, r.v, 1e-8);
    EXPECT_NEAR(l.d, r.d, 1e-7);
    EXPECT_NEAR(l.dd, r.dd, 1e-6);
    const Angle after = get(ramp_from_rest(law, 1.7 * tr, tr), k), own = get(law.at(1.7 * tr), k);
    EXPECT_EQ(after.v, own.v);
    EXPECT_EQ(after.d, own.d);
  }
}

TEST(WingPose, LeftWingIsTheMirrorImage) {
  LiangSunLaw law(ls_params());
  auto a = law.at(1.3);
  WingPose r = wing_pose(a, 0.1, false), l = wing_pose(a, 0.1, true);
  // Span to the right / left, same forward and vertical components.
  Vec3 sr = r.C.col(0), sl = l.C.col(0);
  EXPECT_NEAR(sr.x(), sl.x(), 1e-15);
  EXPECT_NEAR(sr.y(), -sl.y(), 1e-15);
  EXPECT_NEAR(sr.z(), sl.z(), 1e-15);
  EXPECT_GT(sr.y(), 0);
  EXPECT_NEAR(r.Omega.y(), l.Omega.y(), 1e-15);
  EXPECT_NEAR(r.Omega.x(), -l.Omega.x(), 1e-15);
}

TEST(WingPose, DownstrokeMovesForwardWithLeadingEdgeUp) {
  LiangSunLaw law(ls_params());
  const double T = law.period();
  WingPose p = wing_pose(law.at(0.25 * T), 0, false);
  Vec3 tip_velocity = p.Omega.cross(p.C.col(0));   // span tip direction moves forward
  EXPECT_GT(tip_velocity.x(), 0);
  Vec3 le = -p.C.col(2);                            // leading edge direction
  EXPECT_GT(le.x(), 0);
  EXPECT_LT(le.z(), 0);                             // up (z down)
  EXPECT_NEAR(std::asin(-le.z()), law.params().alpha_d, 1e-12);   // pitch out of the stroke plane
}

TEST(TableLaw, PeriodicSplineReproducesASmoothLaw) {
  FourierLaw f(4.0, {0.2, 1.0, 0.3}, {0.0, 0.1}, {1.5, 0.2, -0.6});
  const int n = 80;
  std::vector<double> tt, a[3];
  for (int i = 0; i <= n; ++i) {
    double s = double(i) / n;
    auto v = f.at(s * 4.0);
    tt.push_back(s);
    a[0].push_back(v.phi.v);
    a[1].push_back(v.theta.v);
    a[2].push_back(v.psi.v);
  }
  TableLaw tab(4.0, tt, a[0], a[1], a[2]);
  for (double t : {0.01, 0.77, 1.9, 3.99, 5.3}) {
    auto x = tab.at(t), y = f.at(t);
    // Cubic spline error h⁴ f''''/384 ~ 1e-7 at h = 1/80 (value), h² ~ 1e-4 (second derivative).
    EXPECT_NEAR(x.phi.v, y.phi.v, 1e-6) << t;
    EXPECT_NEAR(x.psi.d, y.psi.d, 1e-4) << t;
    EXPECT_NEAR(x.psi.dd, y.psi.dd, 2e-2) << t;
  }
}

static std::string write(const std::string& name, const std::string& text) {
  std::string p = std::string(FLAPSIM_BINARY_DIR) + "/" + name;
  std::ofstream(p) << text;
  return p;
}

static std::string insect_with_table(const std::string& csv) {
  return R"([kinematics]
law = "table"
frequency_hz = 26
stroke_amplitude_deg = 100
file = ")" + csv + R"("
[body]
mass_mg = 1000
length_mm = 40
l1_over_lb = 0.2
body_angle_deg = 40
Ix = 1e-7
Iy = 1e-7
Iz = 1e-7
[[wing]]
mass_mg = 40
length_mm = 48
area_mm2 = 880
Ix = 1e-9
Iy = 2e-8
Iz = 1.9e-8
cm_mm = [17, 0, 0]
)";
}

static InputError read_bad(const std::string& csv_text, const std::string& tag) {
  std::string csv = write("table_" + tag + ".csv", csv_text);
  std::string toml = write("table_" + tag + ".toml", insect_with_table(csv));
  try {
    read_insect(toml);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for " << tag;
  return InputError("", "", "");
}

TEST(TableLaw, GapsAndNonPeriodicTablesAreInputErrorsNamingTheKey) {
  std::string head = "t/T,phi,theta,psi\n";
  auto e1 = read_bad(head + "0,50,0,40\n0.1,40,0,45\n0.2,30,0,50\n0.9,45,0,44\n1,52,0,40\n", "gap");
  EXPECT_EQ(e1.key, "kinematics.file");
  EXPECT_NE(std::string(e1.what()).find("gap"), std::string::npos) << e1.what();
  auto e2 = read_bad(head + "0,50,0,40\n0.25,40,0,45\n0.5,30,0,50\n0.75,45,0,44\n1,52,0,40\n", "aperiodic");
  EXPECT_EQ(e2.key, "kinematics.file");
  EXPECT_NE(std::string(e2.what()).find("periodic"), std::string::npos) << e2.what();
  auto e3 = read_bad(head + "0,50,0,40\n0.25,40,,45\n0.5,30,0,50\n0.75,45,0,44\n1,50,0,40\n", "hole");
  EXPECT_EQ(e3.key, "kinematics.file");
  // A good table reads.
  std::string ok = write("table_ok.csv", head + "0,50,0,40\n0.25,40,0,45\n0.5,30,0,50\n0.75,45,0,44\n1,50,0,40\n");
  EXPECT_NO_THROW(read_insect(write("table_ok.toml", insect_with_table(ok))));
}
