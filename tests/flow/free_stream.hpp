#pragma once
// Free-stream check shared by the single-block verification tests: uniform (p, u) on a block
// moving with `m`, `steps` physical steps of 5 pseudo-iterations each; returns the largest
// deviation of any node's p, u, v, w from the uniform state over all steps, and how far node
// (0, 0, 0) travelled (a check that the grid did move).
#include <algorithm>
#include <array>
#include <cmath>

#include "flow/flow_solver.hpp"

namespace flapsim::flow::test {

struct Drift {
  double worst = 0, travelled = 0;
};

inline Drift free_stream_drift(Block b, const FlowParams& prm, const PrescribedMotion& m, double p, const std::array<double, 3>& u,
                               int steps) {
  FlowSolver s(std::move(b), prm, FarState{}, m, 2);
  s.set_uniform(p, u);
  PseudoControl pc;
  pc.max_iterations = 5;
  pc.min_iterations = 5;
  Drift d;
  for (int n = 0; n < steps; ++n) {
    s.step(0.05, pc);
    const Block& B = s.block();
    for (int k = 0; k < B.L.nk; ++k)
      for (int j = 0; j < B.L.nj; ++j)
        for (int i = 0; i < B.L.ni; ++i) {
          const long o = B.L.at(i, j, k);
          d.worst = std::max({d.worst, std::fabs(B.q[0][o] - p), std::fabs(B.q[1][o] - u[0]), std::fabs(B.q[2][o] - u[1]),
                            std::fabs(B.q[3][o] - u[2])});
        }
  }
  const long o0 = s.block().L.at(0, 0, 0);
  for (int c = 0; c < 3; ++c) d.travelled = std::max(d.travelled, std::fabs(s.block().x[c][o0] - s.block().xb[c][o0]));
  return d;
}

}  // namespace flapsim::flow::test
