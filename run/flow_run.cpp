#include "run/flow_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "common/error.hpp"
#include "common/files.hpp"
#include "common/progress.hpp"
#include "run/output.hpp"

namespace flapsim::run {

namespace fs = std::filesystem;

namespace {

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3e", v);
  return b;
}

struct FieldSeries {
  fs::path dir;
  std::vector<std::pair<double, std::string>> steps;
  void write(const flow::Block& b, long index, double t) {
    char name[64];
    std::snprintf(name, sizeof name, "%s_%06ld.vts", b.name.c_str(), index);
    write_block_vts(dir / name, b);
    char vtm[64];
    std::snprintf(vtm, sizeof vtm, "flow_%06ld.vtm", index);
    write_vtm(dir / vtm, {{b.name, name}});
    steps.emplace_back(t, vtm);
    write_pvd(dir / "flow.pvd", steps);
  }
};

}  // namespace

int run_flow(const FlowCase& fc, const RunSetup& setup) {
  const auto t_start = std::chrono::steady_clock::now();
  auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count(); };
  fs::create_directories(setup.out);
  const fs::path ckdir = setup.out / "checkpoint";

  flow::Block blk = flow::make_block(fc.grid, fc.bc, fc.file);
  flow::FlowSolver s(std::move(blk), fc.prm, fc.far, fc.motion, setup.threads);
  s.set_uniform(fc.p0, fc.u0);
  auto one = [&] { return std::span<flow::Block>(&s.block(), 1); };
  CheckpointMeta start;
  if (!setup.restart.empty()) {
    Checkpoint ck = read_checkpoint(checkpoint_dir_of(setup.restart), s.block().name, fc.name, one());
    start = ck.meta;
    s.restore(start.step, start.time, start.dt_prev);
    restore_fields(ck, one());
  }
  auto checkpoint = [&](long step, double t, double dt_prev, long iterations, double res0) {
    CheckpointMeta m;
    m.case_name = fc.name;
    m.step = step; m.time = t; m.dt_prev = dt_prev; m.iterations = iterations; m.res0 = res0;
    write_checkpoint(ckdir, s.block().name, one(), m);
  };
  const flow::Block& B = s.block();
  const double npts = double(B.L.points());

  Json sum = setup.header.is_object() ? setup.header : Json::object();
  sum["case"] = fc.name;
  sum["kind"] = "flow";
  sum["inputs"] = Json::object();   // create every top-level key before taking references
  sum["results"] = Json::object();
  sum["outputs"] = Json::object();
  Json& in = sum["inputs"];
  in["grid"]["dims"] = Json::array(std::vector<int>{B.L.ni, B.L.nj, B.L.nk});
  in["grid"]["points"] = B.L.points();
  in["flow"]["re"] = fc.prm.re;
  in["flow"]["beta"] = fc.prm.beta;
  in["flow"]["kappa"] = fc.prm.kappa;
  in["solver"]["implicit"] = fc.prm.implicit == flow::Implicit::lusgs ? "lu-sgs" : "block-lu-sgs";
  in["solver"]["cfl"] = fc.prm.cfl;
  in["solver"]["chunks"] = fc.prm.chunks;
  in["solver"]["sweeps"] = fc.prm.sweeps;
  in["solver"]["max_iterations"] = fc.pc.max_iterations;
  in["solver"]["tolerance"] = fc.pc.tolerance;
  in["solver"]["divergence"] = fc.pc.tol_div;
  in["time"]["mode"] = fc.steady ? "steady" : "unsteady";
  if (!fc.steady) { in["time"]["dt"] = fc.dt; in["time"]["steps"] = fc.steps; }
  if (!setup.restart.empty()) in["restart"] = setup.restart;

  Json& res = sum["results"];
  std::string status = "running";
  FieldSeries fields{setup.out / "fields", {}};
  auto write_summary = [&] {
    res["status"] = status;
    res["wall_time_s"] = wall();
    Json& o = sum["outputs"];
    o["history"] = "history.csv";
    o["fields"] = fields.steps.empty() ? Json() : Json("fields/flow.pvd");
    o["checkpoint"] = "checkpoint/";
    if (!o.find("probes")) o["probes"] = Json(Json::Array{});
    atomic_write(setup.out / "summary.json", sum.dump());
  };
  auto finish_outputs = [&](long index, double t) {
    fields.write(s.block(), index, t);
    Json probes = write_probes(setup.out, fc.probes, [&](const LineProbe& p) { return sample_line(s.block(), p.from, p.to, p.points); }, sum["results"]);
    sum["outputs"]["probes"] = probes;
  };
  const bool append = !setup.restart.empty() && fs::exists(setup.out / "history.csv");
  if (append) trim_history(setup.out / "history.csv", fc.steady ? start.iterations : start.step);
  Progress prog(fc.name);
  int code = 0;
  try {
    if (fc.steady) {
      CsvWriter hist(setup.out / "history.csv",
                     {{"iteration", ""}, {"residual", "U^2/c"}, {"residual_drop", ""}, {"divergence", "U/c"}, {"wall_time", "s"}}, append);
      long it0 = start.iterations, done = it0;
      flow::PseudoControl pc = fc.pc;
      pc.max_iterations = int(std::max(0L, long(fc.pc.max_iterations) - it0));
      flow::PseudoReport last;
      bool stopped = false;
      auto on_iter = [&](int it, const flow::PseudoReport& r) {
        done = it0 + it;
        last = r;
        hist.row({double(done), r.res, r.res / r.res0, r.div, wall()});
        if (!setup.quiet) prog.update(double(done), fc.pc.max_iterations, "residual " + fmt(r.res) + " drop " + fmt(r.res / r.res0) + " div " + fmt(r.div));
        if (fc.checkpoint_every > 0 && done % fc.checkpoint_every == 0 && !r.converged)
          checkpoint(0, 0, 0, done, r.res0);
        if (fc.fields_every > 0 && done % fc.fields_every == 0) fields.write(s.block(), done, double(done));
        if (interrupt_requested()) { stopped = true; return false; }
        return true;
      };
      if (pc.max_iterations > 0) last = s.solve_steady(pc, on_iter, start.res0);
      checkpoint(0, 0, 0, done, last.res0);
      res["iterations"] = done;
      res["converged"] = last.converged;
      res["residual"] = last.res;
      res["residual_drop"] = last.res0 > 0 ? last.res / last.res0 : 0.0;
      res["divergence_max"] = last.div;
      res["ns_per_point_iteration"] = done > it0 ? 1e9 * wall() / (npts * double(done - it0)) : 0.0;
      finish_outputs(done, double(done));
      status = stopped ? "interrupted" : last.converged ? "converged" : "not converged";
      if (!setup.quiet) prog.finish(status + " after " + std::to_string(done) + " iterations, residual drop " + fmt(res["residual_drop"].number()));
      if (stopped || !last.converged) code = 1;
    } else {
      CsvWriter hist(setup.out / "history.csv",
                     {{"step", ""}, {"t", "c/U"}, {"pseudo_iterations", ""}, {"residual", "U^2/c"}, {"residual_drop", ""},
                      {"divergence", "U/c"}, {"dt_over_dtau_min", ""}, {"dt_over_dtau_max", ""}, {"wall_time", "s"}}, append);
      long total_pseudo = 0, unconverged = 0;
      std::array<double, 2> ratio{1e300, 0};
      bool stopped = false;
      long n = s.step_index();
      while (n < fc.steps) {
        flow::PseudoReport r = s.step(fc.dt, fc.pc);
        n = s.step_index();
        total_pseudo += r.iterations;
        if (!r.converged) ++unconverged;
        auto rr = s.dt_over_dtau(fc.dt);
        ratio = {std::min(ratio[0], rr[0]), std::max(ratio[1], rr[1])};
        hist.row({double(n), s.time(), double(r.iterations), r.res, r.res0 > 0 ? r.res / r.res0 : 0.0, r.div, rr[0], rr[1], wall()});
        if (!setup.quiet)
          prog.update(double(n), double(fc.steps), "t " + fmt(s.time()) + " pseudo " + std::to_string(r.iterations) + " residual " + fmt(r.res) + " div " + fmt(r.div));
        if (fc.checkpoint_every > 0 && n % fc.checkpoint_every == 0) checkpoint(n, s.time(), s.dt_prev(), 0, 0);
        if (fc.fields_every > 0 && n % fc.fields_every == 0) fields.write(s.block(), n, s.time());
        if (interrupt_requested()) { stopped = true; break; }
      }
      checkpoint(n, s.time(), s.dt_prev(), 0, 0);
      long ran = n - start.step;
      res["steps"] = n;
      res["time"] = s.time();
      res["pseudo_iterations_total"] = total_pseudo;
      res["pseudo_iterations_per_step"] = ran > 0 ? double(total_pseudo) / double(ran) : 0.0;
      res["steps_not_converged"] = unconverged;
      res["dt_over_dtau"] = Json::array(std::vector<double>{ratio[0], ratio[1]});
      res["wall_time_per_step_s"] = ran > 0 ? wall() / double(ran) : 0.0;
      res["ns_per_point_iteration"] = total_pseudo > 0 ? 1e9 * wall() / (npts * double(total_pseudo)) : 0.0;
      finish_outputs(n, s.time());
      status = stopped ? "interrupted" : "completed";
      if (!setup.quiet) prog.finish(status + " at step " + std::to_string(n));
      if (stopped) code = 1;
    }
  } catch (const RunError& e) {
    status = "diverged";
    res["error"] = e.what();
    write_summary();   // the last good checkpoint stays as it was
    throw;
  }
  write_summary();
  if (status == "interrupted")
    std::fprintf(stderr, "flapsim: interrupted; checkpoint in %s (continue with --restart %s)\n", ckdir.c_str(), setup.out.c_str());
  return code;
}

}  // namespace flapsim::run
