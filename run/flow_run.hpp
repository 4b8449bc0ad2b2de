#pragma once
// Runs a flow case end to end on the run driver (run/run_driver.hpp): steady or unsteady, with
// history, probes, fields, checkpoints, progress on stderr, Ctrl-C (checkpoint, then stop) and
// restart. Returns the exit code.
#include <filesystem>
#include <string>

#include "common/json.hpp"
#include "run/flow_case.hpp"

namespace flapsim::run {

struct RunSetup {
  std::filesystem::path out;
  int threads = 1;
  std::string restart;        // folder with a checkpoint (a run's out folder or its checkpoint/)
  Json header;                // summary.json starts with these fields (version, threads, ...)
  bool quiet = false;         // no progress lines (tests)
};

int run_flow(const FlowCase& fc, const RunSetup& setup);

}  // namespace flapsim::run
