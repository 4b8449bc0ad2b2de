// The command-line contract (docs/conventions.md): exit 0 on success, 2 on bad input with the file and
// key in the message, and the outputs in --out.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "common/files.hpp"
#include "common/json.hpp"
#include "tests/flapsim_cli.hpp"

namespace fs = std::filesystem;

namespace {
using Result = flapsim::tests::CliResult;
Result run_cli(const std::string& args) { return flapsim::tests::run_flapsim(args); }

fs::path write_case(const std::string& name, const std::string& text) {
  fs::path p = fs::path(FLAPSIM_BINARY_DIR) / "test-out" / "cli" / name;
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
  return p;
}
}  // namespace

TEST(Cli, VersionAndHelpExitZero) {
  EXPECT_EQ(run_cli("--version").code, 0);
  EXPECT_EQ(run_cli("--help").code, 0);
}

TEST(Cli, UnknownKeyExitsTwoNamingFileAndKey) {
  auto p = write_case("typo.toml", "[flow]\nre = 100\n[grid]\npoints = [9, 9, 2]\npionts = 3\n");
  Result r = run_cli("run " + p.string() + " --out " + (p.parent_path() / "typo-out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("typo.toml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("grid.pionts"), std::string::npos) << r.err;
}

TEST(Cli, MissingCaseFileExitsTwo) {
  Result r = run_cli("run /nonexistent/case.toml");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/nonexistent/case.toml"), std::string::npos) << r.err;
}

TEST(Cli, SmallSteadyRunWritesOutputs) {
  auto p = write_case("small.toml", R"([case]
name = "small"
[grid]
points = [9, 9, 2]
[bc]
j_hi = { type = "wall", velocity = [1.0, 0.0, 0.0] }
k_lo = "periodic"
k_hi = "periodic"
[flow]
re = 10
[solver]
tolerance = 1e-6
divergence = 1e-6
[[probe]]
name = "mid"
from = [0.5, 0.0, 0.0]
to = [0.5, 1.0, 0.0]
points = 9
)");
  fs::path out = p.parent_path() / "small-out";
  fs::remove_all(out);
  Result r = run_cli("run " + p.string() + " --out " + out.string() + " --threads 2");
  EXPECT_EQ(r.code, 0) << r.err;
  for (const char* f : {"summary.json", "history.csv", "probes/mid.csv", "fields/flow.pvd", "checkpoint/small.bin"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
}

// Hostile command lines and case files (issue 12): exit 2 naming the option, table or path.
TEST(Cli, NonPositiveThreadsExitTwoNamingTheOption) {
  auto p = write_case("threads.toml", "[flow]\n[grid]\npoints = [9, 9, 2]\n");
  for (const char* n : {"0", "-1"}) {
    Result r = run_cli("run " + p.string() + " --threads " + n + " --out " + (p.parent_path() / "threads-out").string());
    EXPECT_EQ(r.code, 2) << n;
    EXPECT_NE(r.err.find("--threads"), std::string::npos) << r.err;
  }
}

TEST(Cli, MisspelledTableNamesTheNearestKnownTable) {
  auto p = write_case("fligth.toml", "[fligth]\nwingbeats = 2.0\n");
  Result r = run_cli("run " + p.string() + " --out " + (p.parent_path() / "fligth-out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("fligth.toml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("did you mean [flight]?"), std::string::npos) << r.err;
}

TEST(Cli, DirectoryOrDeviceAsCaseFileExitsTwoNamingThePath) {
  for (const std::string path : {fs::path(FLAPSIM_BINARY_DIR).string(), std::string("/dev/zero")}) {
    Result r = run_cli("run " + path + " --out " + (fs::path(FLAPSIM_BINARY_DIR) / "test-out" / "cli" / "dev-out").string());
    EXPECT_EQ(r.code, 2) << path;
    EXPECT_NE(r.err.find(path), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("TOML case file"), std::string::npos) << r.err;
  }
}

// --set KEY=VALUE replaces a case key: the run's summary records the value set, a key set twice
// takes the last value (before: a TOML "cannot redefine" error), a misspelled key is the case
// file's bad input as if the file had it, and a malformed setting names --set.
TEST(Cli, SetReplacesACaseKeyCheckedAsTheFilesOwn) {
  auto p = write_case("set.toml", "[case]\nname = \"set\"\n[grid]\npoints = [9, 9, 2]\n[bc]\nj_hi = { type = \"wall\", velocity = [1.0, 0.0, 0.0] }\nk_lo = \"periodic\"\nk_hi = \"periodic\"\n"
                                  "[flow]\nre = 10\n[solver]\nmax_iterations = 50\n");
  fs::path out = p.parent_path() / "set-out";
  fs::remove_all(out);
  Result r = run_cli("run " + p.string() + " --out " + out.string() + " --threads 1 --set solver.max_iterations=7 --set flow.re=25 --set 'solver.max_iterations = 3'");
  EXPECT_LE(r.code, 1) << r.err;   // 3 iterations: not converged (1) is the expected outcome
  const flapsim::Json s = flapsim::Json::parse(flapsim::read_file(out / "summary.json"));
  EXPECT_EQ(s.at_path("inputs.flow.re")->number(), 25.0);
  EXPECT_EQ(s.at_path("results.iterations")->number(), 3.0);
  Result bad = run_cli("run " + p.string() + " --out " + out.string() + " --set flow.rey=25");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("flow.rey"), std::string::npos) << bad.err;
  Result malformed = run_cli("run " + p.string() + " --out " + out.string() + " --set flow.re");
  EXPECT_EQ(malformed.code, 2);
  EXPECT_NE(malformed.err.find("--set"), std::string::npos) << malformed.err;
}

// An output folder that cannot be made (a path through a regular file) is bad input naming the
// path, before any work; before this check it was a filesystem error (exit 1) after setting up.
TEST(Cli, OutputFolderThatCannotBeMadeExitsTwoNamingIt) {
  auto p = write_case("out.toml", "[case]\nname = \"out\"\n[grid]\npoints = [9, 9, 2]\n[bc]\nk_lo = \"periodic\"\nk_hi = \"periodic\"\n[flow]\nre = 10\n");
  const fs::path file = p.parent_path() / "a-file";
  std::ofstream(file) << "x";
  Result r = run_cli("run " + p.string() + " --out " + (file / "sub").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find((file / "sub").string()), std::string::npos) << r.err;
}

// `flapsim calibrate` end to end: a tethered quasi-steady run of the dronefly writes its loads;
// calibrating the same model on them gives back its own coefficients (factors 1, C_rot
// π(0.75 − x̂₀); the history's 10 significant digits round loads of order 1 at 5e-11, so the
// factors to 1e-6 and the fit rms below 1e-8) and writes the outputs.
// A history without the Cm column is bad input naming the file and the column.
TEST(Cli, CalibrateOnItsOwnModelsLoadsGivesItsCoefficientsAndNamesAMissingColumn) {
  auto p = write_case("calib.toml", R"([case]
name = "calib"
[flight]
insect = ")" + std::string(FLAPSIM_SOURCE_DIR) + R"(/cases/insects/dronefly.toml"
mode = "tethered"
start = "initial"
wingbeats = 1
steps_per_wingbeat = 100
[aero]
model = "quasi-steady"
)");
  const fs::path run_out = p.parent_path() / "calib-run", cal_out = p.parent_path() / "calib-fit";
  ASSERT_EQ(run_cli("run " + p.string() + " --out " + run_out.string()).code, 0);
  Result r = run_cli("calibrate " + p.string() + " --history " + (run_out / "history.csv").string() + " --out " + cal_out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  flapsim::Json j = flapsim::Json::parse(flapsim::read_file(cal_out / "summary.json"));
  flapsim::Json& k = j["calibration"]["coefficients"];
  EXPECT_NEAR(k["lift_scale"].number(), 1.0, 1e-6);
  EXPECT_NEAR(k["drag_scale"].number(), 1.0, 1e-6);
  EXPECT_NEAR(k["added_mass_scale"].number(), 1.0, 1e-6);
  EXPECT_LT(j["calibration"]["rms_fit"].number(), 1e-8);
  EXPECT_TRUE(fs::exists(cal_out / "calibrated-aero.toml"));
  EXPECT_TRUE(fs::exists(cal_out / "calibration.csv"));

  const fs::path bad = p.parent_path() / "calib-bad.csv";
  std::ofstream(bad) << "t [c/U],CX [0.5 rho U^2 S],CZ [0.5 rho U^2 S]\n0.1,0,1\n";
  r = run_cli("calibrate " + p.string() + " --history " + bad.string() + " --out " + cal_out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("calib-bad.csv"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("column Cm"), std::string::npos) << r.err;
}
