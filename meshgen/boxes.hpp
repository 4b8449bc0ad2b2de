#pragma once
// Verification grids: uniform / stretched / curved boxes (manufactured solutions, cavity,
// Taylor-Green), Cartesian backgrounds of per-axis coordinates, and the sphere and cylinder
// O-grids of the overset verifications. All are right-handed (positive Jacobian) by construction.
#include <array>
#include <string>
#include <vector>

#include "kernels/grid.hpp"

namespace flapsim::meshgen {

// Point distribution on [0, 1] with n points: uniform when beta == 0, otherwise clustered to
// both ends by a tanh law of strength beta (Vinokur-type two-sided stretching).
double stretch01(double s, double beta);

struct BoxSpec {
  std::array<int, 3> n{17, 17, 17};              // points per direction
  std::array<double, 3> lo{0, 0, 0}, hi{1, 1, 1};
  std::array<double, 3> cluster{0, 0, 0};        // two-sided tanh clustering strength per axis
  double wave = 0.0;       // curvature: amplitude (fraction of the box size) of sinusoidal
                           // displacement of interior points; 0 gives a Cartesian grid
};

// Box grid; with wave != 0 every grid line is curved and cells are non-orthogonal:
// x += wave·Lx·sin(π s_y)·sin(π s_z)·sin(2π s_x)-type terms that vanish on the faces.
kernels::GridPoints box(const BoxSpec& spec, std::string name = "box");

}  // namespace flapsim::meshgen

namespace flapsim::meshgen {

// Spherical O-grid around a sphere of diameter D (the length unit) centred at the origin, for
// uniform flow along +x. i: azimuth about the x axis (periodic; i = 0 and i = ni − 1 are the
// same points), j: radial, j = 0 on the sphere, geometric layers from `first_layer` out to
// `outer_radius` (measured from the centre, in D), k: polar angle from the upstream pole
// (θ = 0 on −x) to the downstream pole (θ = π on +x). The poles k = 0 and k = nk − 1 are
// collapsed axis lines (all i coincide): a solver needs an axis treatment there (graph: the
// `axis` BC, docs/numerics.md "Axis").
// Right-handed: (r_i × r_j)·r_k > 0 in every cell.
struct SphereSpec {
  int ni = 33, nj = 65, nk = 33;
  double first_layer = 0.01;    // radial height of the first layer (D)
  double outer_radius = 20.0;   // outer boundary radius from the centre (D)
};

kernels::GridPoints sphere(const SphereSpec& spec, std::string name = "sphere");

}  // namespace flapsim::meshgen

namespace flapsim::meshgen {

// Node coordinates on [lo, hi]: uniform spacing h over [core_lo, core_hi], then spacings
// growing by `ratio` per cell outwards, the last cell clipped to end exactly at lo / hi.
std::vector<double> stretched_axis(double lo, double core_lo, double core_hi, double hi, double h, double ratio);

// Cartesian grid of per-axis coordinates (i, j, k = x, y, z): a stretched background.
kernels::GridPoints axes_grid(const std::array<std::vector<double>, 3>& ax, std::string name);

// Cylindrical O-grid whose axis is z: i azimuth, periodic, clockwise seen from +z so the grid
// is right-handed; j radial from r0 (the wall) to r1 in geometric layers of ratio `ratio`; k
// axial from z0 to z1. An extruded 2-D body, so hole cutting, fringes and loads are checked in
// 3-D at little cost.
kernels::GridPoints cylinder_ogrid(int ni, int nj, int nk, double r0, double r1, double z0, double z1, double ratio = 1.1);

// O-grid around a flat plate of zero thickness (the slit test grid, docs/numerics.md "Slit"),
// extruded along z: elliptic coordinates x = a cosh μ cos θ, y = a sinh μ sin θ, μ from 0 (the
// plate −a ≤ x ≤ a, y = 0) to mu1 in nj points, θ clockwise in ni points (the last repeats the
// first), z from z0 to z1 in nk points. On j = 0 the nodes i and ni − 1 − i coincide exactly; the
// plate's edges i = 0 and (ni − 1)/2 (ni odd) are the map's branch points.
kernels::GridPoints plate_ogrid(int ni, int nj, int nk, double a, double mu1, double z0, double z1);

}  // namespace flapsim::meshgen
