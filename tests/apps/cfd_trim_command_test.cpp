// The CFD trim and the runs started from it, end to end through build/flapsim on grid system 1
// with a few steps and one pseudo-iteration per step (the protocol and the files, not the flow):
// `flapsim trim` writes checkpoint/trim.ckpt, a disturbance run with trim.from starts from it
// without re-trimming, and a damaged trim checkpoint is bad input naming the file (exit 2).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "common/files.hpp"
#include "common/json.hpp"
#include "tests/flapsim_cli.hpp"

using namespace flapsim;
namespace fs = std::filesystem;

namespace {
const fs::path kOut = fs::path(FLAPSIM_BINARY_DIR) / "test-out" / "cfd-trim";
const std::string kFast =
    " --threads 2 --set flight.steps_per_wingbeat=20 --set solver.max_iterations=1 --set trim.spin_up_wingbeats=1";
std::string src(const char* f) { return (fs::path(FLAPSIM_SOURCE_DIR) / f).string(); }
}  // namespace

TEST(CfdTrimCommand, TrimCheckpointStartsAGustWithoutRetrimAndADamagedOneIsRefused) {
  fs::remove_all(kOut);
  // One evaluation, accepted by a tolerance no residual misses: the plumbing, not a trim.
  auto t = tests::run_flapsim("trim " + src("cases/hawkmoth/trim-g1.toml") + " --out " + (kOut / "trim").string() + kFast +
                              " --set trim.max_iterations=1 --set trim.tolerance=1e3");
  ASSERT_EQ(t.code, 0) << t.err;
  const Json s = Json::parse(read_file(kOut / "trim" / "summary.json"));
  const Json* tr = s.find("trim");
  ASSERT_TRUE(tr);
  for (const char* k : {"alpha_d_deg", "alpha_u_deg", "phi_mean_deg", "converged", "wingbeats_flown", "iterates"})
    EXPECT_TRUE(tr->find(k)) << k;
  EXPECT_EQ(tr->find("iterates")->items().size(), 1u);
  EXPECT_EQ(tr->find("wingbeats_flown")->number(), 2);   // spin-up 0.9 + ramp and wingbeat 1.1
  EXPECT_FALSE(s.find("floquet"));
  ASSERT_TRUE(fs::exists(kOut / "trim" / "checkpoint" / "trim.ckpt"));

  const std::string gust = " --out " + (kOut / "gust").string() + kFast + " --set flight.wingbeats=0.2" +
                           " --set 'trim.from=\"" + (kOut / "trim").string() + "\"'";
  auto g = tests::run_flapsim("run " + src("cases/hawkmoth/gust-g1.toml") + gust);
  ASSERT_EQ(g.code, 0) << g.err;
  EXPECT_EQ(g.err.find("[trim]"), std::string::npos) << "re-trimmed: " << g.err;
  const Json r = Json::parse(read_file(kOut / "gust" / "summary.json"));
  EXPECT_TRUE(r.find("trim_from"));
  ASSERT_TRUE(r.find("results"));
  EXPECT_NEAR(r.find("results")->find("t_end_wingbeats")->number(), 0.2, 1e-9);
  const std::string dev = read_file(kOut / "gust" / "disturbance.csv");
  // header, the ramp's 2 + 1 rows from t = -0.1 T, then 4 free steps
  EXPECT_EQ(std::count(dev.begin(), dev.end(), '\n'), 1 + 3 + 4);

  // The gust checkpoints with its flow (every step here, and after the last): 0.1 T, then a
  // restart to 0.2 T, gives the continuous run's history and disturbance rows byte for byte.
  const std::string half = " --out " + (kOut / "gust-half").string() + kFast + " --set flight.checkpoint_every=1" +
                           " --set 'trim.from=\"" + (kOut / "trim").string() + "\"'";
  ASSERT_EQ(tests::run_flapsim("run " + src("cases/hawkmoth/gust-g1.toml") + half + " --set flight.wingbeats=0.1").code, 0);
  auto h = tests::run_flapsim("run " + src("cases/hawkmoth/gust-g1.toml") + half + " --set flight.wingbeats=0.2 --restart " +
                              (kOut / "gust-half").string());
  ASSERT_EQ(h.code, 0) << h.err;
  for (const char* f : {"history.csv", "disturbance.csv"})
    EXPECT_TRUE(read_file(kOut / "gust" / f) == read_file(kOut / "gust-half" / f)) << f << ": the restarted gust differs";

  // A gust whose flow diverges (central convection, no entropy fix, CFL 1000, two pseudo-
  // iterations per step: it blows up a few steps after the ramp) stops with the flow's diagnostic,
  // says so in summary.json and keeps its last checkpoint; a restart from it is accepted and
  // replays the last step to the same diagnostic (the same block, cell and value).
  const std::string bad_flow = kFast + " --set flight.wingbeats=1 --set flight.checkpoint_every=1 --set solver.max_iterations=2"
                               " --set flow.kappa=1 --set flow.entropy_fix=0 --set solver.cfl=1000 --set 'trim.from=\"" +
                               (kOut / "trim").string() + "\"'";
  const fs::path dv = kOut / "gust-diverged";
  auto d = tests::run_flapsim("run " + src("cases/hawkmoth/gust-g1.toml") + " --out " + dv.string() + bad_flow);
  EXPECT_EQ(d.code, 1) << d.err;
  for (const char* w : {"diverged at step", "block ", "cell (", "variable ", "last checkpoint kept"})
    EXPECT_NE(d.err.find(w), std::string::npos) << w << " missing from: " << d.err;
  const Json ds = Json::parse(read_file(dv / "summary.json"));
  EXPECT_EQ(ds.find("results")->find("status")->string(), "diverged");
  ASSERT_TRUE(fs::exists(dv / "checkpoint" / "flight.ckpt"));
  auto again = tests::run_flapsim("run " + src("cases/hawkmoth/gust-g1.toml") + " --out " + (kOut / "gust-again").string() +
                                  bad_flow + " --restart " + dv.string());
  EXPECT_EQ(again.code, 1) << again.err;
  auto diagnostic = [](const std::string& err) { return err.substr(err.find("diverged at step")); };
  ASSERT_NE(again.err.find("diverged at step"), std::string::npos) << again.err;
  EXPECT_EQ(diagnostic(again.err).substr(0, 120), diagnostic(d.err).substr(0, 120));

  // One flipped byte in the flow part of the checkpoint: exit 2 naming the file.
  const fs::path ck = kOut / "trim" / "checkpoint" / "trim.ckpt";
  std::string bytes = read_file(ck);
  bytes[bytes.size() / 2] = char(bytes[bytes.size() / 2] ^ 0x10);
  std::ofstream(ck, std::ios::binary) << bytes;
  auto bad = tests::run_flapsim("run " + src("cases/hawkmoth/gust-g1.toml") + gust);
  EXPECT_EQ(bad.code, 2) << bad.err;
  EXPECT_NE(bad.err.find("trim.ckpt"), std::string::npos) << bad.err;
}
