#include "flight/insect.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace flapsim::flight {

double Planform::chord(double r) const {
  // ĉ(r̂) = r̂^(p-1) (1-r̂)^(q-1) / B(p,q), ∫ĉ dr̂ = 1, so c(r) = ĉ(r/R) in units of the mean chord.
  double x = r / R;
  if (x <= 0 || x >= 1) return 0;
  return cbar * std::pow(x, p - 1) * std::pow(1 - x, q - 1) / std::beta(p, q);
}

double Insect::mass() const {
  double m = m_body;
  for (const auto& w : wings) m += w.m;
  return m;
}

std::vector<double> Insect::breakpoints() const {
  std::set<double> b;
  for (const auto& w : wings)
    for (double t : w.law->breakpoints()) b.insert(t);
  return {b.begin(), b.end()};
}

bool Insect::has_liang_sun() const {
  for (const auto& w : wings)
    if (dynamic_cast<LiangSunLaw*>(w.law.get())) return true;
  return false;
}

Insect::Trim Insect::trim_params() const {
  for (const auto& w : wings)
    if (auto* l = dynamic_cast<LiangSunLaw*>(w.law.get()))
      return {l->params().alpha_d, l->params().alpha_u, l->params().phi_mean};
  return {0, 0, 0};
}

void Insect::set_trim_params(const Trim& k) {
  for (auto& w : wings)
    if (auto* l = dynamic_cast<LiangSunLaw*>(w.law.get())) {
      l->params().alpha_d = k.alpha_d;
      l->params().alpha_u = k.alpha_u;
      l->params().phi_mean = k.phi_mean;
    }
}

// Inertia tensor from moments and the product I_xz = ∫xz dm (Liang & Sun eq. 2.1d sign:
// the tensor entry is -I_xz). Rejects a tensor that is not positive definite.
static Mat3 inertia(const Section& s, double unit, const std::string& what) {
  // Every key seen before any is checked: a missing one is then said beside a misspelling of it
  // (Iyy for Iy), never beside a valid neighbour not read yet (Iz).
  for (const char* k : {"Ix", "Iy", "Iz", "Ixz"}) (void)s.has(k);
  double Ix = s.positive("Ix", 0.0), Iy = s.positive("Iy", 0.0), Iz = s.positive("Iz", 0.0);
  double Ixz = s.get("Ixz", 0.0);
  Mat3 I;
  I << Ix, 0, -Ixz, 0, Iy, 0, -Ixz, 0, Iz;
  Eigen::SelfAdjointEigenSolver<Mat3> es(I);
  if (es.eigenvalues().minCoeff() <= 0)
    s.fail("Ixz", "an inertia (Ix, Iy, Iz, Ixz) that is positive definite" + what,
           "smallest eigenvalue " + std::to_string(es.eigenvalues().minCoeff()));
  return I / unit;
}

// Reads the tabulated kinematics (CSV: t/T, phi, theta, psi in degrees, one period, last row
// equal to the first).
static std::shared_ptr<AngleLaw> read_table(const Section& k, const std::filesystem::path& dir, double T) {
  std::string name = k.require_string("file");
  std::filesystem::path p = std::filesystem::path(name).is_absolute() ? std::filesystem::path(name) : dir / name;
  std::ifstream in(p);
  if (!in) k.fail("file", "a readable CSV file", p.string() + " (cannot open)");
  std::vector<double> col[4];
  std::string line;
  int row = 0;
  bool header = true;
  while (std::getline(in, line)) {
    ++row;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    if (line.back() == ',') cells.push_back("");
    std::vector<double> v;
    bool ok = cells.size() == 4;
    for (const auto& cell : cells) {
      try {
        std::size_t used = 0;
        v.push_back(std::stod(cell, &used));
        if (cell.find_first_not_of(" \t\r", used) != std::string::npos) ok = false;
      } catch (...) {
        ok = false;
      }
    }
    if (!ok) {
      if (header && row == 1) { header = false; continue; }
      k.fail("file", "a complete table of 4 numbers per row (t/T, phi, theta, psi in degrees)",
             p.string() + " row " + std::to_string(row) + " has an empty, missing or non-numeric cell");
    }
    header = false;
    for (int j = 0; j < 4; ++j) col[j].push_back(j == 0 ? v[0] : v[std::size_t(j)] * deg);
  }
  const auto& t = col[0];
  std::size_t n = t.size();
  if (n < 4) k.fail("file", "a table of at least 4 rows", p.string() + " has " + std::to_string(n));
  if (std::abs(t.front()) > 1e-12 || std::abs(t.back() - 1) > 1e-12)
    k.fail("file", "a table over one period, t/T from 0 to 1", p.string());
  std::vector<double> dt;
  for (std::size_t i = 1; i < n; ++i) {
    if (t[i] <= t[i - 1]) k.fail("file", "strictly increasing t/T", p.string() + " row " + std::to_string(i + 1));
    dt.push_back(t[i] - t[i - 1]);
  }
  std::vector<double> sorted = dt;
  std::nth_element(sorted.begin(), sorted.begin() + long(sorted.size() / 2), sorted.end());
  double med = sorted[sorted.size() / 2];
  for (std::size_t i = 0; i < dt.size(); ++i)
    if (dt[i] > 4 * med)
      k.fail("file", "a table without gaps (no t/T step above 4x the median step)",
             p.string() + " jumps from t/T = " + std::to_string(t[i]) + " to " + std::to_string(t[i + 1]));
  for (int j = 1; j < 4; ++j)
    if (std::abs(col[j].back() - col[j].front()) > 1e-6 * deg)
      k.fail("file", "a periodic table (the row at t/T = 1 equal to the row at t/T = 0)",
             p.string() + " column " + std::to_string(j + 1) + " differs");
  return std::make_shared<TableLaw>(T, col[0], col[1], col[2], col[3]);
}

// One kinematics key: the wing's own [wing.kinematics] value if given, else the insect's.
struct KinKeys {
  Section own, common;
  const Section& pick(std::string_view key) const { return own.has(key) ? own : common; }
  double get(std::string_view key, double def) const { return pick(key).get(key, def); }
};

static std::vector<double> degrees(const KinKeys& k, std::string_view key) {
  auto v = k.pick(key).get(key, std::vector<double>{});
  for (auto& x : v) x *= deg;
  return v;
}

Insect parse_insect(const Section& root, const std::filesystem::path& dir, const std::string& file) {
  Insect ins;
  ins.file = file;
  Section si = root.sub("insect"), sb = root.sub("body"), sk = root.sub("kinematics");
  ins.name = si.get("name", std::filesystem::path(file).stem().string());
  auto wings = root.array("wing");
  if (wings.empty()) root.fail("wing", "at least one [[wing]] table");

  Reference& ref = ins.ref;
  ref.rho = si.positive("air_density", 1.225);
  ref.g = si.positive("gravity", 9.81);
  ref.Re = si.positive("reynolds", 1000.0);
  ref.n = sk.positive("frequency_hz", 0.0);
  if (ref.n <= 0) sk.fail("frequency_hz", "a positive wingbeat frequency (Hz)");

  // Reference values from the first wing (pair): c = S1/R, U = 2 Φ n r2, S = 2 S1.
  const Section& w0 = wings[0];
  KinKeys k0{w0.sub("kinematics"), sk};
  const double R0 = w0.positive("length_mm", 0.0) * 1e-3;
  const double S1 = w0.positive("area_mm2", 0.0) * 1e-6;
  const double c0 = w0.has("mean_chord_mm") ? w0.positive("mean_chord_mm", 0.0) * 1e-3 : S1 / R0;
  const double Phi0 = k0.pick("stroke_amplitude_deg").positive("stroke_amplitude_deg", 0.0) * deg;
  if (R0 <= 0 || S1 <= 0) w0.fail("length_mm", "positive wing length_mm and area_mm2");
  if (Phi0 <= 0) sk.fail("stroke_amplitude_deg", "a positive stroke amplitude (deg)");
  ref.c = c0;
  ref.S = 2 * S1;
  ref.U = 2 * Phi0 * ref.n * w0.positive("r2_over_R", 0.5) * R0;
  ref.nu = ref.U * ref.c / ref.Re;
  ins.T = ref.U / (ref.n * ref.c);
  ins.g = ref.g * ref.c / (ref.U * ref.U);
  const double L = ref.c, M = ref.mass(), I_unit = M * L * L;

  // Body (Table 1). The wing root lies l1 from the body CM; χ0 is the free body angle (the
  // body angle at which the root is straight above the CM when the body hangs from it), so
  // at body angle χ the CM -> root line is at χ + 90° - χ0 above x_b. [Derived from the
  // table caption of Liang & Sun 2013 and the trimmed φ̄ of their ESM; docs/flight.md §4.3
  // flags the definition as unverified.]
  ins.m_body = sb.positive("mass_mg", 0.0) * 1e-6 / M;
  const double lb = sb.positive("length_mm", 0.0) * 1e-3;
  const double l1 = sb.positive("l1_over_lb", 0.0) * lb / L;
  const double chi = sb.get("body_angle_deg", 0.0) * deg, chi0 = sb.get("chi0_deg", 90.0) * deg;
  const double elev = chi + 0.5 * kPi - chi0;
  if (ins.m_body <= 0) sb.fail("mass_mg", "a positive body mass (mg)");
  ins.I_body = inertia(sb, I_unit, " (body, kg m², about the body CM)");

  const std::string law0 = sk.choice("law", "liang-sun", {"liang-sun", "fourier", "table"});
  for (std::size_t iw = 0; iw < wings.size(); ++iw) {
    const Section& sw = wings[iw];
    KinKeys kk{sw.sub("kinematics"), sk};
    const std::string law = kk.own.has("law") ? kk.own.choice("law", "liang-sun", {"liang-sun", "fourier", "table"}) : law0;
    Wing w;
    const double R = sw.positive("length_mm", 0.0) * 1e-3 / L;
    const double S1w = sw.positive("area_mm2", 0.0) * 1e-6;
    const double cw = (sw.has("mean_chord_mm") ? sw.positive("mean_chord_mm", 0.0) * 1e-3 : S1w / (R * L)) / L;
    // Ellington's r̂1 from r̂2 (r̂2 = 0.929 r̂1^0.732), then the beta parameters (§8.2).
    const double r2 = sw.positive("r2_over_R", 0.5);
    const double r1 = std::pow(r2 / 0.929, 1 / 0.732);
    const double kb = r1 * (1 - r1) / (r2 * r2 - r1 * r1) - 1;
    if (!(kb > 0)) sw.fail("r2_over_R", "a value giving a valid beta planform (about 0.4-0.65)");
    w.plan.R = R;
    w.plan.p = r1 * kb;
    w.plan.q = (1 - r1) * kb;
    w.plan.x0 = sw.get("axis_chord_fraction", 0.25);
    if (w.plan.x0 < 0 || w.plan.x0 > 1) sw.fail("axis_chord_fraction", "a fraction of the chord in [0, 1]");
    w.plan.cbar = cw;
    w.m = sw.positive("mass_mg", 0.0) * 1e-6 / M;
    auto cm = sw.get("cm_mm", std::array<double, 3>{0.4 * R * L * 1e3, 0, 0});
    w.rho = Vec3(cm[0], cm[1], cm[2]) * 1e-3 / L;
    // Table 2 inertias are about the wing root (the wing-frame origin): shift to the wing CM.
    Mat3 Jroot = inertia(sw, I_unit, " (wing, kg m², about the root in wing axes)");
    Mat3 J = Jroot - w.m * (w.rho.squaredNorm() * Mat3::Identity() - w.rho * w.rho.transpose());
    if (Eigen::SelfAdjointEigenSolver<Mat3>(J).eigenvalues().minCoeff() <= 0)
      sw.fail("cm_mm", "a wing CM consistent with the root inertia (inertia about the CM positive definite)");
    w.J = J;
    w.beta = kk.get("stroke_plane_deg", 0.0) * deg;
    Vec3 hinge(l1 * std::cos(elev), sw.get("root_y_mm", 0.0) * 1e-3 / L, -l1 * std::sin(elev));
    if (sw.has("hinge_mm")) {
      auto h = sw.get("hinge_mm", std::array<double, 3>{0, 0, 0});
      hinge = Vec3(h[0], h[1], h[2]) * 1e-3 / L;
    }
    if (law == "liang-sun") {
      LiangSunLaw::Params p;
      p.T = ins.T;
      p.Phi = kk.pick("stroke_amplitude_deg").positive("stroke_amplitude_deg", 0.0) * deg;
      p.phi_mean = kk.get("phi_mean_deg", 0.0) * deg;
      p.alpha_d = kk.get("alpha_d_deg", 45.0) * deg;
      p.alpha_u = kk.get("alpha_u_deg", 45.0) * deg;
      p.dt_r = kk.pick("rotation_fraction").positive("rotation_fraction", 0.3);
      if (p.dt_r >= 0.5) kk.pick("rotation_fraction").fail("rotation_fraction", "a flip duration below 0.5 T");
      p.advance = kk.get("advance", 0.0);
      p.phase = kk.get("phase", 0.0);
      w.law = std::make_shared<LiangSunLaw>(p);
    } else if (law == "fourier") {
      w.law = std::make_shared<FourierLaw>(ins.T, degrees(kk, "phi_deg"), degrees(kk, "theta_deg"), degrees(kk, "psi_deg"),
                                           kk.get("phase", 0.0));
    } else {
      w.law = read_table(kk.pick("file"), dir, ins.T);
    }
    const std::string base = sw.get("name", "");
    const bool pair = sw.get("pair", true);
    if (pair) {
      Wing l = w;
      w.name = base.empty() ? "right" : base + "_right";
      l.name = base.empty() ? "left" : base + "_left";
      w.hinge = hinge;
      l.hinge = Vec3(hinge.x(), -hinge.y(), hinge.z());
      l.left = true;
      const Eigen::DiagonalMatrix<double, 3> P(1, -1, 1);
      l.rho = P * w.rho;            // the mirror wing's frame is P C P: its CM is P ρ in it
      l.J = P * w.J * P;
      ins.wings.push_back(w);
      ins.wings.push_back(l);
    } else {
      w.name = base.empty() ? "wing" + std::to_string(iw) : base;
      w.left = sw.get("left", false);
      w.hinge = hinge;
      ins.wings.push_back(w);
    }
    // A wing's name names its output columns and files: one each.
    const std::size_t added = ins.wings.size() - (pair ? 2 : 1);
    for (std::size_t n = added; n < ins.wings.size(); ++n)
      for (std::size_t a = 0; a < added; ++a)
        if (ins.wings[a].name == ins.wings[n].name)
          sw.fail("name", "a wing name no other [[wing]] has", "a second \"" + ins.wings[n].name + "\"");
  }
  return ins;
}

static void flatten(const toml::table& t, const std::string& prefix, toml::table& out) {
  for (auto&& [k, v] : t) {
    const std::string key = prefix + std::string(k.str());
    if (const toml::table* sub = v.as_table()) flatten(*sub, key + ".", out);
    else out.insert_or_assign(key, v);
  }
}

toml::table flat_key_paths(const toml::table& t) {
  toml::table out;
  flatten(t, "", out);
  return out;
}

Insect read_insect(const std::filesystem::path& file, const toml::table& set, const std::string& where) {
  Case c = Case::load(file);
  if (!set.empty()) c = c.with(flat_key_paths(set), where);
  Insect ins = parse_insect(c.root(), file.parent_path(), file.string());
  c.check_all_used();
  return ins;
}

}  // namespace flapsim::flight
