// `flapsim calibrate CASE.toml [--history CSV] [--wingbeat N] [--out DIR]`: fits the quasi-steady
// coefficients to the tethered loads a run of CASE wrote (its history.csv: one wingbeat's time
// history of CX, CZ, Cm), then trims the calibrated model. Writes summary.json (the fit, its rms
// before and after, the trim beside the case's kinematics), calibration.csv (the loads: given,
// base model, calibrated model) and calibrated-aero.toml (an [aero] table for flight cases).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "apps/command.hpp"
#include "apps/flight_io.hpp"
#include "common/csv_read.hpp"
#include "common/error.hpp"
#include "flight/calibrate.hpp"
#include "flight/trim.hpp"

namespace flapsim::app {

namespace {

// The named columns of a CSV with a header "name [unit],...": every row as numbers. Bad input
// names the file, the row (1 = header) and the column.
std::vector<std::vector<double>> read_columns(const std::filesystem::path& file, const std::vector<std::string>& want) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "", "a readable CSV file (a run's history.csv)", "no such file");
  std::string line;
  if (!std::getline(in, line)) throw InputError(file.string(), "row 1", "a header line");
  std::vector<std::string> names;
  for (const auto& cell : csv_cells(line)) names.push_back(split_csv_header(cell).name);
  std::vector<std::size_t> idx;
  for (const auto& w : want) {
    auto it = std::find(names.begin(), names.end(), w);
    if (it == names.end()) throw InputError(file.string(), "column " + w, "a column named " + w + " in the header");
    idx.push_back(std::size_t(it - names.begin()));
  }
  std::vector<std::vector<double>> rows;
  for (int r = 2; std::getline(in, line); ++r) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = csv_cells(line);
    std::vector<double> v(idx.size());
    for (std::size_t k = 0; k < idx.size(); ++k) {
      const std::string where = "row " + std::to_string(r) + ", column " + want[k];
      if (idx[k] >= cells.size()) throw InputError(file.string(), where, "a value", "a short row");
      if (!csv_number(cells[idx[k]], v[k])) throw InputError(file.string(), where, "a finite number", "'" + cells[idx[k]] + "'");
    }
    rows.push_back(std::move(v));
  }
  return rows;
}

Json theta_json(const std::vector<std::string>& names, const std::vector<double>& v) {
  Json j = Json::object();
  for (std::size_t i = 0; i < names.size(); ++i) j[names[i]] = v[i];
  return j;
}

}  // namespace

static Registration reg("calibrate", "Fit the quasi-steady coefficients to a tethered run's loads, then trim the fitted model",
                        [](CLI::App& sub) {
  auto o = add_case_options(sub, "threads (the flight layer runs on one)");
  auto history = std::make_shared<std::string>();
  auto wingbeat = std::make_shared<int>(0);
  sub.add_option("--history", *history, "the loads to fit (default: out/<case-name>/history.csv, what `flapsim run CASE` wrote)");
  sub.add_option("--wingbeat", *wingbeat, "which wingbeat of the history (1 = the first; default: the last complete one)")
      ->check(CLI::Range(1, 1 << 20));
  return std::function<int()>([o, history, wingbeat] {
    using namespace flight;
    Case c = load_case(*o);
    FlightCase fc = read_flight_case(c);   // the insect and the kinematics the loads were computed with
    if (!fc.tethered) c.root().sub("flight").fail("mode", "\"tethered\" (the loads of a body held fixed)");
    const Insect& ins = fc.insect;
    const std::filesystem::path hist = history->empty() ? out_dir("", c.name()) / "history.csv" : std::filesystem::path(*history);
    const auto out = out_dir(o->out, c.name() + "-calibrate");

    const auto rows = read_columns(hist, {"t", "CX", "CZ", "Cm"});
    const double T = ins.T;
    const int complete = rows.empty() ? 0 : int(std::floor(rows.back()[0] / T + 1e-9));
    const int nb = *wingbeat > 0 ? *wingbeat : complete;
    if (nb < 1 || nb > complete)
      throw InputError(hist.string(), "--wingbeat", "a complete wingbeat of the history, 1 … " + std::to_string(complete),
                       std::to_string(nb));
    std::vector<LoadSample> samples;
    for (const auto& r : rows)
      if (r[0] > (nb - 1) * T + 1e-9 * T && r[0] <= nb * T + 1e-9 * T) {
        LoadSample s;
        s.t = r[0];
        s.L.F = Vec3(r[1], 0, r[2]);
        s.L.M = Vec3(0, r[3], 0);
        samples.push_back(s);
      }

    const Calibration cal = calibrate(ins, fc.qs, samples);
    std::fprintf(stderr, "[%s] calibrated on wingbeat %d (%zu samples): rms %.4f -> %.4f\n", c.name().c_str(), nb,
                 samples.size(), cal.rms_base, cal.rms_fit);

    // The loads side by side.
    {
      CsvWriter csv(out / "calibration.csv",
                    {{"t", "c/U"}, {"phase", "T"}, {"CX", "0.5 rho U^2 S"}, {"CZ", "0.5 rho U^2 S"}, {"Cm", "0.5 rho U^2 S c"},
                     {"CX_base", "0.5 rho U^2 S"}, {"CZ_base", "0.5 rho U^2 S"}, {"Cm_base", "0.5 rho U^2 S c"},
                     {"CX_fit", "0.5 rho U^2 S"}, {"CZ_fit", "0.5 rho U^2 S"}, {"Cm_fit", "0.5 rho U^2 S c"}});
      QuasiSteady base(ins, fc.qs), fit(ins, cal.params);
      for (const auto& s : samples) {
        const Load b = base.evaluate(s.t, BodyState{}).total(), f = fit.evaluate(s.t, BodyState{}).total();
        csv.row({s.t, s.t / T - (nb - 1), s.L.F.x(), s.L.F.z(), s.L.M.y(), b.F.x(), b.F.z(), b.M.y(), f.F.x(), f.F.z(), f.M.y()});
      }
    }

    // The calibrated model's free-flight trim, beside the kinematics of the case.
    Insect ti = ins;
    QuasiSteady qs(ti, cal.params);
    const Insect::Trim k0 = ins.trim_params();
    TrimResult tr = trim(ti, qs, SimOptions{Integrator::RK4, 0, 1}, fc.steps, fc.trim);

    Json j = summary_header("calibrate", o->case_file, 1);
    j["reference"] = reference_json(ins);
    Json cj = Json::object();
    cj["history"] = hist.string();
    cj["wingbeat"] = nb;
    cj["samples"] = int(samples.size());
    cj["fitted_components"] = Json::array(std::vector<std::string>{"CX", "CZ", "Cm"});
    cj["coefficients"] = theta_json(cal.names, cal.theta);
    cj["base"] = theta_json(cal.names, cal.theta_base);
    cj["rms_base"] = cal.rms_base;
    cj["rms_fit"] = cal.rms_fit;
    cj["rms_base_CX_CZ_Cm"] = Json::array(std::vector<double>(cal.rms_base_comp.begin(), cal.rms_base_comp.end()));
    cj["rms_fit_CX_CZ_Cm"] = Json::array(std::vector<double>(cal.rms_fit_comp.begin(), cal.rms_fit_comp.end()));
    cj["condition"] = cal.condition;
    j["calibration"] = cj;
    j["trim"] = trim_json(tr, ti);
    Json kj = Json::object();
    kj["alpha_d_deg"] = k0.alpha_d / deg;
    kj["alpha_u_deg"] = k0.alpha_u / deg;
    kj["phi_mean_deg"] = k0.phi_mean / deg;
    j["case_kinematics"] = kj;
    Json dj = Json::object();
    dj["alpha_d_deg"] = (tr.kin.alpha_d - k0.alpha_d) / deg;
    dj["alpha_u_deg"] = (tr.kin.alpha_u - k0.alpha_u) / deg;
    dj["phi_mean_deg"] = (tr.kin.phi_mean - k0.phi_mean) / deg;
    j["trim_minus_case_kinematics"] = dj;
    atomic_write(out / "summary.json", j.dump() + "\n");

    std::ostringstream a;
    a.precision(10);
    const QuasiSteadyParams& p = cal.params;
    a << "# The quasi-steady coefficients fitted by `flapsim calibrate " << o->case_file << "` to\n# " << hist.string()
      << " (wingbeat " << nb << "): paste into a flight case.\n[aero]\nmodel = \"quasi-steady\"\n"
      << "cl = [" << p.cl[0] << ", " << p.cl[1] << ", " << p.cl[2] << ", " << p.cl[3] << "]\n"
      << "cd = [" << p.cd[0] << ", " << p.cd[1] << ", " << p.cd[2] << ", " << p.cd[3] << "]\n"
      << "c_rot = " << p.c_rot << "\nadded_mass_scale = " << p.added_mass_scale << "\nadded_mass_model = \""
      << (p.kirchhoff ? "kirchhoff" : "normal-only") << "\"\ninduced_inflow = \"" << (p.induced_inflow ? "momentum" : "none") << "\"\n";
    atomic_write(out / "calibrated-aero.toml", a.str());
    std::fprintf(stderr, "[%s] calibrated model trims at alpha_d %.2f, alpha_u %.2f, phi_mean %.2f deg (case: %.2f, %.2f, %.2f)%s\n",
                 c.name().c_str(), tr.kin.alpha_d / deg, tr.kin.alpha_u / deg, tr.kin.phi_mean / deg, k0.alpha_d / deg,
                 k0.alpha_u / deg, k0.phi_mean / deg, tr.converged ? "" : " — trim NOT converged");
    std::printf("%s\n%s\n%s\n", (out / "summary.json").c_str(), (out / "calibration.csv").c_str(),
                (out / "calibrated-aero.toml").c_str());
    return 0;
  });
});

}  // namespace flapsim::app
