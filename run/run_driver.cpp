#include "run/run_driver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "common/error.hpp"
#include "common/progress.hpp"
#include "run/fields.hpp"

namespace flapsim::run {

namespace fs = std::filesystem;

namespace {

bool due(long every, long n) { return every > 0 && n % every == 0; }

class Driver {
 public:
  Driver(System& s, Observers& obs, const RunSpec& spec, const RunSetup& setup)
      : s_(s), obs_(obs), spec_(spec), setup_(setup), ckdir_(setup.out / "checkpoint"), prog_(spec.case_name),
        problem_(problem_of(s, spec, s.blocks())) {}

  int run() {
    fs::create_directories(setup_.out);
    restore();
    open_history();
    open_summary();
    try {
      if (spec_.steady) iterate();
      else march();
    } catch (const RunError& e) {   // the last good checkpoint stays as it was
      status_ = dynamic_cast<const DivergedError*>(&e) ? "diverged" : "failed";
      results()["error"] = e.what();
      write_summary();
      throw;
    }
    finish();
    return stopped_ || (spec_.steady && !last_.converged) ? 1 : 0;
  }

 private:
  System& s_;
  Observers& obs_;
  const RunSpec& spec_;
  const RunSetup& setup_;
  const fs::path ckdir_;
  const std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  Progress prog_;
  const ProblemParams problem_;
  CheckpointMeta start_;
  std::unique_ptr<FieldSeries> fields_;
  CsvWriter hist_;
  CsvWriter worst_;   // output.worst_nodes
  Json sum_;
  std::string status_ = "running";
  flow::PseudoReport last_;
  long index_ = 0;           // iterations (steady) or steps done
  long unconverged_ = 0;     // steps whose pseudo-iterations stopped at the cap (the whole run)
  long pseudo_total_ = 0;    // pseudo-iterations of the steps (the whole run)
  long counted_from_ = 0;    // the step pseudo_total_ counts from (a restart from a checkpoint without the counts)
  long pseudo_run_ = 0;      // pseudo-iterations of this run (timings)
  flow::PseudoReport nk_sum_;   // Newton–Krylov: the steps' residual evaluations, sweeps, Krylov iterations (this run)
  bool stopped_ = false;
  long checkpointed_ = -1;   // the index the last checkpoint was written at

  double wall() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
  Json& results() { return sum_["results"]; }

  // restore: the checkpoint checked against this run (its problem, its sums), the time level,
  // the blocks moved there, the fields, the driver's counts and the observers' sums.
  void restore() {
    if (setup_.restart.empty()) return;
    const fs::path dir = checkpoint_dir_of(setup_.restart);
    const fs::path file = checkpoint_file(dir, spec_.case_name);
    Checkpoint ck = read_checkpoint(dir, spec_.case_name, spec_.case_name, s_.blocks());
    if (ck.meta.format >= 3) check_problem(file, ck.meta.problem, problem_);
    if (!spec_.steady && ck.meta.format >= 3) {   // t = n Δt, summed step by step: rounding of n ulps of t
      const double tn = double(ck.meta.step) * spec_.dt;
      if (!(std::abs(ck.meta.time - tn) <= 1e-9 * std::max(1.0, tn)))
        throw InputError(file.string(), "", "a checkpoint whose time is its step times time.dt (" + format_number(tn, "%.17g") + ")",
                         "time " + format_number(ck.meta.time, "%.17g") + " at step " + std::to_string(ck.meta.step) + " (a damaged file)");
    }
    std::vector<std::vector<double>> groups = split_sums(file, ck.meta);
    for (std::size_t i = 0; i < obs_.size(); ++i)
      if (!obs_[i]->accepts(groups[i].size()))
        throw InputError(file.string(), "", std::to_string(obs_[i]->sum_count()) + " running sums in list " + std::to_string(i + 1) +
                                                " (this kind of run's)", std::to_string(groups[i].size()) + " values");
    start_ = ck.meta;
    s_.restore(start_.step, start_.time, start_.dt_prev);
    restore_fields(ck, s_.blocks());
    if (start_.pseudo_iterations >= 0) {
      pseudo_total_ = start_.pseudo_iterations;
      unconverged_ = start_.steps_not_converged;
    } else {
      counted_from_ = start_.step;
    }
    for (std::size_t i = 0; i < obs_.size(); ++i) obs_[i]->restore(groups[i]);
  }

  // The observers' sums, one list each. Format 2 held them as one list, and its multi-block runs
  // ended it with the pseudo-iteration total (an observer then): that becomes the driver's count.
  std::vector<std::vector<double>> split_sums(const fs::path& file, CheckpointMeta& m) {
    if (m.format >= 3) {
      if (m.sums.size() != obs_.size())
        throw InputError(file.string(), "", std::to_string(obs_.size()) + " lists of running sums (this kind of run's)",
                         std::to_string(m.sums.size()));
      return m.sums;
    }
    std::size_t n = 0;
    for (auto& o : obs_) n += o->sum_count();
    std::vector<double> flat = m.sums.empty() ? std::vector<double>{} : m.sums[0];
    if (flat.size() == n + 1) {
      m.pseudo_iterations = long(flat.back());
      m.steps_not_converged = 0;   // not carried: counted from the restart
      flat.pop_back();
    }
    if (flat.size() != n)
      throw InputError(file.string(), "", std::to_string(n) + " running sums (this kind of run's)", std::to_string(flat.size()) + " values");
    std::vector<std::vector<double>> groups;
    std::size_t at = 0;
    for (auto& o : obs_) {
      groups.emplace_back(flat.begin() + long(at), flat.begin() + long(at + o->sum_count()));
      at += o->sum_count();
    }
    return groups;
  }

  void open_history() {
    fields_ = std::make_unique<FieldSeries>(setup_.out / "fields", start_.fields);
    const fs::path path = setup_.out / "history.csv";
    const bool append = !setup_.restart.empty() && fs::exists(path);
    if (append) trim_history(path, spec_.steady ? start_.iterations : start_.step);
    std::vector<Column> cols;
    if (spec_.steady) cols = {{"iteration", ""}};
    else cols = {{"step", ""}, {"t", "c/U"}, {"pseudo_iterations", ""}};
    for (Column c : {Column{"residual", "U^2/c"}, Column{"residual_drop", ""}, Column{"divergence", "U/c"}}) cols.push_back(c);
    for (auto& o : obs_) o->columns(spec_.steady, cols);
    hist_ = CsvWriter(path, cols, append);
    if (spec_.worst_nodes > 0) {
      const fs::path wpath = setup_.out / "worst_nodes.csv";
      const bool wappend = !setup_.restart.empty() && fs::exists(wpath);
      if (wappend) trim_history(wpath, spec_.steady ? start_.iterations : start_.step);
      worst_ = CsvWriter(wpath, {{spec_.steady ? "iteration" : "step", ""}, {"list", ""}, {"rank", ""}, {"block", ""}, {"i", ""}, {"j", ""}, {"k", ""},
                                 {"momentum", "U^2/c"}, {"divergence", "U/c"}, {"share", ""}, {"receivers", ""}, {"holes", ""}, {"set", ""},
                                 {"div_signed", "U/c"}, {"Ru", "U^2/c"}, {"Rv", "U^2/c"}, {"Rw", "U^2/c"}},
                         wappend);
    }
  }

  void open_summary() {
    sum_ = setup_.header.is_object() ? setup_.header : Json::object();
    sum_["case"] = spec_.case_name;
    sum_["kind"] = spec_.kind;
    sum_["inputs"] = Json::object();   // create every top-level key before taking references
    sum_["results"] = Json::object();
    sum_["outputs"] = Json::object();
    Json& in = sum_["inputs"];
    s_.describe(in);
    const flow::FlowParams& prm = s_.params();
    in["flow"]["re"] = prm.re;
    in["flow"]["beta"] = prm.beta;
    in["flow"]["kappa"] = prm.kappa;
    in["flow"]["convection"] = prm.low_floor > 0 ? "low-dissipation" : "fds";
    in["flow"]["upwind_order"] = prm.upwind_order;
    in["solver"]["implicit"] = prm.implicit == flow::Implicit::lusgs ? "lu-sgs" : "block-lu-sgs";
    in["solver"]["cfl"] = prm.cfl;
    in["solver"]["chunks"] = prm.chunks;
    in["solver"]["sweeps"] = prm.sweeps;
    in["solver"]["viscous_diagonal"] = prm.viscous_face_diagonal ? "face" : "node";
    in["solver"]["max_iterations"] = spec_.pc.max_iterations;
    in["solver"]["tolerance"] = spec_.pc.tolerance;
    in["solver"]["divergence"] = spec_.pc.tol_div;
    if (spec_.pc.method == flow::PseudoMethod::newton_krylov) {   // only then: the pseudo-time summaries stay as recorded
      in["solver"]["method"] = "newton-krylov";
      in["solver"]["krylov"] = spec_.pc.nk.krylov;
      in["solver"]["krylov_restarts"] = spec_.pc.nk.restarts;
      in["solver"]["linear_tolerance"] = spec_.pc.nk.linear_tol;
      in["solver"]["cfl_max"] = spec_.pc.nk.cfl_max;
      in["solver"]["cfl_law"] = spec_.pc.nk.law == flow::CflLaw::ser ? "ser" : "constant";
    }
    in["time"]["mode"] = spec_.steady ? "steady" : "unsteady";
    if (!spec_.steady) { in["time"]["dt"] = spec_.dt; in["time"]["steps"] = spec_.steps; }
    if (!setup_.restart.empty()) in["restart"] = setup_.restart;
  }

  // record: a history row, observers' columns after the driver's, and a progress line.
  void record(const flow::PseudoReport& r) {
    const double drop = r.res0 > 0 ? r.res / r.res0 : 0.0;
    std::vector<double> v;
    if (spec_.steady) v = {double(index_)};
    else v = {double(index_), s_.time(), double(r.iterations)};
    for (double x : {r.res, drop, r.div}) v.push_back(x);
    const Tick t{spec_.steady, index_, s_.time(), r};
    for (auto& o : obs_) o->row(t, v);
    hist_.row(v);
    if (worst_.is_open()) record_worst();
    if (setup_.quiet) return;
    std::string extra;
    for (auto& o : obs_) o->progress(t, extra);
    if (spec_.steady)
      prog_.update(double(index_), spec_.pc.max_iterations, "residual " + format_number(r.res) + " drop " + format_number(drop) + " div " + format_number(r.div) + extra);
    else
      prog_.update(double(index_), double(spec_.steps), "t " + format_number(s_.time()) + " pseudo " + std::to_string(r.iterations) + " residual " +
                                                          format_number(r.res) + " div " + format_number(r.div) + extra);
  }

  // worst_nodes.csv (output.worst_nodes, docs/cases.md): where the residual of this step's last
  // pseudo-iteration sits. list 0: per block (rank = block, RMS of |J R_mom| and |∇·u| over its
  // solved nodes, share of Σ|J R_mom|²); 1: the worst nodes by |J R_mom| (share of Σ|J R_mom|²);
  // 2: by |∇·u| (share of Σ|∇·u|²). receivers, holes, set: such nodes in the 3×3×3 neighbourhood.
  void record_worst() {
    const flow::ResidualRanking rr = flow::rank_residuals(s_.blocks(), s_.params().beta, std::size_t(spec_.worst_nodes));
    double sm = 0, sp = 0;
    for (std::size_t b = 0; b < rr.block_sum_m.size(); ++b) { sm += rr.block_sum_m[b]; sp += rr.block_sum_p[b]; }
    const double x = double(index_);
    for (std::size_t b = 0; b < rr.block_sum_m.size(); ++b) {
      const double n = std::max(1.0, rr.block_points[b]);
      worst_.row({x, 0, double(b), double(b), -1, -1, -1, std::sqrt(rr.block_sum_m[b] / n), std::sqrt(rr.block_sum_p[b] / n),
                  sm > 0 ? rr.block_sum_m[b] / sm : 0.0, 0, 0, 0, 0, 0, 0, 0});
    }
    for (int list : {1, 2}) {
      const auto& w = list == 1 ? rr.by_momentum : rr.by_divergence;
      for (std::size_t r = 0; r < w.size(); ++r) {
        const flow::NodeResidual& n = w[r];
        const double share = list == 1 ? (sm > 0 ? n.mom * n.mom / sm : 0.0) : (sp > 0 ? n.div * n.div / sp : 0.0);
        worst_.row({x, double(list), double(r + 1), double(n.block), double(n.i), double(n.j), double(n.k), n.mom, n.div, share,
                    double(n.receivers), double(n.holes), double(n.set), n.r[0], n.r[1], n.r[2], n.r[3]});
      }
    }
  }

  void write_fields() { fields_->write(s_.blocks(), index_, spec_.steady ? double(index_) : s_.time()); }

  // checkpoint: after the fields of the same index (it lists the series written so far).
  void checkpoint(long iterations, double res0) {
    CheckpointMeta m;
    m.case_name = spec_.case_name;
    m.step = s_.step_index();
    m.time = s_.time();
    m.dt_prev = s_.dt_prev();
    m.iterations = iterations;
    m.res0 = res0;
    m.problem = problem_;
    m.pseudo_iterations = pseudo_total_;
    m.steps_not_converged = unconverged_;
    for (auto& o : obs_) o->sums(m.sums.emplace_back());
    m.fields = fields_->series();
    write_checkpoint(ckdir_, spec_.case_name, s_.blocks(), m);
    checkpointed_ = index_;
  }

  bool interrupted() { return stopped_ = stopped_ || interrupt_requested(); }

  // advance (steady): pseudo-iterations until converged, what is left of the budget after a restart.
  void iterate() {
    const long it0 = start_.iterations;
    index_ = it0;
    prog_.count_from(double(it0));
    flow::PseudoControl pc = spec_.pc;
    pc.max_iterations = int(std::max(0L, long(spec_.pc.max_iterations) - it0));
    pc.min_iterations = int(std::max(1L, long(spec_.pc.min_iterations) - it0));
    auto on_iter = [&](int it, const flow::PseudoReport& r) {
      index_ = it0 + it;
      last_ = r;
      ++pseudo_run_;
      record(r);
      if (spec_.fields_due(index_)) write_fields();
      if (due(spec_.checkpoint_every, index_) && !r.converged) checkpoint(index_, r.res0);
      return !interrupted();
    };
    if (pc.max_iterations > 0) last_ = s_.solve_steady(pc, on_iter, start_.res0);
    if (checkpointed_ != index_) checkpoint(index_, last_.res0 > 0 ? last_.res0 : start_.res0);
    status_ = stopped_ ? "interrupted" : last_.converged ? "converged" : "not converged";
  }

  // advance (unsteady): physical steps to the case's last.
  void march() {
    index_ = s_.step_index();
    prog_.count_from(double(index_));
    while (index_ < spec_.steps) {
      last_ = s_.step(spec_.dt, spec_.pc);
      index_ = s_.step_index();
      pseudo_total_ += last_.iterations;
      nk_sum_.evaluations += last_.evaluations;
      nk_sum_.preconditioner += last_.preconditioner;
      nk_sum_.linear += last_.linear;
      pseudo_run_ += last_.iterations;
      if (!last_.converged) ++unconverged_;
      record(last_);
      if (spec_.fields_due(index_)) write_fields();
      if (due(spec_.checkpoint_every, index_)) checkpoint(0, 0);
      if (interrupted()) break;
    }
    if (checkpointed_ != index_) checkpoint(0, 0);
    status_ = stopped_ ? "interrupted" : "completed";
  }

  // probes: sampled from the end state (points no block holds are skipped).
  void probes() {
    sum_["outputs"]["probes"] = write_probes(setup_.out, spec_.probes, [&](const LineProbe& p) {
      std::vector<ProbeSample> line;
      for (int m = 0; m < p.points; ++m) {
        ProbeSample ps;
        const double f = double(m) / double(p.points - 1);
        for (int c = 0; c < 3; ++c) ps.x[std::size_t(c)] = p.from[std::size_t(c)] + f * (p.to[std::size_t(c)] - p.from[std::size_t(c)]);
        ps.found = s_.sample(ps.x, ps.q);
        line.push_back(ps);
      }
      return line;
    }, results());
  }

  void write_summary() {
    Json& res = results();
    res["status"] = status_;
    res["wall_time_s"] = wall();
    Json& o = sum_["outputs"];
    o["history"] = "history.csv";
    o["fields"] = fields_->series().empty() ? Json() : Json("fields/flow.pvd");
    o["checkpoint"] = "checkpoint/";
    if (!o.find("probes")) o["probes"] = Json(Json::Array{});
    atomic_write(setup_.out / "summary.json", sum_.dump());
  }

  // finish: the end state's fields (unless just written), probes, results, summary.json.
  void finish() {
    if (!spec_.fields_due(index_)) write_fields();
    for (auto& o : obs_) o->finish(spec_.steady);
    probes();
    Json& res = results();
    double points = 0;
    for (const flow::Block& b : s_.blocks()) points += double(b.L.points());
    if (spec_.steady) {
      res["iterations"] = index_;
      res["converged"] = last_.converged;
    } else {
      const long ran = index_ - start_.step;
      res["steps"] = index_;
      res["time"] = s_.time();
      res["pseudo_iterations_total"] = pseudo_total_;
      res["pseudo_iterations_per_step"] = double(pseudo_total_) / double(std::max(1L, index_ - counted_from_));
      res["steps_not_converged"] = unconverged_;
      res["wall_time_per_step_s"] = ran > 0 ? wall() / double(ran) : 0.0;
    }
    res["residual"] = last_.res;
    res["residual_drop"] = last_.res0 > 0 ? last_.res / last_.res0 : 0.0;
    res["divergence_max"] = last_.div;
    res["ns_per_point_iteration"] = pseudo_run_ > 0 ? 1e9 * wall() / (points * double(pseudo_run_)) : 0.0;
    if (spec_.pc.method == flow::PseudoMethod::newton_krylov) {   // iterations above are Newton steps
      const flow::PseudoReport& n = spec_.steady ? last_ : nk_sum_;
      res["newton"]["residual_evaluations"] = n.evaluations;
      res["newton"]["preconditioner_sweeps"] = n.preconditioner;
      res["newton"]["krylov_iterations"] = n.linear;
      res["newton"]["cfl_last"] = last_.cfl;
    }
    for (auto& o : obs_) o->summary(sum_, res);
    write_summary();
    if (!setup_.quiet)
      prog_.finish(spec_.steady ? status_ + " after " + std::to_string(index_) + " iterations, residual drop " + format_number(res["residual_drop"].number())
                                : status_ + " at step " + std::to_string(index_));
    if (stopped_)
      std::fprintf(stderr, "flapsim: interrupted; checkpoint in %s (continue with --restart %s)\n", ckdir_.c_str(), setup_.out.c_str());
  }
};

}  // namespace

ProblemParams problem_of(const System& system, const RunSpec& spec, std::span<const flow::Block> blocks) {
  ProblemParams p = spec.problem;
  const flow::FlowParams& prm = system.params();
  // time first: a case without flow.beta takes its β from Δt (flow::unsteady_beta), and the
  // refusal names the first key that differs, the cause rather than its consequence.
  p.push_back({"time.mode", {spec.steady ? 0.0 : 1.0}});   // 0 steady, 1 unsteady
  if (!spec.steady) p.push_back({"time.dt", {spec.dt}});
  for (auto [key, v] : {std::pair{"flow.re", prm.re}, {"flow.beta", prm.beta}, {"flow.kappa", prm.kappa}, {"flow.entropy_fix", prm.entropy}})
    p.push_back({key, {v}});
  if (prm.upwind_order != 3) p.push_back({"flow.upwind_order", {double(prm.upwind_order)}});
  if (prm.low_floor > 0) {   // convection = "low-dissipation"
    p.push_back({"flow.dissipation_floor", {prm.low_floor}});
    p.push_back({"flow.dissipation_scale", {prm.low_scale}});
  }
  for (const flow::Block& b : blocks)
    p.push_back({blocks.size() == 1 ? std::string("grid") : "grid of block '" + b.name + "'", {grid_signature(b)}});
  // The boundary conditions: per face its row of the BC table (the row's index in
  // flow::bc_kinds()), the wall's slip velocity, and a sub-face's row (-1: none), direction and
  // index range. A restart onto a wall turned symmetry plane is another problem.
  const auto row = [](flow::Bc r) { return r == nullptr ? -1.0 : double(r - flow::bc_kinds().data()); };
  for (const flow::Block& b : blocks)
    for (int f = 0; f < 6; ++f) {
      const flow::FaceBc& fb = b.bc[std::size_t(f)];
      p.push_back({"bc." + std::string(kFaceKeys[f]) + (blocks.size() == 1 ? std::string() : " of block '" + b.name + "'"),
                   {row(fb.type), fb.slip[0], fb.slip[1], fb.slip[2], row(fb.part), double(fb.part_dir), double(fb.part_lo), double(fb.part_hi)}});
    }
  system.problem(p);
  return p;
}

int drive(System& system, Observers& observers, const RunSpec& spec, const RunSetup& setup) {
  return Driver(system, observers, spec, setup).run();
}

}  // namespace flapsim::run
