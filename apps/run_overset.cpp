// `flapsim run` for multi-block overset cases (a case with [[block]] tables): graph/overset_case.
// These cases also have a [flow] table, which the single-block "flow" kind accepts too, so
// this kind puts itself first in the list (whatever the static initialisation order).
#include "apps/command.hpp"
#include "apps/run_kinds.hpp"
#include "run/overset_case.hpp"

namespace flapsim::app {

namespace {
struct FirstRegistration {
  explicit FirstRegistration(RunKind k) { run_kinds().insert(run_kinds().begin(), std::move(k)); }
};

FirstRegistration reg({"overset", [](const Case& c) { return run::is_overset_case(c); },
                       [](Case& c, const RunOptions& o) {
                         run::OversetCase oc = run::read_overset_case(c);
                         run::RunSetup rs;
                         rs.out = out_dir(o.out, oc.name);
                         rs.threads = o.threads;
                         rs.restart = o.restart;
                         rs.header = summary_header("run", c.file(), o.threads);
                         int code = run::run_overset(std::move(oc), rs);
                         std::printf("results: %s (summary.json, history.csv, fields/)\n", rs.out.c_str());
                         return code;
                       }});
}  // namespace

}  // namespace flapsim::app
