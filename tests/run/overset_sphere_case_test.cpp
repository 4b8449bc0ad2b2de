// The "sphere" block type of overset case files (graph/overset_case.cpp): the O-grid gets a
// wall at j = 0, an overset outer face and axis BCs on both poles; bad sizes name the key.
#include <cmath>

#include <gtest/gtest.h>

#include "common/error.hpp"
#include "run/overset_case.hpp"

using namespace flapsim;
using namespace flapsim::graph;
using namespace flapsim::flow;
using namespace flapsim::run;

namespace {
std::string sphere_case(const std::string& sphere_keys) {
  return R"(
[case]
name = "sph"
[[block]]
name = "background"
type = "stretched"
lo = [-4.0, -4.0, -4.0]
hi = [4.0, 4.0, 4.0]
core_lo = [-2.0, -2.0, -2.0]
core_hi = [2.0, 2.0, 2.0]
spacing = 0.25
ratio = 1.2
bc = { i_lo = "farfield", i_hi = "farfield", j_lo = "farfield", j_hi = "farfield", k_lo = "farfield", k_hi = "farfield" }
[[block]]
name = "ball"
type = "sphere"
)" + sphere_keys + R"(
[freestream]
velocity = [1.0, 0.0, 0.0]
)";
}
}  // namespace

TEST(OversetCase, SphereBlockHasWallOversetFaceAndAxisPoles) {
  Case c = Case::from_string(sphere_case("points = [17, 13, 15]\nfirst_layer = 0.02\nouter_radius = 1.5\n"), "sph.toml");
  OversetCase oc = read_overset_case(c);
  ASSERT_EQ(oc.setup.blocks.size(), 2u);
  const Block& b = oc.setup.blocks[1];
  EXPECT_EQ(b.name, "ball");
  EXPECT_EQ(b.L.ni, 16);   // the repeated seam point dropped
  EXPECT_EQ(b.L.nj, 13);
  EXPECT_EQ(b.L.nk, 15);
  EXPECT_EQ(b.bc[0].type, bc_kind("periodic"));
  EXPECT_EQ(b.bc[2].type, bc_kind("wall"));
  EXPECT_EQ(b.bc[4].type, bc_kind("axis"));
  EXPECT_EQ(b.bc[5].type, bc_kind("axis"));
  EXPECT_TRUE(oc.setup.faces[1][3]);    // overset outer face
  EXPECT_FALSE(oc.setup.faces[1][2]);
  // outer radius from the centre: the last radial layer sits at r = 1.5
  const long o = b.L.at(3, b.L.nj - 1, 7);
  EXPECT_NEAR(std::sqrt(b.x[0][o] * b.x[0][o] + b.x[1][o] * b.x[1][o] + b.x[2][o] * b.x[2][o]), 1.5, 1e-12);
}

TEST(OversetCase, SphereLayersThatCannotReachTheOuterRadiusNameTheKey) {
  // 12 layers of at least 0.2 D cannot end at r = 1.5 (1.0 D from the wall): geometric layers
  // would have to shrink outwards.
  Case c = Case::from_string(sphere_case("points = [17, 13, 15]\nfirst_layer = 0.2\nouter_radius = 1.5\n"), "sph.toml");
  try {
    read_overset_case(c);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("first_layer"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("sph.toml"), std::string::npos) << e.what();
  }
}
