#pragma once
// The periodic hover solution by shooting (Liang & Sun ESM §S3.2-S3.4; docs/flight.md §6).
//
// Unknowns z = (u0, w0, q0, θ0, α_d, α_u, φ̄). Residual, one wingbeat flown from z:
//   R = [u(T)-u0, w(T)-w0, q(T)-q0, θ(T)-θ0,  Δx_E/T, Δz_E/T,  mean θ]
// i.e. a periodic longitudinal state, no mean horizontal or vertical drift, and the mean pitch
// at the reference attitude (x_b horizontal at the mean hover attitude; "zero mean pitch rate"
// is implied by θ(T) = θ0). Newton with a finite-difference Jacobian, Broyden rank-one updates,
// a backtracking line search, and a fresh Jacobian when Broyden stalls. A tethered trim of
// (α_d, α_u, φ̄) against the cycle-mean loads gives the start.
// Then the monodromy matrix of the 8 states (u, v, w, p, q, r, φ, θ) by central differences
// and its eigenvalues, the Floquet multipliers (Wu & Sun 2012).
#include <complex>
#include <string>
#include <vector>

#include "flight/simulator.hpp"

namespace flapsim::flight {

// One wingbeat from x0 at t = 0: the end state, the drift and the mean pitch; optionally every
// step's state and loads.
struct Period {
  BodyState x1;
  Vec3 impulse_E;        // ∫ C_Eb F_A dt
  double mean_pitch = 0;
  std::vector<double> t;
  std::vector<BodyState> x;
  std::vector<Loads> loads;
};
Period fly_period(const Insect& ins, AeroModel& aero, const SimOptions& o, int steps, const BodyState& x0,
                  bool record = false);

using State8 = Eigen::Matrix<double, 8, 1>;   // (u, v, w, p, q, r, φ, θ)

// The smooth blend of a ramp of n steps at step i: ½(1 - cos πi/n), 0 → 1 (1 when n = 0).
double ramp_weight(int i, int n);

// x with its (u, v, w, p, q, r, φ, θ) moved by d (yaw and position kept).
BodyState shifted(const BodyState& x, const State8& d);

// Where a time-marching model's flight continues from (the CFD trim's warm start, docs/flight.md
// §6.5): the simulator's checkpoint (the flow included) a few steps before the end of a flown
// wingbeat, and the body states over those steps (path[0] at the checkpoint, path.back() at the
// wingbeat's end).
struct WarmStart {
  std::string sim;
  std::vector<BodyState> path;
  Insect::Trim kin{0, 0, 0};   // the α_d, α_u, φ̄ the wingbeat was flown with
  bool empty() const { return sim.empty(); }
  void save(const Simulator& s);   // sim = s's checkpoint
  void restore(Simulator& s) const;   // s back at the checkpoint
};

// Holds the body at `hold` for `wingbeats` from rest (the flow's spin-up) and returns the warm
// start `ramp_steps` before their end.
WarmStart spin_up(const Insect& ins, AeroModel& aero, const SimOptions& o, int steps, const BodyState& hold,
                  int wingbeats, int ramp_steps);

// Continues from `w`: over its steps the body follows w.path plus s(t) (state8(target) -
// state8(w.path.back())), s = ½(1 - cos πτ) rising from 0 to 1 (a flow solver sees no jump), so it
// reaches target's velocities, rates and attitude when the wingbeat ends; over the same steps the
// kinematics blend from w.kin to ins's own (α_d, α_u, φ̄ by the same s(t): the wing grids do not
// jump); then one free wingbeat, recorded (the returned Period; its quadratures start at the
// wingbeat's start). `w` becomes that wingbeat's own end, so evaluations chain.
Period fly_warm(Insect& ins, AeroModel& aero, const SimOptions& o, int steps, WarmStart& w, const BodyState& target);

// What each residual component is divided by: its change in one wingbeat from a mean force of
// the weight (u, w: gT; drifts: gT/2) or a mean moment of weight × c (q: m g T / I_yy; θ(T) - θ0:
// half that times T), so max |R| is the imbalance as a fraction of the weight, the same for every
// insect (the dronefly's gT is a tenth of the hawkmoth's); the mean pitch in degrees.
Eigen::Matrix<double, 7, 1> residual_scale(const Insect& ins);

struct TrimOptions {
  double tolerance = 1e-10;     // max |R_i| (scaled by residual_scale)
  int max_iterations = 40;
  double fd_step = 1e-6;        // finite-difference step (U, U/c, rad)
  bool tethered_start = true;
  // Start the shooting from this state (u, w, q, θ of it) instead of rest, e.g. a trimmed.toml's
  // [initial] (then the tethered start is skipped).
  bool seeded = false;
  BodyState seed;
  // Time-marching (stateful) models only: the Jacobian comes from this stateless model and is
  // updated by Broyden; the flow spins up tethered for `spin_up` wingbeats, every evaluation
  // ramps over `ramp` T from the previous one's end into its initial state, the Newton step is
  // capped at `max_step` (velocities U, rate U/c, angles rad).
  AeroModel* jacobian = nullptr;
  int spin_up = 2;
  double ramp = 0.1;
  double max_step = 3 * deg;
};

struct TrimResult {
  Insect::Trim kin;             // α_d, α_u, φ̄ (rad)
  BodyState x0;                 // trimmed state at t = 0
  bool converged = false;
  int iterations = 0;           // Newton/Broyden iterations
  int periods = 0;              // wingbeats flown in all
  double residual = 0;          // max |R_i| at the end (R scaled by residual_scale)
  std::vector<double> history;  // max |R_i| per iteration
  Period orbit;                 // the trimmed wingbeat, recorded
  Eigen::MatrixXd monodromy;    // ∂X(T)/∂X(0), X = (u, v, w, p, q, r, φ, θ)
  Eigen::VectorXcd multipliers;
  // Time-marching models: every iterate z = (u0, w0, q0, θ0, α_d, α_u, φ̄) and its residual, and
  // the warm start at the end of the trimmed wingbeat (a disturbance run ramps from it).
  std::vector<Eigen::Matrix<double, 7, 1>> iterates, residuals;
  WarmStart warm;
};

// Trims `ins` in place (its Liang & Sun laws get the trimmed α_d, α_u, φ̄). Needs at least one
// wing with the Liang & Sun law. Returns converged = false (with the history) if it fails.
// A stateless model: Newton with a finite-difference Jacobian, from a tethered start, then the
// Floquet multipliers. A time-marching model (the flow solver): Broyden from the Jacobian of
// to.jacobian, one warm-started wingbeat per evaluation, no Floquet analysis (16 more wingbeats).
TrimResult trim(Insect& ins, AeroModel& aero, const SimOptions& o, int steps, const TrimOptions& to);

// Monodromy matrix of the 8 states about the orbit starting at x0 (central differences).
Eigen::MatrixXd monodromy(const Insect& ins, AeroModel& aero, const SimOptions& o, int steps, const BodyState& x0,
                          double delta);

// The same for a time-marching model, about the orbit a converged trim_warm left: every column
// one wingbeat from (a copy of) the trim's warm start w with the start state x0 moved by δ along
// one state, forward differences against the undisplaced wingbeat from the same warm start
// (9 wingbeats; δ must stand above the flow's pseudo-time noise: 1e-2 U, U/c or rad for CFD).
Eigen::MatrixXd monodromy_warm(Insect& ins, AeroModel& aero, const SimOptions& o, int steps, const WarmStart& w,
                               const BodyState& x0, double delta);

// The 8 states (u, v, w, p, q, r, φ, θ) of a body state and back (ψ = 0, position at the origin).
Eigen::Matrix<double, 8, 1> state8(const BodyState& x);
BodyState from_state8(const Eigen::Matrix<double, 8, 1>& s);

}  // namespace flapsim::flight
