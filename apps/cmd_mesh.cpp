// `flapsim mesh CASE.toml [--out DIR]`: builds the grid system of the case's [mesh] tables and
// writes OUT/grids/ (grid.xyz Plot3D, <block>.vts with the quality arrays of meshgen/quality.hpp
// QualityFields: cell data jacobian, skew_deg, point data stretching_ratio [i, j, k]; grid.vtm,
// quality.json, planform.csv) and OUT/summary.json. An insect case that names its insect
// ([flight] insect) has its wing grids written at their pose at t = 0 (coupling/insect_grids.hpp),
// in the earth frame; `--frame wing` (or a case without [flight]) writes each wing grid in its
// own wing frame (docs/meshgen.md, "Files").
#include <chrono>
#include <cstdio>
#include <functional>
#include <optional>

#include "apps/command.hpp"
#include "common/case.hpp"
#include "common/files.hpp"
#include "common/vtk.hpp"
#include "coupling/insect_grids.hpp"
#include "meshgen/grid_io.hpp"
#include "meshgen/mesh_case.hpp"

namespace flapsim::app {

namespace {
// `flapsim mesh` reads [case] name and the [mesh] tables only; the other tables of a full case
// belong to other commands, which check them. Mark them read so that check_all_used() reports
// the typos of the tables this command owns.
void mark_read(const Section& s, const toml::table& t, bool top) {
  for (auto&& [k, v] : t) {
    std::string key(k.str());
    if (top && key == "mesh") continue;
    if (auto* sub = v.as_table()) mark_read(s.sub(key), *sub, false);
    else if (auto* arr = v.as_array(); arr && !arr->empty() && arr->is_array_of_tables()) {
      auto elems = s.array(key);
      for (std::size_t i = 0; i < elems.size(); ++i) mark_read(elems[i], *arr->get(i)->as_table(), false);
    } else
      s.has(key);
  }
}

int run_mesh(const std::string& case_file, const std::string& out_opt, const std::string& frame) {
  Case c = Case::load(case_file);
  const auto t0 = std::chrono::steady_clock::now();
  meshgen::MeshCase m = meshgen::read_mesh_case(c);
  std::optional<coupling::InsectMotion> insect;
  if (m.kind == "insect" && frame == "earth") insect = coupling::read_insect_motion(c);
  mark_read(c.root(), toml::parse_file(case_file), true);
  c.check_all_used();
  const std::filesystem::path out = out_dir(out_opt, c.name()), grids = out / "grids";
  std::filesystem::create_directories(grids);

  std::fprintf(stderr, "flapsim mesh: %s (%s)\n", c.name().c_str(), m.kind.c_str());
  meshgen::GridSystem sys = meshgen::build_grid_system(m);
  std::string written = m.kind == "insect" ? "wing" : "grid";
  if (insect) {
    coupling::pose_grid_system(sys, m, *insect, 0.0);
    written = "earth";
    std::fprintf(stderr, "  wing grids at their pose at t = 0 (%s, earth frame)\n", insect->insect().name.c_str());
  } else if (m.kind == "insect") {
    std::fprintf(stderr, "  wing grids in their wing frames (%s)\n",
                 frame == "wing" ? "--frame wing" : "the case names no insect: no [flight] insect key");
  }
  const double t_gen = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::vector<const kernels::GridPoints*> ptrs;
  std::vector<std::pair<std::string, std::string>> vtm;
  Json blocks = Json::Array{};
  Json summary = summary_header("mesh", case_file, 1);
  summary["case"] = c.name();
  summary["kind"] = m.kind;
  summary["frame"] = written;   // earth: wing grids at their pose at t = 0; wing: in the wing frames
  if (insect) summary["insect"] = insect->insect().name;
  Json sblocks = Json::Array{};
  bool converged = true;
  for (const auto& b : sys.blocks) {
    ptrs.push_back(&b.grid);
    meshgen::QualityFields qf;
    meshgen::Quality q = meshgen::measure(b.grid, b.wall, &qf);
    write_vts(grids / (b.grid.name + ".vts"), b.grid.dims(), b.grid.x, b.grid.y, b.grid.z,
              {{"stretching_ratio", 3, std::move(qf.stretching)}},
              {{"jacobian", 1, std::move(qf.jacobian)}, {"skew_deg", 1, std::move(qf.skew_deg)}});
    vtm.emplace_back(b.grid.name, b.grid.name + ".vts");
    blocks.push_back(meshgen::quality_json(b.grid.name, q, b.planform));
    Json sb = Json::object();
    sb["name"] = b.grid.name;
    sb["dims"] = Json::array(b.grid.dims());
    if (b.wing) {
      sb["k_root"] = b.wing->k_root;
      sb["k_tip"] = b.wing->k_tip;
      const auto& r = *b.smoothing;
      Json sm = Json::object();
      sm["sections"] = r.sections;
      sm["iterations_total"] = r.iterations_total;
      sm["iterations_max"] = r.iterations_max;
      sm["residual_initial"] = r.residual_initial;
      sm["residual_final"] = r.residual_final;
      sm["converged"] = r.converged;
      sb["smoothing"] = sm;
      converged = converged && r.converged;
    }
    sblocks.push_back(sb);
    std::fprintf(stderr, "  %-14s %4d x %4d x %4d  jacobian [%.3g, %.3g]  stretching [%.3g %.3g %.3g]\n",
                 b.grid.name.c_str(), b.grid.ni, b.grid.nj, b.grid.nk, q.min_jacobian, q.max_jacobian,
                 q.max_stretching_ratio[0], q.max_stretching_ratio[1], q.max_stretching_ratio[2]);
  }
  meshgen::write_plot3d(grids / "grid.xyz", ptrs);
  write_vtm(grids / "grid.vtm", vtm);
  Json quality = Json::object();
  quality["blocks"] = blocks;
  atomic_write(grids / "quality.json", quality.dump() + "\n");
  if (m.kind == "insect") {
    CsvWriter csv(grids / "planform.csv", {{"x_w", "c"}, {"z_le", "c"}, {"z_te", "c"}});
    const auto& p = m.planform;
    for (int n = 0; n <= 400; ++n) {
      double x = p.x_root() + (p.x_tip() - p.x_root()) * n / 400.0;
      csv.row({x, p.z_le(x), p.z_te(x)});
    }
    summary["wing_outer_cell_size"] = sys.wing_outer_cell_size;
  }
  summary["blocks"] = sblocks;
  summary["plot3d"] = "grids/grid.xyz";
  summary["wall_time_s"] = t_gen;
  atomic_write(out / "summary.json", summary.dump() + "\n");
  std::fprintf(stderr, "flapsim mesh: %zu blocks in %.2f s -> %s\n", sys.blocks.size(), t_gen, grids.string().c_str());
  if (!converged) throw RunError("elliptic smoothing did not converge (see " + (out / "summary.json").string() + ")");
  return 0;
}
}  // namespace

static Registration reg("mesh", "Generate the grid system of a case (Plot3D, VTK, quality.json)", [](CLI::App& sub) {
  auto file = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  sub.add_option("case", *file, "case file (TOML)")->required();
  auto frame = std::make_shared<std::string>("earth");
  sub.add_option("--out", *out, "output folder (default out/<case-name>/)");
  sub.add_option("--frame", *frame, "insect grids: earth (wing grids at their pose at t = 0, default) or wing (each in its wing frame)")
      ->check(CLI::IsMember({"earth", "wing"}));
  return std::function<int()>([file, out, frame] { return run_mesh(*file, *out, *frame); });
});

}  // namespace flapsim::app
