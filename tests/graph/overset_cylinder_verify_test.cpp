// Steady flow past a circular cylinder at Re = 20 on an overset pair (an O-grid in a
// stretched Cartesian background, cases/verify/cylinder-overset-re20.toml), end to end through
// the case reader, hole cutting, exchange, flow graph and wall loads.
// Tolerance: Cd within 3 % of 2.045 (Dennis & Chang 1970, steady Navier-Stokes solutions);
// published values at Re = 20 span 2.00 (Fornberg 1980) to 2.09 (Tritton 1959, experiment),
// which the 3 % band covers. Lift is zero by symmetry (|Cl| <= 1e-3). Recirculation length
// behind the cylinder L/D = 0.94 (Dennis & Chang 1970; Coutanceau & Bouard 1977 measured
// 0.93): within 5 % (the wake closure is located on a 0.005 D sampling step).
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "common/json.hpp"
#include "run/overset_case.hpp"

using namespace flapsim;
using namespace flapsim::graph;
using namespace flapsim::flow;
using namespace flapsim::run;

TEST(OversetVerify, CylinderRe20DragAndWakeMatchDennisChang) {
  Case c = Case::load(std::string(FLAPSIM_SOURCE_DIR) + "/cases/verify/cylinder-overset-re20.toml");
  OversetCase oc = read_overset_case(c);
  RunSetup rs;
  rs.out = std::filesystem::temp_directory_path() / ("flapsim_ov_cyl_" + std::to_string(::getpid()));
  rs.threads = 2;
  rs.quiet = true;
  EXPECT_EQ(run_overset(std::move(oc), rs), 0);   // converged
  std::ifstream f(rs.out / "summary.json");
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  Json j = Json::parse(text);
  const auto& cf = j["loads"]["total"]["cf"].items();
  const double cd = cf[0].number(), cl = cf[1].number();
  std::printf("Cd = %.4f, Cl = %.2e, orphans %g\n", cd, cl, j["results"]["orphans"].number());
  EXPECT_NEAR(cd, 2.045, 0.03 * 2.045);
  EXPECT_LE(std::fabs(cl), 1e-3);
  EXPECT_EQ(j["results"]["orphans"].number(), 0.0);
  const double lr = j["results"]["recirculation_end"]["cylinder"].number() - 0.5;
  std::printf("L/D = %.4f\n", lr);
  EXPECT_NEAR(lr, 0.94, 0.05 * 0.94);
  std::filesystem::remove_all(rs.out);
}
