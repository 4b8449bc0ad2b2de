#pragma once
// Overset verification grids: a stretched Cartesian background, a spherical O-grid and a cylindrical O-grid
// (i azimuth, periodic, clockwise seen from +z so the grid is right-handed; j radial, wall at
// j = 0, geometric layers of ratio `ratio`; k axial, symmetry planes) whose axis is z: an
// extruded 2-D body, so hole cutting, fringes and loads are checked in 3-D at little cost.
#include <cmath>
#include <numbers>
#include <vector>

#include "flow/block.hpp"
#include "meshgen/boxes.hpp"

namespace flapsim::graph {

inline kernels::GridPoints cylinder_ogrid(int ni, int nj, int nk, double r0, double r1, double z0, double z1, double ratio = 1.1) {
  kernels::GridPoints g("cylinder", ni, nj, nk);
  double sum = 0;
  for (int j = 0; j < nj - 1; ++j) sum += std::pow(ratio, j);
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j) {
      double acc = 0;
      for (int m = 0; m < j; ++m) acc += std::pow(ratio, m);
      const double r = r0 + (r1 - r0) * acc / sum;
      for (int i = 0; i < ni; ++i) {
        double th = -2 * std::numbers::pi * double(i % (ni - 1)) / double(ni - 1);   // clockwise: right-handed with z up
        g.set(i, j, k, {r * std::cos(th), r * std::sin(th), z0 + (z1 - z0) * k / double(nk - 1)});
      }
    }
  return g;
}

inline flow::Block cylinder_block(int ni, int nj, int nk, double r0, double r1, double z0, double z1, bool wall = true,
                            double ratio = 1.1, const std::string& file = "test") {
  std::array<flow::FaceBc, 6> bc;
  bc[0].type = bc[1].type = flow::bc_kind("periodic");
  bc[2].type = wall ? flow::bc_kind("wall") : flow::bc_kind("dirichlet");
  bc[3].type = flow::bc_kind("dirichlet");   // overset face: receivers
  bc[4].type = bc[5].type = flow::bc_kind("symmetry");
  return flow::make_block(cylinder_ogrid(ni, nj, nk, r0, r1, z0, z1, ratio), bc, file);
}

// Spherical O-grid (meshgen::sphere: i azimuth about x, periodic; j radial, wall at j = 0; k
// polar angle) with axis faces at the poles k = 0, nk − 1 and an overset (Dirichlet) outer face.
inline flow::Block sphere_block(const meshgen::SphereSpec& s, bool wall = true, const std::string& file = "test") {
  std::array<flow::FaceBc, 6> bc;
  bc[0].type = bc[1].type = flow::bc_kind("periodic");
  bc[2].type = wall ? flow::bc_kind("wall") : flow::bc_kind("dirichlet");
  bc[3].type = flow::bc_kind("dirichlet");   // overset face: receivers
  bc[4].type = bc[5].type = flow::bc_kind("axis");
  return flow::make_block(meshgen::sphere(s), bc, file);
}

inline flow::Block background_block(std::array<int, 3> n, std::array<double, 3> lo, std::array<double, 3> hi, double cluster,
                                     bool symmetric_z, const std::string& file = "test") {
  meshgen::BoxSpec s;
  s.n = n;
  s.lo = lo;
  s.hi = hi;
  s.cluster = {cluster, cluster, 0.0};
  std::array<flow::FaceBc, 6> bc;   // Dirichlet: boundary nodes hold their values
  if (symmetric_z) bc[4].type = bc[5].type = flow::bc_kind("symmetry");
  return flow::make_block(meshgen::box(s, "background"), bc, file);
}

// Node coordinates on [lo, hi]: uniform spacing h over [core_lo, core_hi], then spacings
// growing by `ratio` per cell outwards, the last cell clipped to end exactly at lo / hi.
inline std::vector<double> stretched_axis(double lo, double core_lo, double core_hi, double hi, double h, double ratio) {
  std::vector<double> up, down;
  const int nc = std::max(1, int(std::lround((core_hi - core_lo) / h)));
  for (int m = 0; m <= nc; ++m) up.push_back(core_lo + (core_hi - core_lo) * m / nc);
  const double hc = (core_hi - core_lo) / nc;
  for (double x = core_hi, d = hc * ratio; x < hi - 1e-12;) {
    x = (hi - x < 1.5 * d) ? hi : x + d;   // no sliver cell at the end
    up.push_back(x);
    d *= ratio;
  }
  for (double x = core_lo, d = hc * ratio; x > lo + 1e-12;) {
    x = (x - lo < 1.5 * d) ? lo : x - d;
    down.push_back(x);
    d *= ratio;
  }
  std::vector<double> a(down.rbegin(), down.rend());
  a.insert(a.end(), up.begin(), up.end());
  return a;
}

// Cartesian background of per-axis coordinates (i, j, k = x, y, z).
inline kernels::GridPoints axes_grid(const std::array<std::vector<double>, 3>& ax, std::string name) {
  kernels::GridPoints g(std::move(name), int(ax[0].size()), int(ax[1].size()), int(ax[2].size()));
  for (int k = 0; k < g.nk; ++k)
    for (int j = 0; j < g.nj; ++j)
      for (int i = 0; i < g.ni; ++i) g.set(i, j, k, {ax[0][std::size_t(i)], ax[1][std::size_t(j)], ax[2][std::size_t(k)]});
  return g;
}

}  // namespace flapsim::graph
