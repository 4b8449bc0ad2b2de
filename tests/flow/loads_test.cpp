// Wall loads over the solid part of a face (flow/loads.cpp): a wing's planform is the `wall`
// sub-face of its slit sheet, and only that part carries loads.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "flow/loads.hpp"
#include "meshgen/boxes.hpp"

namespace flapsim::flow {
namespace {

TEST(Loads, WallSubFaceOfASheetCarriesThePressureOverItsSpanOnly) {
  // A flat plate of chord 2a in y = 0, spanning z ∈ [0, 0.6] (meshgen::plate_ogrid, i around,
  // j normal, k spanwise), whose j = 0 face is a slit with a wall part over k ∈ [k0, k1]. With
  // p = 1 on the upper (+y) side of the face, 0 elsewhere, and the fluid at rest, the force is
  // F = −∫ p n dA = −(0, 2a (z_k1 − z_k0), 0) over the part alone (the whole face would give
  // twice that here). Tolerance: the node-centred area sum misses at most the end cell of the
  // chord at each edge, a(1 − cos(2π/nn)) each (cosine spacing), times the span.
  const int ni = 49, nj = 9, nk = 13, nn = ni - 1, k0 = 3, k1 = 9;
  const double a = 0.5, z1 = 0.6;
  std::array<FaceBc, 6> bc;
  bc[0].type = bc[1].type = bc_kind("periodic");
  bc[2].type = bc_kind("slit");
  bc[2].part = bc_kind("wall");
  bc[2].part_dir = 2;
  bc[2].part_lo = k0;
  bc[2].part_hi = k1;
  bc[3].type = bc[4].type = bc[5].type = bc_kind("dirichlet");
  Block b = make_block(meshgen::plate_ogrid(ni, nj, nk, a, 1.2, 0.0, z1), bc, "plate");
  for (int k = 0; k < b.L.nk; ++k)
    for (int i = nn / 2 + 1; i < nn; ++i) b.q[0][b.L.at(i, 0, k)] = 1.0;   // the upper side
  const Loads l = wall_loads(b, 100.0, {0, 0, 0});
  const double span = z1 * (k1 - k0) / double(nk - 1);
  const double tol = 2 * a * (1 - std::cos(2 * std::numbers::pi / nn)) * span;
  EXPECT_NEAR(l.force_p[1], -2 * a * span, tol);
  EXPECT_NEAR(l.force_p[0], 0.0, 1e-12);
  EXPECT_NEAR(l.force_p[2], 0.0, 1e-12);
  EXPECT_NEAR(l.force_v[1], 0.0, 1e-12);   // fluid at rest: no shear
}

}  // namespace
}  // namespace flapsim::flow
