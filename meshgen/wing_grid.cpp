#include "meshgen/wing_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/error.hpp"
#include "meshgen/boxes.hpp"
#include "meshgen/distribution.hpp"

namespace flapsim::meshgen {

namespace {
constexpr double kPi = 3.14159265358979323846;

// A point of the +y half of a "stadium" (two straight sides joined by semicircles of radius
// rho around the centres z = cl and z = ct on y = 0) at perimeter fraction sigma ∈ [0, 0.5]
// of the whole perimeter, measured from the rear extreme; with the outward normal. rho = 0
// gives the segment. (The −y half is built as its mirror, so slit points coincide exactly.)
struct Pt { double z, y, nz, ny; };

Pt stadium(double sigma, double cl, double ct, double rho) {
  const double q = 0.5 * kPi * rho, lf = ct - cl;
  const double s = sigma * (2 * lf + 2 * kPi * rho);
  double th;
  if (sigma == 0.5 || s >= q + lf) {           // leading-edge quarter arc, up to the front
    th = rho > 0 ? 0.5 * kPi + (s - q - lf) / rho : kPi;
    if (sigma == 0.5) th = kPi;
    return {cl + rho * std::cos(th), rho * std::sin(th), std::cos(th), std::sin(th)};
  }
  if (s > q) return {ct - (s - q), rho, 0.0, 1.0};   // upper flat
  th = rho > 0 ? s / rho : 0.0;                 // trailing-edge quarter arc
  return {ct + rho * std::cos(th), rho * std::sin(th), std::cos(th), std::sin(th)};
}

// Perimeter fraction on the outer stadium (radius rho + D) of the normal projection of the
// wall point at sigma ∈ [0, 0.5]: flats map to flats, arcs to arcs at the same angle.
double projected_outer(double sigma, double cl, double ct, double rho, double D) {
  const double lf = ct - cl, R = rho + D, qo = 0.5 * kPi * R, po = 2 * lf + 2 * kPi * R;
  Pt p = stadium(sigma, cl, ct, rho);
  double so;
  if (sigma == 0.5) so = 0.5 * po;
  else if (std::abs(p.ny - 1.0) < 1e-15 && p.nz == 0.0) so = qo + (ct - p.z);   // flat
  else {
    double th = std::atan2(p.ny, p.nz);
    if (th < 0) th += 2 * kPi;
    so = th < 0.5 * kPi + 1e-15 && p.z >= ct - 1e-15 ? th * R : qo + lf + (th - 0.5 * kPi) * R;
  }
  return so / po;
}

// Thomas algorithm for one line, two right-hand sides (z and y share the matrix).
void tridiag(int n, const double* a, const double* b, const double* c, double* r1, double* r2, double* w) {
  double inv = 1.0 / b[0];   // one division per row
  r1[0] *= inv; r2[0] *= inv;
  for (int m = 1; m < n; ++m) {
    w[m] = c[m - 1] * inv;
    inv = 1.0 / (b[m] - a[m] * w[m]);
    r1[m] = (r1[m] - a[m] * r1[m - 1]) * inv;
    r2[m] = (r2[m] - a[m] * r2[m - 1]) * inv;
  }
  for (int m = n - 2; m >= 0; --m) { r1[m] -= w[m + 1] * r1[m + 1]; r2[m] -= w[m + 1] * r2[m + 1]; }
}

// One section plane: n = ni − 1 periodic points per ring, nj rings; arrays are [i * nj + j]
// (the j-lines the sweeps solve along are contiguous).
struct Section {
  int n, nj;
  std::vector<double> Z, Y;
  std::vector<double> phi, psi;       // control functions at every node
  std::vector<double> wall_nz, wall_ny;
  std::vector<char> controlled;       // wall control active (the wall, not the sheet)
  std::vector<double> rdot;           // target |r_η| at each wall node
  std::vector<double> first;          // target in-plane first-layer height at each wall node
  std::vector<double> dist;           // algebraic arc-length distance of each node from the wall
  std::size_t idx(int i, int j) const { return std::size_t(i) * nj + j; }
  double& z(int i, int j) { return Z[idx(i, j)]; }
  double& y(int i, int j) { return Y[idx(i, j)]; }
};

struct Smoother {
  const WingGridSpec& s;
  std::vector<double> decay;          // e^{−a j}
  double rdot;                        // |r_η*| of the geometric layers at the wall: s1·ln q/(q − 1)

  explicit Smoother(const WingGridSpec& spec) : s(spec), decay(spec.nj) {
    double q = geometric_ratio(s.nj - 1, s.first_layer, s.outer_distance);
    rdot = std::abs(q - 1) < 1e-12 ? s.first_layer : s.first_layer * std::log(q) / (q - 1);
    for (int j = 0; j < s.nj; ++j) decay[j] = std::exp(-s.decay * j);
  }

  // Background control: the φ, ψ for which the algebraic grid solves the system exactly at
  // every interior node ([α r_ξ  γ r_η](φ, ψ)ᵀ = −(α r_ξξ − 2β r_ξη + γ r_ηη)); φ is then
  // filtered along i: the solution keeps the algebraic grid's layer distribution (ψ, which
  // includes the curvature of the rings) and its i-lines lose their kinks.
  void background(Section& g) const {
    const int n = g.n, nj = g.nj;
    g.phi.assign(std::size_t(n) * nj, 0.0);
    g.psi.assign(std::size_t(n) * nj, 0.0);
    for (int j = 1; j < nj - 1; ++j)
      for (int i = 0; i < n; ++i) {
        int ip = (i + 1) % n, im = (i + n - 1) % n;
        double zx = 0.5 * (g.z(ip, j) - g.z(im, j)), yx = 0.5 * (g.y(ip, j) - g.y(im, j));
        double ze = 0.5 * (g.z(i, j + 1) - g.z(i, j - 1)), ye = 0.5 * (g.y(i, j + 1) - g.y(i, j - 1));
        double al = ze * ze + ye * ye, be = zx * ze + yx * ye, ga = zx * zx + yx * yx;
        double crz = 0.25 * (g.z(ip, j + 1) - g.z(ip, j - 1) - g.z(im, j + 1) + g.z(im, j - 1));
        double cry = 0.25 * (g.y(ip, j + 1) - g.y(ip, j - 1) - g.y(im, j + 1) + g.y(im, j - 1));
        double fz = al * (g.z(ip, j) - 2 * g.z(i, j) + g.z(im, j)) - 2 * be * crz + ga * (g.z(i, j + 1) - 2 * g.z(i, j) + g.z(i, j - 1));
        double fy = al * (g.y(ip, j) - 2 * g.y(i, j) + g.y(im, j)) - 2 * be * cry + ga * (g.y(i, j + 1) - 2 * g.y(i, j) + g.y(i, j - 1));
        // Cramer on [α z_ξ, γ z_η; α y_ξ, γ y_η](φ, ψ) = −(fz, fy)
        double det = al * ga * (zx * ye - yx * ze);
        g.phi[g.idx(i, j)] = (-fz * ga * ye + fy * ga * ze) / det;
        g.psi[g.idx(i, j)] = (-al * zx * fy + al * yx * fz) / det;
      }
    // The filter fades in away from the wall (weight 1 − e^{−j/j_f}; three times slower where
    // the wall control is off, around a sheet's ends) so that the wall layers keep the
    // algebraic structure, and fades out towards the outer boundary, whose points are fixed.
    std::vector<double> tmp(n), raw(n), row(n);
    for (int j = 1; j < nj - 1; ++j) {
      for (int i = 0; i < n; ++i) raw[i] = row[i] = g.phi[g.idx(i, j)];
      for (int pass = 0; pass < s.filter_passes; ++pass) {
        for (int i = 0; i < n; ++i) tmp[i] = 0.25 * (row[(i + n - 1) % n] + 2 * row[i] + row[(i + 1) % n]);
        std::swap(tmp, row);
      }
      const double out = std::exp(-double(nj - 1 - j) / 6.0);
      const double keep = std::max(std::exp(-double(j) / s.filter_fade), out);
      const double keep_off = std::max(std::exp(-double(j) / (3 * s.filter_fade)), out);
      for (int i = 0; i < n; ++i) {
        double kp = g.controlled[i] ? keep : keep_off;
        g.phi[g.idx(i, j)] = kp * raw[i] + (1 - kp) * row[i];
      }
    }
  }

  // Line i: SLOR update (Update) or the largest normalised residual |L r| / (2(α + γ)).
  template <bool Update>
  double line(Section& g, int i, const std::vector<double>& P, const std::vector<double>& Q,
              std::vector<double>& work) const {
    // Where the wall control is off (a sheet's ends and the fan around them) the first layer
    // stays where the algebraic start put it: the line starts at j = 2.
    const int n = g.n, nj = g.nj, j0 = g.controlled[i] ? 1 : 2, m = nj - 1 - j0;
    const int ip = (i + 1) % n, im = (i + n - 1) % n;
    double* a = work.data();
    double* b = a + m; double* c = b + m; double* rz = c + m; double* ry = rz + m; double* w = ry + m;
    double res = 0;
    for (int j = j0; j < nj - 1; ++j) {
      double zx = 0.5 * (g.z(ip, j) - g.z(im, j)), yx = 0.5 * (g.y(ip, j) - g.y(im, j));
      double ze = 0.5 * (g.z(i, j + 1) - g.z(i, j - 1)), ye = 0.5 * (g.y(i, j + 1) - g.y(i, j - 1));
      double al = ze * ze + ye * ye, be = zx * ze + yx * ye, ga = zx * zx + yx * yx;
      std::size_t node = g.idx(i, j);
      double phi = g.phi[node] + P[i] * decay[j], ps = g.psi[node] + Q[i] * decay[j];
      // ψ along the line is implicit while the line matrix stays diagonally dominant
      double pi_ = std::clamp(ps, -1.8, 1.8), pe = ps - pi_;
      double crz = 0.25 * (g.z(ip, j + 1) - g.z(ip, j - 1) - g.z(im, j + 1) + g.z(im, j - 1));
      double cry = 0.25 * (g.y(ip, j + 1) - g.y(ip, j - 1) - g.y(im, j + 1) + g.y(im, j - 1));
      double aj = ga * (1 - 0.5 * pi_), cj = ga * (1 + 0.5 * pi_), bj = -2 * (al + ga);
      double fz = al * ((1 + 0.5 * phi) * g.z(ip, j) + (1 - 0.5 * phi) * g.z(im, j)) - 2 * be * crz + ga * pe * ze;
      double fy = al * ((1 + 0.5 * phi) * g.y(ip, j) + (1 - 0.5 * phi) * g.y(im, j)) - 2 * be * cry + ga * pe * ye;
      if constexpr (!Update) {
        double lz = fz + aj * g.z(i, j - 1) + bj * g.z(i, j) + cj * g.z(i, j + 1);
        double ly = fy + aj * g.y(i, j - 1) + bj * g.y(i, j) + cj * g.y(i, j + 1);
        res = std::max(res, std::sqrt(lz * lz + ly * ly) / (2 * (al + ga)));
      } else {
        a[j - j0] = aj; b[j - j0] = bj; c[j - j0] = cj;
        rz[j - j0] = -fz; ry[j - j0] = -fy;
      }
    }
    if constexpr (Update) {
      rz[0] -= a[0] * g.z(i, j0 - 1); ry[0] -= a[0] * g.y(i, j0 - 1);
      rz[m - 1] -= c[m - 1] * g.z(i, nj - 1); ry[m - 1] -= c[m - 1] * g.y(i, nj - 1);
      tridiag(m, a, b, c, rz, ry, w);
      for (int j = j0; j < nj - 1; ++j) {
        double dz = s.sor * (rz[j - j0] - g.z(i, j)), dy = s.sor * (ry[j - j0] - g.y(i, j));
        g.z(i, j) += dz; g.y(i, j) += dy;
        double mv = std::sqrt(dz * dz + dy * dy);
        if (!std::isfinite(mv)) return mv;   // diverged: the caller stops
        res = std::max(res, mv);
      }
    }
    return res;
  }

  double residual(Section& g, const std::vector<double>& P, const std::vector<double>& Q,
                  std::vector<double>& work) const {
    double r = 0;
    for (int i = 0; i < g.n; ++i) r = std::max(r, line<false>(g, i, P, Q, work));
    return r;
  }

  // Sorenson's wall control: the φ, ψ at the wall that make the equation hold there with the
  // target derivative r_η* = |r_η*| n̂ (direction and first-layer height), r_ηη eliminated by
  // the one-sided Taylor relation r_ηη = (8 r_1 − r_2 − 7 r_0)/2 − 3 r_η* and r_ξη from r_η*
  // along the wall (docs/numerics.md §11.3): [α r_ξ  γ r_η*](φ, ψ)ᵀ = −(α r_ξξ − 2β r_ξη + γ r_ηη).
  // P, Q are their differences from the background control next to the wall.
  void update_control(Section& g, std::vector<double>& P, std::vector<double>& Q) const {
    const int n = g.n;
    // Hilgenstock-type feedback: scale the target derivative by the measured first-layer
    // error, so that the first layer itself (not only r_η) meets the prescribed height.
    for (int i = 0; i < n; ++i) {
      double h1 = std::hypot(g.z(i, 1) - g.z(i, 0), g.y(i, 1) - g.y(i, 0));
      g.rdot[i] *= std::pow(g.first[i] / h1, s.control_relaxation);
    }
    for (int i = 0; i < n; ++i) {
      if (!g.controlled[i]) continue;
      int ip = (i + 1) % n, im = (i + n - 1) % n;
      double zx = 0.5 * (g.z(ip, 0) - g.z(im, 0)), yx = 0.5 * (g.y(ip, 0) - g.y(im, 0));
      double zxx = g.z(ip, 0) - 2 * g.z(i, 0) + g.z(im, 0), yxx = g.y(ip, 0) - 2 * g.y(i, 0) + g.y(im, 0);
      double ze = g.rdot[i] * g.wall_nz[i], ye = g.rdot[i] * g.wall_ny[i];
      double zxe = 0.5 * (g.rdot[ip] * g.wall_nz[ip] - g.rdot[im] * g.wall_nz[im]);
      double yxe = 0.5 * (g.rdot[ip] * g.wall_ny[ip] - g.rdot[im] * g.wall_ny[im]);
      double zee = 0.5 * (8 * g.z(i, 1) - g.z(i, 2) - 7 * g.z(i, 0)) - 3 * ze;
      double yee = 0.5 * (8 * g.y(i, 1) - g.y(i, 2) - 7 * g.y(i, 0)) - 3 * ye;
      double al = ze * ze + ye * ye, be = zx * ze + yx * ye, ga = zx * zx + yx * yx;
      double fz = al * zxx - 2 * be * zxe + ga * zee, fy = al * yxx - 2 * be * yxe + ga * yee;
      double det = al * ga * (zx * ye - yx * ze);
      if (!(std::abs(det) > 0)) continue;
      double phi0 = (-fz * ga * ye + fy * ga * ze) / det;
      double psi0 = (-al * zx * fy + al * yx * fz) / det;
      double tp = phi0 - g.phi[g.idx(i, 1)], tq = psi0 - g.psi[g.idx(i, 1)];
      auto relax = [&](double& v, double target) {   // ELLIP2D-style relaxed, limited step
        double step = s.control_relaxation * (target - v);
        double lim = 0.5 * std::max(std::abs(v), 1.0);
        v += std::clamp(step, -lim, lim);
      };
      relax(P[i], tp);
      relax(Q[i], tq);
    }
  }
};

}  // namespace

double half_thickness(const Planform& p, const WingGridSpec& s, double x) {
  if (x <= p.x_root() || x >= p.x_tip()) return 0.0;
  double e = std::min(x - p.x_root(), p.x_tip() - x), l = s.tip_rounding, h0 = 0.5 * s.thickness;
  if (e >= l) return h0;
  double u = 1.0 - e / l;
  return h0 * std::sqrt(std::max(0.0, 1.0 - u * u));   // elliptic closure: C¹ into the plate
}

std::vector<double> span_stations(const Planform& p, const WingGridSpec& s, int& k_root, int& k_tip) {
  const int n = s.nk - 1;
  const int nr = s.root_extension > 0 ? std::max(2, int(std::lround(0.15 * n))) : 0;
  const int nt = s.tip_extension > 0 ? std::max(2, int(std::lround(0.30 * n))) : 0;
  const int nw = n - nr - nt;
  if (nw < 4) throw std::invalid_argument("span_stations: too few spanwise points");
  const double L = p.x_tip() - p.x_root();
  // Wing: two-sided tanh, end spacing span_end_ratio of the mean, so root and tip are resolved.
  const double beta = tanh_beta_for_end_spacing(nw, s.span_end_ratio / nw);
  std::vector<double> x(s.nk);
  k_root = nr;
  k_tip = nr + nw;
  for (int k = 0; k <= nw; ++k) x[nr + k] = p.x_root() + L * stretch01(double(k) / nw, beta);
  x[k_tip] = p.x_tip();
  const double h = x[k_tip] - x[k_tip - 1];   // extensions continue from the end spacing
  if (nt > 0) {
    auto d = geometric(nt, std::min(h, 0.999 * s.tip_extension), s.tip_extension);
    for (int k = 1; k <= nt; ++k) x[k_tip + k] = p.x_tip() + d[k];
  }
  if (nr > 0) {
    auto d = geometric(nr, std::min(h, 0.999 * s.root_extension), s.root_extension);
    for (int k = 1; k <= nr; ++k) x[k_root - k] = p.x_root() - d[k];
  }
  return x;
}

double unclustered_edge_spacing(const WingGridSpec& s) {
  const double pref = 2 * (1.0 - s.thickness) + kPi * s.thickness;   // as wing_grid's
  return 0.5 * pref / double((s.ni - 1) / 2);
}

WingGrid wing_grid(const Planform& p, const WingGridSpec& s, std::string name) {
  if (s.ni < 9 || s.ni % 2 == 0 || s.nj < 4 || !(s.first_layer > 0) ||
      !(s.outer_distance > s.first_layer) || !(s.thickness > 0) || !(s.tip_rounding > 0))
    throw std::invalid_argument("wing_grid: need odd ni >= 9, nj >= 4, 0 < first_layer < outer_distance");
  WingGrid out;
  out.planform = p.moments();
  out.x_stations = span_stations(p, s, out.k_root, out.k_tip);
  const int n = s.ni - 1, nh = n / 2, nj = s.nj;
  const double D = s.outer_distance;
  Smoother sm(s);
  constexpr int kArc = 400;            // samples of each j-line's arc length
  std::vector<double> arc_u(kArc + 1, 0.0), arc_s(kArc + 1, 0.0);

  // Wall perimeter fractions: each half clustered towards both edges (two-sided tanh), with
  // the edge spacing taken at the mean chord; the same fractions at every station.
  const double pref = 2 * (1.0 - s.thickness) + kPi * s.thickness;
  const double beta = tanh_beta_for_end_spacing(nh, s.edge_spacing / (0.5 * pref));
  std::vector<double> sig(n);
  for (int i = 0; i < n; ++i)
    sig[i] = i <= nh ? 0.5 * stretch01(double(i) / nh, beta) : 1.0 - 0.5 * stretch01(double(n - i) / nh, beta);

  out.grid = kernels::GridPoints(std::move(name), s.ni, nj, s.nk);
  std::vector<double> P(n, 0.0), Q(n, 0.0), work(6 * nj);
  std::vector<double> prevZ, prevY;    // smoothing correction of the previous station
  SmoothingReport& rep = out.smoothing;
  rep.sections = s.nk;

  // The section at station x is the reference plate (half-thickness h0, semicircular edges)
  // with its y scaled by h(x)/h0: the edges become half-ellipses while the plate closes, and
  // on the sheet (h = 0) the edge points spread along the sheet instead of collapsing onto its
  // ends. `wall` carries the true in-plane outward normal, `start` the direction the j-lines
  // leave in: the true normal blended with the reference one (the fan around a sheet's edge).
  const double h0 = 0.5 * s.thickness;
  auto section_point = [&](int i, double x, Pt& wall, Pt& start) {
    const double xc = std::clamp(x, p.x_root(), p.x_tip()), h = half_thickness(p, s, x);
    // the −y side is the exact mirror of the +y side: slit points coincide bit for bit
    Pt r = stadium(sig[i <= nh ? i : n - i], p.z_le(xc) + h0, p.z_te(xc) - h0, h0);
    if (i > nh) { r.y = -r.y; r.ny = -r.ny; }
    double tz = h * r.nz, ty = h0 * r.ny, tn = std::hypot(tz, ty);   // normal ∝ (h n_z, h0 n_y)
    wall = {r.z, r.y * h / h0, tn > 0 ? tz / tn : r.nz, tn > 0 ? ty / tn : r.ny};
    double w = h / h0, bz = w * wall.nz + (1 - w) * r.nz, by = w * wall.ny + (1 - w) * r.ny;
    double bn = std::hypot(bz, by);
    start = {wall.z, wall.y, bz / bn, by / bn};
  };
  std::vector<double> rdot(n, sm.rdot);

  for (int k = 0; k < s.nk; ++k) {
    const double x = out.x_stations[k];
    const double xc = std::clamp(x, p.x_root(), p.x_tip());
    const double h = half_thickness(p, s, x);
    const double cl = p.z_le(xc) + h0, ct = p.z_te(xc) - h0;
    if (!(ct >= cl)) throw std::invalid_argument("wing_grid: chord smaller than the thickness");

    Section g{n, nj, std::vector<double>(std::size_t(n) * nj), std::vector<double>(std::size_t(n) * nj),
              {}, {}, std::vector<double>(n), std::vector<double>(n), std::vector<char>(n, 1),
              rdot, std::vector<double>(n, s.first_layer), std::vector<double>(std::size_t(n) * nj)};
    std::vector<Pt> wall(n), outer(n), start(n);
    std::vector<double> tilt(n, 0.0);
    for (int i = 0; i < n; ++i) {
      section_point(i, x, wall[i], start[i]);
      const int iu = i <= nh ? i : n - i;
      double so_frac = (1 - s.outer_uniformity) * projected_outer(sig[iu], cl, ct, h0, D) +
                       s.outer_uniformity * double(iu) / n;
      outer[i] = stadium(so_frac, cl, ct, h0 + D);
      if (i > nh) { outer[i].y = -outer[i].y; outer[i].ny = -outer[i].ny; }
      g.wall_nz[i] = start[i].nz;   // the j-lines are held to leave the wall this way
      g.wall_ny[i] = start[i].ny;
      // Spanwise tilt of the 3-D surface normal: (τ, n_y, n_z) ⊥ ∂r/∂x at fixed i gives
      // τ = −(n_y ∂y/∂x + n_z ∂z/∂x). The j-lines lean by τ in x near the wall (below), so
      // their in-plane first layer is s1/√(1 + τ²). Limited to 45° where the tip closes.
      if (h > 0) {
        const double e = 1e-6;
        Pt a, b, sa, sb;
        section_point(i, x + e, a, sa);
        section_point(i, x - e, b, sb);
        double t = -(wall[i].ny * (a.y - b.y) + wall[i].nz * (a.z - b.z)) / (2 * e);
        tilt[i] = std::clamp(t, -1.0, 1.0);
        g.first[i] = s.first_layer / std::sqrt(1 + tilt[i] * tilt[i]);
      }
    }
    // Wall control on the wall only (a sheet keeps the algebraic first layer), and only where
    // the target direction crosses the wall tangent at a good angle.
    for (int i = 0; i < n; ++i) {
      const Pt &a = wall[(i + 1) % n], &b = wall[(i + n - 1) % n];
      double tz = a.z - b.z, ty = a.y - b.y, tn = std::hypot(tz, ty);
      g.controlled[i] = h > 0 && tn > 0 && std::abs(tz * start[i].ny - ty * start[i].nz) > 0.5 * tn;
    }
    // Algebraic start: each j-line is the curve leaving the wall along the start direction,
    // blended (smoothstep in u) into the straight line to the outer point,
    //   C(u) = (1 − b) (r_w + u D f n_s) + b (r_w + u (r_o − r_w)),  b = u²(3 − 2u),
    // (f: the in-plane first-layer factor of the lean below), and its points are placed by arc
    // length with the wall-normal law (first layer, the line's own length): every line has
    // the law's ratios, however much longer than D it is.
    for (int i = 0; i < n; ++i) {
      const double f = g.first[i] / s.first_layer;
      auto curve = [&](double u, double& z, double& y) {
        double b = u * u * (3 - 2 * u);
        z = wall[i].z + (1 - b) * u * D * f * start[i].nz + b * u * (outer[i].z - wall[i].z);
        y = wall[i].y + (1 - b) * u * D * f * start[i].ny + b * u * (outer[i].y - wall[i].y);
      };
      for (int m = 1; m <= kArc; ++m) {   // arc-length table on u_m = (m/M)², fine at the wall
        double u = double(m) * m / (double(kArc) * kArc), z, y, z0, y0;
        curve(u, z, y);
        curve(arc_u[m - 1], z0, y0);
        arc_u[m] = u;
        arc_s[m] = arc_s[m - 1] + std::hypot(z - z0, y - y0);
      }
      const std::vector<double> d = geometric(nj - 1, g.first[i], arc_s[kArc]);
      for (int j = 0, m = 0; j < nj; ++j) {
        while (m + 1 < kArc && arc_s[m + 1] < d[j]) ++m;
        double u = arc_u[m] + (arc_u[m + 1] - arc_u[m]) * (d[j] - arc_s[m]) / (arc_s[m + 1] - arc_s[m]);
        curve(std::min(u, 1.0), g.z(i, j), g.y(i, j));
        g.dist[g.idx(i, j)] = d[j];
      }
    }
    for (int i = 0; i < n; ++i) {   // exact boundaries
      g.z(i, 0) = wall[i].z; g.y(i, 0) = wall[i].y;
      g.z(i, nj - 1) = outer[i].z; g.y(i, nj - 1) = outer[i].y;
    }

    if (s.smooth) {
      sm.background(g);
      const std::vector<double> alg_z = g.Z, alg_y = g.Y;
      if (!prevZ.empty())   // warm start: the previous station's smoothing correction,
        for (int j = 1; j < nj - 1; ++j) {   // away from the wall (its layers differ station to station)
          const double w = 1 - std::exp(-double(j) / s.filter_fade);
          for (int i = 0; i < n; ++i) {
            std::size_t m = g.idx(i, j);
            g.Z[m] += w * prevZ[m];
            g.Y[m] += w * prevY[m];
          }
        }
      rep.residual_initial = std::max(rep.residual_initial, sm.residual(g, P, Q, work));
      int it = 0;
      double move = 0;
      for (; it < s.max_iterations; ++it) {
        sm.update_control(g, P, Q);
        move = 0;
        // alternate the sweep direction: symmetric sweeps keep the grid symmetric about y = 0
        for (int ii = 0; ii < n && std::isfinite(move); ++ii) {
          double mv = sm.line<true>(g, it % 2 ? n - 1 - ii : ii, P, Q, work);
          move = std::isfinite(mv) ? std::max(move, mv) : mv;
        }
        if (!std::isfinite(move))
          throw RunError("elliptic smoothing diverged in the section at x_w = " + std::to_string(x) +
                         " c (sweep " + std::to_string(it) + "); lower mesh.wing.smoothing.sor or control_relaxation");
        if (move < s.tolerance) { ++it; break; }
      }
      if (move >= s.tolerance) rep.converged = false;
      rep.iterations_total += it;
      rep.iterations_max = std::max(rep.iterations_max, it);
      rep.residual_final = std::max(rep.residual_final, sm.residual(g, P, Q, work));
      prevZ.resize(g.Z.size());
      prevY.resize(g.Y.size());
      for (std::size_t m = 0; m < g.Z.size(); ++m) { prevZ[m] = g.Z[m] - alg_z[m]; prevY[m] = g.Y[m] - alg_y[m]; }
      rdot = g.rdot;
      // The smoothing keeps the j-lines' shapes (orthogonal at the wall, smooth) but not the
      // layer law along them: the filtered φ moves points along the rings, which bends the
      // lines and shifts the rings, so measured ratios grow to 1.23–1.30 mid-field and next to
      // the fixed outer boundary. Re-place the points along each smoothed line (polyline arc
      // length) by the law, first layer exact: the grid keeps the smoothed lines and gets
      // the law's ratios back.
      for (int i = 0; i < n; ++i) {
        double* zl = &g.Z[g.idx(i, 0)];
        double* yl = &g.Y[g.idx(i, 0)];
        std::vector<double> c(nj, 0.0), z0(zl, zl + nj), y0(yl, yl + nj);
        for (int j = 1; j < nj; ++j) c[j] = c[j - 1] + std::hypot(z0[j] - z0[j - 1], y0[j] - y0[j - 1]);
        const std::vector<double> d = geometric(nj - 1, g.first[i], c[nj - 1]);
        for (int j = 1, m = 0; j < nj - 1; ++j) {
          while (m + 2 < nj && c[m + 1] < d[j]) ++m;
          double t = (d[j] - c[m]) / (c[m + 1] - c[m]);
          zl[j] = z0[m] + t * (z0[m + 1] - z0[m]);
          yl[j] = y0[m] + t * (y0[m + 1] - y0[m]);
          g.dist[g.idx(i, j)] = d[j];
        }
      }
    }

    for (int j = 0; j < nj; ++j) {
      // lean of the j-lines in x by τ per in-plane distance, fading beyond the first layer
      // within a few tilt_decay lengths of the wall
      for (int i = 0; i < s.ni; ++i) {
        const int ii = i % n;
        const double d = g.dist[g.idx(ii, j)], d1 = g.dist[g.idx(ii, 1)];
        out.grid.set(i, j, k, {x + tilt[ii] * d * std::exp(-(d - d1) / s.tilt_decay), g.y(ii, j), g.z(ii, j)});
      }
    }
  }
  return out;
}

}  // namespace flapsim::meshgen
