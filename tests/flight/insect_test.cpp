// Insect files: Liang & Sun's Tables 1-3 turned into the non-dimensional model, and bad input.
#include <gtest/gtest.h>

#include <cmath>

#include "flight/eom.hpp"
#include "tests/flight/helpers.hpp"

using namespace flapsim;
using namespace flapsim::flight;

TEST(Insect, HawkmothReferenceValuesFollowFromTheTables) {
  Insect h = fixtures::insect("hawkmoth");
  // U = 2 Φ n r2 with Φ = 114.4°, n = 26.1 Hz, r2 = 0.51 x 48.5 mm.
  const double U = 2 * 114.4 * deg * 26.1 * 0.51 * 48.5e-3;
  EXPECT_NEAR(h.ref.U, U, 1e-12);
  EXPECT_NEAR(h.ref.c, 18.37e-3, 1e-12);
  EXPECT_NEAR(h.ref.S, 2 * 890.9e-6, 1e-15);
  // Re = 3315 must imply the viscosity of air (1.4-1.6e-5 m²/s) if U and c are right.
  EXPECT_GT(h.ref.nu, 1.3e-5);
  EXPECT_LT(h.ref.nu, 1.7e-5);
  // Weight over ½ρU²S: the hover lift coefficient, 1.5-2.5 for these insects (docs/flight.md §5).
  const double CW = h.mass() * h.g;
  EXPECT_GT(CW, 1.5);
  EXPECT_LT(CW, 2.5);
  EXPECT_NEAR(h.mass() * h.ref.mass(), (1485.0 + 2 * 46.82) * 1e-6, 1e-12);
  EXPECT_EQ(h.wings.size(), 2u);
  EXPECT_NEAR(h.wings[0].hinge.y(), -h.wings[1].hinge.y(), 1e-15);
  EXPECT_GT(h.wings[0].hinge.y(), 0);
  EXPECT_LT(h.wings[0].hinge.z(), 0);   // wing root above the body CM
}

TEST(Insect, DroneflyWeightCoefficientIsPlausible) {
  Insect d = fixtures::insect("dronefly");
  EXPECT_NEAR(d.ref.U, 2 * 107.1 * deg * 164 * 0.55 * 11.2e-3, 1e-12);
  EXPECT_GT(d.ref.nu, 1.3e-5);
  EXPECT_LT(d.ref.nu, 1.7e-5);
  EXPECT_GT(d.mass() * d.g, 1.2);
  EXPECT_LT(d.mass() * d.g, 2.5);
}

TEST(Insect, PlanformChordIntegratesToTheMeanChordAndMatchesR2) {
  Insect h = fixtures::insect("hawkmoth");
  const Planform& p = h.wings[0].plan;
  double a = 0, m2 = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    double r = (i + 0.5) / n * p.R, c = p.chord(r), dr = p.R / n;
    a += c * dr;
    m2 += c * r * r * dr;
  }
  EXPECT_NEAR(a / p.R, 1.0, 1e-3);                          // mean chord = c
  EXPECT_NEAR(std::sqrt(m2 / a) / p.R, 0.51, 2e-3);          // r2/R of Table 2
}

TEST(Insect, UnknownKeyNonPositiveInertiaAndUnknownLawAreInputErrors) {
  auto base = [](const std::string& body_extra, const std::string& law) {
    return "[kinematics]\nlaw = \"" + law + "\"\nfrequency_hz = 26\nstroke_amplitude_deg = 100\n"
           "[body]\nmass_mg = 1000\nlength_mm = 40\nl1_over_lb = 0.2\nIx = 1e-7\nIy = 1e-7\nIz = 1e-7\n" +
           body_extra + "[[wing]]\nmass_mg = 40\nlength_mm = 48\narea_mm2 = 880\nIx = 1e-9\nIy = 2e-8\nIz = 1.9e-8\n"
           "cm_mm = [17, 0, 0]\n";
  };
  auto err = [](const std::string& text) -> InputError {
    try {
      Case c = Case::from_string(text, "bad.toml");
      parse_insect(c.root(), ".", "bad.toml");
      c.check_all_used();
    } catch (const InputError& e) {
      return e;
    }
    ADD_FAILURE() << "accepted:\n" << text;
    return InputError("", "", "");
  };
  EXPECT_EQ(err(base("Ixx = 3\n", "liang-sun")).key, "body.Ixx");
  EXPECT_EQ(err(base("Ixz = 2e-7\n", "liang-sun")).key, "body.Ixz");   // I_x I_z < I_xz²
  EXPECT_EQ(err(base("", "sinusoid")).key, "kinematics.law");
  // A second wing of the same name (issue 12): its output would overwrite the first's.
  const std::string wing = "[[wing]]\nname = \"fore\"\nmass_mg = 40\nlength_mm = 48\narea_mm2 = 880\nIx = 1e-9\nIy = 2e-8\nIz = 1.9e-8\ncm_mm = [17, 0, 0]\n";
  const InputError dup = err(base("", "liang-sun") + wing + wing);
  EXPECT_EQ(dup.key, "wing[2].name") << dup.what();
  EXPECT_NE(std::string(dup.what()).find("fore_right"), std::string::npos) << dup.what();
}

// law = "fourier" in an insect file gives the series in degrees (a0 without the ½).
TEST(Insect, FourierKinematicsReadFromTheFile) {
  Case c = Case::from_string(R"([kinematics]
law = "fourier"
frequency_hz = 26
stroke_amplitude_deg = 100
phi_deg = [10, 50, 5]
theta_deg = [0, 0, 3]
psi_deg = [90, 0, -40]
[body]
mass_mg = 1000
length_mm = 40
l1_over_lb = 0.2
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
)", "fourier.toml");
  Insect ins = parse_insect(c.root(), ".", "fourier.toml");
  EXPECT_NO_THROW(c.check_all_used());
  const double T = ins.T, t = 0.3 * T, w = 2 * kPi / T;
  StrokeAngles a = ins.wings[0].law->at(t);
  EXPECT_NEAR(a.phi.v, (10 + 50 * std::cos(w * t) + 5 * std::sin(w * t)) * deg, 1e-14);
  EXPECT_NEAR(a.theta.v, 3 * std::sin(w * t) * deg, 1e-14);
  EXPECT_NEAR(a.psi.d, -40 * w * std::cos(w * t) * deg, 1e-12);
  EXPECT_FALSE(ins.has_liang_sun());
}
