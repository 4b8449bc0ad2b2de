// Free-stream preservation on a spherical O-grid with axis faces at both poles (graph/bc.cpp
// axis BC, graph/block.cpp degenerate pole metrics): uniform flow oblique to the axis, the grid
// rotating and translating, must stay uniform to round-off (tolerance 1e-12, as
// FreeStreamVerify). It holds because the pole metrics S^j = S^k = 0 are the values the
// conservative formulas give there, so Σ δ S = 0 still holds next to the axis, and the ring
// mean of a uniform field is that field.
#include <cmath>

#include <gtest/gtest.h>

#include "flow/flow_solver.hpp"
#include "tests/flow/free_stream.hpp"
#include "flow/locate.hpp"
#include "graph/connectivity.hpp"
#include "flow/verification_blocks.hpp"

using namespace flapsim;
using namespace flapsim::graph;
using namespace flapsim::flow;

TEST(AxisVerify, UniformFlowStaysUniformOnARotatingSphereOGridWithAxisFaces) {
  meshgen::SphereSpec ss;
  ss.ni = 17; ss.nj = 11; ss.nk = 15;
  ss.first_layer = 0.03;
  ss.outer_radius = 2.0;
  FlowParams prm;
  prm.re = 100;
  PrescribedMotion m;
  m.velocity = {0.3, -0.2, 0.1};
  m.omega = {0.4, 0.7, -1.1};
  // Dirichlet sphere and outer faces
  const auto d = test::free_stream_drift(sphere_block(ss, false), prm, m, 0.3, {0.8, 0.5, -0.3}, 4);
  EXPECT_LE(d.worst, 1e-12);
  EXPECT_GT(d.travelled, 0.05);
}

TEST(AxisLocate, PointsOnThePoleLineAreFoundAndLinearFieldsInterpolatedExactly) {
  // Cells touching the axis are wedges (four corners collapsed onto two); donor search and the
  // Newton inversion must still find points on the axis itself (the wake centreline sampled for
  // the recirculation length) and interpolate a linear field exactly there.
  meshgen::SphereSpec ss;
  ss.ni = 17; ss.nj = 11; ss.nk = 15;
  ss.first_layer = 0.03;
  ss.outer_radius = 2.0;
  Block b = sphere_block(ss, true);
  DonorSearch ds(b);
  for (double x : {-1.7, -0.8, 0.61, 1.3}) {
    for (double off : {0.0, 1e-9, 0.013}) {
      const std::array<double, 3> p{x, off, 0.0};
      Donor d = ds.find(b, 0, p, nullptr, false);
      ASSERT_TRUE(d.found) << "x " << x << " offset " << off;
      CellHit h;
      h.found = true; h.i = d.i; h.j = d.j; h.k = d.k;
      for (int c = 0; c < 3; ++c) h.s[c] = d.s[c];
      std::vector<double> f(std::size_t(b.L.size));
      for (long o = 0; o < b.L.size; ++o) f[std::size_t(o)] = 2.0 + 0.5 * b.x[0][o] - 0.25 * b.x[1][o] + 0.75 * b.x[2][o];
      EXPECT_NEAR(interpolate(b.L, f.data(), h), 2.0 + 0.5 * x - 0.25 * off, 1e-9) << "x " << x << " offset " << off;
    }
  }
}
