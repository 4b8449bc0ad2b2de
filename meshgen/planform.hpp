#pragma once
// Wing planforms and sections in the wing frame (x_w along the span from the root hinge to
// the tip, z_w along the chord towards the trailing edge, y_w normal to the wing; unit: the
// mean chord c = S/R, so a planform's area is S/c² = R/c).
//
// Built-in planforms of the model insects of Liang & Sun 2013, Table 2 (one wing):
//   hawkmoth: R = 48.5 mm, c = 18.37 mm, S = 890.9 mm², r2/R = 0.51
//   dronefly: R = 11.2 mm, c = 2.98 mm,  S = 33.34 mm², r2/R = 0.55
// The outline is a shifted beta distribution of chord (docs/flight.md §8.2 after
// Ellington 1984, shifted so root and tip chords stay finite for the O-H grid):
//   c(r̂)/c̄ = A (r̂ + a)^(p−1) (1 + b − r̂)^(q−1),  r̂ = x_w/R ∈ [0, 1],
// with A, p, q solved so that ∫ĉ dr̂ = 1 (area), ∫r̂²ĉ dr̂ = (r2/R)² (second moment) and
// ∫r̂ĉ dr̂ = r̂1 from Ellington's relation r̂2 = 0.929 r̂1^0.732. The leading edge is at
// z_w = −x̂0 c(r), the trailing edge at (1 − x̂0) c(r) (x̂0: the pitch-axis fraction).
#include <filesystem>
#include <string>
#include <vector>

namespace flapsim::meshgen {

struct PlanformMoments {
  double R = 0, c = 0, S = 0, r2_over_R = 0;   // in c units (c = S/R of the planform)
};

// Leading and trailing edges z_le(x) < z_te(x) for x_root <= x <= x_tip, a monotone cubic
// (Fritsch–Carlson) through tabulated stations: C¹, no overshoot between stations.
class Planform {
 public:
  Planform() = default;
  Planform(std::string name, std::vector<double> x, std::vector<double> le, std::vector<double> te);
  const std::string& name() const { return name_; }
  double x_root() const { return x_.front(); }
  double x_tip() const { return x_.back(); }
  // Edges at x (clamped to the root and tip stations).
  double z_le(double x) const;
  double z_te(double x) const;
  double chord(double x) const { return z_te(x) - z_le(x); }
  PlanformMoments moments() const;        // R = x_tip (wing length from the root hinge)
  const std::vector<double>& stations() const { return x_; }

 private:
  std::string name_;
  std::vector<double> x_, le_, te_, dle_, dte_;
};

struct BetaPlanformSpec {
  std::string name = "beta";
  double R = 2.64;            // wing length (c)
  double r2_over_R = 0.51;    // radius of the second moment of area over R
  double pitch_axis = 0.25;   // x̂0: chord fraction of the x_w axis behind the leading edge
  double root_shift = 0.05;   // a: keeps the root chord finite
  double tip_shift = 0.05;    // b: keeps the tip chord finite
  int stations = 401;         // tabulation of the analytic chord law
};

// The shifted beta law above, scaled so that S = R (mean chord 1).
// Throws std::invalid_argument if no beta law has that second moment.
Planform beta_planform(const BetaPlanformSpec& spec);

// Built-in model insects (Table 2): "hawkmoth", "dronefly"; throws std::out_of_range else.
BetaPlanformSpec builtin_planform(const std::string& name);
// Table 2 values in SI-like units for reports and tests: R [mm], c [mm], S [mm²], r2/R.
struct Table2Wing { double R_mm, c_mm, S_mm2, r2_over_R; };
Table2Wing table2(const std::string& name);

// A user outline: CSV with a header row and columns r, z_le, z_te (any one length unit; r
// from the root hinge, increasing; z towards the trailing edge). Scaled to c = S/R. Errors
// are InputError naming `case_file` and `key`, and the row.
Planform outline_planform(const std::filesystem::path& csv, const std::string& case_file,
                          const std::string& key);

}  // namespace flapsim::meshgen
