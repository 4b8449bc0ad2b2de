#include "flight/flight_case.hpp"

#include <cmath>
#include <cstdio>

namespace flapsim::flight {

bool is_flight_case(const Case& c, std::string* aero_model) {
  toml::table doc = toml::parse(c.dump());
  if (!doc["flight"].is_table()) return false;
  if (aero_model) *aero_model = doc["aero"]["model"].value_or(std::string("quasi-steady"));
  return true;
}

std::filesystem::path insect_library() { return std::filesystem::path(FLAPSIM_CASES_DIR) / "insects"; }

std::filesystem::path find_insect(const Section& flight, const std::filesystem::path& case_dir) {
  namespace fs = std::filesystem;
  const std::string v = flight.require_string("insect");
  if (v.find('/') != std::string::npos || fs::path(v).extension() == ".toml") {
    fs::path p = fs::path(v).is_absolute() ? fs::path(v) : case_dir / v;
    std::error_code ec;   // a name too long for the file system is no insect file either (was exit 1)
    if (!fs::exists(p, ec)) flight.fail("insect", "an existing insect file", p.string().substr(0, 200));
    return p;
  }
  std::vector<fs::path> dirs{case_dir / ".." / "insects", case_dir / "insects", fs::path("cases") / "insects",
                             insect_library()};
  for (const auto& d : dirs) {
    std::error_code ec;
    if (fs::exists(d / (v + ".toml"), ec)) return d / (v + ".toml");
  }
  std::string known;
  for (const auto& d : dirs) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(d, ec))
      if (e.path().extension() == ".toml") {
        std::string n = e.path().stem().string();
        if (known.find(n) == std::string::npos) known += (known.empty() ? "" : ", ") + n;
      }
  }
  flight.fail("insect", "a known insect (" + (known.empty() ? std::string("none found") : known) +
                            ") or the path of an insect file", "'" + v + "'");
}

QuasiSteadyParams read_quasi_steady(const Section& a) {
  QuasiSteadyParams qs;
  auto four = [&](const char* key, std::array<double, 4> def) {
    auto v = a.get(key, std::vector<double>(def.begin(), def.end()));
    if (v.size() != 4) a.fail(key, "4 numbers [c0, c1, a, b_deg]");
    return std::array<double, 4>{v[0], v[1], v[2], v[3]};
  };
  qs.cl = four("cl", qs.cl);
  qs.cd = four("cd", qs.cd);
  qs.rotational = a.get("rotational", true);
  qs.added_mass = a.get("added_mass", true);
  qs.kirchhoff = a.choice("added_mass_model", "kirchhoff", {"kirchhoff", "normal-only"}) == "kirchhoff";
  qs.added_mass_scale = a.get("added_mass_scale", 1.0);
  qs.induced_inflow = a.choice("induced_inflow", "none", {"none", "momentum"}) == "momentum";
  qs.c_rot = a.get("c_rot", -1.0);
  qs.strips = a.positive("strips", 20);
  return qs;
}

FlightCase read_flight_case(const Case& c) {
  FlightCase fc;
  fc.file = c.file();
  fc.name = c.name();
  const Section root = c.root();
  const Section f = root.sub("flight");
  const std::filesystem::path dir = std::filesystem::path(c.file()).parent_path();
  fc.insect_file = find_insect(f, dir);
  fc.insect_set = flat_key_paths(f.raw_table("insect_set"));
  fc.insect = read_insect(fc.insect_file, fc.insect_set, c.file() + ": flight.insect_set");
  Insect& ins = fc.insect;

  fc.tethered = f.choice("mode", "free", {"free", "tethered"}) == "tethered";
  fc.start_trim = f.choice("start", "trim", {"trim", "initial"}) == "trim";
  fc.wingbeats = f.positive("wingbeats", 10.0);
  // Bounded: a trim flies some tens of wingbeats before the run's first step (2e9 steps per
  // wingbeat ran for ever without a line of output); the shipped cases use 200.
  fc.steps = int(f.in_range("steps_per_wingbeat", 200, 1, kMaxStepsPerWingbeat, "time steps per wingbeat"));
  // The run's steps must fit a checkpoint's step count (2^31 wingbeats ran for ever, and
  // 1e308 made the step count's rounding undefined).
  if (!(fc.wingbeats * fc.steps <= double(kMaxFlightSteps)))
    f.fail("wingbeats", "at most " + std::to_string(kMaxFlightSteps) + " time steps in all (flight.wingbeats × flight.steps_per_wingbeat = " +
                            std::to_string(fc.steps) + ")", std::to_string(fc.wingbeats));
  fc.sim.integrator = f.choice("integrator", "rk4", {"rk4", "heun"}) == "rk4" ? Integrator::RK4 : Integrator::Heun;
  fc.sim.corrector_passes = f.positive("corrector_passes", 1);
  fc.sim.dt = ins.T / fc.steps;
  // RK4 and the predictor-corrector lose order on a step that straddles a flip-window edge
  // (docs/flight.md §2.10): say so when the edges miss the step boundaries.
  for (double b : ins.breakpoints()) {
    double k = b / fc.sim.dt;
    if (std::abs(k - std::round(k)) > 1e-6) {
      std::fprintf(stderr, "flapsim: warning: %s: flight.steps_per_wingbeat = %d puts the kinematics breakpoint at "
                   "t/T = %.4f between steps (a multiple of 20 aligns rotation_fraction = 0.3)\n",
                   c.file().c_str(), fc.steps, b / ins.T);
      break;
    }
  }
  fc.dist.tumble = f.positive("tumble_deg", 80.0) * deg;
  fc.output_every = f.positive("output_every", 1);
  fc.checkpoint_every = f.positive("checkpoint_every", long(fc.steps));

  const Section a = root.sub("aero");
  fc.aero_model = a.get("model", "quasi-steady");
  if (fc.aero_model == "quasi-steady") fc.qs = read_quasi_steady(a);
  // The flow solver's trim takes its Jacobian from a quasi-steady model: [aero.quasi_steady]
  // (e.g. the table `flapsim calibrate` writes), the model's defaults if absent.
  else fc.qs = read_quasi_steady(a.sub("quasi_steady"));

  const Section k = root.sub("kinematics");
  Insect::Trim t = ins.trim_params();
  t.alpha_d = k.get("alpha_d_deg", t.alpha_d / deg) * deg;
  t.alpha_u = k.get("alpha_u_deg", t.alpha_u / deg) * deg;
  t.phi_mean = k.get("phi_mean_deg", t.phi_mean / deg) * deg;
  ins.set_trim_params(t);
  // A run from t = 0 (tethered, or free from [initial]) may start the wings from rest smoothly:
  // the impulsive start's load spike is a singularity no time step resolves (docs/flight.md §4.4).
  fc.start_ramp = f.get("start_ramp", 0.0);
  if (!(fc.start_ramp >= 0 && fc.start_ramp <= 100)) f.fail("start_ramp", "0 to 100 wingbeats over which the wings start from rest");
  ins.set_start_ramp(fc.start_ramp * ins.T);

  const Section i = root.sub("initial");
  fc.initial.v = Vec3(i.get("u", 0.0), i.get("v", 0.0), i.get("w", 0.0));
  fc.initial.w = Vec3(i.get("p", 0.0), i.get("q", 0.0), i.get("r", 0.0));
  fc.initial.q = quat_from_euler({i.get("roll", 0.0), i.get("pitch", 0.0), i.get("yaw", 0.0)});
  fc.initial.x = Vec3(i.get("x_E", 0.0), i.get("y_E", 0.0), i.get("z_E", 0.0));

  const Section tr = root.sub("trim");
  fc.trim.tolerance = tr.positive("tolerance", fc.trim.tolerance);
  fc.trim.max_iterations = tr.positive("max_iterations", fc.trim.max_iterations);
  fc.trim.fd_step = tr.positive("fd_step", fc.trim.fd_step);
  fc.trim.tethered_start = tr.get("tethered_start", fc.trim.tethered_start);
  fc.trim.spin_up = int(tr.in_range("spin_up_wingbeats", fc.trim.spin_up, 1, 100, "wingbeats of tethered spin-up (time-marching models)"));
  fc.trim.ramp = tr.get("ramp", fc.trim.ramp);
  if (!(fc.trim.ramp > 0 && fc.trim.ramp < 1)) tr.fail("ramp", "a ramp of more than 0 and less than 1 wingbeat (fraction of T)");
  fc.trim.max_step = tr.positive("max_step_deg", fc.trim.max_step / deg) * deg;

  const Section st = root.sub("stability");
  fc.stability.range = st.positive("range", fc.stability.range);
  fc.stability.step = st.positive("step", fc.stability.step);
  if (fc.stability.step > fc.stability.range) st.fail("step", "a step not above stability.range");
  fc.stability.settle = int(st.get("settle", long(fc.stability.settle)));
  fc.stability.monodromy_step = st.positive("monodromy_step", fc.stability.monodromy_step);

  if (root.has("disturbance")) {
    const Section d = root.sub("disturbance");
    std::initializer_list<const char*> types{"headon", "lateral", "oblique", "upward", "downward", "pitch", "roll", "pitch-roll"};
    fc.disturbance = true;
    fc.disturbance_type = d.choice("type", "headon", types);
    fc.disturbance_magnitude = d.get("magnitude", 0.1);
    fc.dist.ramp = d.get("ramp", 0.1);
    if (fc.dist.ramp < 0 || fc.dist.ramp >= 1) d.fail("ramp", "a ramp of 0 to 1 wingbeat (fraction of T)");
    fc.linear = d.get("linear", true);
  }
  if (fc.start_ramp > 0 && ((!fc.tethered && fc.start_trim) || fc.disturbance))
    f.fail("start_ramp", "0 for a run from the trimmed orbit (flight.start = \"initial\" or flight.mode = \"tethered\" start the wings at t = 0)",
           std::to_string(fc.start_ramp));
  fc.dist.wingbeats = fc.wingbeats;
  return fc;
}

}  // namespace flapsim::flight
