#include "run/flow_case.hpp"

#include "run/warm_start.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <unistd.h>

#include "meshgen/boxes.hpp"

namespace flapsim::run {

bool RunControls::fields_due(long n) const {
  if (fields_every > 0 && n % fields_every == 0) return true;
  return fields_cycle > 0 && std::find(fields_at.begin(), fields_at.end(), n % fields_cycle) != fields_at.end();
}

bool is_flow_case(const Case& c) { return c.root().is_table("flow"); }

void check_block_points(const Section& s, const char* key, double points) {
  if (points > double(kMaxBlockPoints)) {
    char got[64];
    std::snprintf(got, sizeof got, "%.0f points", points);
    s.fail(key, "at most " + std::to_string(kMaxBlockPoints) + " (2^27) points in one block (ni·nj·nk)", got);
  }
}

double physical_memory() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? double(pages) * double(page) : 1e300;   // unknown: no bound
}

void check_run_memory(const Section& s, const char* key, double total_points, double memory) {
  const double need = kBytesPerPoint * total_points;
  if (need > memory) {
    char e[160], got[96];
    std::snprintf(e, sizeof e, "a run that fits in memory: %.0f points × %.0f bytes per point within the machine's %.1f GB",
                  total_points, kBytesPerPoint, memory / 1e9);
    std::snprintf(got, sizeof got, "an estimate of %.1f GB", need / 1e9);
    s.fail(key, e, got);
  }
}

std::array<int, 3> read_positive3(const Section& s, const char* key, std::array<int, 3> def) {
  auto v = s.get(key, std::vector<long>{def[0], def[1], def[2]});
  if (v.size() != 3) s.fail(key, "an array of 3 integers", std::to_string(v.size()) + " values");
  double points = 1;   // each count <= 2^27 below, so the product is exact enough in a double
  for (long x : v) {
    if (x <= 0) s.fail(key, "3 positive integers", std::to_string(x));
    if (x > kMaxBlockPoints) s.fail(key, "3 integers of at most " + std::to_string(kMaxBlockPoints) + " (2^27) each", std::to_string(x));
    points *= double(x);
  }
  check_block_points(s, key, points);
  return {int(v[0]), int(v[1]), int(v[2])};
}

std::string read_face(const Section& bc, const char* key, const char* def, flow::FaceBc& f,
                      std::initializer_list<FaceMarker> markers) {
  const bool table = bc.is_table(key);
  const Section at = table ? bc.sub(key) : bc;
  const char* k = table ? "type" : key;
  const std::string name = at.get(k, def);
  if (table) f.slip = at.get("velocity", std::array<double, 3>{0, 0, 0});
  std::string names;
  for (const FaceMarker& m : markers) {
    if (name == m.name) { f.type = flow::bc_kind(m.as); return name; }
    names += std::string(names.empty() ? "" : ", ") + "\"" + m.name + "\"";
  }
  for (const flow::BcKind& r : flow::bc_kinds()) {
    if (name == r.name) { f.type = &r; return name; }
    names += std::string(names.empty() ? "" : ", ") + "\"" + r.name + "\"";
  }
  at.fail(k, "one of " + names, "\"" + name + "\"");
}

meshgen::BoxSpec read_box_spec(const Section& g, std::array<int, 3> default_points) {
  meshgen::BoxSpec bs;
  bs.n = read_positive3(g, "points", default_points);
  bs.lo = g.get("lo", bs.lo);
  bs.hi = g.get("hi", bs.hi);
  for (int d = 0; d < 3; ++d)
    if (!(bs.hi[d] > bs.lo[d])) g.fail("hi", "hi > lo in every direction", "hi[" + std::to_string(d) + "] <= lo[" + std::to_string(d) + "]");
  bs.cluster = g.get("cluster", bs.cluster);
  bs.wave = g.get("wave", 0.0);
  if (std::fabs(bs.wave) > 0.12) g.fail("wave", "|wave| <= 0.12 (larger folds the grid)", std::to_string(bs.wave));
  return bs;
}

std::array<double, 4> InitialField::at(double x, double y, double z, double p0, const std::array<double, 3>& u0) const {
  const double uniform[4] = {p0, u0[0], u0[1], u0[2]};
  std::array<double, 4> r;
  if (from) {   // outside every old block: the uniform [initial] state
    if (!from->at({x, y, z}, r.data())) std::copy(uniform, uniform + 4, r.begin());
    return r;
  }
  for (std::size_t c = 0; c < 4; ++c) r[c] = q[c] ? (*q[c])(x, y, z) : uniform[c];
  return r;
}

InitialField read_initial_field(const Section& root) {
  InitialField f;
  Section t = root.sub("initial_field");
  const char* keys[4] = {"p", "u", "v", "w"};
  for (std::size_t c = 0; c < 4; ++c) {
    if (!t.has(keys[c])) continue;
    const std::string text = t.require_string(keys[c]);
    try {
      f.q[c] = std::make_shared<const Expression>(text);
    } catch (const std::invalid_argument& e) {
      t.fail(keys[c], "an expression in x, y, z (muparser syntax, pi defined)", "\"" + text + "\": " + e.what());
    }
  }
  if (t.has("from") || t.has("case")) {
    if (f.q[0] || f.q[1] || f.q[2] || f.q[3])
      t.fail("from", "either expressions (p, u, v, w) or a previous run (from, case), not both");
    if (!t.has("from")) t.fail("from", "the previous run's directory beside initial_field.case");
    if (!t.has("case")) t.fail("case", "the case file the run in initial_field.from ran, beside initial_field.from");
    f.from = WarmSource::load(t, t.require_string("case"), t.require_string("from"));
  }
  return f;
}

std::function<std::array<double, 4>(double, double, double)> initial_state(const InitialField& init, double p0,
                                                                         const std::array<double, 3>& u0) {
  return [init, p0, u0](double x, double y, double z) { return init.at(x, y, z, p0, u0); };
}

std::function<std::array<double, 4>(double, double, double)> FlowControls::initial_state() const {
  return run::initial_state(init, p0, u0);
}

void FlowControls::set_time_step(double dt_) {
  dt = dt_;
  if (!beta_given) prm.beta = flow::unsteady_beta(dt, prm.cfl);
}

void refuse_multigrid(const Section& root, const FlowControls& c, const std::string& what) {
  if (c.mg.levels > 1)
    root.sub("solver").fail("multigrid", "1: " + what + " has no multigrid yet (single-block and overset cases have)", std::to_string(c.mg.levels));
}

FlowControls read_flow_controls(const Section& root, bool time_table) {
  FlowControls c;
  Section fl = root.sub("flow");
  c.prm.re = fl.positive("re", 100.0);
  c.beta_given = fl.has("beta");
  c.prm.beta = fl.positive("beta", flow::kSteadyBeta);
  c.prm.kappa = fl.get("kappa", 1.0 / 3.0);
  if (c.prm.kappa < -1 || c.prm.kappa > 1) fl.fail("kappa", "a number in [-1, 1] (1/3: third order)", std::to_string(c.prm.kappa));
  c.prm.entropy = fl.get("entropy_fix", 0.0);
  if (c.prm.entropy < 0) fl.fail("entropy_fix", "a fraction >= 0 of the spectral radius", std::to_string(c.prm.entropy));
  if (fl.choice("convection", "fds", {"fds", "low-dissipation"}) == "low-dissipation") {
    c.prm.low_floor = fl.positive("dissipation_floor", kDissipationFloor);
    c.prm.low_scale = fl.positive("dissipation_scale", 1.0);
    if (c.prm.low_scale > 1) fl.fail("dissipation_scale", "a factor in (0, 1] of the upwind dissipation", std::to_string(c.prm.low_scale));
  }
  const long order = fl.get("upwind_order", 3L);
  if (order != 3 && order != 5) fl.fail("upwind_order", "3 (the kappa-scheme) or 5 (fifth-order upwind-biased)", std::to_string(order));
  c.prm.upwind_order = int(order);

  Section in = root.sub("initial");
  c.p0 = in.get("pressure", 0.0);
  c.u0 = in.get("velocity", c.u0);
  c.init = read_initial_field(root);
  Section fs = root.sub("freestream");
  c.far.p = fs.get("pressure", 0.0);
  c.far.u = fs.get("velocity", c.far.u);
  c.problem.push_back({fs.path("pressure"), {c.far.p}});
  c.problem.push_back({fs.path("velocity"), {c.far.u.begin(), c.far.u.end()}});

  if (time_table) {
    Section tm = root.sub("time");
    c.steady = tm.choice("mode", "steady", {"steady", "unsteady"}) == "steady";
    c.dt = tm.positive("dt", 0.01);
    c.steps = tm.get("steps", 100L);
    if (!c.steady && c.steps <= 0) tm.fail("steps", "a positive number of steps for an unsteady case", std::to_string(c.steps));
  } else {
    c.steady = false;
  }

  Section so = root.sub("solver");
  c.prm.cfl = so.positive("cfl", 100.0);
  c.prm.chunks = so.positive("chunks", 2);
  c.prm.implicit = so.choice("implicit", "block-lu-sgs", {"block-lu-sgs", "lu-sgs"}) == "lu-sgs" ? flow::Implicit::lusgs : flow::Implicit::block_lusgs;
  c.prm.sweeps = so.positive("sweeps", 1);
  c.prm.viscous_face_diagonal = so.choice("viscous_diagonal", "node", {"node", "face"}) == "face";
  if (c.prm.viscous_face_diagonal && c.prm.implicit == flow::Implicit::lusgs)
    so.fail("viscous_diagonal", "\"node\" with implicit = \"lu-sgs\" (the face form is the block split's)", "\"face\"");
  if (c.prm.sweeps > 1 && c.prm.implicit == flow::Implicit::lusgs)
    so.fail("sweeps", "1 with implicit = \"lu-sgs\" (more sweeps need the block split)", std::to_string(c.prm.sweeps));
  c.pc.max_iterations = so.positive("max_iterations", c.steady ? 20000 : 50);
  c.pc.min_iterations = so.positive("min_iterations", 1);
  if (c.pc.min_iterations > c.pc.max_iterations)
    so.fail("min_iterations", "solver.min_iterations <= solver.max_iterations (" + std::to_string(c.pc.max_iterations) + ")",
            std::to_string(c.pc.min_iterations));
  c.pc.tolerance = so.positive("tolerance", c.steady ? 1e-6 : 1e-3);
  c.pc.tol_div = so.positive("divergence", c.steady ? 1e-5 : 1e-3);
  // Newton–Krylov (docs/numerics.md "Newton–Krylov"): max_iterations counts Newton steps.
  c.pc.method = so.choice("method", "pseudo-time", {"pseudo-time", "newton-krylov"}) == "newton-krylov" ? flow::PseudoMethod::newton_krylov
                                                                                                       : flow::PseudoMethod::pseudo_time;
  flow::NewtonKrylovControl& nk = c.pc.nk;
  nk.krylov = so.positive("krylov", nk.krylov);
  nk.restarts = so.positive("krylov_restarts", nk.restarts);
  nk.linear_tol = so.positive("linear_tolerance", nk.linear_tol);
  if (nk.linear_tol >= 1.0) so.fail("linear_tolerance", "a linear residual drop below 1", std::to_string(nk.linear_tol));
  nk.cfl_max = so.positive("cfl_max", nk.cfl_max);
  if (nk.cfl_max < c.prm.cfl)
    so.fail("cfl_max", "solver.cfl_max >= solver.cfl (" + std::to_string(c.prm.cfl) + ")", std::to_string(nk.cfl_max));
  nk.law = so.choice("cfl_law", "ser", {"ser", "constant"}) == "ser" ? flow::CflLaw::ser : flow::CflLaw::constant;

  // FAS multigrid (docs/numerics.md "Multigrid"): levels counts the fine grid; a pseudo-iteration
  // (max_iterations, the stopping rule) is then one cycle.
  c.mg.levels = so.positive("multigrid", 1);
  if (c.mg.levels > 12) so.fail("multigrid", "a number of grid levels from 1 (none) to 12", std::to_string(c.mg.levels));
  if (c.mg.levels > 1 && c.pc.method == flow::PseudoMethod::newton_krylov)
    so.fail("multigrid", "1 with method = \"newton-krylov\" (its steps are not pseudo-iterations)", std::to_string(c.mg.levels));
  for (auto [key, v] : {std::pair{"multigrid_pre", &c.mg.pre}, std::pair{"multigrid_post", &c.mg.post}}) {
    const long n = so.get(key, long(*v));
    if (n < 0 || n > 100) so.fail(key, "a number of smoothing steps from 0 to 100", std::to_string(n));
    *v = int(n);
  }
  c.mg.coarsest = so.positive("multigrid_coarsest", c.mg.coarsest);
  c.mg.gamma = so.choice("multigrid_cycle", "v", {"v", "w"}) == "w" ? 2 : 1;
  if (c.mg.pre + c.mg.post < 1) so.fail("multigrid_post", "at least one smoothing step before or after the coarse correction", "0");
  if (c.mg.coarsest > 1000) so.fail("multigrid_coarsest", "a number of smoothing steps up to 1000", std::to_string(c.mg.coarsest));

  Section out = root.sub("output");
  c.fields_every = out.get("fields_every", 0L);
  c.checkpoint_every = out.get("checkpoint_every", c.steady ? 2000L : 50L);
  if (c.fields_every < 0) out.fail("fields_every", "0 (end only) or a positive count", std::to_string(c.fields_every));
  c.worst_nodes = out.get("worst_nodes", 0L);
  if (c.worst_nodes < 0 || c.worst_nodes > 100000) out.fail("worst_nodes", "0 (none) or a count up to 100000", std::to_string(c.worst_nodes));
  if (c.checkpoint_every < 0) out.fail("checkpoint_every", "0 (end only) or a positive count", std::to_string(c.checkpoint_every));
  c.probes = read_probes(root);
  if (time_table && !c.steady) c.set_time_step(c.dt);   // after [solver]: the rule's β takes the CFL
  return c;
}

flow::PrescribedMotion read_motion(const Section& s, ProblemParams& problem) {
  flow::PrescribedMotion m;
  Section mo = s.sub("motion");
  m.velocity = mo.get("velocity", m.velocity);
  m.omega = mo.get("omega", m.omega);
  m.center = mo.get("center", m.center);
  for (auto [key, v] : {std::pair{"velocity", m.velocity}, {"omega", m.omega}, {"center", m.center}})
    problem.push_back({mo.path(key), {v.begin(), v.end()}});
  return m;
}

FlowCase read_flow_case(Case& c) {
  FlowCase fc;
  Section root = c.root();
  fc.file = c.file();
  fc.name = c.name();

  Section g = root.sub("grid");
  std::string type = g.choice("type", "box", {"box"});
  const meshgen::BoxSpec bs = read_box_spec(g, {33, 33, 2});
  check_run_memory(g, "points", double(bs.n[0]) * bs.n[1] * bs.n[2]);
  fc.grid = meshgen::box(bs, fc.name);

  Section bc = root.sub("bc");
  for (int f = 0; f < 6; ++f) read_face(bc, kFaceKeys[f], DefaultFace::single_block, fc.bc[std::size_t(f)]);

  static_cast<FlowControls&>(fc) = read_flow_controls(root);
  if (fc.mg.levels > 1) {
    const std::string why = flow::multigrid_refusal(fc.bc);
    if (!why.empty()) root.sub("solver").fail("multigrid", "1 on a block with " + why + " (no coarse form)", std::to_string(fc.mg.levels));
  }
  fc.motion = read_motion(root, fc.problem);
  c.check_all_used();
  return fc;
}

}  // namespace flapsim::run
