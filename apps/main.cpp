// flapsim command line: sub-commands are registered by apps/cmd_*.cpp (apps/command.hpp).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <system_error>
#include <thread>

#include <CLI/CLI.hpp>

#include "apps/command.hpp"
#include "common/error.hpp"
#include "common/progress.hpp"

namespace flapsim::app {

std::vector<CommandInfo>& commands() {
  static std::vector<CommandInfo> c;
  return c;
}

Registration::Registration(std::string name, std::string help, Setup setup) {
  commands().push_back({std::move(name), std::move(help), std::move(setup)});
}

std::shared_ptr<CaseOptions> add_case_options(CLI::App& sub, const std::string& threads_help) {
  auto o = std::make_shared<CaseOptions>();
  sub.add_option("case", o->case_file, "case file (TOML)")->required();
  sub.add_option("--out", o->out, "output folder (default out/<case-name>/)");
  // 0 or less is no thread count (all cores is the option left out); the bound catches a typo.
  sub.add_option("--threads", o->threads, threads_help)->check(CLI::Range(1, 1 << 16));
  sub.add_option("--set", o->set, "KEY=VALUE: a case key over the file's (a TOML value; repeatable), e.g. flight.wingbeats=1");
  return o;
}

// The case with --set KEY=VALUE over its keys (Case::with, as a study's levels set theirs).
static Case with_settings(const Case& c, const std::vector<std::string>& set) {
  if (set.empty()) return c;
  // A key set twice takes its last value (a script's defaults, then the user's).
  std::vector<std::pair<std::string, std::string>> kvs;
  for (const std::string& kv : set) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError("--set", kv, "KEY=VALUE, e.g. flight.wingbeats=1");
    auto trim = [](std::string x) {
      x.erase(0, x.find_first_not_of(" \t"));
      x.erase(x.find_last_not_of(" \t") + 1);
      return x;
    };
    const std::string key = trim(kv.substr(0, eq)), value = trim(kv.substr(eq + 1));
    auto same = std::find_if(kvs.begin(), kvs.end(), [&](const auto& p) { return p.first == key; });
    if (same != kvs.end()) same->second = value;
    else kvs.emplace_back(key, value);
  }
  std::string text;
  for (const auto& [key, value] : kvs) text += "\"" + key + "\" = " + value + "\n";
  toml::table t;
  try {
    t = toml::parse(text);
  } catch (const toml::parse_error& e) {
    throw InputError("--set", "", "KEY=VALUE with a TOML value (strings in quotes)", std::string(e.description()));
  }
  return c.with(t, "--set");
}


Case load_case(const CaseOptions& o) { return with_settings(Case::load(o.case_file), o.set); }

std::filesystem::path out_dir(const std::string& opt_out, const std::string& case_name) {
  namespace fs = std::filesystem;
  const fs::path out = opt_out.empty() ? fs::path("out") / case_name : fs::path(opt_out);
  // Before any work: a folder that cannot be made or written is bad input naming it, not a
  // filesystem error after the run (exit 2; nothing in it is touched).
  std::error_code ec;
  fs::create_directories(out, ec);
  const fs::path probe = out / ".flapsim-write-test";
  bool ok = !ec && fs::is_directory(out);
  if (ok) {
    std::FILE* f = std::fopen(probe.c_str(), "w");
    ok = f != nullptr;
    if (f) std::fclose(f);
    fs::remove(probe, ec);
  }
  if (!ok)
    throw InputError("--out", out.string(), "a folder flapsim can create and write into",
                     ec ? ec.message() : std::string("not writable"));
  return out;
}

int resolve_threads(int requested) {
  int hw = int(std::max(1u, std::thread::hardware_concurrency()));
  return requested <= 0 ? hw : requested;
}

Json summary_header(const std::string& command, const std::string& case_file, int threads) {
  Json j = Json::object();
  j["flapsim_version"] = FLAPSIM_VERSION;
  j["build_type"] = FLAPSIM_BUILD_TYPE;
  j["command"] = command;
  j["case_file"] = case_file;
  j["threads"] = threads;
  return j;
}

}  // namespace flapsim::app

int main(int argc, char** argv) {
  using namespace flapsim;
  CLI::App app{"flapsim: insects in flapping flight (Navier-Stokes on moving overset grids + "
               "flight dynamics)"};
  app.set_version_flag("--version", std::string("flapsim ") + FLAPSIM_VERSION + " (" +
                                        FLAPSIM_BUILD_TYPE + ")");
  app.require_subcommand(1);
  auto& cmds = app::commands();
  std::sort(cmds.begin(), cmds.end(), [](auto& a, auto& b) { return a.name < b.name; });
  std::function<int()> to_run;
  for (auto& c : cmds) {
    CLI::App* sub = app.add_subcommand(c.name, c.help);
    auto run = c.setup(*sub);
    sub->callback([&to_run, run] { to_run = run; });
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? 0 : 2;   // usage errors are bad input
  }
  install_interrupt_handler();
  try {
    return to_run ? to_run() : 2;
  } catch (const InputError& e) {
    std::fprintf(stderr, "flapsim: bad input: %s\n", e.what());
    return 2;
  } catch (const RunError& e) {
    std::fprintf(stderr, "flapsim: run failed: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "flapsim: error: %s\n", e.what());
    return 1;
  }
}
