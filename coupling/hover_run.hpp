#pragma once
// The tethered CFD hover run (docs/coupling.md, "Hover runs"): an insect case with
// aero.model = "cfd" and flight.mode = "tethered" — the body held at its [initial] attitude, the
// wings flapping with the case's kinematics through the overset flow solver, from rest.
// history.csv per physical step (phase, total and per-wing force and moment coefficients in body
// axes about the body origin, aerodynamic power), summary.json results.wingbeats (one entry per
// wingbeat: means, the balance over the weight, the specific power) and how much the last
// wingbeat differs from the one before; fields at the case's phases; checkpoints, Ctrl-C and
// --restart as every run.
#include <functional>
#include <string>
#include <vector>

#include "common/case.hpp"
#include "coupling/insect_loads.hpp"
#include "coupling/insect_motion.hpp"
#include "graph/multiblock.hpp"
#include "run/flow_case.hpp"
#include "run/flow_run.hpp"

namespace flapsim::coupling {

struct HoverCase : run::RunControls {
  std::string name, file;
  graph::MultiBlockSetup setup;
  std::vector<int> wing_of;          // per block: the insect wing it carries, −1 the background
  std::shared_ptr<InsectMotion> motion;
  long steps_per_wingbeat = 0;
  long wingbeats = 0;
};

// The wings' loads at the solver's current iterate (blocks[b] carries wing wing_of[b]), the body
// where `motion` has it at the solver's time. Solver: run::System or graph::MultiBlockSolver
// (blocks(), time(), params()).
template <class Solver>
flight::Loads current_loads(Solver& s, const std::vector<int>& wing_of, const InsectMotion& motion) {
  const flight::Insect& ins = motion.insect();
  return wing_loads(s.blocks(), wing_of, ins.wings.size(), motion.body(s.time()), s.params().re, ins.ref.S / (ins.ref.c * ins.ref.c))
      .loads;
}

// The monitor of solver.load_tolerance (flow::PseudoControl::monitor): current_loads' total
// force and moment about the body origin over the weight (F/W, M/(W c), body axes). s must
// outlive the monitor.
template <class Solver>
std::function<std::vector<double>()> load_monitor(Solver& s, const HoverCase& hc) {
  const double weight = hc.motion->insect().mass() * hc.motion->insect().g;
  return [&s, wing_of = hc.wing_of, motion = hc.motion, weight] {
    const flight::Load L = current_loads(s, wing_of, *motion).total();
    std::vector<double> m(6);
    for (int k = 0; k < 3; ++k) {
      m[std::size_t(k)] = L.F(k) / weight;
      m[std::size_t(3 + k)] = L.M(k) / weight;
    }
    return m;
  };
}

// A flight case whose aerodynamic model is the flow solver.
bool is_cfd_flight_case(const Case& c);
// Reads and checks every key (InputError naming file, key and expected value). body: the body's
// motion for a free-flight model (coupling/cfd_aero.hpp), which the wings and background follow;
// null: the tethered hover (flight.mode must be "tethered", the body held at [initial]).
// With `follow`, the wings move as that insect's kinematics say (InsectMotion's following form).
HoverCase read_hover_case(Case& c, const BodyMotion* body = nullptr, const flight::Insect* follow = nullptr);
int run_hover(HoverCase hc, const run::RunSetup& setup);

}  // namespace flapsim::coupling
