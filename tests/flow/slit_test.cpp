// Zero-thickness sheets (docs/numerics.md, "Slit"): the slit row makes the coincident j = 0
// nodes of an O-grid around a sheet one interior point.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/case.hpp"
#include "common/error.hpp"
#include "flow/bc.hpp"
#include "flow/verification_blocks.hpp"
#include "meshgen/mesh_case.hpp"
#include "tests/flow/free_stream.hpp"
#include "tests/flow/manufactured_solution.hpp"

namespace flapsim::flow {
namespace {

Block plate(int ni, int nj, int nk) { return plate_block(ni, nj, nk, 0.5, 1.2, 0.0, 0.6, bc_kind("dirichlet"), "plate"); }

TEST(Slit, WithoutTheSlitRowThePlateGridIsRefused) {
  // The plate's edges are branch points (1/J = 0): as a wall face make_block refuses them, so
  // the test below is not accepting a grid any face kind would have taken.
  std::array<FaceBc, 6> bc;
  bc[0].type = bc[1].type = bc_kind("periodic");
  bc[2].type = bc_kind("wall");
  EXPECT_THROW(make_block(meshgen::plate_ogrid(25, 9, 5, 0.5, 1.2, 0.0, 0.6), bc, "plate"), InputError);
}

TEST(Slit, PlateGridMetricsFiniteAcrossTheSheet) {
  const Block b = plate(25, 9, 5);
  const int nn = b.L.ni;   // 24 distinct points around
  ASSERT_EQ(b.fold[2], 0);
  EXPECT_EQ(b.lo[1], 0);   // the sheet's nodes are solved
  for (int k = 0; k < b.L.nk; ++k)
    for (int i = 0; i < nn; ++i) {
      const long o = b.L.at(i, 0, k);
      const bool end = i == 0 || i == nn / 2;
      EXPECT_EQ(b.fixed.at(std::size_t(o)), end ? 1 : 0) << i << " " << k;
      if (end) {
        EXPECT_EQ(b.geo[1][o], 0.0);
        continue;
      }
      // away from the ends 1/J is that of the interior (r_η central across the cut): the
      // elliptic map's J⁻¹ = a²(sinh²μ + sin²θ)·Δμ·Δθ·Δz, here sinh μ = 0
      const double th = 2 * std::acos(-1.0) * i / nn, dmu = 1.2 / 8, dz = 0.6 / 4;
      const double exact = 0.25 * std::sin(th) * std::sin(th) * dmu * (2 * std::acos(-1.0) / nn) * dz;
      EXPECT_NEAR(b.geo[1][o], exact, 0.05 * exact) << i;
      // the ghost layer below is the mirror's first layer, S^ξ and S^η reversed
      const long og = b.L.at(i, -1, k), om = b.L.at(nn - i, 1, k);
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(b.Sb[3 + c][og], -b.Sb[3 + c][om]);
        EXPECT_EQ(b.Sb[6 + c][og], b.Sb[6 + c][om]);
      }
    }
}

TEST(Slit, FreeStreamPreservedOnMovingPlateGrid) {
  FlowParams prm;
  prm.re = 100;
  prm.beta = 10;
  PrescribedMotion m;
  m.velocity = {0.3, -0.2, 0.1};
  m.omega = {0.4, 0.7, -1.1};
  m.center = {0.1, 0.0, -0.1};
  const auto d = test::free_stream_drift(plate(33, 13, 7), prm, m, 0.3, {1.0, 0.5, -0.25}, 4);
  EXPECT_LE(d.worst, 1e-12);   // round-off: the metric identity holds across the cut
  EXPECT_GT(d.travelled, 0.05);
}

// Largest |R*|·J (the pointwise truncation error of the steady momentum equations, R* of the
// exact solution with its forcing) over the sheet's nodes (j = 0) and over interior nodes
// (j = 3), in the middle of the sheet.
std::array<double, 2> truncation(int ni, int nj, int nk) {
  Block b = plate_block(ni, nj, nk, 0.5, 1.0, 0.1, 0.7, bc_kind("dirichlet"), "plate");
  FlowParams prm;
  prm.re = 10;
  FlowSolver s(std::move(b), prm, FarState{}, PrescribedMotion{}, 1);
  s.set_field(testing_mms::exact);
  s.set_source([&](double x, double y, double z) { return testing_mms::forcing(x, y, z, prm.re); });
  Block& B = s.block();
  apply_bcs(B, prm, FarState{});
  residual<kernels::arch>(B, prm, TimeTerm{});
  std::array<double, 2> e{0, 0};
  for (int k = 1; k < B.L.nk - 1; ++k)
    for (int j : {0, 3})
      for (int i = 0; i < B.L.ni; ++i) {
        const long o = B.L.at(i, j, k);
        // the middle of the sheet: near its ends (branch points, J → ∞) R*·J is no measure
        if (!B.solved_node(o) || std::fabs(B.x[0][o]) > 0.3) continue;
        for (int c = 1; c < 4; ++c) e[j == 0 ? 0 : 1] = std::max(e[j == 0 ? 0 : 1], std::fabs(B.res[c][o]) * B.geo[0][o]);
      }
  return e;
}

TEST(SlitVerify, TruncationErrorOnTheSheetAsInTheInterior) {
  // The sheet's nodes have the interior stencil across the cut, so their truncation error is
  // the interior's and falls with it; a one-sided or opened sheet would leave an O(1) error
  // there. (On this grid the pointwise measure falls at first order in the interior too,
  // 0.51 -> 0.24: it is the node scheme's on a stretched grid, not the slit's; the solution
  // error's order on a slit grid is not measured yet.)
  const auto c = truncation(49, 17, 9), f = truncation(97, 33, 17);
  std::printf("sheet %.3e -> %.3e, interior %.3e -> %.3e\n", c[0], f[0], c[1], f[1]);
  EXPECT_LT(f[0], 0.6 * c[0]);
  EXPECT_LT(c[0], 1.5 * c[1]);
  EXPECT_LT(f[0], 1.5 * f[1]);
}

// The hawkmoth g1 wing grids as meshgen generates them, j = 0 a slit with the planform a sub-face.
std::vector<Block> hover_g1_wings(Bc planform) {
  const Case c = Case::load(std::string(FLAPSIM_SOURCE_DIR) + "/cases/hawkmoth/hover-g1.toml");
  const meshgen::GridSystem gs = meshgen::build_grid_system(meshgen::read_mesh_case(c));
  std::vector<Block> wings;
  for (const auto& mb : gs.blocks) {
    if (mb.axes) continue;
    std::array<FaceBc, 6> bc;
    bc[0].type = bc[1].type = bc_kind("periodic");
    bc[2].type = bc_kind("slit");
    bc[2].part = planform;
    bc[2].part_dir = 2;
    bc[2].part_lo = mb.wall.k0;
    bc[2].part_hi = mb.wall.k1;
    wings.push_back(make_block(mb.grid, bc, "hover-g1"));   // before the slit row: InputError (1/J = 0)
    const Block& b = wings.back();
    EXPECT_EQ(b.lo[1], 0);
    EXPECT_EQ(b.fixed.at(std::size_t(b.L.at(3, 0, mb.wall.k0))), 1);       // the planform is set by its row
    EXPECT_EQ(b.fixed.at(std::size_t(b.L.at(3, 0, mb.wall.k0 - 1))), 0);   // the sheet is solved
    EXPECT_EQ(b.fixed.at(std::size_t(b.L.at(0, 0, mb.wall.k1 + 1))), 1);   // a sheet end
  }
  return wings;
}

TEST(Slit, HoverG1WingGridAcceptedWithItsSheets) { EXPECT_EQ(hover_g1_wings(bc_kind("wall")).size(), 2u); }

// Uniform flow on the moving wing grid with the planform held (Dirichlet). The sheet's
// nodes next to the zero-thickness root and tip stations read those rows' coordinate ghosts
// through their cross metrics; extrapolated there (the wall's ghost rule) they broke Σ δ S = 0
// at k_root − 1 and k_tip + 1 by 4 % and the flow drifted by 0.02. Free stream is exact for the
// discrete scheme when the identity holds, so the drift is round-off (the plate's bound).
TEST(SlitVerify, FreeStreamOnHoverG1WingGrid) {
  for (Block& b : hover_g1_wings(bc_kind("dirichlet"))) {
    const std::string name = b.name;
    PrescribedMotion m;
    m.velocity = {0.3, -0.2, 0.1};
    m.omega = {0.4, 0.7, -1.1};
    const auto d = test::free_stream_drift(std::move(b), FlowParams{}, m, 0.1, {0.4, -0.3, 0.2}, 2);
    std::printf("%s worst %.3e\n", name.c_str(), d.worst);
    EXPECT_LE(d.worst, 1e-12) << name;   // round-off, as on the plate grid
    EXPECT_GT(d.travelled, 0.01) << name;
  }
}

}  // namespace
}  // namespace flapsim::flow
