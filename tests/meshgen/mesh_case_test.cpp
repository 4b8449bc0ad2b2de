// [mesh] case tables: impossible parameters are bad input naming the key; the grid system
// and files that `flapsim mesh` writes.
#include <gtest/gtest.h>

#include "tests/flapsim_cli.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "common/case.hpp"
#include "common/files.hpp"
#include "common/json.hpp"
#include "meshgen/grid_io.hpp"
#include "meshgen/mesh_case.hpp"

using namespace flapsim;
using namespace flapsim::meshgen;

namespace {
std::string key_of_error(const std::string& toml) {
  try {
    Case c = Case::from_string(toml, "bad.toml");
    read_mesh_case(c);
    c.check_all_used();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file, "bad.toml");
    return e.key;
  }
  return "(accepted)";
}
}  // namespace

TEST(MeshCase, ImpossibleParametersNameTheKey) {
  // first layer beyond the outer boundary
  EXPECT_EQ(key_of_error("[mesh.wing]\nfirst_layer = 3.0\n"), "mesh.wing.first_layer");
  // too few points for the asked stretching: 20 layers from 0.001 c to 2.6 c need q > 1.25
  EXPECT_EQ(key_of_error("[mesh.wing]\ndims = [73, 20, 45]\n"), "mesh.wing.dims");
  // the leading edge must be a grid point
  EXPECT_EQ(key_of_error("[mesh.wing]\ndims = [72, 50, 45]\n"), "mesh.wing.dims");
  // a plate thicker than the tip chord
  EXPECT_EQ(key_of_error("[mesh.wing]\nthickness = 0.5\n"), "mesh.wing.thickness");
  // too few background points to stretch to the far field
  EXPECT_EQ(key_of_error("[mesh.background]\ndims = [41, 97, 97]\nspacing = 0.3\n"), "mesh.background.dims");
  EXPECT_EQ(key_of_error("[mesh.planform]\nshape = \"moth\"\n"), "mesh.planform.shape");
  EXPECT_EQ(key_of_error("[mesh.wing]\nfirst_layr = 0.001\n"), "mesh.wing.first_layr");   // a typo
  EXPECT_EQ(key_of_error("[mesh.sphere]\n[mesh]\nkind = \"sphere\"\n"), "(accepted)");
  EXPECT_EQ(key_of_error("[mesh]\nkind = \"sphere\"\n[mesh.sphere]\ndims = [33, 12, 33]\n"), "mesh.sphere.dims");
  // an edge spacing above the unclustered spacing clusters nothing (10 made the smoothing diverge: exit 1)
  EXPECT_EQ(key_of_error("[mesh.wing]\nedge_spacing = 10.0\n"), "mesh.wing.edge_spacing");
  EXPECT_EQ(key_of_error("[mesh.wing]\nedge_spacing = 0.02\n"), "(accepted)");   // below 0.0282 c at the default 73 points
  // the stations' spanwise spacing is a fraction of the wing's mean, at most all of it
  EXPECT_EQ(key_of_error("[mesh.wing]\nspan_end_ratio = 1.5\n"), "mesh.wing.span_end_ratio");
  EXPECT_EQ(key_of_error("[mesh.wing]\nspan_end_ratio = 0.1\n"), "(accepted)");
  // two wings of one name would write one block over the other
  EXPECT_EQ(key_of_error("[[mesh.wings]]\nname = \"right\"\n[[mesh.wings]]\nname = \"right\"\n"), "mesh.wings[1].name");
}

// hover-g1's wing grid with edge_spacing = 0.03 c (47 points around, unclustered 0.044 c): the
// elliptic smoothing diverges at the default sor = 1.4. A setting of the case, so bad input
// naming the file and the smoothing key, no longer a run failure (exit 1).
TEST(MeshCase, DivergingWingSmoothingIsBadInputNamingTheSmoothingKey) {
  const Case g1 = Case::load(std::string(FLAPSIM_SOURCE_DIR) + "/cases/hawkmoth/hover-g1.toml");
  toml::table set;
  set.insert("mesh.wing.edge_spacing", 0.03);
  Case c = g1.with(set, "test");
  MeshCase m = read_mesh_case(c);
  try {
    build_grid_system(m);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file, g1.file());
    EXPECT_EQ(e.key, "mesh.wing.smoothing.sor") << e.what();
    EXPECT_NE(std::string(e.what()).find("diverged"), std::string::npos) << e.what();
  }
}

TEST(MeshCase, CrossingOutlineNamesTheOutlineKey) {
  auto dir = std::filesystem::temp_directory_path() / ("flapsim_mesh_case_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "cross.csv") << "r,z_le,z_te\n0,-0.2,0.8\n1,0.5,0.4\n2,-0.2,0.8\n";
  std::ofstream(dir / "wing.toml") << "[mesh.planform]\nshape = \"outline\"\noutline = \"cross.csv\"\n";
  try {
    Case c = Case::load(dir / "wing.toml");
    read_mesh_case(c);
    FAIL() << "crossing outline accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key, "mesh.planform.outline");
  }
  std::filesystem::remove_all(dir);
}

TEST(MeshCase, MatchedBackgroundTooCoarseIsBadInputAfterTheWingGrid) {
  // the background spacing is only known once the wing grid exists: still bad input, named
  Case c = Case::from_string(
      "[mesh.wing]\ndims = [41, 31, 21]\nfirst_layer = 0.002\nedge_spacing = 0.008\n"
      "[mesh.background]\ndims = [31, 31, 31]\n",
      "coarse.toml");
  MeshCase m = read_mesh_case(c);
  try {
    build_grid_system(m);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key, "mesh.background.dims");
  }
}

TEST(GridIo, Plot3dRoundTripKeepsEveryBlockBitForBit) {
  SphereSpec s;
  s.ni = 9; s.nj = 7; s.nk = 5;
  auto a = sphere(s);
  BoxSpec b;
  b.n = {4, 5, 6};
  b.wave = 0.05;
  auto c = box(b);
  auto path = std::filesystem::temp_directory_path() / ("flapsim_roundtrip_" + std::to_string(::getpid()) + ".xyz");
  write_plot3d(path, {&a, &c});
  // documented layout: 3 framed records of header + one per block
  const std::size_t np = a.size() + c.size();
  EXPECT_EQ(std::filesystem::file_size(path), (4 + 4 + 4) + (4 + 24 + 4) + 2 * 8 + 24 * np);
  auto r = read_plot3d(path);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].dims(), a.dims());
  EXPECT_EQ(r[1].dims(), c.dims());
  EXPECT_EQ(r[0].x, a.x);
  EXPECT_EQ(r[0].z, a.z);
  EXPECT_EQ(r[1].y, c.y);
  std::filesystem::remove(path);
}

// End to end: the command writes the grids, the quality figures with the fields and a
// summary; bad input exits with 2.
TEST(MeshCommand, WritesGridsQualityAndSummary) {
  auto dir = std::filesystem::temp_directory_path() / ("flapsim_mesh_cmd_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "sphere.toml") << "[case]\nname = \"s\"\n[mesh]\nkind = \"sphere\"\n"
                                        "[mesh.sphere]\ndims = [17, 33, 17]\nfirst_layer = 0.01\n";
  ASSERT_EQ(flapsim::tests::run_flapsim("mesh " + (dir / "sphere.toml").string() + " --out " + (dir / "out").string()).code, 0);
  for (const char* f : {"grids/grid.xyz", "grids/sphere.vts", "grids/grid.vtm", "grids/quality.json", "summary.json"})
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / f)) << f;
  Json q = Json::parse(read_file(dir / "out" / "grids" / "quality.json"));
  const Json& b = q.find("blocks")->items().at(0);
  std::vector<std::string> keys;
  for (const auto& [k, v] : b.members()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"name", "dims", "cells", "min_jacobian", "max_jacobian",
                                            "max_skew_deg", "wall_nonorthogonality_deg", "wall_first_layer",
                                            "max_stretching_ratio"}));
  EXPECT_NEAR(b.find("wall_first_layer")->find("mean")->number(), 0.01, 1e-12);
  auto r = read_plot3d(dir / "out" / "grids" / "grid.xyz");
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].dims(), (std::array<int, 3>{17, 33, 17}));

  std::ofstream(dir / "bad.toml") << "[mesh]\nkind = \"sphere\"\n[mesh.sphere]\nfirst_layer = 50.0\n";
  const auto bad = flapsim::tests::run_flapsim("mesh " + (dir / "bad.toml").string() + " --out " + (dir / "bad").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("mesh.sphere.first_layer"), std::string::npos) << bad.err;
  std::filesystem::remove_all(dir);
}
