#include "run/systems.hpp"

#include <algorithm>
#include <cmath>

#include "flow/locate.hpp"
#include "graph/multiblock.hpp"

namespace flapsim::run {

namespace {

// What both solvers offer under the same names.
template <class Solver>
class SolverSystem : public System {
 public:
  template <class... Args>
  explicit SolverSystem(Args&&... args) : s_(std::forward<Args>(args)...) {}
  const flow::FlowParams& params() const override { return s_.params(); }
  long step_index() const override { return s_.step_index(); }
  double time() const override { return s_.time(); }
  double dt_prev() const override { return s_.dt_prev(); }
  void restore(long n, double t, double dt_prev) override { s_.restore(n, t, dt_prev); }
  flow::PseudoReport solve_steady(const flow::PseudoControl& pc, const std::function<bool(int, const flow::PseudoReport&)>& on_iter,
                                  double res0) override {
    return s_.solve_steady(pc, on_iter, res0);
  }
  flow::PseudoReport step(double dt, const flow::PseudoControl& pc) override { return s_.step(dt, pc); }
 protected:
  Solver s_;
};

class SingleBlock : public SolverSystem<flow::FlowSolver> {
 public:
  SingleBlock(const FlowCase& fc, int threads)
      : SolverSystem(flow::make_block(fc.grid, fc.bc, fc.file), fc.prm, fc.far, fc.motion, threads) {
    s_.set_field(fc.initial_state());
    s_.enable_multigrid(fc.grid, fc.bc, fc.file, fc.mg);
  }
  std::span<flow::Block> blocks() override { return {&s_.block(), 1}; }
  bool sample(const std::array<double, 3>& x, double q[4]) const override {
    const flow::Block& b = s_.block();
    const flow::CellHit h = flow::locate(b, x);
    for (int c = 0; c < 4; ++c) q[c] = h.found ? flow::interpolate(b.L, b.q[c], h) : std::nan("");
    return h.found;
  }
  void describe(Json& in) const override {
    const flow::Block& b = s_.block();
    in["grid"]["dims"] = Json::array(std::vector<int>{b.L.ni, b.L.nj, b.L.nk});
    in["grid"]["points"] = b.L.points();
    if (const flow::Multigrid* mg = s_.multigrid()) {
      Json& m = in["solver"]["multigrid"];
      m["levels"] = mg->levels();
      m["pre"] = mg->control().pre;
      m["post"] = mg->control().post;
      m["coarsest"] = mg->control().coarsest;
      std::vector<Json> dims;
      for (int l = 1; l < mg->levels(); ++l) {
        const kernels::Layout& L = mg->coarse(l).L;
        dims.push_back(Json::array(std::vector<int>{L.ni, L.nj, L.nk}));
      }
      m["coarse_dims"] = Json::array(dims);
    }
  }
  const flow::FlowSolver& solver() const { return s_; }
};

// Δt/Δτ over the solved nodes after each step (unsteady): its range per step in the history,
// over the run in the results.
class DualTimeRatio : public Observer {
 public:
  DualTimeRatio(const SingleBlock& s, double dt) : s_(s), dt_(dt) {}
  void columns(bool steady, std::vector<Column>& c) const override {
    if (!steady) c.insert(c.end(), {{"dt_over_dtau_min", ""}, {"dt_over_dtau_max", ""}});
  }
  void row(const Tick& t, std::vector<double>& v) override {
    if (t.steady) return;
    const auto r = s_.solver().dt_over_dtau(dt_);
    range_ = {std::min(range_[0], r[0]), std::max(range_[1], r[1])};
    v.insert(v.end(), {r[0], r[1]});
  }
  void summary(Json&, Json& res) override {
    if (range_[1] > 0) res["dt_over_dtau"] = Json::array(std::vector<double>{range_[0], range_[1]});
  }

 private:
  const SingleBlock& s_;
  double dt_;
  std::array<double, 2> range_{1e300, 0};
};

class MultiBlock : public SolverSystem<graph::MultiBlockSolver> {
 public:
  MultiBlock(OversetCase& oc, int threads) : MultiBlock(oc, threads, oc.setup.overset, oc.setup.faces) {}
  std::span<flow::Block> blocks() override { return s_.blocks(); }
  bool sample(const std::array<double, 3>& x, double q[4]) const override { return conn().sample(s_.blocks(), x, q); }
  void describe(Json& in) const override {
    for (std::size_t bi = 0; bi < s_.blocks().size(); ++bi) {
      const flow::Block& b = s_.blocks()[bi];
      in["blocks"][b.name]["dims"] = Json::array(std::vector<int>{b.L.ni, b.L.nj, b.L.nk});
      if (bi < levels_.size() && levels_[bi] > 1) in["blocks"][b.name]["multigrid_levels"] = levels_[bi];
    }
  }
  const graph::ConnectivityStats& stats() const { return conn().stats(); }
  graph::MultiBlockTiming timing() const { return s_.timing(); }
  // The hole margin and fringe depth choose the receivers, the overset faces which faces are
  // interpolated: all three change the discrete problem (max_orphans is a check, not a setting).
  void problem(ProblemParams& p) const override {
    p.push_back({"overset.hole_margin", {opt_.hole_margin}});
    p.push_back({"overset.fringe_layers", {double(opt_.fringe_layers)}});
    for (std::size_t b = 0; b < faces_.size(); ++b) {
      std::vector<double> f(faces_[b].begin(), faces_[b].end());
      p.push_back({"overset faces of block '" + s_.blocks()[b].name + "'", f});
    }
  }

 private:
  // The options and faces copied before take() moves the setup into the solver.
  MultiBlock(OversetCase& oc, int threads, graph::OversetOptions opt, std::vector<graph::OversetFaces> faces)
      : SolverSystem(take(oc, threads)), opt_(opt), faces_(std::move(faces)) {
    s_.set_field(initial_state(oc.init, oc.p0, oc.u0));
    levels_ = s_.enable_multigrid(oc.mg);
  }
  graph::OversetOptions opt_;
  std::vector<int> levels_;   // multigrid levels per block (1: none)
  std::vector<graph::OversetFaces> faces_;
  static graph::MultiBlockSetup take(OversetCase& oc, int threads) {
    oc.setup.threads = threads;
    return std::move(oc.setup);
  }
  const graph::Connectivity& conn() const { return s_.connectivity(); }
};

// Receivers, orphans and nodes back from a hole (re-initialised by interpolation) after each
// update; holes and connectivity timings in the results.
class ConnectivityReport : public Observer {
 public:
  explicit ConnectivityReport(const MultiBlock& s) : s_(s) {}
  void columns(bool, std::vector<Column>& c) const override {
    c.insert(c.end(), {{"receivers", ""}, {"orphans", ""}, {"reentered", ""}});
  }
  void row(const Tick&, std::vector<double>& v) override {
    v.insert(v.end(), {double(s_.stats().receivers), double(s_.stats().orphans), double(s_.stats().reentered)});
  }
  void summary(Json&, Json& res) override {
    res["receivers"] = s_.stats().receivers;
    res["orphans"] = s_.stats().orphans;
    res["holes"] = s_.stats().holes;
    if (!s_.stats().orphan_notes.empty()) res["orphan_notes"] = Json::array(s_.stats().orphan_notes);   // the last update's first few
    const graph::MultiBlockTiming T = s_.timing();
    res["connectivity_s_per_update"] = T.updates > 0 ? T.connectivity / double(T.updates) : 0.0;
    res["pseudo_iteration_s"] = T.iterations > 0 ? T.pseudo / double(T.iterations) : 0.0;
  }

 private:
  const MultiBlock& s_;
};

}  // namespace

SystemAndObservers single_block_system(const FlowCase& fc, int threads) {
  auto s = std::make_unique<SingleBlock>(fc, threads);
  SystemAndObservers r;
  r.observers.push_back(std::make_unique<DualTimeRatio>(*s, fc.dt));
  r.system = std::move(s);
  return r;
}

SystemAndObservers multi_block_system(OversetCase& oc, int threads) {
  auto s = std::make_unique<MultiBlock>(oc, threads);
  SystemAndObservers r;
  r.observers.push_back(std::make_unique<ConnectivityReport>(*s));
  r.system = std::move(s);
  return r;
}

}  // namespace flapsim::run
