#pragma once
// Grid metrics in conservative (Thomas–Lombard) form, docs/numerics.md §2.2: for (l, m, n) cyclic
// and component x (y, z by cyclic permutation x→y→z→x),
//   (ξ^l_x / J) = δ_n( y_m z ) − δ_m( y_n z )     with y_m = δ_m y, δ = 2nd-order central
// so the discrete identity Σ_l δ_l S^l = 0 holds to round-off (free-stream preservation).
// Input coordinates carry three ghost layers (filled by the caller: periodic copies, mirror
// images or extrapolation); metrics come out on the nodes with one ghost layer around them.
// Run once per grid (rigid grids keep S in their own frame): scalar code, not a hot path.
#include <array>
#include <vector>

namespace flapsim::kernels {

// Index box with `g` ghost layers, i fastest (for the metric computation only).
struct Box {
  int n[3];
  int g;
  long at(int i, int j, int k) const {
    return (i + g) + long(n[0] + 2 * g) * ((j + g) + long(n[1] + 2 * g) * (k + g));
  }
  long size() const { return long(n[0] + 2 * g) * (n[1] + 2 * g) * (n[2] + 2 * g); }
};

struct MetricsOut {
  // S[l][c]: component c of S^l = ∇ξ^l / J; vol = 1/J (cell volume in index units).
  std::vector<double> S[3][3];
  std::vector<double> vol;
};

// coords[c] on box `b` (b.g = 3). Result on box {n, 2}: valid on [-1, n] in every direction.
MetricsOut metrics_conservative(const Box& b, const std::array<std::vector<double>, 3>& coords);

}  // namespace flapsim::kernels
