#include "flight/disturbance.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "common/error.hpp"
#include "common/progress.hpp"

namespace flapsim::flight {

const std::vector<std::string>& disturbance_types() {
  static const std::vector<std::string> t{"headon", "lateral", "oblique", "upward", "downward", "pitch", "roll", "pitch-roll"};
  return t;
}

State8 disturbance_delta(const std::string& type, double a) {
  State8 d = State8::Zero();
  const double h = a / std::sqrt(2.0);
  if (type == "headon") d(0) = a;
  else if (type == "lateral") d(1) = a;
  else if (type == "oblique") d(0) = d(1) = h;
  else if (type == "upward") d(2) = a;
  else if (type == "downward") d(2) = -a;
  else if (type == "pitch") d(7) = a;
  else if (type == "roll") d(6) = a;
  else if (type == "pitch-roll") d(6) = d(7) = h;
  return d;
}

namespace {
// A checkpoint state's head: the simulator's time at the end of the ramp (the sink's t = 0) and
// the free steps flown; Simulator::save follows. NaN and −1 when the state is shorter.
struct Head {
  double origin = std::numeric_limits<double>::quiet_NaN();
  long n = -1;
};
constexpr std::size_t kHeadBytes = sizeof(double) + sizeof(long);
Head read_head(const std::string& state) {
  Head h;
  if (state.size() >= kHeadBytes) {
    std::memcpy(&h.origin, state.data(), sizeof h.origin);
    std::memcpy(&h.n, state.data() + sizeof h.origin, sizeof h.n);
  }
  return h;
}
}  // namespace

double disturbance_checkpoint_time(const std::string& state) {
  return Simulator::saved_time(state, kHeadBytes) - read_head(state).origin;
}

DisturbanceResult fly_disturbance(const Insect& ins, AeroModel& aero, const SimOptions& o, int steps,
                                  const Period& orbit, const State8& delta, const DisturbanceOptions& d,
                                  const std::function<void(double, const BodyState&, const Loads&)>& sink,
                                  const WarmStart* warm, const DisturbanceCheckpoints* ck) {
  SimOptions so = o;
  so.dt = ins.T / steps;
  Simulator sim(ins, aero, so);
  const int nr = warm ? int(warm->path.size()) - 1 : int(std::lround(d.ramp * steps));
  double origin = 0;   // the simulator's time at the end of the ramp: the sink's t = 0
  long n = 0;          // free steps flown
  if (ck && ck->resume) {
    const Head h = read_head(*ck->resume);
    if (!std::isfinite(h.origin) || h.n < 0) throw RunError("disturbance checkpoint: a truncated or corrupt head");
    origin = h.origin;
    n = h.n;
    std::istringstream in(*ck->resume, std::ios::binary);
    in.seekg(std::streamoff(kHeadBytes));
    try {
      sim.restore(in);
    } catch (const RunError& e) {
      throw RunError(std::string("disturbance checkpoint: ") + e.what());
    }
    if (in.peek() != std::char_traits<char>::eof()) throw RunError("disturbance checkpoint: bytes past the simulator's state");
  } else if (warm) {
    // The flow of the trimmed orbit at -ramp T; the path from there to t = 0 plus s(t) of the
    // disturbance and of what the path misses the orbit's start by.
    warm->restore(sim);
    const State8 dd = delta + state8(orbit.x.front()) - state8(warm->path.back());
    sink(-nr * so.dt, sim.state(), sim.loads());
    for (int i = 1; i <= nr; ++i) {
      const BodyState xi = shifted(warm->path[std::size_t(i)], ramp_weight(i, nr) * dd);
      sim.step_prescribed([&](double) { return xi; });
      sink((i - nr) * so.dt, sim.state(), sim.loads());
    }
    origin = sim.t();
  } else {
    // The periodic solution at step k (any integer), position continued with the orbit's drift.
    auto on_orbit = [&](long k) {
      long n = ((k % steps) + steps) % steps;
      BodyState x = orbit.x[std::size_t(n)];
      x.x += double((k - n) / steps) * (orbit.x.back().x - orbit.x.front().x);
      return x;
    };
    sim.start(-nr * so.dt, shifted(on_orbit(-nr), ramp_weight(0, nr) * delta));
    sink(sim.t(), sim.state(), sim.loads());
    for (int i = 1; i <= nr; ++i) {
      const BodyState xi = shifted(on_orbit(i - nr), ramp_weight(i, nr) * delta);
      sim.step_prescribed([&](double) { return xi; });
      sink(sim.t(), sim.state(), sim.loads());
    }
  }
  auto checkpoint = [&] {
    if (!ck || !ck->save || !pack(sim.state()).allFinite()) return;   // keep the last good one
    std::ostringstream out(std::ios::binary);
    out.write(reinterpret_cast<const char*>(&origin), sizeof origin);
    out.write(reinterpret_cast<const char*>(&n), sizeof n);
    sim.save(out);
    ck->save(out.str());
  };
  DisturbanceResult r;
  const long total = std::lround(d.wingbeats * steps);
  Progress prog("disturbance");
  prog.count_from(double(n));
  r.tumbled = sim.state().tilt() > d.tumble;   // a resumed run that had tumbled flies no further
  while (!r.tumbled && n < total) {
    sim.step();
    ++n;
    sink(sim.t() - origin, sim.state(), sim.loads());
    prog.update(double(n), double(total), "t/T " + std::to_string((sim.t() - origin) / ins.T));
    if (sim.state().tilt() > d.tumble || !pack(sim.state()).allFinite()) {
      r.tumbled = true;
      break;
    }
    if (interrupt_requested()) break;
    if (ck && ck->every > 0 && n % ck->every == 0 && n < total) checkpoint();
  }
  checkpoint();
  r.t_end = sim.t() - origin;
  return r;
}

}  // namespace flapsim::flight
