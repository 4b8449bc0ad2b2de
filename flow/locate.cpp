#include "flow/locate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace flapsim::flow {

static void corner_offsets(const kernels::Layout& L, long off[8]) {
  for (int c = 0; c < 8; ++c) off[c] = (c & 1) + ((c >> 1) & 1) * L.ld + ((c >> 2) & 1) * L.sk;
}

TrilinearCell::TrilinearCell(const kernels::FieldSet& x, const kernels::Layout& L, int i, int j, int k) {
  long off[8];
  corner_offsets(L, off);
  const long o = L.at(i, j, k);
  for (int d = 0; d < 3; ++d) {
    double X[8];
    for (int c = 0; c < 8; ++c) X[c] = x[d][o + off[c]];
    a[0][d] = X[0];
    a[1][d] = X[1] - X[0];
    a[2][d] = X[2] - X[0];
    a[3][d] = X[4] - X[0];
    a[4][d] = X[3] - X[2] - X[1] + X[0];
    a[5][d] = X[5] - X[4] - X[1] + X[0];
    a[6][d] = X[6] - X[4] - X[2] + X[0];
    a[7][d] = X[7] - X[6] - X[5] - X[3] + X[4] + X[2] + X[1] - X[0];
  }
}

bool TrilinearCell::solve(const std::array<double, 3>& p, double s[3]) const {
  s[0] = s[1] = s[2] = 0.5;
  for (int it = 0; it < 30; ++it) {
    const double s01 = s[0] * s[1], s02 = s[0] * s[2], s12 = s[1] * s[2], s012 = s01 * s[2];
    double f[3], J[3][3];   // residual x(s) − p and ∂x/∂s
    for (int d = 0; d < 3; ++d) {
      f[d] = a[0][d] + a[1][d] * s[0] + a[2][d] * s[1] + a[3][d] * s[2] + a[4][d] * s01 + a[5][d] * s02 + a[6][d] * s12 +
             a[7][d] * s012 - p[std::size_t(d)];
      J[d][0] = a[1][d] + a[4][d] * s[1] + a[5][d] * s[2] + a[7][d] * s12;
      J[d][1] = a[2][d] + a[4][d] * s[0] + a[6][d] * s[2] + a[7][d] * s02;
      J[d][2] = a[3][d] + a[5][d] * s[0] + a[6][d] * s[1] + a[7][d] * s01;
    }
    const double c00 = J[1][1] * J[2][2] - J[1][2] * J[2][1], c01 = J[1][2] * J[2][0] - J[1][0] * J[2][2],
                 c02 = J[1][0] * J[2][1] - J[1][1] * J[2][0];
    const double det = J[0][0] * c00 + J[0][1] * c01 + J[0][2] * c02;
    double cn[3];   // column norms |∂x/∂s_d|
    for (int d = 0; d < 3; ++d) cn[d] = std::sqrt(J[0][d] * J[0][d] + J[1][d] * J[1][d] + J[2][d] * J[2][d]);
    const double cmax = std::max({cn[0], cn[1], cn[2]}), cmin = std::min({cn[0], cn[1], cn[2]});
    if (!(std::fabs(det) > 1e-10 * cn[0] * cn[1] * cn[2]) || cmin < 1e-6 * cmax) {
      // Degenerate map: the cell touches a collapsed axis line (a pole of a spherical O-grid,
      // where one column vanishes). Least-squares step on the other two coordinates, the
      // degenerate one held (any value maps to the same point there).
      int z = 0;
      for (int d = 1; d < 3; ++d)
        if (cn[d] < cn[z]) z = d;
      const int u = (z + 1) % 3, v = (z + 2) % 3;
      double uu = 0, uv = 0, vv = 0, fu = 0, fv = 0;
      for (int e = 0; e < 3; ++e) {
        uu += J[e][u] * J[e][u]; uv += J[e][u] * J[e][v]; vv += J[e][v] * J[e][v];
        fu += J[e][u] * f[e]; fv += J[e][v] * f[e];
      }
      const double d2 = uu * vv - uv * uv;
      if (!(d2 > 1e-300)) return false;
      const double du = (vv * fu - uv * fv) / d2, dv = (uu * fv - uv * fu) / d2;
      s[u] -= du; s[v] -= dv;
      if (std::fabs(s[u]) > 10 || std::fabs(s[v]) > 10) return false;
      if (du * du + dv * dv < 1e-28) break;
      continue;
    }
    // ds = J⁻¹ f by the adjugate
    const double ds[3] = {
        (c00 * f[0] + (J[0][2] * J[2][1] - J[0][1] * J[2][2]) * f[1] + (J[0][1] * J[1][2] - J[0][2] * J[1][1]) * f[2]) / det,
        (c01 * f[0] + (J[0][0] * J[2][2] - J[0][2] * J[2][0]) * f[1] + (J[0][2] * J[1][0] - J[0][0] * J[1][2]) * f[2]) / det,
        (c02 * f[0] + (J[0][1] * J[2][0] - J[0][0] * J[2][1]) * f[1] + (J[0][0] * J[1][1] - J[0][1] * J[1][0]) * f[2]) / det};
    double n2 = 0;
    for (int d = 0; d < 3; ++d) {
      s[d] -= ds[d];
      n2 += ds[d] * ds[d];
      if (std::fabs(s[d]) > 10 && cn[d] > 1e-3 * cmax) return false;   // diverging (a collapsing direction may wander: clamped below)
    }
    if (n2 < 1e-28) break;
  }
  // On a collapsed edge (an axis) the coordinate along the collapsed direction is arbitrary and
  // Newton, ill-conditioned there, may leave it anywhere: every value maps to the same point,
  // so it is clamped into the cell rather than read as "outside" by a walk or an acceptance test.
  const double s01 = s[0] * s[1], s02 = s[0] * s[2], s12 = s[1] * s[2];
  double cn[3] = {0, 0, 0};   // squared column norms |∂x/∂s_d|² at the solution
  for (int d = 0; d < 3; ++d) {
    const double j0 = a[1][d] + a[4][d] * s[1] + a[5][d] * s[2] + a[7][d] * s12;
    const double j1 = a[2][d] + a[4][d] * s[0] + a[6][d] * s[2] + a[7][d] * s02;
    const double j2 = a[3][d] + a[5][d] * s[0] + a[6][d] * s[1] + a[7][d] * s01;
    cn[0] += j0 * j0; cn[1] += j1 * j1; cn[2] += j2 * j2;
  }
  const double big = std::max({cn[0], cn[1], cn[2]});
  for (int d = 0; d < 3; ++d)
    if (cn[d] <= 1e-16 * big) s[d] = std::clamp(s[d], 0.0, 1.0);
  return true;
}

bool invert_trilinear(const kernels::FieldSet& x, const kernels::Layout& L, int i, int j, int k,
                      const std::array<double, 3>& p, double s[3], double tol) {
  if (!TrilinearCell(x, L, i, j, k).solve(p, s)) return false;
  for (int d = 0; d < 3; ++d)
    if (s[d] < -tol || s[d] > 1 + tol) return false;
  for (int d = 0; d < 3; ++d) s[d] = std::min(1.0, std::max(0.0, s[d]));
  return true;
}

CellHit locate(const Block& b, const std::array<double, 3>& p) {
  const auto& L = b.L;
  int best[3] = {0, 0, 0};
  double bd = std::numeric_limits<double>::max();
  for (int k = 0; k < L.nk; ++k)
    for (int j = 0; j < L.nj; ++j)
      for (int i = 0; i < L.ni; ++i) {
        long o = L.at(i, j, k);
        double dx = b.x[0][o] - p[0], dy = b.x[1][o] - p[1], dz = b.x[2][o] - p[2];
        double d2 = dx * dx + dy * dy + dz * dz;
        if (d2 < bd) { bd = d2; best[0] = i; best[1] = j; best[2] = k; }
      }
  CellHit h;
  int n[3] = {L.ni, L.nj, L.nk};
  for (int dk = -1; dk <= 0; ++dk)
    for (int dj = -1; dj <= 0; ++dj)
      for (int di = -1; di <= 0; ++di) {
        int c[3] = {best[0] + di, best[1] + dj, best[2] + dk};
        bool ok = true;
        for (int d = 0; d < 3; ++d) {
          int lo = b.periodic(d) ? -1 : 0, hi = b.periodic(d) ? n[d] - 1 : n[d] - 2;
          ok = ok && c[d] >= lo && c[d] <= hi;
        }
        if (!ok) continue;
        double s[3];
        if (invert_trilinear(b.x, L, c[0], c[1], c[2], p, s, 1e-7)) {
          h.found = true;
          h.i = c[0]; h.j = c[1]; h.k = c[2];
          for (int d = 0; d < 3; ++d) h.s[d] = s[d];
          return h;
        }
      }
  return h;
}

double interpolate(const kernels::Layout& L, const double* a, const CellHit& h) {
  long off[8];
  corner_offsets(L, off);
  long o = L.at(h.i, h.j, h.k);
  double v = 0;
  for (int c = 0; c < 8; ++c) {
    double w = ((c & 1) ? h.s[0] : 1 - h.s[0]) * (((c >> 1) & 1) ? h.s[1] : 1 - h.s[1]) * (((c >> 2) & 1) ? h.s[2] : 1 - h.s[2]);
    v += w * a[o + off[c]];
  }
  return v;
}

}  // namespace flapsim::flow
