// `flapsim run` for flow cases (a case with a [flow] table): graph/flow_run.
#include "apps/command.hpp"
#include "apps/run_kinds.hpp"
#include "run/flow_run.hpp"

namespace flapsim::app {

static RunKindRegistration reg({"flow", [](const Case& c) { return run::is_flow_case(c); },
                                [](Case& c, const RunOptions& o) {
                                  run::FlowCase fc = run::read_flow_case(c);
                                  run::RunSetup rs;
                                  rs.out = out_dir(o.out, fc.name);
                                  rs.threads = o.threads;
                                  rs.restart = o.restart;
                                  rs.header = summary_header("run", c.file(), o.threads);
                                  int code = run::run_flow(fc, rs);
                                  std::printf("results: %s (summary.json, history.csv, fields/, probes/)\n", rs.out.c_str());
                                  return code;
                                }});

}  // namespace flapsim::app
