// The flight commands end to end (build/flapsim): outputs with the docs/conventions.md names, trimmed.toml
// flown by `flapsim run`, and the exit codes for bad input (2) and a failed trim (1).
#include <gtest/gtest.h>

#include "tests/flapsim_cli.hpp"


#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/files.hpp"
#include "common/json.hpp"

using namespace flapsim;
namespace fs = std::filesystem;

static const fs::path kOut = fs::path(FLAPSIM_BINARY_DIR) / "test-out" / "flight";

static int flapsim_cmd(const std::string& args, std::string* err = nullptr) {
  auto r = flapsim::tests::run_flapsim(args);
  if (err) *err = r.err;
  return r.code;
}

static std::string write_case(const std::string& name, const std::string& body) {
  fs::create_directories(kOut);
  fs::path p = kOut / name;
  std::ofstream(p) << body;
  return p.string();
}

static const std::string kInsect = std::string(FLAPSIM_SOURCE_DIR) + "/cases/insects/dronefly.toml";

TEST(FlightCommands, TrimWritesSummaryHistoryAndATrimmedCaseThatRunFlies) {
  std::string c = write_case("df.toml", "[flight]\ninsect = \"" + kInsect + "\"\nwingbeats = 2\n[aero]\nmodel = \"quasi-steady\"\n");
  ASSERT_EQ(flapsim_cmd("trim " + c + " --out " + (kOut / "trim").string()), 0);
  Json s = Json::parse(read_file(kOut / "trim" / "summary.json"));
  const Json* t = s.find("trim");
  ASSERT_TRUE(t);
  for (const char* k : {"alpha_d_deg", "alpha_u_deg", "phi_mean_deg", "u0", "w0", "q0", "theta0", "converged",
                        "iterations", "residual"})
    EXPECT_TRUE(t->find(k)) << k;
  ASSERT_TRUE(s.find("floquet") && s.find("floquet")->find("multipliers"));
  EXPECT_EQ(s.find("floquet")->find("multipliers")->items().size(), 8u);
  std::string head = read_file(kOut / "trim" / "history.csv");
  head = head.substr(0, head.find('\n'));
  for (const char* k : {"t [c/U]", "u [U]", "q [U/c]", "roll [rad]", "pitch [rad]", "u_E [U]", "w_E [U]",
                        "x_E [c]", "z_E [c]", "CX", "CZ", "Cm", "right_CZ", "left_CZ"})
    EXPECT_NE(head.find(k), std::string::npos) << k;
  // The trimmed case flies the hover: after 2 wingbeats the insect is back where it started.
  ASSERT_EQ(flapsim_cmd("run " + (kOut / "trim" / "trimmed.toml").string() + " --out " + (kOut / "run").string()), 0);
  Json r = Json::parse(read_file(kOut / "run" / "summary.json"));
  const Json* res = r.find("results");
  ASSERT_TRUE(res);
  EXPECT_LT(std::abs(res->find("x_E")->number()), 1e-6);
  EXPECT_LT(std::abs(res->find("z_E")->number()), 1e-6);
}

TEST(FlightCommands, StabilityWritesModesForBothSystems) {
  std::string c = write_case("df-stab.toml", "[flight]\ninsect = \"" + kInsect + "\"\nwingbeats = 2\n[aero]\n"
                                             "model = \"quasi-steady\"\n[disturbance]\ntype = \"roll\"\nmagnitude = 0.01\n");
  ASSERT_EQ(flapsim_cmd("stability " + c + " --out " + (kOut / "stab").string()), 0);
  Json s = Json::parse(read_file(kOut / "stab" / "summary.json"));
  for (const char* sys : {"longitudinal", "lateral"}) {
    const Json* l = s.find(sys);
    ASSERT_TRUE(l) << sys;
    EXPECT_EQ(l->find("eigenvalues")->items().size(), 4u);
    EXPECT_EQ(l->find("A")->items().size(), 4u);
    EXPECT_FALSE(l->find("modes")->items().empty());
  }
  EXPECT_TRUE(fs::exists(kOut / "stab" / "linear.csv"));
}

TEST(FlightCommands, BadInputExitsTwoNamingTheKey) {
  std::string err;
  std::string c1 = write_case("bad1.toml", "[flight]\ninsect = \"grasshopper\"\n[aero]\nmodel = \"quasi-steady\"\n");
  EXPECT_EQ(flapsim_cmd("trim " + c1, &err), 2);
  EXPECT_NE(err.find("flight.insect"), std::string::npos) << err;
  EXPECT_NE(err.find("hawkmoth"), std::string::npos) << err;   // the known insects are listed
  std::string c2 = write_case("bad2.toml", "[flight]\ninsect = \"" + kInsect + "\"\nwingbeat = 3\n[aero]\nmodel = \"quasi-steady\"\n");
  EXPECT_EQ(flapsim_cmd("run " + c2, &err), 2);
  EXPECT_NE(err.find("flight.wingbeat"), std::string::npos) << err;
  std::string c3 = write_case("bad3.toml", "[flight]\ninsect = \"" + kInsect + "\"\n[aero]\nmodel = \"quasi-steady\"\n"
                                           "[disturbance]\ntype = \"sideways\"\n");
  EXPECT_EQ(flapsim_cmd("stability " + c3, &err), 2);
  EXPECT_NE(err.find("disturbance.type"), std::string::npos) << err;
}

// flight.start_ramp starts the wings from rest: the first row of a free run from [initial] has no
// aerodynamic load (the quasi-steady model's loads come from the wings' rates and accelerations,
// zero at t = 0) where the impulsive start has the mid-flip rotation's; the ramp is refused where
// the wings do not start at t = 0 (a run from the trim, a disturbance, a trim) and outside [0, 100].
TEST(FlightCommands, StartRampStartsTheWingsFromRestAndIsRefusedWhereTheyDoNotStartAtZero) {
  auto body = [&](const std::string& flight, const std::string& more = "") {
    return "[case]\nname = \"ramp\"\n[flight]\ninsect = \"" + kInsect + "\"\nwingbeats = 0.5\nsteps_per_wingbeat = 40\n" + flight +
           "[aero]\nmodel = \"quasi-steady\"\n" + more;
  };
  auto first_loads = [&](const std::string& c, const fs::path& out) {
    EXPECT_EQ(flapsim_cmd("run " + c + " --out " + out.string()), 0);
    std::istringstream h(read_file(out / "history.csv"));
    std::string head, row;
    std::getline(h, head);
    std::getline(h, row);
    std::vector<double> v;
    for (std::size_t at = 0; at < row.size();) {
      std::size_t e = row.find(',', at);
      if (e == std::string::npos) e = row.size();
      v.push_back(std::stod(row.substr(at, e - at)));
      at = e + 1;
    }
    return std::vector<double>(v.begin() + 16, v.begin() + 22);   // CX ... Cn
  };
  const auto ramped = first_loads(write_case("ramp.toml", body("start = \"initial\"\nstart_ramp = 0.25\n")), kOut / "ramp");
  const auto impulsive = first_loads(write_case("noramp.toml", body("start = \"initial\"\n")), kOut / "noramp");
  double big = 0;
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(ramped[std::size_t(i)], 0.0, 1e-12) << i;
    big = std::max(big, std::abs(impulsive[std::size_t(i)]));
  }
  EXPECT_GT(big, 0.1);
  for (auto [cmd, c] : {std::pair{"run", body("start_ramp = 0.25\n")},
                        {"run", body("start = \"initial\"\nstart_ramp = -1\n")},
                        {"run", body("start = \"initial\"\nstart_ramp = 0.25\n", "[disturbance]\ntype = \"lateral\"\n")},
                        {"trim", body("start = \"initial\"\nstart_ramp = 0.25\n")}}) {
    std::string err;
    EXPECT_EQ(flapsim_cmd(std::string(cmd) + " " + write_case("ramp-bad.toml", c) + " --out " + (kOut / "ramp-bad").string(), &err), 2) << c;
    EXPECT_NE(err.find("flight.start_ramp"), std::string::npos) << err;
  }
}

// flight.steps_per_wingbeat = 2e9 trimmed for ever without a line of output: now bounded.
TEST(FlightCommands, StepsPerWingbeatOutsideItsRangeExitsTwoNamingTheKeyAndTheRange) {
  for (const char* n : {"2000000000", "100001", "0"}) {
    std::string err;
    const std::string c = write_case("spw.toml", "[flight]\ninsect = \"" + kInsect + "\"\nsteps_per_wingbeat = " + n + "\n[aero]\nmodel = \"quasi-steady\"\n");
    EXPECT_EQ(flapsim_cmd("run " + c + " --out " + (kOut / "spw-out").string(), &err), 2) << n;
    EXPECT_NE(err.find("flight.steps_per_wingbeat"), std::string::npos) << err;
    EXPECT_NE(err.find("[1, 100000]"), std::string::npos) << err;
  }
}

// Found by the fuzz suite (scripts/fuzz_cases.py): 2^31 wingbeats ran for ever (the steps no
// checkpoint can count), and an insect name too long for the file system was a filesystem error
// (exit 1). Both are bad input naming flight.wingbeats or flight.insect.
TEST(FlightCommands, WingbeatsBeyondACheckpointsStepCountOrAnInsectNameTooLongExitTwoNamingTheKey) {
  struct Bad {
    std::string flight, key;
  };
  for (const Bad& b : {Bad{"insect = \"" + kInsect + "\"\nwingbeats = 2147483648.0\nsteps_per_wingbeat = 40\n", "flight.wingbeats"},
                       Bad{"insect = \"" + kInsect + "\"\nwingbeats = 1e308\n", "flight.wingbeats"},
                       Bad{"insect = \"" + std::string(5000, 'a') + "\"\n", "flight.insect"}}) {
    std::string err;
    const std::string c = write_case("long.toml", "[flight]\n" + b.flight + "[aero]\nmodel = \"quasi-steady\"\n");
    EXPECT_EQ(flapsim_cmd("run " + c + " --out " + (kOut / "long-out").string(), &err), 2) << b.key;
    EXPECT_NE(err.find(b.key), std::string::npos) << err.substr(0, 400);
  }
}

TEST(FlightCommands, TrimThatDoesNotConvergeExitsOneWithItsResidualHistory) {
  std::string err;
  std::string c = write_case("noconv.toml", "[flight]\ninsect = \"" + kInsect + "\"\n[aero]\nmodel = \"quasi-steady\"\n"
                                            "[trim]\nmax_iterations = 1\ntethered_start = false\n");
  EXPECT_EQ(flapsim_cmd("trim " + c + " --out " + (kOut / "noconv").string(), &err), 1);
  EXPECT_NE(err.find("residual history"), std::string::npos) << err;
  Json s = Json::parse(read_file(kOut / "noconv" / "summary.json"));
  EXPECT_EQ(s.find("trim")->find("converged")->dump(), "false\n");
}

// docs/conventions.md "Lessons": a restart equals a continuous run, bit for bit. 2 wingbeats, then --restart to 4,
// against 4 in one go: the histories are the same file.
TEST(FlightCommands, RestartEqualsAContinuousRunBitForBit) {
  auto body = [&](int wb) {
    return "[case]\nname = \"r\"\n[flight]\ninsect = \"" + kInsect + "\"\nstart = \"initial\"\nwingbeats = " +
           std::to_string(wb) + "\nsteps_per_wingbeat = 100\nintegrator = \"heun\"\n[aero]\nmodel = \"quasi-steady\"\n"
           "[initial]\nu = 0.05\nq = 0.01\n";
  };
  const std::string c2 = write_case("restart2.toml", body(2)), c4 = write_case("restart4.toml", body(4));
  const fs::path a = kOut / "restart-a", b = kOut / "restart-b";
  fs::remove_all(a);
  fs::remove_all(b);
  ASSERT_EQ(flapsim_cmd("run " + c4 + " --out " + a.string()), 0);
  ASSERT_EQ(flapsim_cmd("run " + c2 + " --out " + b.string()), 0);
  // A run killed after its checkpoint has written rows past it (the continuous run's own, from
  // the first step after the checkpoint on): the restart drops exactly those.
  fs::copy_file(a / "history.csv", b / "history.csv", fs::copy_options::overwrite_existing);
  ASSERT_EQ(flapsim_cmd("run " + c4 + " --out " + b.string() + " --restart " + b.string()), 0);
  const std::string ha = read_file(a / "history.csv"), hb = read_file(b / "history.csv");
  EXPECT_GT(ha.size(), 1000u);
  EXPECT_TRUE(ha == hb) << "restarted history differs from the continuous one";
}

// A disturbance run (the lateral gust from the trimmed hover) checkpoints: two wingbeats, then a
// restart to four (over histories holding rows past the checkpoint, as a killed run leaves
// them: the continuous run's own), give the four-wingbeat run's history.csv and
// disturbance.csv byte for byte; a restart with another gust is refused naming the checkpoint
// and the key.
TEST(FlightCommands, DisturbanceRestartEqualsAContinuousRunBitForBit) {
  auto body = [&](int wb, double v) {
    return "[case]\nname = \"g\"\n[flight]\ninsect = \"" + kInsect + "\"\nwingbeats = " + std::to_string(wb) +
           "\nsteps_per_wingbeat = 100\ncheckpoint_every = 30\nintegrator = \"heun\"\n[aero]\nmodel = \"quasi-steady\"\n"
           "[disturbance]\ntype = \"lateral\"\nmagnitude = " + std::to_string(v) + "\nlinear = false\n";
  };
  const std::string c2 = write_case("gust2.toml", body(2, 0.1)), c4 = write_case("gust4.toml", body(4, 0.1));
  const fs::path a = kOut / "gust-a", b = kOut / "gust-b", r = kOut / "gust-r";
  for (const fs::path& d : {a, b, r}) fs::remove_all(d);
  ASSERT_EQ(flapsim_cmd("run " + c4 + " --out " + a.string()), 0);
  ASSERT_EQ(flapsim_cmd("run " + c2 + " --out " + b.string()), 0);
  for (const char* f : {"history.csv", "disturbance.csv"}) fs::copy_file(a / f, b / f, fs::copy_options::overwrite_existing);
  ASSERT_EQ(flapsim_cmd("run " + c4 + " --out " + b.string() + " --restart " + b.string()), 0);
  for (const char* f : {"history.csv", "disturbance.csv"}) {
    const std::string ta = read_file(a / f), tb = read_file(b / f);
    EXPECT_GT(std::count(ta.begin(), ta.end(), '\n'), 400) << f;   // header, the ramp's 11 rows, 400 steps
    EXPECT_TRUE(ta == tb) << f << ": the restarted run differs from the continuous one";
  }
  const Json sa = Json::parse(read_file(a / "summary.json")), sb = Json::parse(read_file(b / "summary.json"));
  EXPECT_EQ(sa.find("results")->find("t_end")->number(), sb.find("results")->find("t_end")->number());
  std::string err;
  EXPECT_EQ(flapsim_cmd("run " + write_case("gust4-other.toml", body(4, 0.2)) + " --out " + r.string() + " --restart " + b.string(), &err), 2) << err;
  EXPECT_NE(err.find("flight.ckpt"), std::string::npos) << err;
  EXPECT_NE(err.find("disturbance"), std::string::npos) << err;
}

// A flight checkpoint with a flipped bit, cut short, or of another time step or quasi-steady model
// is bad input: exit 2 naming the file (before: a truncated one exited 1 naming none, a flipped bit went unnoticed).
TEST(FlightCommands, DamagedOrOtherProblemCheckpointExitsTwoNamingTheFile) {
  auto body = [&](int steps, const std::string& aero = "") {
    return "[case]\nname = \"r\"\n[flight]\ninsect = \"" + kInsect + "\"\nstart = \"initial\"\nwingbeats = 2\nsteps_per_wingbeat = " +
           std::to_string(steps) + "\nintegrator = \"heun\"\n[aero]\nmodel = \"quasi-steady\"\n" + aero + "[initial]\nu = 0.05\n";
  };
  const std::string c = write_case("damaged.toml", body(100));
  const fs::path a = kOut / "damaged-a", ck = a / "checkpoint" / "flight.ckpt";
  fs::remove_all(a);
  ASSERT_EQ(flapsim_cmd("run " + c + " --out " + a.string()), 0);
  const std::string good = read_file(ck);
  auto restart = [&](const std::string& bytes, const std::string& case_file, const std::string& says) {
    atomic_write(ck, bytes);
    const fs::path r = kOut / "damaged-r";
    fs::remove_all(r);
    std::string err;
    EXPECT_EQ(flapsim_cmd("run " + case_file + " --out " + r.string() + " --restart " + a.string(), &err), 2) << err;
    EXPECT_NE(err.find(ck.string()), std::string::npos) << err;
    EXPECT_NE(err.find(says), std::string::npos) << err;
  };
  std::string flipped = good;
  flipped[flipped.size() / 2] ^= 0x01;
  restart(flipped, c, "checksum");
  restart(good.substr(0, good.size() - 20), c, "truncated");
  restart(good, write_case("damaged-dt.toml", body(120)), "flight.steps_per_wingbeat");
  restart(good, write_case("damaged-cl.toml", body(100, "cl = [0.3, 1.58, 2.13, 7.2]\n")), "aero.cl");
  restart(good, write_case("damaged-am.toml", body(100, "added_mass_model = \"normal-only\"\n")), "added_mass_model");
  std::string ramped = body(100);
  ramped.replace(ramped.find("integrator"), 0, "start_ramp = 0.2\n");
  restart(good, write_case("damaged-ramp.toml", ramped), "flight.start_ramp");
}

// [flight.insect_set] replaces keys of the insect file for one case: a quasi-steady trim with the
// dronefly's frequency raised 5 % through it gives the angles of a trim on an edited copy of the
// insect file digit for digit (and smaller angles than the file as it is: less weight per ½ρU²S);
// trimmed.toml carries the set and flies back to its start; a checkpoint of one set is refused
// for another, and a key the insect file does not have exits 2 naming it.
TEST(FlightCommands, InsectSetReplacesInsectFileKeysAsAnEditedCopyWould) {
  std::string text = read_file(kInsect);
  const std::string key = "frequency_hz = 164.0";
  ASSERT_NE(text.find(key), std::string::npos);
  text.replace(text.find(key), key.size(), "frequency_hz = 172.2");
  const std::string copy = write_case("dronefly-172.toml", text);
  auto body = [&](const std::string& insect, const std::string& set) {
    return "[flight]\ninsect = \"" + insect + "\"\nwingbeats = 2\n" + set + "[aero]\nmodel = \"quasi-steady\"\n";
  };
  auto trim = [&](const std::string& name, const std::string& c) {
    EXPECT_EQ(flapsim_cmd("trim " + c + " --out " + (kOut / name).string()), 0) << name;
    return *Json::parse(read_file(kOut / name / "summary.json")).find("trim");
  };
  const Json base = trim("set-base", write_case("set-base.toml", body(kInsect, "")));
  const Json edited = trim("set-copy", write_case("set-copy.toml", body(copy, "")));
  const Json set = trim("set", write_case("set.toml", body(kInsect, "[flight.insect_set.kinematics]\nfrequency_hz = 172.2\n")));
  for (const char* k : {"alpha_d_deg", "alpha_u_deg", "phi_mean_deg"}) EXPECT_EQ(set.find(k)->number(), edited.find(k)->number()) << k;
  for (const char* k : {"alpha_d_deg", "alpha_u_deg"})   // α falls with the weight's share of ½ρU²S
    EXPECT_LT(set.find(k)->number() + 0.5, base.find(k)->number()) << k;
  // trimmed.toml: the set written with it (without it the faster wings would climb away)
  const std::string trimmed = read_file(kOut / "set" / "trimmed.toml");
  const std::string line = "\"kinematics.frequency_hz\" = ";
  const auto at = trimmed.find(line);
  ASSERT_NE(at, std::string::npos) << trimmed;
  EXPECT_NEAR(std::stod(trimmed.substr(at + line.size())), 172.2, 1e-12);
  ASSERT_EQ(flapsim_cmd("run " + (kOut / "set" / "trimmed.toml").string() + " --out " + (kOut / "set-run").string()), 0);
  const Json r = Json::parse(read_file(kOut / "set-run" / "summary.json"));
  EXPECT_LT(std::abs(r.find("results")->find("z_E")->number()), 1e-6);
  // a restart of that run with another set, and a key the insect file lacks
  std::string err;
  std::string other = trimmed;
  other.replace(at + line.size(), other.find('\n', at) - at - line.size(), "170.0");
  EXPECT_EQ(flapsim_cmd("run " + write_case("set-other.toml", other) + " --out " + (kOut / "set-other").string() + " --restart " +
                        (kOut / "set-run").string(), &err), 2) << err;
  EXPECT_NE(err.find("flight.insect_set.kinematics.frequency_hz"), std::string::npos) << err;
  EXPECT_EQ(flapsim_cmd("trim " + write_case("set-bad.toml", body(kInsect, "[flight.insect_set.kinematics]\nfrequncy_hz = 172.2\n")) +
                        " --out " + (kOut / "set-bad").string(), &err), 2) << err;
  EXPECT_NE(err.find("frequncy_hz"), std::string::npos) << err;
}
