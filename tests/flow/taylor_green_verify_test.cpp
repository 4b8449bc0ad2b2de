// 2-D Taylor–Green vortex (periodic [0, 2π]², Re = 100), a thin periodic 3-D slab.
// Exact: u = cos x sin y e^(−2νt), v = −sin x cos y e^(−2νt), p = −¼(cos 2x + cos 2y) e^(−4νt),
// kinetic energy ∝ e^(−4νt) (Taylor & Green 1937). Tolerances (issue 2 "Show"): BDF2 observed
// temporal order >= 1.9 (from three step sizes, by differences so the spatial error cancels);
// kinetic energy within 0.5% of exact on the finest step.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "flow/flow_solver.hpp"
#include "meshgen/boxes.hpp"

using namespace flapsim;
using namespace flapsim::flow;

namespace {
const double PI = std::acos(-1.0);

struct TgRun {
  std::vector<double> u, v;
  double ke = 0, ke0 = 0;
};

TgRun run(int n, double dt, double T, double re) {
  meshgen::BoxSpec bs;
  bs.n = {n + 1, n + 1, 2};            // periodic: the last point repeats the first
  bs.hi = {2 * PI, 2 * PI, 2 * PI / n};
  std::array<FaceBc, 6> bc;
  for (auto& f : bc) f.type = bc_kind("periodic");
  Block b = make_block(meshgen::box(bs, "tg"), bc, "taylor-green");
  FlowParams prm;
  prm.re = re;
  // β = 100: with the upwind dissipation of the pseudo-acoustic waves, small β reduces the
  // observed BDF2 order (measured: β = 1 → 1.32, β = 10 → 1.72, β = 100 → 1.98 on this
  // problem; with κ = 1, no upwind dissipation, it is 2.00 for any β). Larger β as Δt shrinks
  // is also McHugh & Ramshaw's (1995) advice for dual time (docs/numerics.md §6.5).
  prm.beta = 100;
  FlowSolver s(std::move(b), prm, FarState{}, PrescribedMotion{}, 2);
  s.set_field([](double x, double y, double) {
    return std::array<double, 4>{-0.25 * (std::cos(2 * x) + std::cos(2 * y)), std::cos(x) * std::sin(y),
                                 -std::sin(x) * std::cos(y), 0.0};
  });
  auto ke = [&] {
    const Block& B = s.block();
    double e = 0;
    for (int j = 0; j < B.L.nj; ++j)
      for (int i = 0; i < B.L.ni; ++i) {
        long o = B.L.at(i, j, 0);
        e += 0.5 * (B.q[1][o] * B.q[1][o] + B.q[2][o] * B.q[2][o]);
      }
    return e;
  };
  TgRun r;
  r.ke0 = ke();
  PseudoControl pc;
  pc.max_iterations = 1000;
  pc.tolerance = 1e-6;
  pc.tol_div = 1e-8;
  // Initial layer: the exact fields are not an exact discrete solution, and the upwind
  // dissipation damps their grid-scale part fast; step sizes are compared from t0 on, a
  // shared discrete state, so the comparison sits in BDF2's asymptotic range.
  const double t0 = 0.5, dt0 = 0.025;
  for (int k = 0; k < int(std::lround(t0 / dt0)); ++k) s.step(dt0, pc);
  s.restore(0, s.time(), 0.0);   // restart the BDF history: first step BDF1 from q(t0)
  int steps = int(std::lround((T - t0) / dt));
  for (int k = 0; k < steps; ++k) {
    auto rep = s.step(dt, pc);
    EXPECT_TRUE(rep.converged) << "step " << k << " residual " << rep.res;
  }
  r.ke = ke();
  const Block& B = s.block();
  for (int j = 0; j < B.L.nj; ++j)
    for (int i = 0; i < B.L.ni; ++i) {
      long o = B.L.at(i, j, 0);
      r.u.push_back(B.q[1][o]);
      r.v.push_back(B.q[2][o]);
    }
  return r;
}

double diff(const TgRun& a, const TgRun& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.u.size(); ++i)
    s += (a.u[i] - b.u[i]) * (a.u[i] - b.u[i]) + (a.v[i] - b.v[i]) * (a.v[i] - b.v[i]);
  return std::sqrt(s / double(a.u.size()));
}
}  // namespace

TEST(TaylorGreenVerify, Bdf2SecondOrderInTimeAndEnergyDecay) {
  const double re = 100, T = 2.9, nu = 1.0 / re;
  const int n = 64;   // KE error is the h³ upwind dissipation: 0.46% at n = 64, 0.24% at 80
  TgRun r1 = run(n, 0.4, T, re), r2 = run(n, 0.2, T, re), r3 = run(n, 0.1, T, re);
  double d12 = diff(r1, r2), d23 = diff(r2, r3);
  double order = std::log2(d12 / d23);
  double ke_exact = r3.ke0 * std::exp(-4 * nu * T);
  double ke_err = std::fabs(r3.ke - ke_exact) / ke_exact;
  std::printf("|u(0.4)-u(0.2)| %.3e  |u(0.2)-u(0.1)| %.3e  temporal order %.3f  KE error %.4f%%\n", d12, d23, order,
              100 * ke_err);
  EXPECT_GE(order, 1.9);
  EXPECT_LE(ke_err, 0.005);
}
