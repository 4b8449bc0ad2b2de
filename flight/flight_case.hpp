#pragma once
// A flight case file: which insect, how to fly it (free or tethered, from the trimmed state or a
// given one), the integrator, the aerodynamic model's settings, and the trim, stability and
// disturbance options. Every key is listed with its default in docs/flight.md.
#include <filesystem>
#include <string>

#include "common/case.hpp"
#include "flight/disturbance.hpp"
#include "flight/quasi_steady.hpp"
#include "flight/stability.hpp"

namespace flapsim::flight {

// The most time steps per wingbeat a case may ask for (flight.steps_per_wingbeat).
inline constexpr long kMaxStepsPerWingbeat = 100000;
// The most time steps a flight run may take in all: a checkpoint's step count
// (run::kMaxCheckpointSteps; apps/run_flight.cpp checks they agree).
inline constexpr long kMaxFlightSteps = 1L << 31;

struct FlightCase {
  std::string name, file;
  std::filesystem::path insect_file;
  toml::table insect_set;           // [flight.insect_set]: keys of the insect file replaced for this case (flat key paths)
  Insect insect;
  std::string aero_model;           // "quasi-steady" (a CFD bridge adds its own)
  QuasiSteadyParams qs;
  bool tethered = false;
  bool start_trim = true;           // start = "trim": shoot for the periodic hover first
  BodyState initial;                // start = "initial"
  double start_ramp = 0;            // the wings' start from rest over this fraction of T (0: impulsive)
  double wingbeats = 10;
  int steps = 200;                  // per wingbeat
  SimOptions sim;
  int output_every = 1;
  long checkpoint_every = 200;      // steps (the case's default: one wingbeat)
  TrimOptions trim;
  StabilityOptions stability;
  bool disturbance = false;
  std::string disturbance_type;
  double disturbance_magnitude = 0;
  DisturbanceOptions dist;
  bool linear = true;               // also write the linear prediction of a disturbance run
};

// Reads the [flight], [aero], [kinematics], [initial], [trim], [stability] and [disturbance]
// tables and the insect file they name. Does not call check_all_used() (the command does, after
// every reader has run).
FlightCase read_flight_case(const Case& c);

// The quasi-steady model's keys of an [aero] table (cl, cd, rotational, added_mass, c_rot,
// strips); shared by flight cases and `flapsim inverse` (its blade-element split model).
QuasiSteadyParams read_quasi_steady(const Section& aero);

// True for a case that has a [flight] table (without marking any key as read).
bool is_flight_case(const Case& c, std::string* aero_model = nullptr);

// The insect file for `insect = NAME|PATH`: a path (relative to the case file) or a name looked
// up in <case dir>/../insects/, <case dir>/insects/, ./cases/insects/ and the source tree's
// cases/insects/.
std::filesystem::path find_insect(const Section& flight, const std::filesystem::path& case_dir);
// The source tree's cases/insects/ (the last place find_insect looks).
std::filesystem::path insect_library();

}  // namespace flapsim::flight
