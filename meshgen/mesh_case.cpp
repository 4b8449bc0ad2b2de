#include "meshgen/mesh_case.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "meshgen/distribution.hpp"

namespace flapsim::meshgen {

namespace {
std::array<int, 3> dims3(const Section& s, const char* key, std::array<int, 3> def) {
  auto v = s.get(key, std::vector<long>{def[0], def[1], def[2]});
  if (v.size() != 3 || v[0] < 2 || v[1] < 2 || v[2] < 2)
    s.fail(key, "three integers [ni, nj, nk], each >= 2");
  return {int(v[0]), int(v[1]), int(v[2])};
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

void read_planform(const Section& s, MeshCase& m) {
  std::string shape = s.choice("shape", "hawkmoth", {"hawkmoth", "dronefly", "beta", "outline"});
  if (shape == "outline") {
    std::string f = s.require_string("outline");
    std::filesystem::path p = f;
    if (p.is_relative()) p = std::filesystem::path(s.file()).parent_path() / p;
    m.planform = outline_planform(p, s.file(), s.path("outline"));
    return;
  }
  BetaPlanformSpec b = shape == "beta" ? BetaPlanformSpec{} : builtin_planform(shape);
  b.R = s.positive("R", b.R);
  b.r2_over_R = s.get("r2_over_R", b.r2_over_R);
  if (!(b.r2_over_R > 0.3 && b.r2_over_R < 0.75)) s.fail("r2_over_R", "a value in (0.3, 0.75)", num(b.r2_over_R));
  b.pitch_axis = s.get("pitch_axis", b.pitch_axis);
  if (!(b.pitch_axis >= 0 && b.pitch_axis <= 1)) s.fail("pitch_axis", "a chord fraction in [0, 1]", num(b.pitch_axis));
  b.root_shift = s.positive("root_shift", b.root_shift);
  b.tip_shift = s.positive("tip_shift", b.tip_shift);
  try {
    m.planform = beta_planform(b);
  } catch (const std::invalid_argument&) {
    s.fail("r2_over_R", "a second moment that a (shifted) beta chord law can reach", num(b.r2_over_R));
  }
}

void read_wing(const Section& s, MeshCase& m) {
  WingGridSpec& w = m.wing;
  auto d = dims3(s, "dims", {w.ni, w.nj, w.nk});
  w.ni = d[0]; w.nj = d[1]; w.nk = d[2];
  if (w.ni < 9 || w.ni % 2 == 0) s.fail("dims", "an odd ni >= 9 (the leading edge is the middle point)", std::to_string(w.ni));
  if (w.nj < 4) s.fail("dims", "nj >= 4", std::to_string(w.nj));
  if (w.nk < 10) s.fail("dims", "nk >= 10 (root extension, wing, tip extension)", std::to_string(w.nk));
  w.outer_distance = s.positive("outer_distance", w.outer_distance);
  w.first_layer = s.positive("first_layer", w.first_layer);
  if (!(w.first_layer < w.outer_distance / (w.nj - 1)))
    s.fail("first_layer", "a first layer inside the outer boundary (< outer_distance/(nj - 1) = " +
                              num(w.outer_distance / (w.nj - 1)) + ")", num(w.first_layer));
  w.max_wall_ratio = s.get("max_stretching", w.max_wall_ratio);
  if (!(w.max_wall_ratio > 1)) s.fail("max_stretching", "a ratio > 1", num(w.max_wall_ratio));
  double q = geometric_ratio(w.nj - 1, w.first_layer, w.outer_distance);
  if (q > w.max_wall_ratio) {
    int need = int(std::ceil(std::log(1 + w.outer_distance * (w.max_wall_ratio - 1) / w.first_layer) /
                             std::log(w.max_wall_ratio))) + 1;
    s.fail("dims", "nj >= " + std::to_string(need) + " to reach outer_distance from first_layer at a ratio <= " +
                       num(w.max_wall_ratio), "nj = " + std::to_string(w.nj) + " (ratio " + num(q) + ")");
  }
  w.thickness = s.positive("thickness", w.thickness);
  double cmin = 1e300;
  for (double x : m.planform.stations()) cmin = std::min(cmin, m.planform.chord(x));
  if (!(w.thickness < cmin)) s.fail("thickness", "less than the smallest chord (" + num(cmin) + " c)", num(w.thickness));
  w.tip_rounding = s.positive("tip_rounding", w.tip_rounding);
  if (!(2 * w.tip_rounding < m.planform.x_tip() - m.planform.x_root()))
    s.fail("tip_rounding", "less than half the span", num(w.tip_rounding));
  w.tip_extension = s.positive("tip_extension", w.tip_extension);
  w.span_end_ratio = s.positive("span_end_ratio", w.span_end_ratio);
  if (!(w.span_end_ratio <= 1)) s.fail("span_end_ratio", "a fraction in (0, 1] of the mean spanwise spacing", num(w.span_end_ratio));
  w.root_extension = s.get("root_extension", w.root_extension);
  if (w.root_extension < 0) s.fail("root_extension", "a length >= 0", num(w.root_extension));
  w.edge_spacing = s.positive("edge_spacing", w.edge_spacing);
  if (!(w.edge_spacing < unclustered_edge_spacing(w)))
    s.fail("edge_spacing", "a spacing below the unclustered one around the section (" + num(unclustered_edge_spacing(w)) +
                               " c at dims[0] = " + std::to_string(w.ni) + ")", num(w.edge_spacing));
  w.outer_uniformity = s.get("outer_uniformity", w.outer_uniformity);
  if (!(w.outer_uniformity >= 0 && w.outer_uniformity <= 1)) s.fail("outer_uniformity", "a value in [0, 1]");
  w.tilt_decay = s.positive("tilt_decay", w.tilt_decay);
  Section sm = s.sub("smoothing");
  w.smooth = sm.get("enabled", w.smooth);
  w.max_iterations = sm.positive("max_iterations", w.max_iterations);
  w.tolerance = sm.positive("tolerance", w.tolerance);
  w.decay = sm.positive("decay", w.decay);
  w.filter_passes = int(sm.get("filter_passes", long(w.filter_passes)));
  if (w.filter_passes < 0) sm.fail("filter_passes", "an integer >= 0");
  w.filter_fade = sm.positive("filter_fade", w.filter_fade);
  w.control_relaxation = sm.positive("control_relaxation", w.control_relaxation);
  if (w.control_relaxation > 1) sm.fail("control_relaxation", "a value in (0, 1]", num(w.control_relaxation));
  w.sor = sm.positive("sor", w.sor);
  if (w.sor >= 2) sm.fail("sor", "an over-relaxation factor in (0, 2)", num(w.sor));
}

void read_background(const Section& s, MeshCase& m) {
  BackgroundSpec& b = m.background;
  b.n = dims3(s, "dims", b.n);
  b.near_lo = s.get("near_lo", b.near_lo);
  b.near_hi = s.get("near_hi", b.near_hi);
  m.match_spacing = !s.has("spacing");
  if (!m.match_spacing) b.spacing = s.positive("spacing", b.spacing);
  b.far_distance = s.positive("far_distance", b.far_distance);
  b.max_ratio = s.get("max_ratio", b.max_ratio);
  if (!(b.max_ratio > 1)) s.fail("max_ratio", "a ratio > 1", num(b.max_ratio));
  for (int d = 0; d < 3; ++d)
    if (!(b.near_hi[d] > b.near_lo[d])) s.fail("near_hi", "near_hi > near_lo on every axis");
  if (!m.match_spacing)
    for (int d = 0; d < 3; ++d)
      if (auto e = check(b, d); !e.empty()) s.fail("dims", e + std::string(" on axis ") + "xyz"[d]);
}
}  // namespace

MeshCase read_mesh_case(const Case& c) {
  MeshCase m;
  Section mesh = c.root().sub("mesh");
  m.kind = mesh.choice("kind", "insect", {"insect", "sphere", "box"});
  if (m.kind == "sphere") {
    Section s = mesh.sub("sphere");
    auto d = dims3(s, "dims", {m.sphere.ni, m.sphere.nj, m.sphere.nk});
    if (d[0] < 5 || d[2] < 3) s.fail("dims", "ni >= 5 (azimuth) and nk >= 3 (polar)");
    m.sphere.ni = d[0]; m.sphere.nj = d[1]; m.sphere.nk = d[2];
    m.sphere.outer_radius = s.positive("outer_radius", m.sphere.outer_radius);
    m.sphere.first_layer = s.positive("first_layer", m.sphere.first_layer);
    if (!(m.sphere.first_layer < (m.sphere.outer_radius - 0.5) / (m.sphere.nj - 1)))
      s.fail("first_layer", "a first layer inside the outer boundary (< (outer_radius - 0.5)/(nj - 1))");
    const double qmax = s.get("max_stretching", 1.25);
    if (!(qmax > 1)) s.fail("max_stretching", "a ratio > 1", num(qmax));
    double q = geometric_ratio(m.sphere.nj - 1, m.sphere.first_layer, m.sphere.outer_radius - 0.5);
    if (q > qmax) {
      int need = int(std::ceil(std::log(1 + (m.sphere.outer_radius - 0.5) * (qmax - 1) / m.sphere.first_layer) /
                               std::log(qmax))) + 1;
      s.fail("dims", "nj >= " + std::to_string(need) + " to reach outer_radius from first_layer at a ratio <= " + num(qmax),
             "nj = " + std::to_string(m.sphere.nj) + " (ratio " + num(q) + ")");
    }
    return m;
  }
  if (m.kind == "box") {
    Section s = mesh.sub("box");
    m.box.n = dims3(s, "dims", m.box.n);
    m.box.lo = s.get("lo", m.box.lo);
    m.box.hi = s.get("hi", m.box.hi);
    m.box.cluster = s.get("cluster", m.box.cluster);
    m.box.wave = s.get("wave", m.box.wave);
    for (int d = 0; d < 3; ++d)
      if (!(m.box.hi[d] > m.box.lo[d])) s.fail("hi", "hi > lo on every axis");
    if (std::abs(m.box.wave) > 0.1) s.fail("wave", "|wave| <= 0.1 (larger folds the grid)");
    return m;
  }
  auto wings = mesh.array("wings");
  if (!wings.empty()) {
    m.wings.clear();
    for (const auto& w : wings) {
      std::string n = w.require_string("name");
      if (n.empty() || n.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
        w.fail("name", "a name of lower-case letters, digits and _", n);
      // a wing name names a block and its files: a second wing of one name would overwrite the first's
      if (std::find(m.wings.begin(), m.wings.end(), n) != m.wings.end())
        w.fail("name", "a wing name no other [[mesh.wings]] has", "a second \"" + n + "\"");
      m.wings.push_back(n);
    }
  }
  m.file = c.file();
  read_planform(mesh.sub("planform"), m);
  read_wing(mesh.sub("wing"), m);
  read_background(mesh.sub("background"), m);
  return m;
}

GridSystem build_grid_system(const MeshCase& m) {
  GridSystem sys;
  if (m.kind == "sphere") {
    Block b{sphere(m.sphere), WallFace{0, m.sphere.nk - 1, true}, {}, {}, {}, {}};
    sys.blocks.push_back(std::move(b));
    return sys;
  }
  if (m.kind == "box") {
    sys.blocks.push_back(Block{box(m.box), WallFace{}, {}, {}, {}, {}});
    return sys;
  }
  // The smoothing diverges for some settings (edge_spacing = 0.03 c on hover-g1's 47 points
  // around, at the default sor): the case's settings, so bad input.
  WingGrid wg;
  try {
    wg = wing_grid(m.planform, m.wing, "wing");
  } catch (const RunError& e) {
    throw InputError(m.file, "mesh.wing.smoothing.sor",
                     "wing grid settings under which the elliptic smoothing converges (a lower mesh.wing.smoothing.sor or "
                     "control_relaxation, or another mesh.wing.edge_spacing or dims)", e.what());
  }
  sys.wing_outer_cell_size = outer_cell_size(wg.grid);
  for (const auto& name : m.wings) {
    Block b{wg.grid, wg.wall(), wg.planform, wg.smoothing, wg, {}};
    b.grid.name = "wing_" + name;
    sys.blocks.push_back(std::move(b));
  }
  BackgroundSpec bs = m.background;
  if (m.match_spacing) bs.spacing = sys.wing_outer_cell_size;
  for (int d = 0; d < 3; ++d)
    if (auto e = check(bs, d); !e.empty())
      throw InputError(m.file, "mesh.background.dims", e + " on axis " + "xyz"[d] + std::string(" at spacing ") + std::to_string(bs.spacing));
  Background bg = background_grid(bs);
  sys.blocks.push_back(Block{std::move(bg.grid), WallFace{}, {}, {}, {}, std::move(bg.axis)});
  return sys;
}

}  // namespace flapsim::meshgen
