#include "meshgen/planform.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/error.hpp"

namespace flapsim::meshgen {

// Fritsch–Carlson monotone slopes for the cubic Hermite through (x_i, y_i).
static std::vector<double> pchip_slopes(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  std::vector<double> d(n, 0.0), del(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) del[i] = (y[i + 1] - y[i]) / (x[i + 1] - x[i]);
  if (n == 2) return {del[0], del[0]};
  for (std::size_t i = 1; i + 1 < n; ++i) {
    if (del[i - 1] * del[i] <= 0) continue;
    double h0 = x[i] - x[i - 1], h1 = x[i + 1] - x[i];
    double w1 = 2 * h1 + h0, w2 = h1 + 2 * h0;
    d[i] = (w1 + w2) / (w1 / del[i - 1] + w2 / del[i]);   // weighted harmonic mean
  }
  // One-sided three-point ends, limited to keep monotonicity.
  auto end = [&](double h0, double h1, double d0, double d1) {
    double s = ((2 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
    if (s * d0 <= 0) return 0.0;
    if (d0 * d1 <= 0 && std::abs(s) > 3 * std::abs(d0)) return 3 * d0;
    return s;
  };
  d[0] = end(x[1] - x[0], x[2] - x[1], del[0], del[1]);
  d[n - 1] = end(x[n - 1] - x[n - 2], x[n - 2] - x[n - 3], del[n - 2], del[n - 3]);
  return d;
}

static double hermite(const std::vector<double>& x, const std::vector<double>& y,
                      const std::vector<double>& d, double t) {
  if (t <= x.front()) return y.front();
  if (t >= x.back()) return y.back();
  std::size_t i = std::upper_bound(x.begin(), x.end(), t) - x.begin() - 1;
  double h = x[i + 1] - x[i], s = (t - x[i]) / h;
  double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s);
  double h01 = s * s * (3 - 2 * s), h11 = s * s * (s - 1);
  return h00 * y[i] + h10 * h * d[i] + h01 * y[i + 1] + h11 * h * d[i + 1];
}

Planform::Planform(std::string name, std::vector<double> x, std::vector<double> le, std::vector<double> te)
    : name_(std::move(name)), x_(std::move(x)), le_(std::move(le)), te_(std::move(te)) {
  if (x_.size() < 2 || le_.size() != x_.size() || te_.size() != x_.size())
    throw std::invalid_argument("Planform: need >= 2 stations with both edges");
  dle_ = pchip_slopes(x_, le_);
  dte_ = pchip_slopes(x_, te_);
}

double Planform::z_le(double x) const { return hermite(x_, le_, dle_, x); }
double Planform::z_te(double x) const { return hermite(x_, te_, dte_, x); }

// Gauss–Legendre (5 points) on each tabulation interval, subdivided: exact for the cubics.
template <class F>
static double integrate(const std::vector<double>& x, F f) {
  static const double gx[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
  static const double gw[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665, 0.2369268850561891};
  double sum = 0;
  for (std::size_t i = 0; i + 1 < x.size(); ++i) {
    double a = x[i], b = x[i + 1], m = 0.5 * (a + b), h = 0.5 * (b - a);
    for (int q = 0; q < 5; ++q) sum += gw[q] * h * f(m + h * gx[q]);
  }
  return sum;
}

PlanformMoments Planform::moments() const {
  PlanformMoments m;
  m.R = x_tip();
  m.S = integrate(x_, [&](double r) { return chord(r); });
  m.c = m.S / m.R;
  m.r2_over_R = std::sqrt(integrate(x_, [&](double r) { return r * r * chord(r); }) / m.S) / m.R;
  return m;
}

// Moments m_n = ∫ r̂^n (r̂+a)^(p−1) (1+b−r̂)^(q−1) dr̂ on [0, 1] by composite Gauss–Legendre.
static std::array<double, 3> beta_moments(double p, double q, double a, double b) {
  std::vector<double> x(201);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = double(i) / (x.size() - 1);
  std::array<double, 3> m{};
  for (int n = 0; n < 3; ++n)
    m[n] = integrate(x, [&](double r) { return std::pow(r, n) * std::pow(r + a, p - 1) * std::pow(1 + b - r, q - 1); });
  return m;
}

Planform beta_planform(const BetaPlanformSpec& s) {
  const double r2 = s.r2_over_R;
  const double r1 = std::pow(r2 / 0.929, 1.0 / 0.732);   // Ellington 1984, r̂2 = 0.929 r̂1^0.732
  // Start from the unshifted beta law (docs/flight.md §8.2), then Newton on (p, q).
  double k = r1 * (1 - r1) / (r2 * r2 - r1 * r1) - 1;
  if (!(k > 0)) throw std::invalid_argument("beta_planform: r2/R has no beta chord law");
  double p = r1 * k, q = (1 - r1) * k;
  auto residual = [&](double pp, double qq) {
    auto m = beta_moments(pp, qq, s.root_shift, s.tip_shift);
    return std::array<double, 2>{m[1] / m[0] - r1, m[2] / m[0] - r2 * r2};
  };
  for (int it = 0; it < 50; ++it) {
    auto f = residual(p, q);
    if (std::hypot(f[0], f[1]) < 1e-13) break;
    const double e = 1e-6;
    auto fp = residual(p + e, q), fq = residual(p, q + e);
    double a11 = (fp[0] - f[0]) / e, a12 = (fq[0] - f[0]) / e, a21 = (fp[1] - f[1]) / e, a22 = (fq[1] - f[1]) / e;
    double det = a11 * a22 - a12 * a21;
    double dp = (-f[0] * a22 + f[1] * a12) / det, dq = (-a11 * f[1] + a21 * f[0]) / det;
    double lim = 0.5 / std::max({1.0, std::abs(dp) / p, std::abs(dq) / q});   // stay positive
    p += dp * std::min(1.0, 2 * lim);
    q += dq * std::min(1.0, 2 * lim);
    if (!(p > 0 && q > 0)) throw std::invalid_argument("beta_planform: no shifted beta law for r2/R");
  }
  auto f = residual(p, q);
  if (std::hypot(f[0], f[1]) > 1e-9) throw std::invalid_argument("beta_planform: Newton did not converge");
  const double A = 1.0 / beta_moments(p, q, s.root_shift, s.tip_shift)[0];
  std::vector<double> x(s.stations), le(s.stations), te(s.stations);
  for (int i = 0; i < s.stations; ++i) {
    double rh = double(i) / (s.stations - 1);
    double ch = A * std::pow(rh + s.root_shift, p - 1) * std::pow(1 + s.tip_shift - rh, q - 1);
    x[i] = rh * s.R;
    le[i] = -s.pitch_axis * ch;        // chord in units of the mean chord c̄ = S/R = 1
    te[i] = (1 - s.pitch_axis) * ch;
  }
  return Planform(s.name, std::move(x), std::move(le), std::move(te));
}

Table2Wing table2(const std::string& name) {
  // Liang & Sun 2013, Table 2 (one wing).
  if (name == "hawkmoth") return {48.5, 18.37, 890.9, 0.51};
  if (name == "dronefly") return {11.2, 2.98, 33.34, 0.55};
  throw std::out_of_range("no built-in planform '" + name + "'");
}

BetaPlanformSpec builtin_planform(const std::string& name) {
  Table2Wing t = table2(name);
  BetaPlanformSpec s;
  s.name = name;
  s.R = t.R_mm / t.c_mm;
  s.r2_over_R = t.r2_over_R;
  return s;
}

Planform outline_planform(const std::filesystem::path& csv, const std::string& case_file,
                          const std::string& key) {
  std::ifstream in(csv);
  if (!in) throw InputError(case_file, key, "a readable CSV outline (r, z_le, z_te)", csv.string() + " (cannot open)");
  std::string line;
  std::getline(in, line);   // header row: r, z_le, z_te (units free)
  std::vector<double> r, le, te;
  int row = 1;
  auto where = [&](int rw) { return csv.string() + " row " + std::to_string(rw); };
  while (std::getline(in, line)) {
    ++row;
    if (line.find_first_not_of(" \t\r,") == std::string::npos) continue;
    std::stringstream ss(line);
    std::string cell;
    double v[3];
    int n = 0;
    while (n < 3 && std::getline(ss, cell, ',')) {
      try {
        std::size_t used = 0;
        v[n] = std::stod(cell, &used);
        if (cell.find_first_not_of(" \t\r", used) != std::string::npos) throw std::invalid_argument(cell);
      } catch (const std::exception&) {
        throw InputError(case_file, key, "numbers in the columns r, z_le, z_te", where(row) + ": '" + cell + "'");
      }
      ++n;
    }
    if (n != 3) throw InputError(case_file, key, "three columns r, z_le, z_te", where(row));
    if (!r.empty() && !(v[0] > r.back()))
      throw InputError(case_file, key, "r increasing from row to row", where(row));
    if (v[0] < 0) throw InputError(case_file, key, "r >= 0 (measured from the root hinge)", where(row));
    if (!(v[2] > v[1]))
      throw InputError(case_file, key, "z_te > z_le (leading and trailing edges must not cross)", where(row));
    r.push_back(v[0]); le.push_back(v[1]); te.push_back(v[2]);
  }
  if (r.size() < 3) throw InputError(case_file, key, "at least 3 stations in the outline", csv.string());
  Planform raw(csv.stem().string(), r, le, te);
  // The interpolant may still cross between stations where the edges come close.
  for (std::size_t i = 0; i + 1 < r.size(); ++i)
    for (int s = 1; s < 16; ++s) {
      double x = r[i] + (r[i + 1] - r[i]) * s / 16.0;
      if (!(raw.chord(x) > 0))
        throw InputError(case_file, key, "edges that do not cross between stations", where(int(i) + 2) + " to the next");
    }
  double cbar = raw.moments().c;
  for (std::size_t i = 0; i < r.size(); ++i) { r[i] /= cbar; le[i] /= cbar; te[i] /= cbar; }
  return Planform(csv.stem().string(), r, le, te);
}

}  // namespace flapsim::meshgen
