#include "meshgen/boxes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace flapsim::meshgen {

double stretch01(double s, double beta) {
  if (beta == 0.0) return s;
  return 0.5 * (1.0 + std::tanh(beta * (2.0 * s - 1.0)) / std::tanh(beta));
}

kernels::GridPoints box(const BoxSpec& b, std::string name) {
  kernels::GridPoints g(std::move(name), b.n[0], b.n[1], b.n[2]);
  const double pi = std::acos(-1.0);
  for (int k = 0; k < b.n[2]; ++k)
    for (int j = 0; j < b.n[1]; ++j)
      for (int i = 0; i < b.n[0]; ++i) {
        double s[3] = {b.n[0] > 1 ? double(i) / (b.n[0] - 1) : 0.0,
                       b.n[1] > 1 ? double(j) / (b.n[1] - 1) : 0.0,
                       b.n[2] > 1 ? double(k) / (b.n[2] - 1) : 0.0};
        double t[3];
        for (int d = 0; d < 3; ++d) t[d] = stretch01(s[d], b.cluster[d]);
        // Displacements vanish on the faces normal to their own direction, so the box keeps
        // its faces planar and the map stays smooth and one-to-one for |wave| small (< ~0.1).
        double dx = b.wave * std::sin(pi * t[0]) * std::sin(2 * pi * t[1]) * std::cos(pi * t[2]);
        double dy = b.wave * std::sin(pi * t[1]) * std::sin(2 * pi * t[2]) * std::cos(pi * t[0]);
        double dz = b.wave * std::sin(pi * t[2]) * std::sin(2 * pi * t[0]) * std::cos(pi * t[1]);
        double u[3] = {t[0] + dx, t[1] + dy, t[2] + dz};
        std::array<double, 3> p;
        for (int d = 0; d < 3; ++d) p[d] = b.lo[d] + (b.hi[d] - b.lo[d]) * u[d];
        g.set(i, j, k, p);
      }
  return g;
}

}  // namespace flapsim::meshgen

#include <stdexcept>

#include "meshgen/distribution.hpp"

namespace flapsim::meshgen {

kernels::GridPoints sphere(const SphereSpec& s, std::string name) {
  if (s.ni < 5 || s.nj < 2 || s.nk < 3 || !(s.outer_radius > 0.5 + s.first_layer))
    throw std::invalid_argument("sphere: need ni >= 5, nj >= 2, nk >= 3, outer_radius > 0.5 + first_layer");
  const double pi = std::acos(-1.0);
  kernels::GridPoints g(std::move(name), s.ni, s.nj, s.nk);
  auto d = geometric(s.nj - 1, s.first_layer, s.outer_radius - 0.5);
  for (int k = 0; k < s.nk; ++k) {
    // θ from the upstream pole: x = −r cos θ keeps (azimuth, radius, θ) right-handed.
    double th = pi * k / (s.nk - 1);
    double ct = (k == 0) ? 1.0 : (k == s.nk - 1 ? -1.0 : std::cos(th));
    double st = (k == 0 || k == s.nk - 1) ? 0.0 : std::sin(th);
    for (int j = 0; j < s.nj; ++j) {
      double r = 0.5 + d[j];
      for (int i = 0; i < s.ni; ++i) {
        double ph = 2 * pi * (i == s.ni - 1 ? 0 : i) / (s.ni - 1);   // exact seam
        g.set(i, j, k, {-r * ct, -r * st * std::cos(ph), r * st * std::sin(ph)});
      }
    }
  }
  return g;
}

std::vector<double> stretched_axis(double lo, double core_lo, double core_hi, double hi, double h, double ratio) {
  std::vector<double> up, down;
  const int nc = std::max(1, int(std::lround((core_hi - core_lo) / h)));
  for (int m = 0; m <= nc; ++m) up.push_back(core_lo + (core_hi - core_lo) * m / nc);
  const double hc = (core_hi - core_lo) / nc;
  for (double x = core_hi, d = hc * ratio; x < hi - 1e-12;) {
    x = (hi - x < 1.5 * d) ? hi : x + d;   // no sliver cell at the end
    up.push_back(x);
    d *= ratio;
  }
  for (double x = core_lo, d = hc * ratio; x > lo + 1e-12;) {
    x = (x - lo < 1.5 * d) ? lo : x - d;
    down.push_back(x);
    d *= ratio;
  }
  std::vector<double> a(down.rbegin(), down.rend());
  a.insert(a.end(), up.begin(), up.end());
  return a;
}

kernels::GridPoints axes_grid(const std::array<std::vector<double>, 3>& ax, std::string name) {
  kernels::GridPoints g(std::move(name), int(ax[0].size()), int(ax[1].size()), int(ax[2].size()));
  for (int k = 0; k < g.nk; ++k)
    for (int j = 0; j < g.nj; ++j)
      for (int i = 0; i < g.ni; ++i) g.set(i, j, k, {ax[0][std::size_t(i)], ax[1][std::size_t(j)], ax[2][std::size_t(k)]});
  return g;
}

kernels::GridPoints cylinder_ogrid(int ni, int nj, int nk, double r0, double r1, double z0, double z1, double ratio) {
  kernels::GridPoints g("cylinder", ni, nj, nk);
  double sum = 0;
  for (int j = 0; j < nj - 1; ++j) sum += std::pow(ratio, j);
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j) {
      double acc = 0;
      for (int m = 0; m < j; ++m) acc += std::pow(ratio, m);
      const double r = r0 + (r1 - r0) * acc / sum;
      for (int i = 0; i < ni; ++i) {
        double th = -2 * std::numbers::pi * double(i % (ni - 1)) / double(ni - 1);   // clockwise: right-handed with z up
        g.set(i, j, k, {r * std::cos(th), r * std::sin(th), z0 + (z1 - z0) * k / double(nk - 1)});
      }
    }
  return g;
}

kernels::GridPoints plate_ogrid(int ni, int nj, int nk, double a, double mu1, double z0, double z1) {
  kernels::GridPoints g("plate", ni, nj, nk);
  const int nn = ni - 1;
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j) {
      const double mu = mu1 * j / double(nj - 1);
      for (int i = 0; i < ni; ++i) {
        // the −y half is the mirror of the +y half, so the j = 0 pairs coincide bit for bit
        const int t = i % nn <= nn / 2 ? i % nn : nn - i % nn;
        const double th = 2 * std::numbers::pi * double(t) / double(nn), sg = i % nn <= nn / 2 ? -1.0 : 1.0;   // clockwise
        g.set(i, j, k, {a * std::cosh(mu) * std::cos(th), sg * a * std::sinh(mu) * std::sin(th), z0 + (z1 - z0) * k / double(nk - 1)});
      }
    }
  return g;
}

}  // namespace flapsim::meshgen
