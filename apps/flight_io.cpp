#include "apps/flight_io.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "coupling/cfd_aero.hpp"
#include "run/output.hpp"

namespace flapsim::app {

using namespace flight;

// checkpoint/flight.ckpt, format 2: magic, the problem parameters (as a flow run's, run/output.hpp),
// the payload (trimmed kinematics, held state, simulator), FNV-1a of every byte before it. The
// first format was the payload alone; it stays readable.
extern const char kFlightMagic[8];
const char kFlightMagic[8] = {'F', 'L', 'A', 'P', 'F', 'L', 'T', '2'};
// A disturbance run's checkpoint/flight.ckpt: the same frame around fly_disturbance's state.
extern const char kDisturbanceMagic[8];
const char kDisturbanceMagic[8] = {'F', 'L', 'A', 'P', 'D', 'S', 'T', '1'};

// What defines the flight a checkpoint holds a state of: the time step, the mode, the insect
// (mass, period, chord: another insect file differs) and the quasi-steady model's settings. Not
// the kinematics: the checkpoint carries the (trimmed) angles it flew. A disturbance run's also
// holds its disturbance (a trim's, read by the gust runs started from it, does not).
run::ProblemParams flight_problem(const FlightCase& fc, const char* magic) {
  const QuasiSteadyParams& q = fc.qs;
  run::ProblemParams pp{{"flight.steps_per_wingbeat", {double(fc.steps)}},
          {"flight.mode", {fc.tethered ? 1.0 : 0.0}},   // 1 tethered, 0 free
          {"flight.insect (mass, T, c)", {fc.insect.mass(), fc.insect.T, fc.insect.ref.c}},
          {"aero.cl", {q.cl.begin(), q.cl.end()}},
          {"aero.cd", {q.cd.begin(), q.cd.end()}},
          {"aero (rotational, added_mass, c_rot, strips)", {double(q.rotational), double(q.added_mass), q.c_rot, double(q.strips)}},
          {"aero (added_mass_model kirchhoff, added_mass_scale, induced_inflow)",
           {double(q.kirchhoff), q.added_mass_scale, double(q.induced_inflow)}}};
  if (fc.start_ramp > 0) pp.push_back({"flight.start_ramp", {fc.start_ramp}});   // absent: the checkpoints before the key
  // The insect file's keys a case replaced (a string as the two halves of its hash)
  for (auto&& [k, v] : fc.insect_set) {
    std::vector<double> vals;
    auto add = [&](const toml::node& n) {
      if (auto d = n.value<double>()) vals.push_back(*d);
      else if (auto b = n.value<bool>()) vals.push_back(*b ? 1.0 : 0.0);
      else if (auto str = n.value<std::string>()) {
        const std::uint64_t h = fnv1a64(str->data(), str->size());
        vals.insert(vals.end(), {double(h >> 32), double(h & 0xffffffffu)});
      }
    };
    if (const toml::array* a = v.as_array()) for (const auto& e : *a) add(e);
    else add(v);
    pp.push_back({"flight.insect_set." + std::string(k.str()), vals});
  }
  if (std::memcmp(magic, kDisturbanceMagic, 8) == 0) {
    const auto& t = disturbance_types();
    const double type = double(std::find(t.begin(), t.end(), fc.disturbance_type) - t.begin());
    pp.push_back({"disturbance (type, magnitude, ramp)", {type, fc.disturbance_magnitude, fc.dist.ramp}});
  }
  return pp;
}

namespace {
// The flight and trim checkpoints' bytes, in the machine's byte order.
struct Writer {
  std::string s;
  void raw(const void* p, std::size_t n) { s.append(static_cast<const char*>(p), n); }
  void num(double v) { raw(&v, 8); }
  void count(std::size_t n) { const std::uint64_t v = n; raw(&v, 8); }
  void state(const BodyState& x) { const StateVec y = pack(x); raw(y.data(), 13 * 8); }
  void load(const Load& l) { raw(l.F.data(), 24); raw(l.M.data(), 24); }
};
}  // namespace

std::string seal_flight_checkpoint(const FlightCase& fc, const std::string& payload, const char* magic) {
  Writer w;
  w.raw(magic, 8);
  const run::ProblemParams pp = flight_problem(fc, magic);
  w.count(pp.size());
  for (const auto& p : pp) {
    w.count(p.name.size());
    w.raw(p.name.data(), p.name.size());
    w.count(p.value.size());
    w.raw(p.value.data(), p.value.size() * sizeof(double));
  }
  w.s += payload;
  const std::uint64_t h = fnv1a64(w.s.data(), w.s.size());
  w.raw(&h, 8);
  return w.s;
}

// The payload of `data` (read from `file`), its checksum and problem checked against the case.
std::string open_flight_checkpoint(const FlightCase& fc, const std::filesystem::path& file, const std::string& data, const char* magic) {
  auto bad = [&](const std::string& what) { throw InputError(file.string(), "", "a checkpoint written by flapsim", what); };
  if (data.size() < 8 || std::memcmp(data.data(), magic, 8) != 0) {
    // the first format (no magic); a file with another flapsim magic is another kind of run's
    if (std::memcmp(magic, kFlightMagic, 8) == 0 && data.compare(0, 4, "FLAP") != 0) return data;
    bad("a file that does not start with its magic (" + std::string(magic, 8) + ")");
  }
  std::uint64_t stored = 0;
  if (data.size() < 24) bad("a truncated file (" + std::to_string(data.size()) + " bytes)");
  std::memcpy(&stored, data.data() + data.size() - 8, 8);
  if (fnv1a64(data.data(), data.size() - 8) != stored)
    bad("a file whose checksum does not match its contents (damaged or truncated: " + std::to_string(data.size()) + " bytes)");
  std::size_t at = 8;
  const std::size_t end = data.size() - 8;
  auto i64 = [&] {
    if (end - at < 8) bad("a corrupt header");
    std::int64_t v;
    std::memcpy(&v, data.data() + at, 8);
    at += 8;
    if (v < 0 || std::uint64_t(v) > end - at) bad("a corrupt count " + std::to_string(v));
    return std::size_t(v);
  };
  run::ProblemParams pp(i64());
  for (auto& p : pp) {
    const std::size_t n = i64();
    p.name.assign(data.data() + at, n);
    at += n;
    p.value.resize(i64());
    if (p.value.size() * 8 > end - at) bad("a corrupt count " + std::to_string(p.value.size()));
    std::memcpy(p.value.data(), data.data() + at, p.value.size() * 8);
    at += p.value.size() * 8;
  }
  run::check_problem(file, pp, flight_problem(fc, magic));
  return data.substr(at, end - at);
}


const char kTrimMagic[8] = {'F', 'L', 'A', 'P', 'T', 'R', 'M', '1'};

namespace {
struct Reader {
  const std::string& s;
  const std::filesystem::path& file;
  std::size_t at = 0;
  void raw(void* p, std::size_t n) {
    if (s.size() - at < n) throw InputError(file.string(), "", "a complete trim checkpoint", "one that ends early");
    std::memcpy(p, s.data() + at, n);
    at += n;
  }
  double num() { double v; raw(&v, 8); return v; }
  std::size_t count(std::size_t most) {
    std::uint64_t v;
    raw(&v, 8);
    if (v > most) throw InputError(file.string(), "", "a trim checkpoint with counts up to " + std::to_string(most), std::to_string(v));
    return std::size_t(v);
  }
  BodyState state() { StateVec y; raw(y.data(), 13 * 8); BodyState x = unpack(y); x.q = Quat(y(6), y(7), y(8), y(9)); return x; }
  Load load() { Load l; raw(l.F.data(), 24); raw(l.M.data(), 24); return l; }
};
}  // namespace

void write_trim_checkpoint(const std::filesystem::path& path, const FlightCase& fc, const TrimResult& r) {
  Writer w;
  for (double v : {r.kin.alpha_d, r.kin.alpha_u, r.kin.phi_mean, r.residual, double(r.converged), double(r.periods)}) w.num(v);
  w.state(r.x0);
  w.count(r.orbit.t.size());
  for (std::size_t i = 0; i < r.orbit.t.size(); ++i) {
    w.num(r.orbit.t[i]);
    w.state(r.orbit.x[i]);
    w.load(r.orbit.loads[i].body);
    for (const Load& l : r.orbit.loads[i].wings) w.load(l);
  }
  w.state(r.orbit.x1);
  w.count(r.warm.sim.size());
  w.raw(r.warm.sim.data(), r.warm.sim.size());
  w.count(r.warm.path.size());
  for (const BodyState& x : r.warm.path) w.state(x);
  std::filesystem::create_directories(path.parent_path());
  atomic_write(path, seal_flight_checkpoint(fc, w.s, kTrimMagic));
}

TrimResult read_trim_checkpoint(const std::filesystem::path& path, const FlightCase& fc) {
  if (!std::filesystem::is_regular_file(path)) throw InputError(path.string(), "trim.from", "a trim checkpoint written by `flapsim trim` of this case");
  const std::string payload = open_flight_checkpoint(fc, path, read_file(path), kTrimMagic);
  Reader in{payload, path};
  TrimResult r;
  r.kin.alpha_d = in.num();
  r.kin.alpha_u = in.num();
  r.kin.phi_mean = in.num();
  r.residual = in.num();
  r.converged = in.num() != 0;
  r.periods = int(in.num());
  r.x0 = in.state();
  const std::size_t n = in.count(std::size_t(fc.steps) + 1);
  for (std::size_t i = 0; i < n; ++i) {
    r.orbit.t.push_back(in.num());
    r.orbit.x.push_back(in.state());
    Loads L;
    L.body = in.load();
    for (std::size_t k = 0; k < fc.insect.wings.size(); ++k) L.wings.push_back(in.load());
    r.orbit.loads.push_back(L);
  }
  r.orbit.x1 = in.state();
  r.warm.sim.resize(in.count(payload.size()));
  in.raw(r.warm.sim.data(), r.warm.sim.size());
  const std::size_t m = in.count(std::size_t(fc.steps) + 1);
  for (std::size_t i = 0; i < m; ++i) r.warm.path.push_back(in.state());
  r.warm.kin = r.kin;
  if (in.at != payload.size()) throw InputError(path.string(), "", "a trim checkpoint of this insect", "bytes past its end");
  if (n == 0 || m < 2) throw InputError(path.string(), "", "a trim checkpoint with a recorded wingbeat and warm start", "none");
  return r;
}

std::unique_ptr<FlightSetup> open_flight_case(Case c, int threads) {
  auto s = std::make_unique<FlightSetup>(std::move(c));
  s->fc = read_flight_case(s->c);
  const FlightCase& fc = s->fc;
  if (fc.aero_model == "cfd") {
    const Section f = s->c.root().sub("flight");
    if (fc.sim.integrator != Integrator::Heun)
      f.fail("integrator", "\"heun\" with aero.model = \"cfd\" (the predictor-corrector on the flow's stepping protocol)", "\"rk4\"");
    if (fc.disturbance && !fc.start_trim)
      f.fail("start", "\"trim\" for a [disturbance] with aero.model = \"cfd\" (the flow of the hover orbit comes from the CFD trim)", "\"initial\"");
    s->trim_from = s->c.root().sub("trim").get("from", std::string());
    // reads the flow tables, checks every key; the wings follow fc.insect (the trim moves its angles)
    s->aero = std::make_unique<coupling::CfdAero>(s->c, threads, &s->fc.insect);
    s->jacobian = std::make_unique<QuasiSteady>(s->fc.insect, s->fc.qs);
    return s;
  }
  s->c.check_all_used();
  if (fc.aero_model != "quasi-steady")
    throw InputError(s->c.file(), "aero.model", "\"quasi-steady\" or \"cfd\"", "\"" + fc.aero_model + "\"");
  s->aero = std::make_unique<QuasiSteady>(s->fc.insect, s->fc.qs);
  return s;
}

std::unique_ptr<FlightSetup> open_flight_case(const std::string& file, int threads) { return open_flight_case(Case::load(file), threads); }

FlightHistory::FlightHistory(const std::filesystem::path& path, const Insect& ins, bool append, bool iterations)
    : iterations_(iterations) {
  std::vector<Column> cols{{"t", "c/U"}, {"u", "U"}, {"v", "U"}, {"w", "U"}, {"p", "U/c"}, {"q", "U/c"},
                           {"r", "U/c"}, {"roll", "rad"}, {"pitch", "rad"}, {"yaw", "rad"}, {"u_E", "U"},
                           {"v_E", "U"}, {"w_E", "U"}, {"x_E", "c"}, {"y_E", "c"}, {"z_E", "c"}};
  const char* names[6] = {"CX", "CY", "CZ", "Cl", "Cm", "Cn"};
  for (auto* n : names) cols.push_back({n, ""});
  for (const auto& w : ins.wings)
    for (auto* n : names) cols.push_back({w.name + "_" + n, ""});
  if (iterations_) cols.push_back({"pseudo_iterations", ""});
  csv_ = CsvWriter(path, cols, append);
}

void FlightHistory::row(double t, const BodyState& x, const Loads& L, long iterations) {
  Euler e = euler_angles(x.q);
  Vec3 vE = x.v_E();
  Load tot = L.total();
  std::vector<double> r{t, x.v.x(), x.v.y(), x.v.z(), x.w.x(), x.w.y(), x.w.z(), e.roll, e.pitch, e.yaw,
                        vE.x(), vE.y(), vE.z(), x.x.x(), x.x.y(), x.x.z()};
  auto add = [&](const Load& l) {
    for (int i = 0; i < 3; ++i) r.push_back(l.F(i));
    for (int i = 0; i < 3; ++i) r.push_back(l.M(i));
  };
  add(tot);
  for (const auto& w : L.wings) add(w);
  if (iterations_) r.push_back(double(iterations));
  csv_.row(r);
}

Json vec_json(const Vec3& v) { return Json::array(std::vector<double>{v.x(), v.y(), v.z()}); }

static Json complex_list(const Eigen::VectorXcd& z) {
  Json a = Json::Array{};
  for (int i = 0; i < z.size(); ++i) a.push_back(Json::array(std::vector<double>{z(i).real(), z(i).imag()}));
  return a;
}

static Json matrix_json(const Eigen::MatrixXd& M) {
  Json a = Json::Array{};
  for (int i = 0; i < M.rows(); ++i) {
    std::vector<double> row(std::size_t(M.cols()));
    for (int j = 0; j < M.cols(); ++j) row[std::size_t(j)] = M(i, j);
    a.push_back(Json::array(row));
  }
  return a;
}

Json reference_json(const Insect& ins) {
  Json j = Json::object();
  const Reference& r = ins.ref;
  j["insect"] = ins.name;
  j["insect_file"] = ins.file;
  j["c_m"] = r.c;
  j["U_m_per_s"] = r.U;
  j["S_m2"] = r.S;
  j["rho_kg_per_m3"] = r.rho;
  j["nu_m2_per_s"] = r.nu;
  j["Re"] = r.Re;
  j["frequency_hz"] = r.n;
  j["T"] = ins.T;
  j["time_unit_s"] = r.time();
  j["mass"] = ins.mass();
  j["g"] = ins.g;
  j["weight_coefficient"] = ins.mass() * ins.g;
  j["wings"] = Json::Array{};
  for (const auto& w : ins.wings) j["wings"].push_back(w.name);
  return j;
}

Json trim_json(const TrimResult& r, const Insect& ins) {
  Json j = Json::object();
  j["alpha_d_deg"] = r.kin.alpha_d / deg;
  j["alpha_u_deg"] = r.kin.alpha_u / deg;
  j["phi_mean_deg"] = r.kin.phi_mean / deg;
  j["u0"] = r.x0.v.x();
  j["w0"] = r.x0.v.z();
  j["q0"] = r.x0.w.y();
  j["theta0"] = euler_angles(r.x0.q).pitch;
  j["converged"] = r.converged;
  j["iterations"] = r.iterations;
  j["residual"] = r.residual;
  j["residual_history"] = Json::array(r.history);
  if (!r.history.empty())   // a CFD trim that stopped short ends where it last flew, not at its best
    j["best_iteration"] = double(std::min_element(r.history.begin(), r.history.end()) - r.history.begin() + 1);
  // R_i divided by these (u0 w0 q0 theta0 drift_x drift_z mean_theta; U, U/c, rad): max |R| is a
  // fraction of the weight (docs/flight.md §6.1)
  const auto scale = residual_scale(ins);
  j["residual_scale"] = Json::array(std::vector<double>(scale.data(), scale.data() + 7));
  j["wingbeats_flown"] = r.periods;
  if (!r.iterates.empty()) {   // a time-marching model's shooting: every iterate and its residual
    Json its = Json::Array{};
    for (std::size_t i = 0; i < r.iterates.size(); ++i) {
      const auto& z = r.iterates[i];
      const auto& q = r.residuals[i];
      Json e = Json::object();
      e["u0"] = z(0);
      e["w0"] = z(1);
      e["q0"] = z(2);
      e["theta0"] = z(3);
      e["alpha_d_deg"] = z(4) / deg;
      e["alpha_u_deg"] = z(5) / deg;
      e["phi_mean_deg"] = z(6) / deg;
      e["residual"] = Json::array(std::vector<double>(q.data(), q.data() + 7));
      its.push_back(e);
    }
    j["iterates"] = its;
    j["residual_components"] = Json::array(std::vector<std::string>{"u(T)-u0", "w(T)-w0", "q(T)-q0", "theta(T)-theta0",
                                                                    "mean u_E", "mean w_E", "mean theta"});
  }
  return j;
}

Json floquet_json(const TrimResult& r, double T) {
  Json j = Json::object();
  j["states"] = Json::array(std::vector<std::string>{"u", "v", "w", "p", "q", "r", "roll", "pitch"});
  j["multipliers"] = complex_list(r.multipliers);
  Json ex = Json::Array{};   // Floquet exponents ln(mu)/T (c/U units)
  for (int i = 0; i < r.multipliers.size(); ++i) {
    std::complex<double> l = std::log(r.multipliers(i)) / T;
    ex.push_back(Json::array(std::vector<double>{l.real(), l.imag()}));
  }
  j["exponents"] = ex;
  j["monodromy"] = matrix_json(r.monodromy);
  return j;
}

Json derivatives_json(const StabilityResult& s) {
  Json j = Json::object();
  const char* F[6] = {"X", "Y", "Z", "L", "M", "N"};
  const char* V[6] = {"u", "v", "w", "p", "q", "r"};
  for (int i = 0; i < 6; ++i)
    for (int k = 0; k < 6; ++k) j[std::string(F[i]) + "_" + V[k]] = s.D(i, k);
  j["mean_loads"] = Json::object();
  j["mean_loads"]["CX"] = s.mean0.F.x();
  j["mean_loads"]["CY"] = s.mean0.F.y();
  j["mean_loads"]["CZ"] = s.mean0.F.z();
  j["mean_loads"]["Cl"] = s.mean0.M.x();
  j["mean_loads"]["Cm"] = s.mean0.M.y();
  j["mean_loads"]["Cn"] = s.mean0.M.z();
  j["m"] = s.m;
  j["Ix"] = s.Ix;
  j["Iy"] = s.Iy;
  j["Iz"] = s.Iz;
  j["Ixz"] = s.Ixz;
  j["g"] = s.g;
  return j;
}

Json linear_json(const LinearSystem& s, double T) {
  Json j = Json::object();
  j["states"] = Json::array(s.states);
  j["A"] = matrix_json(s.A);
  j["eigenvalues"] = complex_list(s.eigenvalues);
  j["modes"] = Json::Array{};
  for (const auto& m : s.modes) {
    Json o = Json::object();
    o["kind"] = m.kind;
    o["stable"] = m.stable;
    o["eigenvalue"] = Json::array(std::vector<double>{m.lambda.real(), m.lambda.imag()});
    if (m.t_half > 0) { o["t_half"] = m.t_half; o["t_half_wingbeats"] = m.t_half / T; }
    if (m.t_double > 0) { o["t_double"] = m.t_double; o["t_double_wingbeats"] = m.t_double / T; }
    if (m.period > 0) { o["period"] = m.period; o["period_wingbeats"] = m.period / T; }
    Json mag = Json::Array{}, ph = Json::Array{};
    for (int i = 0; i < 4; ++i) {
      mag.push_back(std::abs(m.vector(i)));
      ph.push_back(std::arg(m.vector(i)) / deg);
    }
    o["eigenvector_magnitude"] = mag;
    o["eigenvector_phase_deg"] = ph;
    j["modes"].push_back(o);
  }
  return j;
}

TrimResult run_trim(FlightSetup& s, const std::filesystem::path& out, Json& summary) {
  if (s.fc.start_ramp > 0)   // the shooting flies whole periodic wingbeats from t = 0
    s.c.root().sub("flight").fail("start_ramp", "0 for a trim (the shooting flies whole periodic wingbeats from t = 0)", std::to_string(s.fc.start_ramp));
  TrimOptions to = s.fc.trim;
  if (!s.fc.start_trim) {   // start = "initial": shoot from the case's state (a trimmed.toml converges at once)
    to.seeded = true;
    to.seed = s.fc.initial;
  }
  to.jacobian = s.jacobian.get();
  TrimResult r;
  if (!s.trim_from.empty()) {   // a time-marching model's converged trim, flown before
    const std::filesystem::path from = std::filesystem::path(s.trim_from) / "checkpoint" / "trim.ckpt";
    r = read_trim_checkpoint(from, s.fc);
    s.fc.insect.set_trim_params(r.kin);
    summary["trim_from"] = from.string();
  } else {
    r = trim(s.fc.insect, *s.aero, s.fc.sim, s.fc.steps, to);
    // Written converged or not (its converged flag says which): a flow trim costs wingbeats.
    if (s.aero->stateful()) write_trim_checkpoint(out / "checkpoint" / "trim.ckpt", s.fc, r);
  }
  summary["trim"] = trim_json(r, s.fc.insect);
  if (!r.converged) {
    atomic_write(out / "summary.json", summary.dump() + "\n");
    std::ostringstream o;
    o << "trim did not converge after " << r.iterations << " iterations; residual history (max |R|):";
    for (double h : r.history) o << " " << h;
    throw RunError(o.str());
  }
  std::fprintf(stderr, "trim: alpha_d %.3f deg, alpha_u %.3f deg, phi_mean %.3f deg, residual %.2e after %d iterations\n",
               r.kin.alpha_d / deg, r.kin.alpha_u / deg, r.kin.phi_mean / deg, r.residual, r.iterations);
  return r;
}

// [flight.insect_set] of a written case, flat key paths ("" when the case has none).
static std::string insect_set_table(const FlightCase& fc) {
  if (fc.insect_set.empty()) return "";
  std::ostringstream o;
  o << "\n[flight.insect_set]\n";
  for (auto&& [k, v] : fc.insect_set) {
    o << '"' << k.str() << "\" = ";
    v.visit([&](auto&& n) { o << n; });   // the value as TOML (toml++ formats each node type)
    o << "\n";
  }
  return o.str();
}

void write_trimmed_case(const std::filesystem::path& path, const FlightCase& fc, const TrimResult& r) {
  std::ostringstream o;
  o.precision(17);
  auto s = [](const std::string& v) { return "\"" + v + "\""; };
  o << "# Written by `flapsim trim` from " << fc.file << ": flies the trimmed hover.\n"
    << "[case]\nname = " << s(fc.name + "-trimmed") << "\n\n"
    << "[flight]\ninsect = " << s(std::filesystem::absolute(fc.insect_file).lexically_normal().string()) << "\n"
    << "mode = \"free\"\nstart = \"initial\"\n"
    << "wingbeats = " << fc.wingbeats << "\nsteps_per_wingbeat = " << fc.steps << "\n"
    << "integrator = " << s(fc.sim.integrator == Integrator::RK4 ? "rk4" : "heun") << "\n"
    << "corrector_passes = " << fc.sim.corrector_passes << "\n"
    << "tumble_deg = " << fc.dist.tumble / deg << "\noutput_every = " << fc.output_every << "\n"
    << insect_set_table(fc) << "\n"
    << "[aero]\nmodel = " << s(fc.aero_model) << "\n"
    << "cl = [" << fc.qs.cl[0] << ", " << fc.qs.cl[1] << ", " << fc.qs.cl[2] << ", " << fc.qs.cl[3] << "]\n"
    << "cd = [" << fc.qs.cd[0] << ", " << fc.qs.cd[1] << ", " << fc.qs.cd[2] << ", " << fc.qs.cd[3] << "]\n"
    << "rotational = " << (fc.qs.rotational ? "true" : "false") << "\nadded_mass = " << (fc.qs.added_mass ? "true" : "false")
    << "\nadded_mass_model = " << s(fc.qs.kirchhoff ? "kirchhoff" : "normal-only")
    << "\nadded_mass_scale = " << fc.qs.added_mass_scale
    << "\ninduced_inflow = " << s(fc.qs.induced_inflow ? "momentum" : "none")
    << "\nc_rot = " << fc.qs.c_rot << "\nstrips = " << fc.qs.strips << "\n\n"
    << "[kinematics]\nalpha_d_deg = " << r.kin.alpha_d / deg << "\nalpha_u_deg = " << r.kin.alpha_u / deg
    << "\nphi_mean_deg = " << r.kin.phi_mean / deg << "\n\n"
    << "[initial]\nu = " << r.x0.v.x() << "\nw = " << r.x0.v.z() << "\nq = " << r.x0.w.y()
    << "\npitch = " << euler_angles(r.x0.q).pitch << "\n\n"
    << "[stability]\nrange = " << fc.stability.range << "\nstep = " << fc.stability.step
    << "\nsettle = " << fc.stability.settle << "\n";
  if (fc.disturbance)
    o << "\n[disturbance]\ntype = " << s(fc.disturbance_type) << "\nmagnitude = " << fc.disturbance_magnitude
      << "\nramp = " << fc.dist.ramp << "\nlinear = " << (fc.linear ? "true" : "false") << "\n";
  atomic_write(path, o.str());
}

// The linear response of both systems to the case's disturbance, one row per step.
void write_linear(const std::filesystem::path& path, const flight::FlightCase& fc, const flight::StabilityResult& st) {
  using namespace flight;
  State8 d = disturbance_delta(fc.disturbance_type, fc.disturbance_magnitude);
  CsvWriter csv(path, {{"t", "c/U"}, {"u", "U"}, {"v", "U"}, {"w", "U"}, {"p", "U/c"}, {"q", "U/c"}, {"r", "U/c"},
                       {"roll", "rad"}, {"pitch", "rad"}});
  const long n = std::lround(fc.wingbeats * fc.steps);
  for (long k = 0; k <= n; k += fc.output_every) {
    double t = k * fc.insect.T / fc.steps;
    Eigen::Vector4d lo = st.lon.response(Eigen::Vector4d(d(0), d(2), d(4), d(7)), t);
    Eigen::Vector4d la = st.lat.response(Eigen::Vector4d(d(1), d(3), d(5), d(6)), t);
    csv.row({t, lo(0), la(0), lo(1), la(1), lo(2), la(2), la(3), lo(3)});
  }
}

}  // namespace flapsim::app
