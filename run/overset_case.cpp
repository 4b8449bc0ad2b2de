#include "run/overset_case.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "common/error.hpp"
#include "common/files.hpp"
#include "common/progress.hpp"
#include "flow/loads.hpp"
#include "run/multiblock_output.hpp"
#include "run/output.hpp"
#include "graph/overset_grids.hpp"
#include "meshgen/boxes.hpp"

namespace flapsim::run {

bool is_overset_case(const Case& c) { return !c.root().array("block").empty(); }

namespace {

const char* face_names[6] = {"i_lo", "i_hi", "j_lo", "j_hi", "k_lo", "k_hi"};

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3e", v);
  return b;
}

}  // namespace

OversetCase read_overset_case(Case& c) {
  OversetCase oc;
  Section root = c.root();
  oc.file = c.file();
  oc.name = c.name();
  for (Section b : root.array("block")) {
    const std::string name = b.require_string("name");
    const std::string type = b.choice("type", "box", {"box", "stretched", "cylinder", "sphere"});
    flow::Block blk;
    graph::OversetFaces of{};
    std::array<flow::FaceBc, 6> bc;
    auto read_bc = [&] {
      Section bt = b.sub("bc");
      for (int f = 0; f < 6; ++f)   // "overset": Dirichlet face whose outer node layers are receivers
        of[std::size_t(f)] = read_face(bt, face_names[f], DefaultFace::overset, bc[std::size_t(f)], {{"overset", "dirichlet"}}) == "overset";
    };
    if (type == "stretched") {   // uniform core, geometric stretching outside it, per axis
      const auto lo = b.get("lo", std::array<double, 3>{-20, -20, -20}), hi = b.get("hi", std::array<double, 3>{20, 20, 20});
      const auto clo = b.get("core_lo", std::array<double, 3>{-1, -1, -1}), chi = b.get("core_hi", std::array<double, 3>{1, 1, 1});
      const double h = b.positive("spacing", 0.1), ratio = b.positive("ratio", 1.1);
      if (ratio < 1 || ratio > 1.5) b.fail("ratio", "a growth ratio in [1, 1.5]", std::to_string(ratio));
      std::array<std::vector<double>, 3> ax;
      for (int d = 0; d < 3; ++d) {
        if (!(lo[d] <= clo[d] && clo[d] < chi[d] && chi[d] <= hi[d])) b.fail("core_lo", "lo <= core_lo < core_hi <= hi on every axis", "axis " + std::to_string(d));
        ax[std::size_t(d)] = graph::stretched_axis(lo[d], clo[d], chi[d], hi[d], h, ratio);
      }
      read_bc();
      blk = flow::make_block(graph::axes_grid(ax, name), bc, oc.file);
    } else if (type == "box") {
      meshgen::BoxSpec bs = read_box_spec(b, {33, 33, 33});
      read_bc();
      blk = flow::make_block(meshgen::box(bs, name), bc, oc.file);
    } else if (type == "sphere") {   // sphere O-grid about the x axis: wall at j = 0, overset outer face, axis poles
      auto n = read_positive3(b, "points", {33, 41, 33});
      meshgen::SphereSpec ss;
      ss.ni = n[0]; ss.nj = n[1]; ss.nk = n[2];
      ss.first_layer = b.positive("first_layer", 0.01);
      ss.outer_radius = b.positive("outer_radius", 2.5);
      if (ss.ni < 5 || ss.nk < 3 || ss.nj < 3) b.fail("points", "ni >= 5 (azimuth, the last repeats the first), nj >= 3, nk >= 3", "");
      if (!(ss.outer_radius > 0.5 + ss.first_layer * (ss.nj - 1)))
        b.fail("first_layer", "first_layer·(nj − 1) < outer_radius − 0.5 (geometric layers growing outwards)", std::to_string(ss.first_layer));
      blk = graph::sphere_block(ss, true, oc.file);
      of[3] = true;
    } else {   // cylinder O-grid about the z axis: wall at j = 0, overset outer face, symmetry ends
      auto n = read_positive3(b, "points", {65, 33, 5});
      const double r0 = b.positive("radius", 0.5), r1 = b.positive("outer_radius", 2.0), ratio = b.positive("ratio", 1.1);
      if (!(r1 > r0)) b.fail("outer_radius", "outer_radius > radius", std::to_string(r1));
      const double z0 = b.get("z_lo", 0.0), z1 = b.get("z_hi", 1.0);
      if (!(z1 > z0)) b.fail("z_hi", "z_hi > z_lo", std::to_string(z1));
      blk = graph::cylinder_block(n[0], n[1], n[2], r0, r1, z0, z1, true, ratio, oc.file);
      of[3] = true;
    }
    blk.name = name;
    flow::PrescribedMotion m;
    Section mo = b.sub("motion");
    m.velocity = mo.get("velocity", m.velocity);
    m.omega = mo.get("omega", m.omega);
    m.center = mo.get("center", m.center);
    oc.motion.push_back(m);
    oc.setup.blocks.push_back(std::move(blk));
    oc.setup.faces.push_back(of);
    oc.setup.motion.push_back([m](double t) { return m.at(t); });
  }
  Section ov = root.sub("overset");
  oc.setup.overset.hole_margin = ov.get("hole_margin", 0.0);
  oc.setup.overset.fringe_layers = ov.positive("fringe_layers", 2);
  oc.setup.overset.max_orphans = ov.get("max_orphans", 0L);
  if (oc.setup.overset.hole_margin < 0) ov.fail("hole_margin", "a distance >= 0", std::to_string(oc.setup.overset.hole_margin));

  const FlowControls ctl = read_flow_controls(root);
  oc.setup.prm = ctl.prm;
  oc.setup.far = ctl.far;
  oc.p0 = ctl.p0;
  oc.u0 = ctl.u0;
  oc.steady = ctl.steady;
  oc.dt = ctl.dt;
  oc.steps = ctl.steps;
  oc.pc = ctl.pc;
  oc.average_from = root.sub("time").get("average_from", 0.0);
  Section lo = root.sub("loads");
  oc.ref_area = lo.positive("area", 1.0);
  oc.ref_length = lo.positive("length", 1.0);
  oc.ref_center = lo.get("center", oc.ref_center);
  Section out = root.sub("output");
  oc.fields_every = out.get("fields_every", 0L);
  if (oc.fields_every < 0) out.fail("fields_every", "0 (end only) or a positive count", std::to_string(oc.fields_every));
  oc.checkpoint_every = out.get("checkpoint_every", oc.steady ? 2000L : 50L);
  if (oc.checkpoint_every < 0) out.fail("checkpoint_every", "0 (end only) or a positive count", std::to_string(oc.checkpoint_every));
  oc.probes = read_probes(root);
  c.check_all_used();
  return oc;
}

int run_overset(OversetCase oc, const RunSetup& setup) {
  namespace fs = std::filesystem;
  const auto t0 = std::chrono::steady_clock::now();
  auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  fs::create_directories(setup.out);
  const fs::path ckdir = setup.out / "checkpoint";
  oc.setup.threads = setup.threads;
  const std::array<double, 3> far_u = oc.setup.far.u;
  graph::MultiBlockSolver s(std::move(oc.setup));
  s.set_field([&](double, double, double) { return std::array<double, 4>{oc.p0, oc.u0[0], oc.u0[1], oc.u0[2]}; });

  std::vector<int> walls;
  for (int b = 0; b < int(s.blocks().size()); ++b)
    for (auto& f : s.blocks()[std::size_t(b)].bc)
      if (f.type->solid) { walls.push_back(b); break; }
  const double qa = 0.5 * oc.ref_area, qm = 0.5 * oc.ref_area * oc.ref_length;
  auto loads_now = [&] {   // per wall block, then the total (block order)
    std::vector<flow::Loads> l;
    flow::Loads tot;
    for (int b : walls) {
      l.push_back(flow::wall_loads(s.blocks()[std::size_t(b)], s.params().re, oc.ref_center));
      tot.add(l.back());
    }
    l.push_back(tot);
    return l;
  };
  std::vector<Column> cols = {{oc.steady ? "iteration" : "step", ""}, {"t", "c/U"}, {"pseudo_iterations", ""},
                                         {"residual", "U^2/c"}, {"divergence", "U/c"}, {"receivers", ""}, {"orphans", ""}};
  std::vector<std::string> names;
  for (int b : walls) names.push_back(s.blocks()[std::size_t(b)].name);
  names.push_back("total");
  for (auto& n : names)
    for (const char* q : {"cf", "cm"})
      for (int c = 0; c < 3; ++c) cols.push_back({"loads." + n + "." + q + "[" + std::to_string(c) + "]", q[1] == 'f' ? "0.5 rho U^2 S" : "0.5 rho U^2 S c"});

  // The running sums a restart carries on: time integrals of every load coefficient
  // (unsteady time means), their weight, and the pseudo-iterations so far.
  std::vector<std::array<double, 6>> mean(names.size(), std::array<double, 6>{});
  double tmean = 0;
  long total = 0;
  auto sums = [&] {
    std::vector<double> v;
    for (auto& m : mean) v.insert(v.end(), m.begin(), m.end());
    v.push_back(tmean);
    v.push_back(double(total));
    return v;
  };
  // Restart (DESIGN.md "Lessons"): the time level, then the grids moved to its time and the
  // connectivity rebuilt (the same donors as the continuous run: their choice is a total
  // order, independent of warm-start hints), then the fields.
  CheckpointMeta start;
  if (!setup.restart.empty()) {
    const fs::path dir = checkpoint_dir_of(setup.restart);
    Checkpoint ck = read_checkpoint(dir, oc.name, oc.name, s.blocks());
    if (ck.meta.sums.size() != 6 * names.size() + 2)
      throw InputError((dir / (oc.name + ".bin")).string(), "", "running sums of " + std::to_string(walls.size()) + " wall block(s)",
                       std::to_string(ck.meta.sums.size()) + " values");
    start = ck.meta;
    s.restore(start.step, start.time, start.dt_prev);
    restore_fields(ck, s.blocks());
    std::size_t at = 0;
    for (auto& m : mean)
      for (auto& v : m) v = start.sums[at++];
    tmean = start.sums[at++];
    total = long(start.sums[at]);
  }
  const bool append = !setup.restart.empty() && fs::exists(setup.out / "history.csv");
  if (append) trim_history(setup.out / "history.csv", oc.steady ? start.iterations : start.step);
  CsvWriter hist(setup.out / "history.csv", cols, append);
  auto row = [&](double index, double t, int its, const flow::PseudoReport& r, const std::vector<flow::Loads>& l) {
    std::vector<double> v{index, t, double(its), r.res, r.div, double(s.connectivity().stats().receivers), double(s.connectivity().stats().orphans)};
    for (auto& x : l) {
      for (int c = 0; c < 3; ++c) v.push_back(x.force[c] / qa);
      for (int c = 0; c < 3; ++c) v.push_back(x.moment[c] / qm);
    }
    hist.row(v);
  };
  MultiBlockFields fields(setup.out / "fields", start.fields);
  auto checkpoint = [&](long iterations, double res0) {
    CheckpointMeta m;
    m.case_name = oc.name;
    m.step = s.step_index();
    m.time = s.time();
    m.dt_prev = s.dt_prev();
    m.iterations = iterations;
    m.res0 = res0;
    m.sums = sums();
    m.fields = fields.series();
    write_checkpoint(ckdir, oc.name, s.blocks(), m);
  };
  auto due = [](long every, long n) { return every > 0 && n % every == 0; };

  Json sum = setup.header.is_object() ? setup.header : Json::object();
  sum["case"] = oc.name;
  sum["kind"] = "overset";
  sum["inputs"] = Json::object();
  sum["results"] = Json::object();
  sum["outputs"] = Json::object();
  sum["loads"] = Json::object();   // every top-level key exists before references into sum are taken
  Json& in = sum["inputs"];
  for (const flow::Block& b : s.blocks()) in["blocks"][b.name]["dims"] = Json::array(std::vector<int>{b.L.ni, b.L.nj, b.L.nk});
  in["flow"]["re"] = s.params().re;
  in["flow"]["beta"] = s.params().beta;
  in["time"]["mode"] = oc.steady ? "steady" : "unsteady";
  if (!oc.steady) { in["time"]["dt"] = oc.dt; in["time"]["steps"] = oc.steps; }
  if (!setup.restart.empty()) in["restart"] = setup.restart;
  Json& res = sum["results"];
  Progress prog(oc.name);
  std::string status;
  int code = 0;
  bool stopped = false;
  flow::PseudoReport last;
  std::vector<flow::Loads> l;
  long index = 0;   // iterations (steady) or steps done
  try {
    if (oc.steady) {
      const long it0 = start.iterations;
      index = it0;
      flow::PseudoControl pc = oc.pc;   // what is left of the iteration budget
      pc.max_iterations = int(std::max(0L, long(oc.pc.max_iterations) - it0));
      pc.min_iterations = int(std::max(1L, long(oc.pc.min_iterations) - it0));
      auto on_iter = [&](int it, const flow::PseudoReport& r) {
        index = it0 + it;
        last = r;
        l = loads_now();
        row(double(index), 0, int(index), r, l);
        if (!setup.quiet) prog.update(double(index), oc.pc.max_iterations, "residual " + fmt(r.res) + " drop " + fmt(r.res / r.res0));
        if (due(oc.fields_every, index)) fields.write(s.blocks(), index, double(index));
        if (due(oc.checkpoint_every, index) && !r.converged) checkpoint(index, r.res0);
        if (interrupt_requested()) { stopped = true; return false; }
        return true;
      };
      if (pc.max_iterations > 0) last = s.solve_steady(pc, on_iter, start.res0);
      checkpoint(index, last.res0 > 0 ? last.res0 : start.res0);
      l = loads_now();
      for (std::size_t n = 0; n < l.size(); ++n)
        for (int c = 0; c < 3; ++c) { mean[n][std::size_t(c)] = l[n].force[c] / qa; mean[n][std::size_t(3 + c)] = l[n].moment[c] / qm; }
      res["iterations"] = index;
      res["converged"] = last.converged;
      status = stopped ? "interrupted" : last.converged ? "converged" : "not converged";
      if (stopped || !last.converged) code = 1;
    } else {
      index = s.step_index();
      while (index < oc.steps) {
        last = s.step(oc.dt, oc.pc);
        index = s.step_index();
        total += last.iterations;
        l = loads_now();
        row(double(index), s.time(), last.iterations, last, l);
        if (s.time() >= oc.average_from) {
          tmean += oc.dt;
          for (std::size_t m = 0; m < l.size(); ++m)
            for (int c = 0; c < 3; ++c) {
              mean[m][std::size_t(c)] += oc.dt * l[m].force[c] / qa;
              mean[m][std::size_t(3 + c)] += oc.dt * l[m].moment[c] / qm;
            }
        }
        if (!setup.quiet) prog.update(double(index), double(oc.steps), "t " + fmt(s.time()) + " pseudo " + std::to_string(last.iterations) + " residual " + fmt(last.res));
        if (due(oc.fields_every, index)) fields.write(s.blocks(), index, s.time());   // before the checkpoint: it lists the series
        if (due(oc.checkpoint_every, index)) checkpoint(0, 0);
        if (interrupt_requested()) { stopped = true; break; }
      }
      checkpoint(0, 0);
      if (tmean > 0)
        for (auto& m : mean)
          for (auto& v : m) v /= tmean;
      res["steps"] = index;
      res["time"] = s.time();
      res["pseudo_iterations_per_step"] = double(total) / double(std::max(1L, index));
      status = stopped ? "interrupted" : "completed";
      if (stopped) code = 1;
    }
  } catch (const RunError& e) {   // the last good checkpoint stays as it was
    res["status"] = "diverged";
    res["error"] = e.what();
    atomic_write(setup.out / "summary.json", sum.dump());
    throw;
  }
  // The end state's fields (after the checkpoint: a restart's series lists only periodic ones).
  if (!due(oc.fields_every, index)) fields.write(s.blocks(), index, oc.steady ? double(index) : s.time());
  res["status"] = status;
  res["residual"] = last.res;
  res["divergence_max"] = last.div;
  res["receivers"] = s.connectivity().stats().receivers;
  res["orphans"] = s.connectivity().stats().orphans;
  res["holes"] = s.connectivity().stats().holes;
  const auto& T = s.timing();
  res["connectivity_s_per_update"] = T.updates > 0 ? T.connectivity / double(T.updates) : 0.0;
  res["pseudo_iteration_s"] = T.iterations > 0 ? T.pseudo / double(T.iterations) : 0.0;
  res["wall_time_s"] = wall();
  Json loads = Json::object();
  for (std::size_t n = 0; n < names.size(); ++n) {
    loads[names[n]]["cf"] = Json::array(std::vector<double>{mean[n][0], mean[n][1], mean[n][2]});
    loads[names[n]]["cm"] = Json::array(std::vector<double>{mean[n][3], mean[n][4], mean[n][5]});
  }
  sum["loads"] = loads;
  // Recirculation: behind each wall block's origin along the free-stream direction, the
  // first point (steps of 0.005 c out to 20 c) where the axial velocity turns from negative
  // back to positive; distance from the origin in c (for a cylinder or sphere of diameter D
  // centred at the origin, the recirculation length behind it is this minus D/2).
  const auto& U = far_u;
  const double un = std::sqrt(U[0] * U[0] + U[1] * U[1] + U[2] * U[2]);
  if (un > 0)
    for (int b : walls) {
      const auto& X0 = s.blocks()[std::size_t(b)].motion.X0;
      bool back = false;
      double end = 0;
      for (double d = 0.0; d <= 20.0; d += 0.005) {
        double q[4];
        std::array<double, 3> p{X0[0] + d * U[0] / un, X0[1] + d * U[1] / un, X0[2] + d * U[2] / un};
        if (!s.connectivity().sample(s.blocks(), p, q)) continue;
        const double ua = (q[1] * U[0] + q[2] * U[1] + q[3] * U[2]) / un;
        if (ua < 0) back = true;
        else if (back) { end = d; break; }
      }
      res["recirculation_end"][s.blocks()[std::size_t(b)].name] = end;
    }
  sum["outputs"]["probes"] = write_probes(setup.out, oc.probes, [&](const LineProbe& p) {
    std::vector<ProbeSample> line;   // points where no block has a field donor are skipped
    for (int m = 0; m < p.points; ++m) {
      ProbeSample ps;
      const double f = double(m) / double(p.points - 1);
      for (int c = 0; c < 3; ++c) ps.x[std::size_t(c)] = p.from[std::size_t(c)] + f * (p.to[std::size_t(c)] - p.from[std::size_t(c)]);
      ps.found = s.connectivity().sample(s.blocks(), ps.x, ps.q);
      line.push_back(ps);
    }
    return line;
  }, res);
  sum["outputs"]["history"] = "history.csv";
  sum["outputs"]["fields"] = "fields/flow.pvd";
  sum["outputs"]["checkpoint"] = "checkpoint/";
  atomic_write(setup.out / "summary.json", sum.dump());
  if (!setup.quiet) prog.finish(status);
  if (stopped)
    std::fprintf(stderr, "flapsim: interrupted; checkpoint in %s (continue with --restart %s)\n", ckdir.c_str(), setup.out.c_str());
  return code;
}

}  // namespace flapsim::run
