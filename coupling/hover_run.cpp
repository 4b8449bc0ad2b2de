#include "coupling/hover_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/error.hpp"
#include "coupling/insect_grids.hpp"
#include "coupling/insect_loads.hpp"
#include "flight/flight_case.hpp"
#include "graph/connectivity.hpp"
#include "meshgen/mesh_case.hpp"
#include "run/observers.hpp"
#include "run/overset_case.hpp"
#include "run/run_driver.hpp"
#include "run/systems.hpp"

namespace flapsim::coupling {

namespace {

// Each wing's hole (margin 0.02 c) and its two fringe layers need donors between two wings.
constexpr double kMinWingClearance = 0.05;   // c

constexpr const char* kLoadNames[6] = {"CX", "CY", "CZ", "Cl", "Cm", "Cn"};

// Per physical step: the insect's loads and power; per wingbeat: their means (the samples
// t_n = n Δt of one period, n = kN+1 … (k+1)N: for a periodic signal the plain mean of a period's
// samples is the trapezoidal rule), which a checkpoint carries, so a restart mid-wingbeat
// continues them.
class HoverLoads : public run::Observer {
 public:
  HoverLoads(run::System& s, const HoverCase& hc)
      : s_(s), wing_of_(hc.wing_of), im_(*hc.motion), spw_(hc.steps_per_wingbeat), beats_(hc.wingbeats) {
    const flight::Insect& ins = im_.insect();
    nw_ = ins.wings.size();
    S_ = ins.ref.S / (ins.ref.c * ins.ref.c);
    weight_ = ins.mass() * ins.g;
    w_per_kg_ = ins.ref.force() * ins.ref.U / (ins.mass() * ins.ref.mass());
    sums_.assign(std::size_t(beats_) * width(), 0.0);
  }

  void columns(bool, std::vector<Column>& c) const override {
    c.push_back({"phase", "T"});
    auto six = [&](const std::string& prefix) {
      for (int k = 0; k < 6; ++k) c.push_back({prefix + kLoadNames[k], k < 3 ? "0.5 rho U^2 S" : "0.5 rho U^2 S c"});
    };
    six("");
    c.push_back({"CP", "0.5 rho U^3 S"});
    c.push_back({"power", "W/kg"});
    for (const auto& w : im_.insect().wings) {
      six(w.name + "_");
      c.push_back({w.name + "_CP", "0.5 rho U^3 S"});
    }
  }

  void row(const run::Tick& t, std::vector<double>& v) override {
    const flight::Insect& ins = im_.insect();
    const RigidMotion body = im_.body(t.t);
    const WingLoads wl = wing_loads(s_.blocks(), wing_of_, nw_, body, s_.params().re, S_);
    const flight::Load L = wl.loads.total();
    double P = 0;
    for (double p : wl.power) P += p;
    v.push_back(std::fmod(t.t / ins.T, 1.0));
    for (int k = 0; k < 3; ++k) v.push_back(L.F(k));
    for (int k = 0; k < 3; ++k) v.push_back(L.M(k));
    v.push_back(P);
    v.push_back(P * w_per_kg_);
    for (std::size_t w = 0; w < nw_; ++w) {
      for (int k = 0; k < 3; ++k) v.push_back(wl.loads.wings[w].F(k));
      for (int k = 0; k < 3; ++k) v.push_back(wl.loads.wings[w].M(k));
      v.push_back(wl.power[w]);
    }
    const long beat = (t.index - 1) / spw_;
    if (beat >= beats_) return;
    // The wings' weight about O, body axes: Σ m_w r_w × g_b, g_b = C_Eb^T (0, 0, g) (z_E down).
    const Array3 gb = body.rotate_back({0, 0, ins.g});
    double mw_pitch = 0;
    for (const auto& wi : flight::wing_inertia(ins, t.t)) mw_pitch += wi.m * (wi.r.z() * gb[0] - wi.r.x() * gb[2]);
    double* s = &sums_[std::size_t(beat) * width()];
    const double f = 1.0 / double(spw_);
    for (int k = 0; k < 3; ++k) { s[k] += f * L.F(k); s[3 + k] += f * L.M(k); }
    s[6] += f * (L.M.y() + mw_pitch);
    s[7] += f * P;
    s[8] += f * std::max(P, 0.0);
    s[9] += 1;
    for (std::size_t w = 0; w < nw_; ++w) s[10 + w] += f * wl.power[w];
  }

  void progress(const run::Tick& t, std::string& line) const override {
    const double beats = t.t / im_.insect().T;
    char b[64];
    std::snprintf(b, sizeof b, " wingbeat %ld phase %.2f", long(std::floor(beats - 1e-9)) + 1, beats - std::floor(beats - 1e-9) );
    line += b;
  }

  std::size_t sum_count() const override { return sums_.size(); }
  void sums(std::vector<double>& out) const override { out.insert(out.end(), sums_.begin(), sums_.end()); }
  // A restart with more wingbeats (flight.wingbeats grown on purpose) takes the wingbeats so far.
  bool accepts(std::size_t n) const override { return n % width() == 0 && n <= sums_.size(); }
  void restore(std::span<const double> s) override { std::copy(s.begin(), s.end(), sums_.begin()); }

  void summary(Json& sum, Json& res) override {
    const flight::Insect& ins = im_.insect();
    Json& fl = sum["inputs"]["flight"];
    fl["insect"] = ins.name;
    fl["mode"] = "tethered";
    fl["wingbeats"] = beats_;
    fl["steps_per_wingbeat"] = spw_;
    const flight::Insect::Trim k = ins.trim_params();
    fl["alpha_d_deg"] = k.alpha_d * 180 / M_PI;
    fl["alpha_u_deg"] = k.alpha_u * 180 / M_PI;
    fl["phi_mean_deg"] = k.phi_mean * 180 / M_PI;
    fl["period"] = ins.T;
    fl["wing_length"] = ins.wings[0].plan.R;     // c
    fl["hinge_y"] = std::abs(ins.wings[0].hinge.y());   // c, from the midplane
    res["weight_coefficient"] = weight_;
    Json list = Json(Json::Array{});
    std::vector<std::array<double, 3>> balance;   // complete wingbeats: vertical, horizontal, pitch (over weight)
    std::vector<double> power;
    const RigidMotion body = im_.body(0);   // tethered: the attitude does not change
    for (long b = 0; b < beats_; ++b) {
      const double* s = &sums_[std::size_t(b) * width()];
      if (s[9] == 0) break;
      Json e = Json::object();
      e["wingbeat"] = b + 1;
      e["steps"] = long(s[9]);
      e["complete"] = long(s[9]) == spw_;
      for (int k = 0; k < 6; ++k) e[kLoadNames[k]] = s[k];
      e["CP"] = s[7];
      const Array3 FE = body.rotate({s[0], s[1], s[2]});   // earth axes, z down
      const std::array<double, 3> bal{-FE[2] / weight_, FE[0] / weight_, s[6] / weight_};
      e["vertical_force_over_weight"] = bal[0];
      e["horizontal_force_over_weight"] = bal[1];
      e["pitch_moment_over_weight_c"] = bal[2];
      e["power_w_per_kg"] = s[7] * w_per_kg_;
      e["positive_power_w_per_kg"] = s[8] * w_per_kg_;
      for (std::size_t w = 0; w < nw_; ++w) {
        e["wings"][ins.wings[w].name]["CP"] = s[10 + w];
        e["wings"][ins.wings[w].name]["power_w_per_kg"] = s[10 + w] * w_per_kg_;
      }
      list.push_back(e);
      if (long(s[9]) == spw_) { balance.push_back(bal); power.push_back(s[7] * w_per_kg_); }
    }
    res["wingbeats"] = list;
    if (balance.size() >= 2) {   // the last complete wingbeat against the one before
      const std::size_t n = balance.size() - 1;
      Json& d = res["last_wingbeat_change"];
      d["vertical_force_over_weight"] = balance[n][0] - balance[n - 1][0];
      d["horizontal_force_over_weight"] = balance[n][1] - balance[n - 1][1];
      d["pitch_moment_over_weight_c"] = balance[n][2] - balance[n - 1][2];
      d["power_relative"] = power[n - 1] != 0 ? (power[n] - power[n - 1]) / std::abs(power[n - 1]) : 0.0;
    }
  }

 private:
  std::size_t width() const { return 10 + nw_; }   // per wingbeat: F, M, pitch balance, CP, CP⁺, count, CP per wing
  run::System& s_;
  std::vector<int> wing_of_;
  InsectMotion im_;
  long spw_, beats_;
  std::size_t nw_ = 0;
  double S_ = 1, weight_ = 1, w_per_kg_ = 1;
  std::vector<double> sums_;
};

}  // namespace

bool is_cfd_flight_case(const Case& c) {
  std::string model;
  return flight::is_flight_case(c, &model) && model == "cfd";
}

HoverCase read_hover_case(Case& c, const BodyMotion* body, const flight::Insect* follow) {
  HoverCase hc;
  hc.file = c.file();
  hc.name = c.name();
  Section root = c.root();
  flight::FlightCase fc = flight::read_flight_case(c);
  Section fl = root.sub("flight");
  if (!fc.tethered && body == nullptr)
    fl.fail("mode", "\"tethered\" (the body held fixed: free flight through the flow solver is not built yet; "
            "aero.model = \"quasi-steady\" flies free)", "\"free\"");
  hc.steps_per_wingbeat = fc.steps;
  const double beats = fc.wingbeats;
  if (body == nullptr && (std::abs(beats - std::round(beats)) > 1e-12 || beats > 1000))
    fl.fail("wingbeats", "a whole number of wingbeats up to 1000 (the CFD run's means are per wingbeat)", std::to_string(beats));
  hc.wingbeats = std::max(1L, long(std::ceil(beats - 1e-12)));   // free flight (body given): the integrator's

  if (root.is_table("time"))
    root.fail("time", "no [time] table: flight.steps_per_wingbeat and flight.wingbeats set the time step and the steps", "[time]");
  if (root.sub("flow").has("re"))
    root.sub("flow").fail("re", "no flow.re: the insect's Reynolds number sets it (insect.reynolds, " + fc.insect_file.string() + ")");
  run::FlowControls ctl = run::read_flow_controls(root, false);
  run::refuse_multigrid(root, ctl, "an insect run (its wing grids' slits have no coarse form)");
  ctl.set_time_step(fc.insect.T / double(hc.steps_per_wingbeat));   // and β by the rule unless flow.beta is given
  static_cast<run::RunControls&>(hc) = ctl;
  hc.steady = false;
  // The loads' stopping rule (docs/numerics.md "Stopping on the loads"): a fraction of the weight.
  hc.pc.monitor_tol = root.sub("solver").get("load_tolerance", 0.0);
  if (!(hc.pc.monitor_tol >= 0 && hc.pc.monitor_tol < 1))
    root.sub("solver").fail("load_tolerance", "0 (off) or a change of the loads still to come below 1 (a fraction of the weight)",
                            std::to_string(hc.pc.monitor_tol));
  hc.steps = hc.wingbeats * hc.steps_per_wingbeat;
  Section out = root.sub("output");
  for (double p : out.get("field_phases", std::vector<double>{})) {   // t/T within a wingbeat
    if (!(p >= 0 && p < 1)) out.fail("field_phases", "phases t/T in [0, 1)", std::to_string(p));
    hc.fields_at.push_back(std::lround(p * double(hc.steps_per_wingbeat)) % hc.steps_per_wingbeat);
  }
  hc.fields_cycle = hc.fields_at.empty() ? 0 : hc.steps_per_wingbeat;

  const meshgen::MeshCase m = meshgen::read_mesh_case(c);
  if (m.kind != "insect") root.sub("mesh").fail("kind", "\"insect\" (the wing grids and the background of a CFD flight case)", m.kind);
  const meshgen::GridSystem gs = meshgen::build_grid_system(m);
  double points = 0;
  for (const auto& b : gs.blocks) points += double(b.grid.size());
  run::check_run_memory(root.sub("mesh"), "wing", points);
  const BodyMotion bm = body ? *body : BodyMotion::tethered(fc.initial.x, fc.initial.q);
  hc.motion = follow ? std::make_shared<InsectMotion>(follow, bm) : std::make_shared<InsectMotion>(std::move(fc.insect), bm);
  InsectBlocks ib = insect_blocks(gs, m, *hc.motion);
  hc.wing_of = ib.wing;
  // Wings that touch leave no donors between their holes: refuse them before the first step.
  const double T = hc.motion->insect().T;
  std::vector<double> phases;   // 200 instants of the wingbeat for the wall checks
  for (int n = 0; n < 200; ++n) phases.push_back(T * n / 200);
  const WingClearance wc = wing_clearance(gs, ib, phases);
  if (wc.distance < kMinWingClearance) {
    char got[200];
    std::snprintf(got, sizeof got, "%.3g c between %s and %s at t/T = %.3f", wc.distance, gs.blocks[std::size_t(wc.a)].grid.name.c_str(),
                  gs.blocks[std::size_t(wc.b)].grid.name.c_str(), wc.t / T);
    throw InputError(hc.file, "kinematics", "kinematics (and the insect's hinges, root_y_mm in " + fc.insect_file.string() +
                                ") that keep the walls of different wings at least " + std::to_string(kMinWingClearance) +
                                " c apart over the wingbeat", got);
  }
  graph::OversetOptions def;
  def.hole_margin = 0.02;   // c: the wings' sheets stay out of the cut
  def.max_orphans = 200;   // measured worst over a wingbeat: g1 18, g2 4, g3 0 (g3 170 before the slit walk; near the roots, docs/coupling.md)
  const graph::OversetOptions ov = run::read_overset_options(root, def);
  check_walls_in_near_field(gs, ib, m, phases, ov);
  Section bc = root.sub("bc");   // the background's faces: far field at rest unless the case says
  std::array<flow::FaceBc, 6> far;
  for (int f = 0; f < 6; ++f) run::read_face(bc, run::kFaceKeys[f], "farfield", far[std::size_t(f)]);
  hc.setup = insect_setup(gs, std::move(ib), far, hc.file);
  hc.setup.overset = ov;
  // What defines the discrete problem besides the flow keys, time.dt and the grids (the run
  // driver adds those): the time step in wingbeats, the kinematics the case sets, and every
  // wing's motion over a wingbeat (the insect file's kinematics and hinges). flight.wingbeats
  // may grow on restart.
  const flight::Insect::Trim k = hc.motion->insect().trim_params();
  hc.problem.push_back({"flight.steps_per_wingbeat", {double(hc.steps_per_wingbeat)}});
  for (auto [key, v] : {std::pair{"kinematics.alpha_d_deg", k.alpha_d}, {"kinematics.alpha_u_deg", k.alpha_u}, {"kinematics.phi_mean_deg", k.phi_mean}})
    hc.problem.push_back({key, {v * 180 / M_PI}});
  for (std::size_t b = 0; b < hc.setup.blocks.size(); ++b)
    if (hc.setup.motion[b]) hc.problem.push_back({"kinematics (motion of block '" + hc.setup.blocks[b].name + "')", {run::motion_signature(hc.setup.motion[b], T)}});
  std::vector<double> at;   // 100 phases: 40 missed the worst one of hover-g1 (220 orphans at t/T = 0.71, root sheets 0.7 c)
  for (int n = 0; n < 100; ++n) at.push_back(T * n / 100);
  check_orphans(hc.setup, at, hc.file, "every phase of the wingbeat", "t/T", T);
  hc.setup.prm = ctl.prm;
  hc.setup.prm.re = hc.motion->insect().ref.Re;
  hc.setup.far = ctl.far;
  c.check_all_used();
  return hc;
}

int run_hover(HoverCase hc, const run::RunSetup& setup) {
  run::OversetCase oc;   // the overset system takes the blocks from an overset case
  static_cast<run::RunControls&>(oc) = hc;
  oc.name = hc.name;
  oc.file = hc.file;
  oc.setup = std::move(hc.setup);
  run::SystemAndObservers so = run::multi_block_system(oc, setup.threads);
  so.observers.push_back(std::make_unique<HoverLoads>(*so.system, hc));   // checkpoint sums: the wingbeat means
  run::RunSpec spec;
  static_cast<run::RunControls&>(spec) = hc;
  if (spec.pc.monitor_tol > 0) spec.pc.monitor = load_monitor(*so.system, hc);
  spec.case_name = hc.name;
  spec.kind = "hover";
  return run::drive(*so.system, so.observers, spec, setup);
}

}  // namespace flapsim::coupling
