#include "meshgen/quality.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/rigid.hpp"   // cross, dot

namespace flapsim::meshgen {

namespace {
using V = std::array<double, 3>;
V sub(V a, V b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double norm(V a) { return std::sqrt(dot(a, a)); }
constexpr double kDeg = 180.0 / 3.14159265358979323846;

double block_size(const kernels::GridPoints& g) {
  auto [a, b] = std::minmax_element(g.x.begin(), g.x.end());
  auto [c, d] = std::minmax_element(g.y.begin(), g.y.end());
  auto [e, f] = std::minmax_element(g.z.begin(), g.z.end());
  return std::max({*b - *a, *d - *c, *f - *e, 1e-300});
}
}  // namespace

std::vector<WallNode> wall_nodes(const kernels::GridPoints& g, const WallFace& w) {
  std::vector<WallNode> out;
  if (w.k1 < w.k0 || g.nj < 2) return out;
  const double tiny = 1e-12 * block_size(g);
  int ilast = w.periodic_i ? g.ni - 2 : g.ni - 1;
  for (int k = w.k0; k <= w.k1; ++k)
    for (int i = 0; i <= ilast; ++i) {
      int ip = i + 1, im = i - 1;
      if (w.periodic_i) {
        if (im < 0) im = g.ni - 2;
        // i + 1 may be the duplicate seam point ni − 1: it is a valid neighbour.
      } else {
        ip = std::min(ip, g.ni - 1);
        im = std::max(im, 0);
      }
      int kp = std::min(k + 1, g.nk - 1), km = std::max(k - 1, 0);
      V ri = sub(g.at(ip, 0, k), g.at(im, 0, k));
      V rk = sub(g.at(i, 0, kp), g.at(i, 0, km));
      V n = cross(ri, rk);
      double nn = norm(n);
      if (nn < tiny * tiny) continue;
      V rj = sub(g.at(i, 1, k), g.at(i, 0, k));
      double h = norm(rj);
      double c = std::min(1.0, std::abs(dot(n, rj)) / (nn * h));
      out.push_back({i, k, std::acos(c) * kDeg, h});
    }
  return out;
}

Quality measure(const kernels::GridPoints& g, const WallFace& wall, QualityFields* fields) {
  Quality q;
  q.dims = g.dims();
  const int ni = g.ni, nj = g.nj, nk = g.nk;
  q.cells = long(std::max(ni - 1, 0)) * std::max(nj - 1, 0) * std::max(nk - 1, 0);
  const double tiny = 1e-12 * block_size(g);
  double jmin = std::numeric_limits<double>::infinity(), jmax = -jmin, cmax = 0;
  const double tiny3 = tiny * tiny * tiny;
  if (fields) {
    fields->jacobian.clear();
    fields->skew_deg.clear();
    fields->stretching.assign(3 * std::size_t(ni) * std::size_t(nj) * std::size_t(nk), 1.0);
  }
  for (int k = 0; k + 1 < nk; ++k)
    for (int j = 0; j + 1 < nj; ++j)
      for (int i = 0; i + 1 < ni; ++i) {
        V mi{0, 0, 0}, mj{0, 0, 0}, mk{0, 0, 0};
        double cell_c = 0;   // this cell's largest |cos| between edges at a corner
        for (int c = 0; c < 8; ++c) {
          int a = i + (c & 1), b = j + ((c >> 1) & 1), d = k + ((c >> 2) & 1);
          V ei = sub(g.at(i + 1, b, d), g.at(i, b, d));
          V ej = sub(g.at(a, j + 1, d), g.at(a, j, d));
          V ek = sub(g.at(a, b, k + 1), g.at(a, b, k));
          for (int m = 0; m < 3; ++m) { mi[m] += 0.125 * ei[m]; mj[m] += 0.125 * ej[m]; mk[m] += 0.125 * ek[m]; }
          double li = norm(ei), lj = norm(ej), lk = norm(ek);
          if (li < tiny || lj < tiny || lk < tiny) continue;   // collapsed edge: polar axis
          double jcorner = dot(ei, cross(ej, ek));
          if (jcorner < -tiny3) ++q.negative_corners;
          // a corner whose edges are coplanar by topology (a sheet's end) has no skew to speak of
          if (std::abs(jcorner) < 1e-9 * li * lj * lk) continue;
          cell_c = std::max({cell_c, std::abs(dot(ei, ej)) / (li * lj), std::abs(dot(ej, ek)) / (lj * lk),
                             std::abs(dot(ek, ei)) / (lk * li)});
        }
        cmax = std::max(cmax, cell_c);
        // (each edge appears in two of the eight corners: 1/8 per corner is the mean of four)
        double jc = dot(mi, cross(mj, mk));
        jmin = std::min(jmin, jc);
        jmax = std::max(jmax, jc);
        if (jc <= 0) ++q.nonpositive_cells;
        if (fields) {
          fields->jacobian.push_back(jc);
          fields->skew_deg.push_back(std::asin(std::min(1.0, cell_c)) * kDeg);
        }
      }
  q.min_jacobian = jmin;
  q.max_jacobian = jmax;
  q.max_skew_deg = std::asin(std::min(1.0, cmax)) * kDeg;

  // Stretching: consecutive spacings along each index line (across the periodic cut too).
  const int n[3] = {ni, nj, nk};
  for (int d = 0; d < 3; ++d) {
    double rmax = 1.0;
    if (n[d] >= 3) {
      int a = (d + 1) % 3, b = (d + 2) % 3;
      for (int u = 0; u < n[b]; ++u)
        for (int v = 0; v < n[a]; ++v) {
          auto pt = [&](int m) {
            int idx[3];
            idx[d] = m; idx[a] = v; idx[b] = u;
            return g.at(idx[0], idx[1], idx[2]);
          };
          auto at_point = [&](int m, double r) {
            if (!fields) return;
            int idx[3];
            idx[d] = m; idx[a] = v; idx[b] = u;
            fields->stretching[3 * (std::size_t(idx[0]) + std::size_t(ni) * (std::size_t(idx[1]) + std::size_t(nj) * std::size_t(idx[2]))) + std::size_t(d)] = r;
          };
          double prev = norm(sub(pt(1), pt(0)));
          double first = prev;
          for (int m = 1; m + 1 < n[d]; ++m) {
            double h = norm(sub(pt(m + 1), pt(m)));
            if (h > tiny && prev > tiny) {
              const double r = std::max(h / prev, prev / h);
              rmax = std::max(rmax, r);
              at_point(m, r);
            }
            prev = h;
          }
          if (d == 0 && wall.periodic_i && prev > tiny && first > tiny) {
            const double r = std::max(first / prev, prev / first);
            rmax = std::max(rmax, r);
            at_point(0, r);
            at_point(n[d] - 1, r);
          }
        }
    }
    q.max_stretching_ratio[d] = rmax;
  }

  auto wn = wall_nodes(g, wall);
  if (!wn.empty()) {
    Stats a{1e300, 0, 0}, f{1e300, 0, 0};
    for (auto& w : wn) {
      a.min = std::min(a.min, w.nonorthogonality_deg); a.max = std::max(a.max, w.nonorthogonality_deg);
      a.mean += w.nonorthogonality_deg;
      f.min = std::min(f.min, w.first_layer); f.max = std::max(f.max, w.first_layer);
      f.mean += w.first_layer;
    }
    a.mean /= double(wn.size());
    f.mean /= double(wn.size());
    q.wall_nonorthogonality_deg = a;
    q.wall_first_layer = f;
  }
  return q;
}

double outer_cell_size(const kernels::GridPoints& g) {
  const int j = g.nj - 2;
  double sum = 0;
  long count = 0;
  for (int k = 0; k + 1 < g.nk; ++k)
    for (int i = 0; i + 1 < g.ni; ++i) {
      // Volume of the hexahedron from its centre Jacobian (mean edge vectors).
      auto mean_edge = [&](int di, int dj, int dk) {
        V e{0, 0, 0};
        for (int c = 0; c < 4; ++c) {
          int a = i, b = j, d = k;
          int o1 = c & 1, o2 = (c >> 1) & 1;
          if (di) { b += o1; d += o2; } else if (dj) { a += o1; d += o2; } else { a += o1; b += o2; }
          V p = sub(g.at(a + di, b + dj, d + dk), g.at(a, b, d));
          for (int m = 0; m < 3; ++m) e[m] += 0.25 * p[m];
        }
        return e;
      };
      double vol = std::abs(dot(mean_edge(1, 0, 0), cross(mean_edge(0, 1, 0), mean_edge(0, 0, 1))));
      sum += std::cbrt(vol);
      ++count;
    }
  return count ? sum / count : 0.0;
}

}  // namespace flapsim::meshgen
