#include "graph/multiblock.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

#include "common/error.hpp"

namespace flapsim::graph {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

MultiBlockSolver::MultiBlockSolver(MultiBlockSetup s)
    : b_(std::move(s.blocks)), motion_(std::move(s.motion)), prm_(s.prm), far_(s.far), threads_(std::max(1, s.threads)),
      arena_(std::make_unique<tbb::task_arena>(threads_)) {
  motion_.resize(b_.size());
  conn_ = std::make_unique<Connectivity>(b_, s.faces, s.overset, s.wall_k);
  norms_.resize(b_.size());
  std::vector<std::pair<int, int>> links;
  for (auto& l : conn_->links()) links.emplace_back(l.donor, l.receiver);
  PseudoGraph::Bodies f;
  f.sweep = [this](int bi) {
    flow::Block& b = b_[std::size_t(bi)];
    flow::fill_ghosts(b, b.q);   // periodic ghosts of receivers written by the last exchange
    norms_[std::size_t(bi)] = flow::residual<kernels::arch>(b, prm_, tt_);
    flow::lusgs_update(b, prm_, tt_);
    flow::apply_bcs(b, prm_, far_);
  };
  f.gather = [this](int e) { gather(conn_->links()[std::size_t(e)], b_); };
  f.scatter = [this](int e) { scatter(conn_->links()[std::size_t(e)], b_); };
  f.reduce = [this] {
    total_ = {};
    for (auto& n : norms_) total_.add(n);   // block order: independent of the schedule
  };
  graph_ = std::make_unique<PseudoGraph>(*arena_, int(b_.size()), links, std::move(f));
  place(0.0);
}

void MultiBlockSolver::place(double t) {
  t_ = t;
  auto t0 = std::chrono::steady_clock::now();
  arena_->execute([&] {
    for (std::size_t bi = 0; bi < b_.size(); ++bi)
      if (motion_[bi]) flow::apply_motion(b_[bi], motion_[bi](t));
    conn_->update(b_);
  });
  timing_.connectivity += seconds_since(t0);
  ++timing_.updates;
}

void MultiBlockSolver::exchange_all() {
  arena_->execute([&] {
    for (auto& l : conn_->links()) gather(l, b_);
    for (auto& l : conn_->links()) scatter(l, b_);
    for (auto& b : b_) flow::apply_bcs(b, prm_, far_);
  });
}

void MultiBlockSolver::set_field(const std::function<std::array<double, 4>(double, double, double)>& f) {
  for (auto& b : b_)
    for (long o = 0; o < b.L.size; ++o) {
      auto v = f(b.x[0][o], b.x[1][o], b.x[2][o]);
      for (int c = 0; c < 4; ++c) b.q[c][o] = v[std::size_t(c)];
    }
  exchange_all();
  for (auto& b : b_) { b.qn = b.q; b.qnm1 = b.q; }
}

void MultiBlockSolver::set_source(const std::function<std::array<double, 4>(double, double, double)>& f) {
  for (auto& b : b_) {
    b.src = kernels::FieldSet(b.L, 4);
    b.has_source = true;
    for (long o = 0; o < b.L.size; ++o) {
      auto v = f(b.x[0][o], b.x[1][o], b.x[2][o]);
      for (int c = 0; c < 4; ++c) b.src[c][o] = v[std::size_t(c)] * b.geo[1][o];   // scaled by 1/J
    }
  }
}

kernels::ResNorms MultiBlockSolver::pseudo_iteration(const flow::TimeTerm& tt) {
  tt_ = tt;
  auto t0 = std::chrono::steady_clock::now();
  arena_->execute([&] { graph_->run(); });
  timing_.pseudo += seconds_since(t0);
  ++timing_.iterations;
  return total_;
}

static double field_points(const std::vector<flow::Block>& blocks) {
  double n = 0;
  for (auto& b : blocks)
    for (int k = b.lo[2]; k < b.hi[2]; ++k)
      for (int j = b.lo[1]; j < b.hi[1]; ++j)
        for (int i = b.lo[0]; i < b.hi[0]; ++i) n += b.iblank.empty() || b.iblank[std::size_t(b.L.at(i, j, k))] == ib_field;
  return n;
}

flow::PseudoReport MultiBlockSolver::iterate(const flow::PseudoControl& pc, const std::string& where,
                                       const std::function<bool(int, const flow::PseudoReport&)>& on_iter, double res0) {
  flow::PseudoReport rep;
  const double np = std::max(1.0, field_points(b_));
  for (int it = 1; it <= pc.max_iterations; ++it) {
    kernels::ResNorms r = pseudo_iteration(tt_);
    rep.iterations = it;
    rep.res = std::sqrt(r.sum_m / np);
    rep.div = r.max_p / prm_.beta;
    if (it == 1) rep.res0 = res0 > 0 ? res0 : rep.res;
    if (!std::isfinite(rep.res) || !std::isfinite(rep.div) || rep.res > 1e8 * std::max(rep.res0, 1e-300) + 1e8) {
      std::ostringstream o;
      o << "diverged at " << where << ", pseudo-iteration " << it << ": RMS momentum residual " << rep.res;
      throw RunError(o.str());
    }
    rep.converged = it >= pc.min_iterations && rep.res <= pc.tolerance * rep.res0 && rep.div <= pc.tol_div;
    if (on_iter && !on_iter(it, rep)) break;
    if (rep.converged) break;
  }
  return rep;
}

flow::PseudoReport MultiBlockSolver::solve_steady(const flow::PseudoControl& pc, const std::function<bool(int, const flow::PseudoReport&)>& on_iter,
                                            double res0) {
  tt_ = {};
  return iterate(pc, "steady iteration", on_iter, res0);
}

flow::PseudoReport MultiBlockSolver::step(double dt, const flow::PseudoControl& pc) {
  auto t0 = std::chrono::steady_clock::now();
  for (auto& b : b_) { b.qnm1 = b.qn; b.qn = b.q; }
  if (n_ == 0) tt_ = {1.0 / dt, 1.0 / dt, 0.0};   // BDF1 start-up
  else {                                            // variable-step BDF2 (docs/numerics.md §6.1)
    double w = dt / dt_prev_;
    tt_ = {(1 + 2 * w) / (1 + w) / dt, (1 + w) / dt, w * w / (1 + w) / dt};
  }
  place(t_ + dt);
  exchange_all();
  flow::PseudoReport r = iterate(pc, "step " + std::to_string(n_ + 1));
  dt_prev_ = dt;
  ++n_;
  timing_.steps += seconds_since(t0);
  ++timing_.step_count;
  return r;
}

}  // namespace flapsim::graph
