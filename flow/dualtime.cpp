#include "flow/dualtime.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <tuple>

#include "common/error.hpp"

namespace flapsim::flow {

namespace {

const char* const var_names[4] = {"p", "u", "v", "w"};

bool field_node(const Block& b, long o) { return b.solved_node(o); }

// Solved field nodes of the system: the count the RMS residual is taken over.
double field_points(std::span<const Block> blocks) {
  double n = 0;
  for (const Block& b : blocks) {
    if (b.iblank.empty() && b.fixed.empty()) {
      n += double(b.hi[0] - b.lo[0]) * (b.hi[1] - b.lo[1]) * (b.hi[2] - b.lo[2]);
      continue;
    }
    for (int k = b.lo[2]; k < b.hi[2]; ++k)
      for (int j = b.lo[1]; j < b.hi[1]; ++j)
        for (int i = b.lo[0]; i < b.hi[0]; ++i) n += field_node(b, b.L.at(i, j, k));
  }
  return n;
}

struct NodeVar {
  const Block* b = nullptr;
  int i = 0, j = 0, k = 0, c = 0;
};

// The first non-finite q (blocks in order, then k, j, i, variable) at a node its block solves;
// failing that, at any node. An overset receiver or hole only holds a copy of a donor's value:
// a NaN there came from the donor block, which is the one to name.
NodeVar first_nonfinite(std::span<const Block> blocks) {
  NodeVar copy;
  for (const Block& b : blocks) {
    const auto& L = b.L;
    for (int k = 0; k < L.nk; ++k)
      for (int j = 0; j < L.nj; ++j)
        for (int i = 0; i < L.ni; ++i)
          for (int c = 0; c < 4; ++c) {
            const long o = L.at(i, j, k);
            if (std::isfinite(b.q[c][o])) continue;
            if (field_node(b, o)) return {&b, i, j, k, c};
            if (!copy.b) copy = {&b, i, j, k, c};
          }
  }
  return copy;
}

}  // namespace

TimeTerm bdf_time_term(long n, double dt, double dt_prev) {
  if (n == 0) return {1.0 / dt, 1.0 / dt, 0.0};   // BDF1 start-up
  const double w = dt / dt_prev;                   // variable-step BDF2 (numerics.md §6.1)
  return {(1 + 2 * w) / (1 + w) / dt, (1 + w) / dt, w * w / (1 + w) / dt};
}

void fill_field(Block& b, const std::function<std::array<double, 4>(double, double, double)>& f) {
  for (long o = 0; o < b.L.size; ++o) {
    auto v = f(b.x[0][o], b.x[1][o], b.x[2][o]);
    for (int c = 0; c < 4; ++c) b.q[c][o] = v[std::size_t(c)];
  }
}

void fill_source(Block& b, const std::function<std::array<double, 4>(double, double, double)>& f) {
  b.src = kernels::FieldSet(b.L, 4);
  b.has_source = true;
  for (long o = 0; o < b.L.size; ++o) {
    auto v = f(b.x[0][o], b.x[1][o], b.x[2][o]);
    for (int c = 0; c < 4; ++c) b.src[c][o] = v[std::size_t(c)] * b.geo[1][o];   // scaled by 1/J
  }
}

PseudoReport DualTimeSolver::solve_steady(const PseudoControl& pc, const PseudoCallback& on_iter, double res0) {
  return converge(TimeTerm{}, pc, on_iter, "steady iteration", res0);
}

PseudoReport DualTimeSolver::step(double dt, const PseudoControl& pc) {
  const auto t0 = std::chrono::steady_clock::now();
  for (Block& b : system_blocks()) {
    b.qnm1 = b.qn;
    b.qn = b.q;
  }
  const TimeTerm tt = bdf_time_term(n_, dt, dt_prev_);
  t_ += dt;
  advance_to(t_);
  PseudoReport r = converge(tt, pc, {}, "step " + std::to_string(n_ + 1), 0.0);
  dt_prev_ = dt;
  ++n_;
  step_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++steps_taken_;
  return r;
}

void DualTimeSolver::check_divergence(const PseudoReport& rep, const std::string& where) const {
  if (!std::isfinite(rep.res) || !std::isfinite(rep.div) || rep.res > 1e8 * std::max(rep.res0, 1e-300) + 1e8) {
    check_finite(where);   // the first non-finite value, if there is one
    std::ostringstream o;
    o << "diverged at " << where << ": " << worst_residual() << ", RMS momentum residual " << rep.res
      << " (started at " << rep.res0 << ")";
    throw DivergedError(o.str());
  }
}

double MonitorTrack::update(const std::vector<double>& m) {
  if (last.size() == m.size()) {
    double dk = 0;
    for (std::size_t i = 0; i < m.size(); ++i) dk = std::max(dk, std::fabs(m[i] - last[i]));
    changes.push_back(dk);
  }
  last = m;
  const std::size_t n = changes.size();
  if (n < std::size_t(2 * W)) return std::numeric_limits<double>::infinity();
  auto envelope = [&](std::size_t end) { return *std::max_element(changes.begin() + long(end - W), changes.begin() + long(end)); };
  const double e = envelope(n), e_before = envelope(n - W);
  if (e == 0) return 0;
  const double rho = std::pow(e / e_before, 1.0 / W);
  return rho < 1 ? e * rho / (1 - rho) : std::numeric_limits<double>::infinity();
}

bool DualTimeSolver::iteration_done(int it, PseudoReport& rep, const PseudoControl& pc, const PseudoCallback& on_iter,
                                    const std::string& where, MonitorTrack& mt) const {
  check_divergence(rep, where);
  if (pc.monitor_tol > 0 && pc.monitor) rep.monitor_change = mt.update(pc.monitor());
  rep.converged = stopping_rule_met(pc, it, rep);
  if (on_iter && !on_iter(it, rep)) return true;
  return rep.converged;
}

PseudoReport DualTimeSolver::converge(const TimeTerm& tt, const PseudoControl& pc, const PseudoCallback& on_iter,
                                      const std::string& where, double res0) {
  if (pc.method == PseudoMethod::newton_krylov) return converge_newton(tt, pc, on_iter, where, res0);
  PseudoReport rep;
  const double np = std::max(1.0, field_points(system_blocks()));
  auto at = [&] { return where + ", pseudo-iteration " + std::to_string(rep.iterations); };
  MonitorTrack mt;
  for (int it = 1; it <= pc.max_iterations; ++it) {
    kernels::ResNorms r = pseudo_iteration(tt);
    rep.iterations = it;
    rep.res = std::sqrt(r.sum_m / np);
    rep.div = r.max_p / prm_.beta;
    rep.evaluations = rep.preconditioner = it;
    rep.cfl = prm_.cfl;
    if (it == 1) rep.res0 = res0 > 0 ? res0 : rep.res;
    if (iteration_done(it, rep, pc, on_iter, at(), mt)) break;
  }
  check_finite(at());
  return rep;
}

ResidualRanking rank_residuals(std::span<const Block> blocks, double beta, std::size_t count) {
  ResidualRanking rr;
  std::vector<NodeResidual> all;
  for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
    const Block& b = blocks[bi];
    const auto& L = b.L;
    double sm = 0, sp = 0, np = 0;
    for (int k = b.lo[2]; k < b.hi[2]; ++k)
      for (int j = b.lo[1]; j < b.hi[1]; ++j)
        for (int i = b.lo[0]; i < b.hi[0]; ++i) {
          const long o = L.at(i, j, k);
          if (!field_node(b, o)) continue;
          NodeResidual n{int(bi), i, j, k};
          const double J = b.geo[0][o];
          n.mom = J * std::sqrt(b.res[1][o] * b.res[1][o] + b.res[2][o] * b.res[2][o] + b.res[3][o] * b.res[3][o]);
          n.div = J * std::fabs(b.res[0][o]) / beta;
          for (int c = 0; c < 4; ++c) n.r[c] = J * b.res[c][o] / (c == 0 ? beta : 1.0);
          for (int dk = -1; dk <= 1; ++dk)   // ghosts: two layers, so the neighbourhood is in storage
            for (int dj = -1; dj <= 1; ++dj)
              for (int di = -1; di <= 1; ++di) {
                const long on = L.at(i + di, j + dj, k + dk);
                if (!b.iblank.empty()) {
                  n.receivers += b.iblank[std::size_t(on)] == -1;
                  n.holes += b.iblank[std::size_t(on)] == 0;
                }
                if (!b.fixed.empty()) n.set += b.fixed[std::size_t(on)] != 0;
              }
          sm += n.mom * n.mom;
          sp += n.div * n.div;
          np += 1;
          all.push_back(n);
        }
    rr.block_sum_m.push_back(sm);
    rr.block_sum_p.push_back(sp);
    rr.block_points.push_back(np);
  }
  auto worst = [&](double NodeResidual::*v) {
    std::vector<NodeResidual> w = all;
    const std::size_t m = std::min(count, w.size());
    // ties broken by storage order (block, k, j, i), so the list is deterministic
    auto before = [&](const NodeResidual& a, const NodeResidual& c) {
      if (a.*v != c.*v) return a.*v > c.*v;
      return std::tie(a.block, a.k, a.j, a.i) < std::tie(c.block, c.k, c.j, c.i);
    };
    std::partial_sort(w.begin(), w.begin() + long(m), w.end(), before);
    w.resize(m);
    return w;
  };
  rr.by_momentum = worst(&NodeResidual::mom);
  rr.by_divergence = worst(&NodeResidual::div);
  return rr;
}

std::string DualTimeSolver::worst_residual() const {
  double worst = -1;
  const Block* wb = nullptr;
  int wi = 0, wj = 0, wk = 0, wc = 0;
  for (const Block& b : system_blocks())
    for (int k = b.lo[2]; k < b.hi[2]; ++k)
      for (int j = b.lo[1]; j < b.hi[1]; ++j)
        for (int i = b.lo[0]; i < b.hi[0]; ++i) {
          const long o = b.L.at(i, j, k);
          if (!field_node(b, o)) continue;
          for (int c = 0; c < 4; ++c) {
            const double v = std::fabs(b.res[c][o] * b.geo[0][o]);
            if (!(v <= worst)) { worst = v; wb = &b; wi = i; wj = j; wk = k; wc = c; }
          }
        }
  if (!wb) return "no field node";
  std::ostringstream o;
  o << "block " << wb->name << ", cell (" << wi << ", " << wj << ", " << wk << "), variable " << var_names[wc]
    << " (residual " << worst << ", value " << wb->q[wc][wb->L.at(wi, wj, wk)] << ")";
  return o.str();
}

void DualTimeSolver::check_finite(const std::string& where) const {
  const NodeVar at = first_nonfinite(system_blocks());
  if (!at.b) return;
  std::ostringstream o;
  o << "diverged at " << where << ": block " << at.b->name << ", cell (" << at.i << ", " << at.j << ", " << at.k
    << "), variable " << var_names[at.c] << " = " << at.b->q[at.c][at.b->L.at(at.i, at.j, at.k)];
  throw DivergedError(o.str());
}

}  // namespace flapsim::flow
