#include "flow/loads.hpp"

#include <algorithm>

namespace flapsim::flow {

void Loads::add(const Loads& o) {
  for (int c = 0; c < 3; ++c) {
    force[c] += o.force[c]; force_p[c] += o.force_p[c]; force_v[c] += o.force_v[c]; moment[c] += o.moment[c];
  }
  power += o.power;
}

Loads wall_loads(const Block& b, double re, const std::array<double, 3>& ref) {
  const auto& L = b.L;
  Loads out;
  for (int f = 0; f < 6; ++f) {
    const FaceBc& fb = b.bc[std::size_t(f)];
    if (!fb.solid()) continue;
    const int d = f / 2, side = f % 2, ta = (d + 1) % 3, tb = (d + 2) % 3;
    const int edge = side == 0 ? 0 : L.n(d) - 1, in = side == 0 ? 1 : -1;
    const double sgn = side == 0 ? 1.0 : -1.0;
    for (int jb = 0; jb < L.n(tb); ++jb)
      for (int ja = 0; ja < L.n(ta); ++ja) {
        int idx[3];
        idx[d] = edge; idx[ta] = ja; idx[tb] = jb;
        if (!fb.row(idx)->solid) continue;
        // trapezoidal weights: ½ on the end lines of the solid part in each non-periodic face direction
        double w = 1.0;
        for (int dir : {ta, tb}) {
          const auto [lo, hi] = fb.solid_span(dir, L.n(dir));
          if (!b.periodic(dir) && hi > lo && (idx[dir] == lo || idx[dir] == hi)) w *= 0.5;
        }
        const long o = L.at(idx[0], idx[1], idx[2]);
        const double J = b.geo[0][o];
        double nA[3];
        for (int c = 0; c < 3; ++c) nA[c] = sgn * b.S[4 * d + c][o];
        // An axis node or a slit's end (a zero-thickness section's edge, 1/J = 0): a branch point
        // of the map, no area and no ∂ξ/∂x (its S is zero only to round-off).
        if (b.geo[1][o] == 0 || (nA[0] == 0 && nA[1] == 0 && nA[2] == 0)) continue;
        // ∂u_i/∂x_j = Σ_l ∂u_i/∂ξ^l ∂ξ^l/∂x_j with ∂ξ/∂x the inverse of ∂x/∂ξ, both from the
        // same differences (one-sided 2nd order across the wall, central along it) so the
        // wall gradient is consistent on stretched grids.
        double du[3][3] = {{0}}, dx[3][3] = {{0}};   // [component][l]
        for (int l = 0; l < 3; ++l) {
          const long s = L.stride(l);
          auto diff = [&](const double* a) {
            if (l == d) return in * (-3 * a[o] + 4 * a[o + in * s] - a[o + 2 * in * s]) / 2;
            const int m = idx[l], n = L.n(l);
            const bool wrap = b.periodic(l);   // periodic ghosts hold the partner values
            const long lo = (wrap || m > 0) ? o - s : o, hi = (wrap || m < n - 1) ? o + s : o;
            return (a[hi] - a[lo]) / ((hi - lo) / double(s));
          };
          for (int c = 0; c < 3; ++c) {
            du[c][l] = diff(b.q[1 + c]);
            dx[c][l] = diff(b.x[c]);
          }
          if (L.n(l) == 1)   // a one-point periodic direction: unit spacing, no variation
            for (int c = 0; c < 3; ++c) { du[c][l] = 0; dx[c][l] = b.S[4 * l + c][o] * J; }
        }
        const double det = dx[0][0] * (dx[1][1] * dx[2][2] - dx[1][2] * dx[2][1]) - dx[0][1] * (dx[1][0] * dx[2][2] - dx[1][2] * dx[2][0]) +
                           dx[0][2] * (dx[1][0] * dx[2][1] - dx[1][1] * dx[2][0]);
        double inv[3][3];   // ∂ξ^l/∂x_j
        for (int l = 0; l < 3; ++l)
          for (int j = 0; j < 3; ++j) {
            const int a1 = (j + 1) % 3, a2 = (j + 2) % 3, b1 = (l + 1) % 3, b2 = (l + 2) % 3;
            inv[l][j] = (dx[a1][b1] * dx[a2][b2] - dx[a1][b2] * dx[a2][b1]) / det;
          }
        double g[3][3];
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) g[i][j] = du[i][0] * inv[0][j] + du[i][1] * inv[1][j] + du[i][2] * inv[2][j];
        const double p = b.q[0][o];
        double tp[3], tv[3];
        for (int i = 0; i < 3; ++i) {
          tp[i] = -p * nA[i] * w;
          tv[i] = 0;
          for (int j = 0; j < 3; ++j) tv[i] += (g[i][j] + g[j][i]) * nA[j] / re * w;
        }
        const std::array<double, 3> x{b.x[0][o], b.x[1][o], b.x[2][o]};
        const auto uw = b.motion.velocity(x);
        const double r[3] = {x[0] - ref[0], x[1] - ref[1], x[2] - ref[2]};
        double t[3];
        for (int c = 0; c < 3; ++c) {
          t[c] = tp[c] + tv[c];
          out.force_p[c] += tp[c];
          out.force_v[c] += tv[c];
          out.force[c] += t[c];
        }
        out.moment[0] += r[1] * t[2] - r[2] * t[1];
        out.moment[1] += r[2] * t[0] - r[0] * t[2];
        out.moment[2] += r[0] * t[1] - r[1] * t[0];
        out.power -= t[0] * uw[0] + t[1] * uw[1] + t[2] * uw[2];
      }
  }
  return out;
}

}  // namespace flapsim::flow
