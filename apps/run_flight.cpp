// `flapsim run` for flight cases (aero = "quasi-steady", or "cfd" in free flight): free flight
// (from the trimmed hover or a given state), tethered flight, or a disturbance motion about the
// trimmed hover (with its linear prediction for a stateless model). Writes history.csv,
// summary.json, checkpoint/flight.ckpt (every flight.checkpoint_every steps, at the end and on
// Ctrl-C; --restart DIR continues from it, appending to the histories), and for disturbances
// disturbance.csv (deviations from the hover) and linear.csv. A run that fails after its start
// (a diverging flow) writes summary.json with results.status and keeps its last checkpoint.
#include <chrono>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <sstream>

#include "apps/command.hpp"
#include "apps/flight_io.hpp"
#include "apps/run_kinds.hpp"
#include "common/progress.hpp"
#include "run/output.hpp"

namespace flapsim::app {

static_assert(flight::kMaxFlightSteps == run::kMaxCheckpointSteps, "a flight run's steps must fit its checkpoint");

// A free or tethered run's checkpoint payload: the trimmed α_d, α_u, φ̄, the held state (13
// doubles), then Simulator::save.
constexpr std::size_t kFreeHeadBytes = (3 + 13) * sizeof(double);

using namespace flight;

int run_flight(Case& c, const RunOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  auto setup = open_flight_case(c, opt.threads);
  FlightSetup& s = *setup;
  FlightCase& fc = s.fc;
  Insect& ins = fc.insect;
  const auto out = out_dir(opt.out, s.c.name());
  std::filesystem::create_directories(out);
  Json j = summary_header("run", opt.case_file, fc.aero_model == "cfd" ? opt.threads : 1);
  j["reference"] = reference_json(ins);
  j["mode"] = fc.tethered ? "tethered" : (fc.disturbance ? "disturbance" : "free");

  const std::filesystem::path ckpt = out / "checkpoint" / "flight.ckpt";
  const bool disturbed = fc.disturbance && !fc.tethered;
  const char* magic = disturbed ? kDisturbanceMagic : kFlightMagic;
  // Starting state (and the hover orbit a disturbance is measured from).
  BodyState x0 = fc.initial;
  Period orbit;
  WarmStart warm;         // a time-marching model's flow at the end of the trimmed wingbeat
  std::string restored;   // checkpoint contents when restarting
  const std::filesystem::path restart(opt.restart);
  const std::filesystem::path from = restart / "checkpoint" / "flight.ckpt";
  if (!opt.restart.empty()) {
    if (!std::filesystem::exists(from)) throw InputError(opt.restart, "--restart", "a folder with checkpoint/flight.ckpt");
    restored = open_flight_checkpoint(fc, from, read_file(from), magic);
    for (const char* f : {"history.csv", "disturbance.csv"})
      if (!std::filesystem::exists(out / f) && std::filesystem::exists(restart / f)) std::filesystem::copy_file(restart / f, out / f);
    j["restarted_from"] = opt.restart;
    // A disturbance is measured from the orbit the first run flew: a flow trim is read back
    // from that run's checkpoint (or trim.from), a quasi-steady one flown again (the same).
    if (disturbed && s.trim_from.empty() && s.aero->stateful() && std::filesystem::exists(restart / "checkpoint" / "trim.ckpt"))
      s.trim_from = opt.restart;
  }
  // A run stopped by its flow (diverged) or anything else after this point: summary.json says
  // so with the diagnostic; the last periodic checkpoint is kept for a restart.
  auto failed = [&](const std::exception& e) {
    Json res = Json::object();
    res["status"] = dynamic_cast<const DivergedError*>(&e) ? "diverged" : "failed";
    res["error"] = std::string(e.what());
    j["results"] = res;
    j["wall_time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    atomic_write(out / "summary.json", j.dump() + "\n");
    if (std::filesystem::exists(ckpt)) std::fprintf(stderr, "flapsim: last checkpoint kept: %s (continue with --restart %s)\n", ckpt.c_str(), out.c_str());
  };
  long rows = 0;
  try {
    if (restored.empty() || disturbed) {
      if (fc.start_trim) {   // a tethered run takes the trimmed kinematics and stays at [initial]
        TrimResult r = run_trim(s, out, j);
        if (r.multipliers.size() > 0) j["floquet"] = floquet_json(r, ins.T);
        if (!fc.tethered) x0 = r.x0;
        orbit = r.orbit;
        warm = r.warm;
      } else if (fc.disturbance) {
        orbit = fly_period(ins, *s.aero, fc.sim, fc.steps, x0, true);
      }
    }

    if (!restored.empty()) {   // rows the stopped run wrote after its checkpoint go
      const double tk = disturbed ? disturbance_checkpoint_time(restored) : Simulator::saved_time(restored, kFreeHeadBytes);
      if (!std::isfinite(tk)) throw InputError(from.string(), "", "a complete flight checkpoint of this case", "no time in it");
      for (const char* f : {"history.csv", "disturbance.csv"}) run::trim_history(out / f, tk);
    }
    const bool counted = s.aero->step_iterations() >= 0;   // a model with an inner solve (CFD)
    FlightHistory hist(out / "history.csv", ins, !restored.empty(), counted);
    long iterations = 0, counted_steps = 0;   // over the steps this invocation flies
    auto keep = [&](long n, double t, const BodyState& x, const Loads& L) {
      const long its = n > 0 ? s.aero->step_iterations() : 0;
      if (n > 0 && counted) {
        iterations += its;
        ++counted_steps;
      }
      if (n % fc.output_every == 0) {
        hist.row(t, x, L, its);
        ++rows;
      }
    };
    Json res = Json::object();
    Simulator sim(ins, *s.aero, fc.sim);
    const long total = std::lround(fc.wingbeats * fc.steps);
    if (disturbed) {
      const State8 d = disturbance_delta(fc.disturbance_type, fc.disturbance_magnitude);
      CsvWriter dev(out / "disturbance.csv", {{"t", "c/U"}, {"u", "U"}, {"v", "U"}, {"w", "U"}, {"p", "U/c"},
                                              {"q", "U/c"}, {"r", "U/c"}, {"roll", "rad"}, {"pitch", "rad"}}, !restored.empty());
      DisturbanceCheckpoints ck;
      ck.every = fc.checkpoint_every;
      ck.save = [&](const std::string& state) { atomic_write(ckpt, seal_flight_checkpoint(fc, state, kDisturbanceMagic)); };
      if (!restored.empty()) ck.resume = &restored;
      // Output rows are counted on the step index from the ramp's start, so a resumed run keeps
      // the continuous run's rows.
      const long nr = warm.empty() ? std::lround(fc.dist.ramp * fc.steps) : long(warm.path.size()) - 1;
      auto sink = [&](double t, const BodyState& x, const Loads& L) {
        const long k = std::lround(t / fc.sim.dt);   // steps since the end of the ramp
        keep(k + nr, t, x, L);
        if ((k + nr) % fc.output_every == 0) {
          long ph = ((k % fc.steps) + fc.steps) % fc.steps;
          State8 dx = state8(x) - state8(orbit.x[std::size_t(ph)]);
          dev.row({t, dx(0), dx(1), dx(2), dx(3), dx(4), dx(5), dx(6), dx(7)});
        }
      };
      DisturbanceResult dr;
      try {
        dr = fly_disturbance(ins, *s.aero, fc.sim, fc.steps, orbit, d, fc.dist, sink, warm.empty() ? nullptr : &warm, &ck);
      } catch (const RunError& e) {   // a damaged or foreign checkpoint is bad input naming it
        if (restored.empty() || std::string(e.what()).rfind("disturbance checkpoint", 0) != 0) throw;
        throw InputError(from.string(), "", "a complete disturbance checkpoint of this case", e.what());
      }
      res["status"] = interrupt_requested() ? "interrupted" : "completed";
      res["type"] = fc.disturbance_type;
      res["magnitude"] = fc.disturbance_magnitude;
      res["tumbled"] = dr.tumbled;
      res["t_end"] = dr.t_end;
      res["t_end_wingbeats"] = dr.t_end / ins.T;
      if (fc.linear && s.aero->stateful()) {
        res["linear"] = "not computed in the run: scripts/plot_floquet STABILITY_DIR OUT_DIR predicts it from the monodromy of a CFD `flapsim stability` run from the same trim";
      } else if (fc.linear && !interrupt_requested()) {   // Ctrl-C: the motion so far, then stop
        StabilityResult st = stability(ins, *s.aero, fc.sim, fc.steps, fc.stability);
        j["longitudinal"] = linear_json(st.lon, ins.T);
        j["lateral"] = linear_json(st.lat, ins.T);
        write_linear(out / "linear.csv", fc, st);
      }
    } else {
      // Checkpoint: the trimmed kinematics, the held state of a tethered run, the simulator.
      auto checkpoint = [&] {
        std::ostringstream o(std::ios::binary);
        Insect::Trim k = ins.trim_params();
        StateVec y0 = pack(x0);
        const double kin[3] = {k.alpha_d, k.alpha_u, k.phi_mean};
        o.write(reinterpret_cast<const char*>(kin), sizeof kin);
        o.write(reinterpret_cast<const char*>(y0.data()), 13 * sizeof(double));
        sim.save(o);
        atomic_write(ckpt, seal_flight_checkpoint(fc, o.str()));
      };
      if (restored.empty()) {
        sim.start(0, x0);
        keep(0, sim.t(), sim.state(), sim.loads());
      } else {
        std::istringstream in(restored, std::ios::binary);
        double kin[3];
        StateVec y0;
        in.read(reinterpret_cast<char*>(kin), sizeof kin);
        in.read(reinterpret_cast<char*>(y0.data()), 13 * sizeof(double));
        auto damaged = [&](const std::string& what) { throw InputError(from.string(), "", "a complete flight checkpoint of this insect", what); };
        if (!in) damaged("a truncated file");
        for (double v : kin)
          if (!std::isfinite(v)) damaged("kinematics that are not finite");
        for (int k = 0; k < 13; ++k)
          if (!std::isfinite(y0(k))) damaged("a held state that is not finite");
        ins.set_trim_params({kin[0], kin[1], kin[2]});
        x0 = unpack(y0);
        try {
          sim.restore(in);
        } catch (const RunError& e) {   // cut short, or another insect's
          damaged(e.what());
        }
        if (in.peek() != std::char_traits<char>::eof()) damaged("bytes past the simulator's state");
        if (!std::isfinite(sim.t()) || sim.steps() < 0 || sim.steps() > run::kMaxCheckpointSteps) damaged("a step count " + std::to_string(sim.steps()));
        const StateVec ys = pack(sim.state());
        for (int k = 0; k < 13; ++k)
          if (!std::isfinite(ys(k))) damaged("a state that is not finite");
      }
      Progress prog(fc.tethered ? "tethered" : "free flight");
      prog.count_from(double(sim.steps()));
      Load mean;   // over the last wingbeat
      bool tumbled = false;
      for (long n = sim.steps() + 1; n <= total; ++n) {
        if (fc.tethered) sim.step_prescribed([&](double) { return x0; });
        else sim.step();
        keep(n, sim.t(), sim.state(), sim.loads());
        if (n > total - fc.steps) {
          mean.F += sim.loads().total().F / fc.steps;
          mean.M += sim.loads().total().M / fc.steps;
        }
        prog.update(double(n), double(total), "t/T " + std::to_string(sim.t() / ins.T));
        if (n % fc.checkpoint_every == 0) checkpoint();
        if (sim.state().tilt() > fc.dist.tumble) { tumbled = true; break; }
        if (interrupt_requested()) break;
      }
      checkpoint();
      prog.finish("");
      res["status"] = interrupt_requested() ? "interrupted" : "completed";
      res["tumbled"] = tumbled;
      res["t_end"] = sim.t();
      res["t_end_wingbeats"] = sim.t() / ins.T;
      const BodyState& x = sim.state();
      Euler e = euler_angles(x.q);
      for (auto [k, v] : {std::pair{"u", x.v.x()}, {"v", x.v.y()}, {"w", x.v.z()}, {"p", x.w.x()}, {"q", x.w.y()},
                          {"r", x.w.z()}, {"roll", e.roll}, {"pitch", e.pitch}, {"yaw", e.yaw}, {"x_E", x.x.x()},
                          {"y_E", x.x.y()}, {"z_E", x.x.z()}})
        res[k] = v;
      Json m = Json::object();
      for (auto [k, v] : {std::pair{"CX", mean.F.x()}, {"CY", mean.F.y()}, {"CZ", mean.F.z()}, {"Cl", mean.M.x()},
                          {"Cm", mean.M.y()}, {"Cn", mean.M.z()}})
        m[k] = v;
      res["mean_last_wingbeat"] = m;
    }
    if (counted) {
      res["pseudo_iterations_total"] = iterations;
      res["pseudo_iterations_per_step"] = double(iterations) / double(std::max(1L, counted_steps));
    }
    j["results"] = res;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    failed(e);
    throw;
  }
  j["history_rows"] = rows;
  j["steps_per_wingbeat"] = fc.steps;
  j["dt"] = fc.sim.dt;
  j["integrator"] = fc.sim.integrator == Integrator::RK4 ? "rk4" : "heun";
  j["wall_time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  atomic_write(out / "summary.json", j.dump() + "\n");
  std::printf("%s\n%s\n", (out / "summary.json").c_str(), (out / "history.csv").c_str());
  return 0;
}

}  // namespace flapsim::app
