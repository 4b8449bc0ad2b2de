// Every file type written for ParaView (.vts, .vtm, .pvd, Plot3D .xyz), read back with VTK's
// own readers (Debian python3-vtk9, installed by scripts/setup) by tests/run/vtk_readback.py:
// a small sphere overset run (seam closed, holes hidden by vtkGhostType, iblank coding) and
// the mesh command on a sphere grid (quality arrays, Plot3D points equal to the .vts ones).
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "common/case.hpp"
#include "run/overset_case.hpp"
#include "tests/flapsim_cli.hpp"

using namespace flapsim;
namespace fs = std::filesystem;

namespace {

const char* kSphere = R"(
[case]
name = "vtk-sphere"
[[block]]
name = "background"
type = "stretched"
lo = [-4.0, -4.0, -4.0]
hi = [4.0, 4.0, 4.0]
core_lo = [-1.5, -1.5, -1.5]
core_hi = [1.5, 1.5, 1.5]
spacing = 0.2
ratio = 1.2
bc = { i_lo = "farfield", i_hi = "farfield", j_lo = "farfield", j_hi = "farfield", k_lo = "farfield", k_hi = "farfield" }
[[block]]
name = "ball"
type = "sphere"
points = [17, 13, 9]
first_layer = 0.05
outer_radius = 1.5
[overset]
hole_margin = 0.05
[flow]
re = 20.0
[freestream]
velocity = [1.0, 0.0, 0.0]
[initial]
velocity = [1.0, 0.0, 0.0]
[solver]
max_iterations = 2
[output]
fields_every = 1
)";

bool vtk_importable() { return std::system("/usr/bin/python3 -c 'import vtk' > /dev/null 2>&1") == 0; }

}  // namespace

TEST(VtkReadback, RunFieldsAndMeshGridsReadBackWithVtksReaders) {
  if (!vtk_importable()) GTEST_SKIP() << "python3-vtk9 is not installed (scripts/setup installs it)";
  const fs::path dir = fs::path(FLAPSIM_BINARY_DIR) / "test-out" / "vtk-readback";
  fs::remove_all(dir);
  fs::create_directories(dir);

  Case c = Case::from_string(kSphere, "vtk-sphere.toml");
  run::RunSetup rs;
  rs.out = dir / "run";
  rs.threads = 1;
  rs.quiet = true;
  run::run_overset(run::read_overset_case(c), rs);   // not converged in 2 iterations: exit 1 is expected

  std::ofstream(dir / "mesh.toml") << "[case]\nname = \"s\"\n[mesh]\nkind = \"sphere\"\n[mesh.sphere]\ndims = [17, 33, 9]\nfirst_layer = 0.01\n";
  ASSERT_EQ(tests::run_flapsim("mesh " + (dir / "mesh.toml").string() + " --out " + (dir / "mesh").string()).code, 0);

  const std::string cmd = "/usr/bin/python3 " + std::string(FLAPSIM_SOURCE_DIR) + "/tests/run/vtk_readback.py run " + (dir / "run").string() +
                          " mesh " + (dir / "mesh").string() + " > " + (dir / "check.log").string() + " 2>&1";
  const int st = std::system(cmd.c_str());
  std::ifstream log(dir / "check.log");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_EQ(st, 0) << text;
}
