#pragma once
// O-H wing grids in the wing frame (planform.hpp for the frame and unit).
//
// Index convention (0-based; the j = 1 is j = 0 here):
//   i around the section, from the trailing edge over the +y_w side to the leading edge
//     (i = (ni − 1)/2) and back under the −y_w side; the O is cut at the trailing edge and
//     i = 0 and i = ni − 1 are the same points (ni − 1 distinct points, ni odd);
//   j wall-normal, j = 0 on the wall, j = nj − 1 on the outer boundary (outer_distance from
//     the surface in every section plane);
//   k spanwise, x_w increasing: root extension, root station k_root, wing, tip station k_tip,
//     tip extension. Outside k_root..k_tip the section is a zero-thickness sheet with the
//     root/tip chord; there the j = 0 points i and ni − 1 − i coincide exactly (a slit).
// (r_i × r_j)·r_k > 0: right-handed, positive Jacobian. The k surfaces are the planes
// x_w = const except near the wall, where the j-lines lean along the 3-D surface normal (the
// leading and trailing edges are swept) within a few tilt_decay of the wall.
//
// Section: flat plate of thickness t with semicircular leading and trailing edges (radius
// t/2); near root and tip the half-thickness falls to zero on an elliptic profile over
// `tip_rounding`, so the wall closes onto the sheet smoothly.
//
// Each section grid starts algebraically (wall normals near the wall blended into straight
// lines towards the outer boundary, points placed by arc length with the geometric layer law
// of the first layer and the line's own length) and is then smoothed by the elliptic system
//   α (r_ξξ + φ r_ξ) − 2β r_ξη + γ (r_ηη + ψ r_η) = 0
// (docs/numerics.md §11.1–11.3): background φ, ψ are those the algebraic grid satisfies exactly,
// filtered along i (keeps its layer distribution, removes its kinks), plus wall terms
// decaying as e^{−a j}, driven each iteration towards the values that make the wall lines
// orthogonal with the prescribed first-layer height (Sorenson/GRAPE control). Finally the
// points of each smoothed j-line are re-placed along it by the same law (the smoothing keeps
// the lines' shapes, not the layer ratios along them), so the wall-normal ratio is the law's.
#include <string>
#include <vector>

#include "kernels/grid.hpp"
#include "meshgen/planform.hpp"
#include "meshgen/quality.hpp"

namespace flapsim::meshgen {

struct WingGridSpec {
  int ni = 73, nj = 50, nk = 45;
  double first_layer = 0.001;      // wall-normal height of the first layer (c)
  double outer_distance = 2.6;     // outer boundary distance from the surface (c)
  double thickness = 0.03;         // plate thickness (c)
  double tip_rounding = 0.1;       // span over which the thickness closes at root and tip (c)
  double tip_extension = 2.6;      // sheet beyond the tip (c)
  double root_extension = 0.5;     // sheet beyond the root (c)
  double span_end_ratio = 0.4;     // spanwise spacing at the root and tip stations / the wing's mean
  double edge_spacing = 0.0025;    // i spacing at leading and trailing edges (c, at chord c)
  double outer_uniformity = 0.7;   // 0: outer points are the wall points' normal projections,
                                   // 1: equally spaced along the outer boundary
  double max_wall_ratio = 1.25;    // largest allowed wall-normal geometric ratio
  // elliptic smoothing
  bool smooth = true;
  int max_iterations = 5000;       // per section
  double tolerance = 1e-9;         // stop when the largest point move in a sweep is below (c)
  double decay = 0.25;             // a: wall-control terms decay as e^{−a j}
  double tilt_decay = 0.03;        // j-lines lean along the 3-D wall normal, fading as e^{−d/λ} (c)
  int filter_passes = 20;          // [1 2 1]/4 passes along i over the background control
  double filter_fade = 8.0;        // j_f: the filter acts with weight 1 − e^{−j/j_f}
  double control_relaxation = 0.03; // under-relaxation of the wall-control update
  double sor = 1.4;                // over-relaxation of the line sweeps
};

struct SmoothingReport {
  int sections = 0;
  int iterations_total = 0, iterations_max = 0;
  // largest normalised residual |L r|/(2(α + γ)) over all sections (c): of the starting
  // grids (algebraic, plus the previous section's correction) and at the end
  double residual_initial = 0;
  double residual_final = 0;
  bool converged = true;           // every section reached the tolerance
};

struct WingGrid {
  kernels::GridPoints grid;
  int k_root = 0, k_tip = 0;       // wall stations: j = 0 is wall for k_root <= k <= k_tip
  std::vector<double> x_stations;  // x_w of every k plane
  PlanformMoments planform;
  SmoothingReport smoothing;
  WallFace wall() const { return {k_root, k_tip, true}; }
};

// Half-thickness of the section at span station x (0 outside the wing and at its ends).
double half_thickness(const Planform& p, const WingGridSpec& s, double x);

// Spanwise stations (nk values): root extension, wing, tip extension; clustered towards root
// and tip. Sets k_root, k_tip.
std::vector<double> span_stations(const Planform& p, const WingGridSpec& s, int& k_root, int& k_tip);

// Throws std::invalid_argument for impossible parameters (the case reader checks first and
// names the key; see mesh_case.hpp), RunError if the smoothing diverges.
WingGrid wing_grid(const Planform& p, const WingGridSpec& s, std::string name = "wing");
// The wall's i spacing at the mean chord without clustering (half the reference section's
// perimeter over (ni − 1)/2 intervals): an edge_spacing at or above it clusters nothing.
double unclustered_edge_spacing(const WingGridSpec& s);

}  // namespace flapsim::meshgen
