#pragma once
// Disturbance motions about the periodic hover (Liang & Sun 2013 §2.4 and §3): the initial
// disturbance is blended in smoothly over -ramp T ... 0 along the periodic solution (the body
// follows the orbit plus s(t) δ, s = ½(1 - cos πτ), so a flow solver sees no jump), then the
// insect flies free for a number of wingbeats or until it tumbles (the body's tilt, the angle
// between z_b and the vertical, above a threshold).
#include <functional>
#include <string>
#include <vector>

#include "flight/trim.hpp"

namespace flapsim::flight {

// The eight initial-disturbance types of Liang & Sun §3 with magnitude a (U or rad):
//  headon u = a | lateral v = a | oblique u = v = a/√2 | upward w = a (an upward gust: the insect
//  sinks, w_E > 0) | downward w = -a | pitch θ = a | roll φ = a | pitch-roll φ = θ = a/√2.
State8 disturbance_delta(const std::string& type, double a);
const std::vector<std::string>& disturbance_types();

struct DisturbanceOptions {
  double ramp = 0.1;          // fraction of T
  double wingbeats = 10;
  double tumble = 80 * deg;   // stop when the tilt of z_b from the vertical exceeds this
};

struct DisturbanceResult {
  bool tumbled = false;
  double t_end = 0;           // c/U
};

// A disturbance run's checkpoints (the caller seals and stores them): `save` receives the run's
// state (the time origin, the free steps flown, the simulator with its aerodynamic model's
// state) every `every` free steps, after the last step and on Ctrl-C; with `resume`, a state
// `save` was given, the run continues from it bit for bit (the ramp is behind it).
struct DisturbanceCheckpoints {
  long every = 0;                                   // free steps; 0: after the last step only
  std::function<void(const std::string&)> save;
  const std::string* resume = nullptr;
};
// The time since the end of the ramp (c/U) a checkpoint state holds (NaN if it is short).
double disturbance_checkpoint_time(const std::string& state);

// Flies the disturbance; `sink(t, x, loads)` receives every step from t = -ramp T on. The orbit
// must be the recorded trimmed wingbeat (fly_period(..., record = true)) at the same step. With
// `warm` (a time-marching model: the trim's warm start at -ramp T) the flow continues from it and
// the ramp runs along its path; t counts from the end of the ramp either way. A resumed run
// gives the sink only the steps after its checkpoint.
DisturbanceResult fly_disturbance(const Insect& ins, AeroModel& aero, const SimOptions& o, int steps,
                                  const Period& orbit, const State8& delta, const DisturbanceOptions& d,
                                  const std::function<void(double, const BodyState&, const Loads&)>& sink,
                                  const WarmStart* warm = nullptr, const DisturbanceCheckpoints* ck = nullptr);

}  // namespace flapsim::flight
