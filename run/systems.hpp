#pragma once
// The two solvers behind run::System: a single-block run (flow::FlowSolver) and a multi-block
// overset run (graph::MultiBlockSolver). This pair of adapters (systems.cpp) is the one place
// the run driver meets the solvers' APIs, with the observers that need a solver's own
// figures (the dual-time ratio of one block; the overset connectivity's counts and timings).
#include <memory>

#include "run/flow_case.hpp"
#include "run/overset_case.hpp"
#include "run/run_driver.hpp"

namespace flapsim::run {

struct SystemAndObservers {
  std::unique_ptr<System> system;
  Observers observers;   // the solver's own history columns and results, first in the list
};

SystemAndObservers single_block_system(const FlowCase& fc, int threads);
// Takes the blocks out of oc.setup.
SystemAndObservers multi_block_system(OversetCase& oc, int threads);

}  // namespace flapsim::run
