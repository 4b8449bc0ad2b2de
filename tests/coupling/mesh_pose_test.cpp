// `flapsim mesh` on an insect case writes the wing grids at their pose (coupling/insect_grids.hpp):
// end to end on grid system 1 of the hawkmoth, against the same grids written in their wing
// frames (`--frame wing`) moved by flight's wing_frames.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "common/files.hpp"
#include "common/json.hpp"
#include "flight/eom.hpp"
#include "flight/flight_case.hpp"
#include "meshgen/grid_io.hpp"
#include "tests/flapsim_cli.hpp"

namespace flapsim {
namespace {

double dist(const Array3& a, const Array3& b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }

TEST(MeshPose, InsectGridsWrittenAtTheirPoseAtTimeZero) {
  namespace fs = std::filesystem;
  const std::string cs = std::string(FLAPSIM_SOURCE_DIR) + "/cases/hawkmoth/hover-g1.toml";
  const fs::path dir = fs::path(FLAPSIM_BINARY_DIR) / "test-out" / ("mesh_pose_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  ASSERT_EQ(tests::run_flapsim("mesh " + cs + " --out " + (dir / "earth").string()).code, 0);
  ASSERT_EQ(tests::run_flapsim("mesh " + cs + " --frame wing --out " + (dir / "wing").string()).code, 0);
  const Json s = Json::parse(read_file(dir / "earth" / "summary.json"));
  EXPECT_EQ(s.find("frame")->string(), "earth");
  EXPECT_EQ(Json::parse(read_file(dir / "wing" / "summary.json")).find("frame")->string(), "wing");
  const auto e = meshgen::read_plot3d(dir / "earth" / "grids" / "grid.xyz");
  const auto w = meshgen::read_plot3d(dir / "wing" / "grids" / "grid.xyz");
  ASSERT_EQ(e.size(), 3u);   // wing_right, wing_left, background (the case's order)
  ASSERT_EQ(w.size(), 3u);

  const Case c = Case::load(cs);
  const flight::FlightCase fc = flight::read_flight_case(c);
  const std::vector<RigidMotion> pose = flight::wing_frames(fc.insect, 0.0, flight::BodyState{});
  ASSERT_EQ(fc.insect.wings[0].name, "right");
  ASSERT_EQ(fc.insect.wings[1].name, "left");
  const int k_root = int(s.find("blocks")->items().at(0).find("k_root")->number());
  const double root_chord = 0.787;   // docs/meshgen.md, the hawkmoth planform
  for (int iw = 0; iw < 2; ++iw) {
    const auto& ge = e[std::size_t(iw)];
    const auto& gw = w[std::size_t(iw)];
    const bool left = iw == 1;
    const Array3 hinge = flight::to_array(fc.insect.wings[std::size_t(iw)].hinge);
    double worst = 0, root = 0, side = 1e300;
    for (int k = 0; k < ge.nk; ++k)
      for (int j = 0; j < ge.nj; ++j)
        for (int i = 0; i < ge.ni; ++i) {
          // the left wing's grid is meshgen's mirrored in its own frame: y_w → −y_w, i reversed
          Array3 xh = gw.at(left ? ge.ni - 1 - i : i, j, k);
          if (left) xh[1] = -xh[1];
          const Array3 x = ge.at(i, j, k);
          worst = std::max(worst, dist(x, pose[std::size_t(iw)].apply(xh)));
          if (j == 0 && k == k_root) root = std::max(root, dist(x, hinge));
          if (j == 0 && k >= k_root) side = std::min(side, left ? -x[1] : x[1]);
        }
    EXPECT_LT(worst, 1e-12) << "wing " << iw;
    // the root section lies around its hinge (within the root chord), the wall on its own side
    EXPECT_LT(root, root_chord) << "wing " << iw;
    EXPECT_GT(side, 0.0) << "wing " << iw;
  }
  // the background, tethered at the origin, is written as generated
  EXPECT_EQ(e[2].x, w[2].x);
  EXPECT_EQ(e[2].z, w[2].z);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace flapsim
