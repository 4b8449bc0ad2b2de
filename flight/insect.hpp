#pragma once
// A model insect: a rigid body carrying N rigid wings whose motion relative to the body is
// prescribed. Read from an insect file (cases/insects/*.toml, SI units / mm / mg as the keys
// say) and stored non-dimensionally (docs/conventions.md "Units": length c, velocity U = 2Φ n r2, time c/U,
// mass ½ρSc, inertia ½ρSc³, with S the area of the wing pair).
//
// Body frame (docs/flight.md §1): origin at the CM of the wingless body, x_b forward and
// horizontal at the hover attitude (so the long axis is at the body angle χ above x_b),
// y_b right, z_b down.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "common/case.hpp"
#include "flight/kinematics.hpp"

namespace flapsim::flight {

// Dimensional reference values (SI) and the non-dimensional units built from them.
struct Reference {
  double c = 0;     // mean chord of one wing (m)
  double U = 0;     // 2 Φ n r2 (m/s)
  double S = 0;     // area of the wing pair (m²)
  double rho = 0;   // air density (kg/m³)
  double nu = 0;    // kinematic viscosity from Re = U c / nu (m²/s)
  double n = 0;     // wingbeat frequency (Hz)
  double g = 0;     // gravity (m/s²)
  double Re = 0;
  double time() const { return c / U; }
  double mass() const { return 0.5 * rho * S * c; }
  double force() const { return 0.5 * rho * U * U * S; }
  double moment() const { return force() * c; }
};

// Chord distribution: Ellington's beta distribution (docs/flight.md §8.2) matching r2/R;
// the feathering axis (x_w) lies x0 of the local chord behind the leading edge.
struct Planform {
  double R = 0;      // span (c)
  double x0 = 0.25;  // feathering axis, fraction of the local chord from the LE
  double cbar = 1;    // mean chord of this wing (c)
  double p = 1, q = 1;
  double chord(double r) const;   // local chord (c) at span r (c) from the root
};

struct Wing {
  std::string name;
  bool left = false;
  Vec3 hinge;              // root position in body axes (c)
  double m = 0;            // mass
  Vec3 rho;                // CM relative to the root, wing axes (c)
  Mat3 J;                  // inertia about its own CM, wing axes
  Planform plan;
  double beta = 0;         // stroke-plane angle (rad), > 0 front of the plane lower
  std::shared_ptr<AngleLaw> law;
  double start_ramp = 0;   // t_r (c/U) of the start from rest (ramp_from_rest); 0: impulsive
  StrokeAngles angles(double t) const { return ramp_from_rest(*law, t, start_ramp); }
  WingPose pose(double t) const { return wing_pose(angles(t), beta, left); }
};

// Copies share their angle laws (set_trim_params on a copy changes the original's wings too):
// read a fresh insect for an independent one.
struct Insect {
  std::string name, file;
  Reference ref;
  double T = 0;            // wingbeat period (c/U)
  double g = 0;            // g c / U²
  double m_body = 0;
  Mat3 I_body;             // about the body CM, body axes
  std::vector<Wing> wings;

  double mass() const;                       // body + wings
  std::vector<double> breakpoints() const;   // non-smooth instants of the wing motion in [0, T)
  // The parameters trim adjusts, on every wing that follows the Liang & Sun law.
  bool has_liang_sun() const;
  struct Trim { double alpha_d, alpha_u, phi_mean; };   // rad
  Trim trim_params() const;
  void set_trim_params(const Trim& k);
  // Every wing starts from rest over t_r (c/U; flight.start_ramp), 0 for an impulsive start.
  void set_start_ramp(double t_r) {
    for (auto& w : wings) w.start_ramp = t_r;
  }
  double start_ramp() const { return wings.empty() ? 0 : wings.front().start_ramp; }
};

// Reads an insect file; InputError names file and key (unknown keys, non-positive-definite
// inertia, a kinematics table with gaps or not periodic). `set` replaces keys of the file first
// (key paths as Case::with takes them, e.g. "kinematics.frequency_hz"; a case's
// [flight.insect_set]), `where` names their source in messages.
Insect read_insect(const std::filesystem::path& file, const toml::table& set = {}, const std::string& where = "");
// A nested table of settings ([flight.insect_set.kinematics] frequency_hz = …, or the flat
// "kinematics.frequency_hz" = … written by `flapsim trim`) as flat key paths.
toml::table flat_key_paths(const toml::table& t);
// The insect tables inside an already-loaded case (the root section); used by read_insect and
// by tests that write an insect inline. Does not call check_all_used().
Insect parse_insect(const Section& root, const std::filesystem::path& dir, const std::string& file);

}  // namespace flapsim::flight
