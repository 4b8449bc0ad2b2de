// Trim by shooting with the quasi-steady model, and the Floquet multipliers of the orbit.
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <cstdio>

#include "common/error.hpp"
#include "common/progress.hpp"
#include "flight/quasi_steady.hpp"
#include "flight/disturbance.hpp"
#include "flight/trim.hpp"
#include "tests/flight/helpers.hpp"

using namespace flapsim;
using namespace flapsim::flight;
using State = Eigen::Matrix<double, 8, 1>;

// Over the trimmed cycle the mean earth-vertical aerodynamic force equals the weight (1e-6
// relative: the momentum of body + wings is periodic, so this follows from the periodicity the
// shooting enforces to 1e-10, less the RK4 quadrature error) and the insect returns to where it
// started (1e-8 c: the drift residual is converged to 1e-10 U).
// Left-right symmetry of the insect and of its hover (a symmetric hover gives zero lateral
// force): on the orbit the lateral states v, p, r, φ stay zero and the lateral aerodynamic force
// and moments vanish (round-off of the mirrored strip sums, 1e-12 of the weight); the monodromy
// does not couple the longitudinal states (u, w, q, θ) with the lateral ones (v, p, r, φ), since
// a mirrored disturbance flies the mirrored motion — its off-diagonal blocks are zero to the
// round-off of its central differences (1e-16 / 1e-6 step, bound 1e-8 of the largest entry).
// Not asserted: the body oscillation on the orbit against Liang & Sun's CFD periodic solution
// (2013, ESM: peak-to-peak u ≈ 0.12 U and θ ≈ 5° for the hawkmoth, 0.025 U and 0.3° for the
// dronefly). The quasi-steady model trims at other angles of attack than the CFD (no
// leading-edge-vortex or wake effects), so its oscillation cannot be expected to match to any
// stated uncertainty; it is printed for the record (docs/flight.md "Measured figures").
static void check_trim(const std::string& name, double u_pp, double theta_pp_deg) {
  Insect ins = fixtures::insect(name);
  QuasiSteady qs(ins, fixtures::qs_params(name));
  TrimResult r = trim(ins, qs, {Integrator::RK4, 0, 1}, 200, {});
  ASSERT_TRUE(r.converged) << name << " residual " << r.residual;
  const double W = ins.mass() * ins.g;
  Period p = fly_period(ins, qs, {Integrator::RK4, 0, 1}, 200, r.x0, true);
  const Vec3 F = p.impulse_E / ins.T;
  EXPECT_NEAR(-F.z() / W, 1.0, 1e-6) << name;
  EXPECT_LT((p.x1.x - r.x0.x).norm(), 1e-8) << name;
  EXPECT_LT((state8(p.x1) - state8(r.x0)).cwiseAbs().maxCoeff(), 1e-9);   // periodic state
  ASSERT_EQ(p.x.size(), p.loads.size());
  for (std::size_t n = 0; n < p.x.size(); ++n) {
    const State s = state8(p.x[n]);
    for (int k : {1, 3, 5, 6}) EXPECT_LT(std::abs(s(k)), 1e-12) << name << " lateral state " << k << " step " << n;
    const Load a = p.loads[n].total();
    EXPECT_LT(std::abs(a.F.y()), 1e-12 * W) << name << " step " << n;
    EXPECT_LT(std::abs(a.M.x()) + std::abs(a.M.z()), 1e-12 * W) << name << " step " << n;
  }
  const int lon[4] = {0, 2, 4, 7}, lat[4] = {1, 3, 5, 6};
  const double big = r.monodromy.cwiseAbs().maxCoeff();
  for (int i : lon)
    for (int j : lat) {
      EXPECT_LT(std::abs(r.monodromy(i, j)), 1e-8 * big) << name << " M(" << i << "," << j << ")";
      EXPECT_LT(std::abs(r.monodromy(j, i)), 1e-8 * big) << name << " M(" << j << "," << i << ")";
    }
  double umin = 1e9, umax = -1e9, tmin = 1e9, tmax = -1e9;
  for (const auto& x : p.x) {
    umin = std::min(umin, x.v.x());
    umax = std::max(umax, x.v.x());
    double th = euler_angles(x.q).pitch;
    tmin = std::min(tmin, th);
    tmax = std::max(tmax, th);
  }
  std::printf("%s: peak-to-peak u %.4f U (CFD %.3f), theta %.2f deg (CFD %.1f)\n", name.c_str(), umax - umin, u_pp,
              (tmax - tmin) / deg, theta_pp_deg);
  std::printf("%s: alpha_d %.3f alpha_u %.3f phi_mean %.3f deg, u0 %.3e w0 %.3e q0 %.3e theta0 %.3e, "
              "%d iterations, %d wingbeats\n",
              name.c_str(), r.kin.alpha_d / deg, r.kin.alpha_u / deg, r.kin.phi_mean / deg, r.x0.v.x(), r.x0.v.z(),
              r.x0.w.y(), euler_angles(r.x0.q).pitch, r.iterations, r.periods);
  for (int i = 0; i < r.multipliers.size(); ++i)
    std::printf("  mu %d: %.6f %+.6fi |mu| %.6f\n", i, r.multipliers(i).real(), r.multipliers(i).imag(),
                std::abs(r.multipliers(i)));
}

TEST(TrimVerify, QuasiSteadyTrimIsPeriodicAndSymmetricForTheHawkmoth) { check_trim("hawkmoth", 0.12, 5.0); }
TEST(TrimVerify, QuasiSteadyTrimIsPeriodicAndSymmetricForTheDronefly) { check_trim("dronefly", 0.025, 0.3); }

// SIGTERM (a batch scheduler's stop) or Ctrl-C during a trim stops it at the next time step
// with a RunError saying so; before, a trim flew all its wingbeats first (with 2e9 steps per
// wingbeat: for ever, the signal ignored).
TEST(Trim, InterruptStopsTheShootingAtOnce) {
  Insect ins = fixtures::insect("hawkmoth");
  QuasiSteady qs(ins, {});
  install_interrupt_handler();
  std::raise(SIGTERM);
  try {
    (void)trim(ins, qs, {Integrator::RK4, 0, 1}, 200, {});
    ADD_FAILURE() << "trim ran to its end after SIGTERM";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("interrupted"), std::string::npos) << e.what();
  }
  clear_interrupt();
  std::signal(SIGINT, SIG_DFL);   // this test's handler ends with it
  std::signal(SIGTERM, SIG_DFL);
}

// A quasi-steady model that declares itself time-marching, so trim() takes the path of the flow
// solver (warm-started evaluations, Broyden from another model's Jacobian). Its loads depend on
// the instant only, so that path must find the very orbit the direct shooting finds.
namespace {
class MarchingQuasiSteady : public AeroModel {
 public:
  MarchingQuasiSteady(const Insect& ins, QuasiSteadyParams p) : q_(ins, p) {}
  std::string name() const override { return "marching quasi-steady"; }
  bool stateful() const override { return true; }
  Loads evaluate(double, const BodyState&) override { throw RunError("stateful"); }
  Loads start(double t0, const BodyState& x0) override { return q_.evaluate(t0, x0); }
  Loads advance(const BodyPath& p) override { ++advances; return q_.evaluate(p.t1, p.x1); }
  void commit() override {}
  void reject() override {}
  void save(std::ostream&) const override {}
  void restore(std::istream&) override {}
  long advances = 0;
 private:
  QuasiSteady q_;
};

// The hawkmoth trimmed through the time-marching path, its own model as the Jacobian.
struct MarchingTrim {
  Insect b = fixtures::insect("hawkmoth");
  MarchingQuasiSteady marching{b, fixtures::qs_params("hawkmoth")};
  QuasiSteady jac{b, fixtures::qs_params("hawkmoth")};
  TrimResult r;
  explicit MarchingTrim(double tolerance) {
    TrimOptions to;
    to.jacobian = &jac;
    to.tolerance = tolerance;
    to.max_iterations = 60;
    r = trim(b, marching, {Integrator::Heun, 0, 1}, 200, to);
  }
};
}  // namespace

// The CFD trim's algorithm (docs/flight.md §6.5) on a model whose answer is known: from the
// supplement's CFD angles, with the Jacobian of a deliberately wrong model (lift and drag
// coefficients 30 % low) that only Broyden's updates correct, the warm-started shooting reaches
// the direct shooting's trim. Bound: both (scaled) residuals are below 1e-9, so 1e-6 allows
// the shooting Jacobian's inverse a norm of up to 1e3. A chained evaluation flies 1.1 wingbeats
// (ramp and wingbeat), the spin-up 1.9 (two less the first ramp), one advance per step: the
// count of advances checks the wingbeats the summary reports.
TEST(Trim, WarmStartedBroydenFromAWrongJacobianFindsTheDirectTrim) {
  const std::string name = "hawkmoth";
  const SimOptions heun{Integrator::Heun, 0, 1};
  Insect a = fixtures::insect(name);
  QuasiSteady qs(a, fixtures::qs_params(name));
  TrimResult ref = trim(a, qs, heun, 200, {});
  ASSERT_TRUE(ref.converged);

  Insect b = fixtures::insect(name);
  b.set_trim_params({47.9 * deg, 47.1 * deg, 9.6 * deg});
  MarchingQuasiSteady marching(b, fixtures::qs_params(name));
  QuasiSteadyParams wrong = fixtures::qs_params(name);
  for (double& c : wrong.cl) c *= 0.7;
  for (double& c : wrong.cd) c *= 0.7;
  QuasiSteady jac(b, wrong);
  TrimOptions to;
  to.jacobian = &jac;
  to.tolerance = 1e-9;
  to.max_iterations = 60;
  TrimResult r = trim(b, marching, heun, 200, to);
  ASSERT_TRUE(r.converged) << "residual " << r.residual << " after " << r.iterations;
  EXPECT_NEAR(r.kin.alpha_d, ref.kin.alpha_d, 1e-6);
  EXPECT_NEAR(r.kin.alpha_u, ref.kin.alpha_u, 1e-6);
  EXPECT_NEAR(r.kin.phi_mean, ref.kin.phi_mean, 1e-6);
  EXPECT_LT((state8(r.x0) - state8(ref.x0)).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(marching.advances, 2 * 200 - 20 + long(r.iterations) * (20 + 200));
  EXPECT_EQ(r.iterates.size(), std::size_t(r.iterations));
  EXPECT_EQ(r.orbit.x.size(), 201u);
  EXPECT_EQ(r.warm.path.size(), 21u);
  std::printf("warm trim: %d evaluations (direct: %d wingbeats flown)\n", r.iterations, ref.periods);
}

// The stateful path refuses to run without a stateless model for its Jacobian.
TEST(Trim, MarchingModelWithoutJacobianModelIsRefused) {
  Insect b = fixtures::insect("hawkmoth");
  MarchingQuasiSteady marching(b, fixtures::qs_params("hawkmoth"));
  EXPECT_THROW(trim(b, marching, {Integrator::Heun, 0, 1}, 200, {}), RunError);
}

// A disturbance flown from the trim's warm start (the path of the flow solver: restore the flow
// at -ramp T, ramp along the recorded end of the trimmed wingbeat) is the disturbance flown
// along the orbit itself (the quasi-steady path) when the model has no memory: the two ramps
// differ only by what the trimmed wingbeat misses periodicity by (residual < 1e-10), which the
// growing lateral motion (Liang & Sun's unstable lateral mode) carries along: the states are
// asserted to agree to 1e-6 after three wingbeats; the time axes agree to round-off.
TEST(Trim, DisturbanceFromTheWarmStartFliesTheOrbitsDisturbance) {
  const std::string name = "hawkmoth";
  const SimOptions heun{Integrator::Heun, 0, 1};
  MarchingTrim mt(1e-10);
  Insect& b = mt.b;
  MarchingQuasiSteady& marching = mt.marching;
  const TrimResult& r = mt.r;
  ASSERT_TRUE(r.converged);
  DisturbanceOptions d;
  d.wingbeats = 3;
  const State8 delta = disturbance_delta("lateral", 0.1);
  std::vector<double> ta, tb;
  std::vector<BodyState> xa, xb;
  fly_disturbance(b, marching, heun, 200, r.orbit, delta, d,
                  [&](double t, const BodyState& x, const Loads&) { ta.push_back(t); xa.push_back(x); }, &r.warm);
  QuasiSteady qs(b, fixtures::qs_params(name));
  fly_disturbance(b, qs, heun, 200, r.orbit, delta, d,
                  [&](double t, const BodyState& x, const Loads&) { tb.push_back(t); xb.push_back(x); });
  ASSERT_EQ(ta.size(), tb.size());
  ASSERT_EQ(ta.size(), std::size_t(20 + 1 + 3 * 200));
  for (std::size_t i = 0; i < ta.size(); ++i) ASSERT_NEAR(ta[i], tb[i], 1e-9 * b.T) << i;
  EXPECT_NEAR(ta[20], 0.0, 1e-9 * b.T);
  const State8 ea = state8(xa.back()), eb = state8(xb.back());
  EXPECT_LT((ea - eb).cwiseAbs().maxCoeff(), 1e-6) << ea.transpose() << "\n" << eb.transpose();
  EXPECT_GT(std::abs(ea(1)), 1e-3);   // the gust did something
}

// The monodromy of a time-marching model (forward differences from the trim's warm start) is
// the direct monodromy (central differences from the orbit's start) for a memoryless model: both
// are ∂X(T)/∂X(0) of the same orbit, the forward one off by O(δ) = 1e-6 × the map's curvature, the
// orbits' starts by the trims' residuals (< 1e-10); asserted 1e-4 of the largest entry.
TEST(Trim, WarmStartMonodromyIsTheDirectMonodromy) {
  const SimOptions heun{Integrator::Heun, 0, 1};
  MarchingTrim mt(1e-10);
  Insect& b = mt.b;
  MarchingQuasiSteady& marching = mt.marching;
  QuasiSteady& jac = mt.jac;
  const TrimResult& r = mt.r;
  ASSERT_TRUE(r.converged);
  const Eigen::MatrixXd Mw = monodromy_warm(b, marching, heun, 200, r.warm, r.x0, 1e-6);
  const Eigen::MatrixXd Md = monodromy(b, jac, heun, 200, r.x0, 1e-6);
  const double big = Md.cwiseAbs().maxCoeff();
  EXPECT_LT((Mw - Md).cwiseAbs().maxCoeff(), 1e-4 * big) << Mw << "\n\n" << Md;
}

// The scaled residual (docs/flight.md §6.1) reads as a fraction of the weight for every insect:
// from the trimmed hover, a weight 2 % heavier sinks the insect by w(T) - w0 = 0.02 gT at most
// (free fall of the imbalance; the flow's heave damping can only take from it), and the damping
// over one wingbeat takes less than a tenth for both insects (the heave mode's time constant is
// many wingbeats; measured 2.2 % hawkmoth, 1.3 % dronefly); the mean sink over the wingbeat,
// the drift component, likewise. Unscaled, the two insects' residuals differ by the ratio of
// their gT, nine; a scale off by a factor fails either bound. (The pitch scales, m g T/I_yy, are
// not checked here: a pure moment imbalance has no knob in the insect file.)
TEST(Trim, ScaledResidualIsTheImbalanceAsAFractionOfTheWeight) {
  for (const std::string name : {"hawkmoth", "dronefly"}) {
    Insect ins = fixtures::insect(name);
    QuasiSteady qs(ins, fixtures::qs_params(name));
    const SimOptions rk4{Integrator::RK4, 0, 1};
    TrimResult r = trim(ins, qs, rk4, 200, {});
    ASSERT_TRUE(r.converged) << name;
    const double sw = residual_scale(ins)(1);
    EXPECT_NEAR(sw, ins.g * ins.T, 1e-15) << name;
    ins.g *= 1.02;
    const Period p = fly_period(ins, qs, rk4, 200, r.x0);
    const double rw = (p.x1.v.z() - r.x0.v.z()) / sw;
    EXPECT_LE(rw, 0.02 * (1 + 1e-9)) << name;
    EXPECT_GT(rw, 0.02 * 0.9) << name;
    // the mean sink over the wingbeat, ∫ εg t dt / T = εgT/2 at most: the drift's scale
    const double rz = (p.x1.x.z() - r.x0.x.z()) / ins.T / residual_scale(ins)(5);
    EXPECT_LE(rz, 0.02 * (1 + 1e-6)) << name;   // the trimmed orbit's own drift is 1e-10
    EXPECT_GT(rz, 0.02 * 0.9) << name;
  }
}
