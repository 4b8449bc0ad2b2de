#include "coupling/cfd_aero.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <istream>
#include <ostream>

#include "common/error.hpp"
#include "coupling/insect_loads.hpp"

namespace flapsim::coupling {

// Before t0 the start of the path, after t1 its end; in between BodyPath::at. Its rates are the
// path's: v and ω change linearly over the step (BodyPath), so v̇, ω̇ are their differences over h.
struct CfdAero::Path {
  flight::BodyPath p;
  flight::BodyState at(double t) const {
    if (t <= p.t0) return p.x0;
    if (t >= p.t1) return p.x1;
    return p.at(t);
  }
  flight::Accel rates() const {
    const double h = p.t1 - p.t0;
    if (!(h > 0)) return {};
    return {(p.x1.v - p.x0.v) / h, (p.x1.w - p.x0.w) / h};
  }
};

// q, qn, qnm1 of every block (ghosts included) and the time level: what a step changes.
struct CfdAero::Levels {
  long n = 0;
  double t = 0, dt_prev = 0;
  flight::BodyPath path;
  std::vector<std::vector<double>> data;
};


CfdAero::CfdAero(Case& c, int threads, const flight::Insect* kinematics) : path_(std::make_shared<Path>()) {
  std::shared_ptr<Path> p = path_;
  const BodyMotion body{[p](double t) { return p->at(t); }, [p](double) { return p->rates(); }};
  hc_ = read_hover_case(c, &body, kinematics);
  hc_.setup.threads = threads;
  s_ = std::make_unique<graph::MultiBlockSolver>(std::move(hc_.setup));
  if (hc_.pc.monitor_tol > 0) hc_.pc.monitor = load_monitor(*s_, hc_);
  committed_ = std::make_unique<Levels>();
}

CfdAero::~CfdAero() = default;

flight::Loads CfdAero::evaluate(double, const flight::BodyState&) {
  throw RunError("the CFD aerodynamic model is time-marching: use the stepping protocol (flight.integrator = \"heun\")");
}

flight::Loads CfdAero::loads() const { return current_loads(*s_, hc_.wing_of, *hc_.motion); }

flight::Loads CfdAero::start(double t0, const flight::BodyState& x0) {
  path_->p = {t0, t0, x0, x0};
  s_->place(t0);   // the grids at the body's start; the air at rest
  s_->set_field([](double, double, double) { return std::array<double, 4>{0, 0, 0, 0}; });
  keep();
  pending_iterations_ = step_iterations_ = 0;
  return loads();
}

flight::Loads CfdAero::advance(const flight::BodyPath& path) {
  if (std::abs(path.t0 - s_->time()) > 1e-9 * std::max(1.0, std::abs(path.t0))) throw RunError("CFD aerodynamic model: a step from t = " + std::to_string(path.t0) +
                                            " but the flow is at t = " + std::to_string(s_->time()));
  path_->p = path;
  report_ = s_->step(path.t1 - path.t0, hc_.pc);
  pending_iterations_ += report_.iterations;
  return loads();
}

void CfdAero::commit() {
  keep();
  step_iterations_ = pending_iterations_;
  pending_iterations_ = 0;
}

void CfdAero::reject() { put_back(); }

void CfdAero::keep() {
  Levels& l = *committed_;
  l.n = s_->step_index();
  l.t = s_->time();
  l.dt_prev = s_->dt_prev();
  l.path = path_->p;
  l.data.resize(12 * s_->blocks().size());   // allocated at the first commit, reused after
  std::size_t m = 0;
  for (const flow::Block& b : s_->blocks())
    for (const kernels::FieldSet* f : {&b.q, &b.qn, &b.qnm1})
      for (int c = 0; c < 4; ++c, ++m) l.data[m].assign((*f)[c], (*f)[c] + b.L.size);
}

void CfdAero::put_back() {
  const Levels& l = *committed_;
  path_->p = l.path;
  s_->restore(l.n, l.t, l.dt_prev);   // the grids back at t (the connectivity rebuilt there)
  std::size_t m = 0;
  for (flow::Block& b : s_->blocks())
    for (kernels::FieldSet* f : {&b.q, &b.qn, &b.qnm1})
      for (int c = 0; c < 4; ++c, ++m) std::memcpy((*f)[c], l.data[m].data(), sizeof(double) * l.data[m].size());
}

// The committed flow, raw: n, t, dt_prev, the path's end state, then every array.
void CfdAero::save(std::ostream& out) const {
  const Levels& l = *committed_;
  auto put = [&](const void* p, std::size_t n) { out.write(static_cast<const char*>(p), std::streamsize(n)); };
  put(&l.n, sizeof l.n);
  put(&l.t, sizeof l.t);
  put(&l.dt_prev, sizeof l.dt_prev);
  const flight::StateVec x = flight::pack(l.path.x1);
  put(x.data(), sizeof(double) * 13);
  const std::uint64_t arrays = l.data.size();
  put(&arrays, sizeof arrays);
  for (const auto& a : l.data) {
    const std::uint64_t n = a.size();
    put(&n, sizeof n);
    put(a.data(), sizeof(double) * a.size());
  }
}

void CfdAero::restore(std::istream& in) {
  Levels& l = *committed_;
  auto get = [&](void* p, std::size_t n) {
    in.read(static_cast<char*>(p), std::streamsize(n));
    if (!in) throw InputError("flight checkpoint", "cfd", "the CFD model's flow after the flight state (the checkpoint ends early)");
  };
  get(&l.n, sizeof l.n);
  get(&l.t, sizeof l.t);
  get(&l.dt_prev, sizeof l.dt_prev);
  flight::StateVec x;
  get(x.data(), sizeof(double) * 13);
  l.path = {l.t, l.t, flight::unpack(x), flight::unpack(x)};
  std::uint64_t arrays = 0;
  get(&arrays, sizeof arrays);
  const std::size_t expect = 12 * s_->blocks().size();   // q, qn, qnm1 × p, u, v, w
  if (arrays != expect) throw InputError("flight checkpoint", "cfd", std::to_string(expect) + " flow arrays (this case's blocks)", std::to_string(arrays));
  l.data.assign(arrays, {});
  std::size_t m = 0;
  for (const flow::Block& b : s_->blocks())
    for (int a = 0; a < 12; ++a, ++m) {
      std::uint64_t n = 0;
      get(&n, sizeof n);
      if (n != std::uint64_t(b.L.size)) throw InputError("flight checkpoint", "cfd", "arrays of block " + b.name + "'s size", std::to_string(n));
      l.data[m].resize(n);
      get(l.data[m].data(), sizeof(double) * n);
    }
  put_back();
  pending_iterations_ = step_iterations_ = 0;
}

}  // namespace flapsim::coupling
