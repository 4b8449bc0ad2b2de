#include "flight/simulator.hpp"

#include <cstring>
#include <istream>
#include <limits>
#include <ostream>

#include "common/error.hpp"

namespace flapsim::flight {

Simulator::Simulator(const Insect& ins, AeroModel& aero, SimOptions o) : ins_(ins), aero_(aero), o_(o) {
  if (o_.integrator == Integrator::RK4 && aero_.stateful())
    throw RunError("rk4 needs a stateless aerodynamic model; '" + aero_.name() + "' is time-marching (use heun)");
}

void Simulator::start(double t0, const BodyState& x0) {
  t_ = t0;
  n_ = 0;
  x_ = x0;
  q_.setZero();
  L_ = aero_.start(t0, x0);
}

Simulator::Ext Simulator::ext(const BodyState& x) const {
  Ext y;
  y << pack(x), q_;
  return y;
}

Simulator::Ext Simulator::f(double t, const Ext& y, const Loads& L) const {
  BodyState x = unpack(y.head<13>());
  Load tot = L.total();
  Ext d;
  d << derivative(ins_, t, x, tot), x.C_Eb() * tot.F, euler_angles(x.q).pitch;
  return d;
}

void Simulator::step() {
  const double h = o_.dt, t1 = t_ + h;
  const Ext y0 = ext(x_);
  const Ext k1 = f(t_, y0, L_);
  Ext y1;
  if (o_.integrator == Integrator::RK4) {
    auto at = [&](double t, const Ext& y) { BodyState x = unpack(y.head<13>()); return f(t, y, aero_.evaluate(t, x)); };
    const Ext k2 = at(t_ + 0.5 * h, y0 + 0.5 * h * k1);
    const Ext k3 = at(t_ + 0.5 * h, y0 + 0.5 * h * k2);
    const Ext k4 = at(t1, y0 + h * k3);
    y1 = y0 + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    x_ = unpack(y1.head<13>());
    L_ = aero_.evaluate(t1, x_);
  } else {
    const Ext yp = y0 + h * k1;                                      // predictor
    BodyState xp = unpack(yp.head<13>());
    Loads Lp = aero_.advance({t_, t1, x_, xp});
    y1 = y0 + 0.5 * h * (k1 + f(t1, yp, Lp));                         // corrector
    for (int pass = 1; pass < o_.corrector_passes; ++pass) {
      aero_.reject();
      xp = unpack(y1.head<13>());
      Lp = aero_.advance({t_, t1, x_, xp});
      y1 = y0 + 0.5 * h * (k1 + f(t1, y1, Lp));
    }
    aero_.commit();
    x_ = unpack(y1.head<13>());
    L_ = Lp;
  }
  q_ = y1.tail<4>();
  t_ = t1;
  ++n_;
}

void Simulator::step_prescribed(const std::function<BodyState(double)>& motion) {
  const double t1 = t_ + o_.dt;
  const BodyState x1 = motion(t1);
  Loads L1 = aero_.advance({t_, t1, x_, x1});
  aero_.commit();
  // Trapezoidal quadratures along the prescribed motion.
  const Ext d0 = f(t_, ext(x_), L_), d1 = f(t1, ext(x1), L1);
  q_ += 0.5 * o_.dt * (d0.tail<4>() + d1.tail<4>());
  x_ = x1;
  L_ = L1;
  t_ = t1;
  ++n_;
}

static void put(std::ostream& o, const double* v, std::size_t n) {
  o.write(reinterpret_cast<const char*>(v), std::streamsize(n * sizeof(double)));
}
static void get(std::istream& i, double* v, std::size_t n) {
  i.read(reinterpret_cast<char*>(v), std::streamsize(n * sizeof(double)));
  if (!i) throw RunError("checkpoint is truncated");
}

double Simulator::saved_time(const std::string& blob, std::size_t at) {
  double t = std::numeric_limits<double>::quiet_NaN();   // the head's first field (save below)
  if (blob.size() >= at + sizeof t) std::memcpy(&t, blob.data() + at, sizeof t);
  return t;
}

void Simulator::save(std::ostream& out) const {
  const double head[3] = {t_, double(n_), double(L_.wings.size())};
  put(out, head, 3);
  StateVec y = pack(x_);
  put(out, y.data(), 13);
  put(out, q_.data(), 4);
  auto load = [&](const Load& l) { put(out, l.F.data(), 3); put(out, l.M.data(), 3); };
  load(L_.body);
  for (const auto& w : L_.wings) load(w);
  aero_.save(out);
}

void Simulator::restore(std::istream& in) {
  double head[3];
  get(in, head, 3);
  if (std::size_t(head[2]) != ins_.wings.size()) throw RunError("checkpoint is for an insect with another number of wings");
  t_ = head[0];
  n_ = long(head[1]);
  StateVec y;
  get(in, y.data(), 13);
  x_ = unpack(y);
  x_.q = Quat(y(6), y(7), y(8), y(9));   // as saved (unpack normalises)
  get(in, q_.data(), 4);
  L_.wings.assign(ins_.wings.size(), Load{});
  auto load = [&](Load& l) { get(in, l.F.data(), 3); get(in, l.M.data(), 3); };
  load(L_.body);
  for (auto& w : L_.wings) load(w);
  aero_.restore(in);
}

}  // namespace flapsim::flight
