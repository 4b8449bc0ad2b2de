#pragma once
// The verification grids of meshgen/ as flow blocks with their boundary conditions: the
// overset test cases (a stretched background, a sphere and a cylinder O-grid) and the case
// reader's `sphere` and `cylinder` block types. The outer face of an O-grid is Dirichlet: with
// an overset face marked there its node layers are receivers.
#include <array>
#include <string>

#include "flow/block.hpp"
#include "meshgen/boxes.hpp"

namespace flapsim::flow {

// meshgen::cylinder_ogrid: periodic azimuth, wall (or Dirichlet) at j = 0, symmetry ends.
Block cylinder_block(int ni, int nj, int nk, double r0, double r1, double z0, double z1, bool wall = true, double ratio = 1.1,
                     const std::string& file = "test");

// meshgen::plate_ogrid: periodic azimuth, a slit at j = 0 (all of it interior flow), `outer`
// at j = nj − 1 and at the ends k = 0, nk − 1.
Block plate_block(int ni, int nj, int nk, double a, double mu1, double z0, double z1, Bc outer, const std::string& file = "test");

// meshgen::sphere: periodic azimuth, wall (or Dirichlet) at j = 0, axis faces at the poles
// k = 0, nk − 1.
Block sphere_block(const meshgen::SphereSpec& s, bool wall = true, const std::string& file = "test");

// meshgen::box clustered towards both ends in x and y (tanh strength `cluster`), Dirichlet
// faces (boundary nodes hold their values), symmetry planes in z when symmetric_z.
Block background_block(std::array<int, 3> n, std::array<double, 3> lo, std::array<double, 3> hi, double cluster, bool symmetric_z,
                       const std::string& file = "test");

}  // namespace flapsim::flow
