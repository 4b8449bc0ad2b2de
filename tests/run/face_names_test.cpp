// Both kinds of case read their [bc] faces through one reader (run::read_face) from the one BC
// table (flow/bc.cpp): every row's name is accepted by each, each keeps its own default face,
// and "overset" is an overset-case marker only.
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "flow/bc.hpp"
#include "run/flow_case.hpp"
#include "run/overset_case.hpp"

using namespace flapsim;

TEST(FaceNames, SingleBlockCasesAcceptEveryRowOfTheTableAndDefaultToWall) {
  for (const flow::BcKind& k : flow::bc_kinds()) {
    Case c = Case::from_string(std::string("[flow]\n[bc]\ni_lo = \"") + k.name + "\"\nj_hi = { type = \"" + k.name +
                               "\", velocity = [1.0, 0.0, 0.0] }\n", "faces.toml");
    run::FlowCase fc = run::read_flow_case(c);
    EXPECT_EQ(fc.bc[0].type, &k) << k.name;
    EXPECT_EQ(fc.bc[3].type, &k) << k.name;
    EXPECT_EQ(fc.bc[3].slip[0], 1.0);
    EXPECT_EQ(fc.bc[1].type, flow::bc_kind("wall"));   // unsaid: a closed box, as always
  }
  Case c = Case::from_string("[flow]\n[bc]\ni_lo = \"overset\"\n", "faces.toml");
  try {
    run::read_flow_case(c);
    ADD_FAILURE() << "\"overset\" accepted in a single-block case";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key, "bc.i_lo");
    EXPECT_NE(std::string(e.what()).find("\"outflow\""), std::string::npos) << e.what();   // lists the table
  }
}

TEST(FaceNames, OversetBlocksAcceptTheSameNamesPlusTheOversetMarkerAndDefaultToDirichlet) {
  Case c = Case::from_string(
      "[flow]\n[[block]]\nname = \"b\"\ntype = \"box\"\npoints = [9, 9, 2]\n"
      "[block.bc]\ni_lo = \"outflow\"\ni_hi = { type = \"wall\", velocity = [0.0, 1.0, 0.0] }\nj_lo = \"overset\"\n"
      "k_lo = \"periodic\"\nk_hi = \"periodic\"\n", "ov-faces.toml");
  run::OversetCase oc = run::read_overset_case(c);
  const flow::Block& b = oc.setup.blocks[0];
  EXPECT_EQ(b.bc[0].type, flow::bc_kind("outflow"));
  EXPECT_EQ(b.bc[1].type, flow::bc_kind("wall"));
  EXPECT_EQ(b.bc[1].slip[1], 1.0);
  EXPECT_EQ(b.bc[2].type, flow::bc_kind("dirichlet"));   // overset: Dirichlet nodes ...
  EXPECT_TRUE(oc.setup.faces[0][2]);                      // ... whose outer layers are receivers
  EXPECT_FALSE(oc.setup.faces[0][0]);
  EXPECT_EQ(b.bc[3].type, flow::bc_kind("dirichlet"));   // unsaid: keeps its values, as always
}
