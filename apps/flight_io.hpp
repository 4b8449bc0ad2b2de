#pragma once
// Shared by `flapsim trim`, `flapsim stability` and the flight RunKind of `flapsim run`:
// opening a flight case, the aerodynamic model it names, history.csv rows with the column names
// of docs/conventions.md, the summary.json blocks, and trimmed.toml.
#include <filesystem>
#include <memory>

#include "common/files.hpp"
#include "common/json.hpp"
#include "flight/flight_case.hpp"

namespace flapsim::app {

// The aerodynamic model keeps a reference to fc.insect: a setup lives at one address.
struct FlightSetup {
  Case c;
  flight::FlightCase fc;
  std::unique_ptr<flight::AeroModel> aero;
  std::unique_ptr<flight::AeroModel> jacobian;   // a CFD case's quasi-steady model (its trim's Jacobian)
  std::string trim_from;                          // trim.from: a folder whose checkpoint/trim.ckpt to start from
  FlightSetup(Case cc) : c(std::move(cc)) {}
  FlightSetup(const FlightSetup&) = delete;
  FlightSetup& operator=(const FlightSetup&) = delete;
};
// Reads the case, checks every key, builds the aerodynamic model (InputError for an unknown
// one): quasi-steady, or the flow solver (aero.model = "cfd": coupling::CfdAero on `threads`
// threads; free flight from [initial] with the heun integrator only, as yet).
std::unique_ptr<FlightSetup> open_flight_case(Case c, int threads = 1);
std::unique_ptr<FlightSetup> open_flight_case(const std::string& file, int threads = 1);

// Flight checkpoints: magic, the problem parameters that define the flight (time step, mode,
// insect, quasi-steady settings), the payload, FNV-1a of every byte before it.
// open_flight_checkpoint returns the payload, or InputError naming `file` when the checksum,
// magic or problem does not match the case.
extern const char kFlightMagic[8];   // checkpoint/flight.ckpt of a run
extern const char kTrimMagic[8];     // checkpoint/trim.ckpt of a time-marching model's trim
extern const char kDisturbanceMagic[8];   // checkpoint/flight.ckpt of a disturbance run
std::string seal_flight_checkpoint(const flight::FlightCase& fc, const std::string& payload, const char* magic = kFlightMagic);
std::string open_flight_checkpoint(const flight::FlightCase& fc, const std::filesystem::path& file, const std::string& data,
                                   const char* magic = kFlightMagic);

// checkpoint/trim.ckpt: a converged trim of a time-marching model (kinematics, start state, the
// recorded wingbeat and the warm start at its end), so disturbance runs start from it without
// re-trimming (trim.from = DIR).
void write_trim_checkpoint(const std::filesystem::path& path, const flight::FlightCase& fc, const flight::TrimResult& r);
flight::TrimResult read_trim_checkpoint(const std::filesystem::path& path, const flight::FlightCase& fc);

// history.csv: t, u v w, p q r, roll pitch yaw, u_E v_E w_E, x_E y_E z_E, CX CY CZ Cl Cm Cn and
// <wing>_CX ... <wing>_Cn for every wing.
class FlightHistory {
 public:
  // With `iterations`, a last column pseudo_iterations: the model's inner iterations of the
  // step the row ends (AeroModel::step_iterations; the CFD model's pseudo-iterations).
  FlightHistory(const std::filesystem::path& path, const flight::Insect& ins, bool append = false, bool iterations = false);
  void row(double t, const flight::BodyState& x, const flight::Loads& L, long iterations = -1);
 private:
  CsvWriter csv_;
  bool iterations_ = false;
};

Json reference_json(const flight::Insect& ins);
// trim {alpha_d_deg, alpha_u_deg, phi_mean_deg, u0, w0, q0, theta0, converged, iterations, residual, ...}
Json trim_json(const flight::TrimResult& r, const flight::Insect& ins);
// floquet {states, multipliers [[re, im]], monodromy}
Json floquet_json(const flight::TrimResult& r, double T);
Json derivatives_json(const flight::StabilityResult& s);
// {states, A, eigenvalues [[re, im]], modes [...]}
Json linear_json(const flight::LinearSystem& s, double T);
Json vec_json(const flight::Vec3& v);

// Trims (RunError with the residual history if the shooting fails, after writing summary.json
// with converged = false). With start = "initial" the shooting starts from [initial] and the
// case's kinematics. Prints a one-line result on stderr.
flight::TrimResult run_trim(FlightSetup& s, const std::filesystem::path& out, Json& summary);

// A case file that `flapsim run` flies from the trimmed state.
void write_trimmed_case(const std::filesystem::path& path, const flight::FlightCase& fc, const flight::TrimResult& r);

// The linear response of both systems to the case's disturbance (linear.csv: t and the
// deviations u v w p q r roll pitch from the hover), one row per output step.
void write_linear(const std::filesystem::path& path, const flight::FlightCase& fc, const flight::StabilityResult& st);

}  // namespace flapsim::app
