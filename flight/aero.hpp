#pragma once
// The aerodynamic-model interface between the flight layer and whatever computes the air loads.
//
// Two ways to use a model:
//  * stateless evaluation, evaluate(t, state): the loads at one instant for one body state
//    (quasi-steady models; any integrator may call it at any stage);
//  * the stepping protocol of a stateful, time-marching model (the CFD bridge):
//      start(t0, x0)        set the flow up at t0 and return the loads there;
//      advance(path)        march the flow from the committed time path.t0 to path.t1 while the
//                           body follows `path` (the predicted body motion over the step; the
//                           wing motion relative to the body is the insect's prescribed motion,
//                           see wing_frames()), and return the loads at path.t1;
//      commit()             accept the step just advanced;
//      reject()             discard it (the next advance starts again from path.t0, e.g. for a
//                           corrector pass with the corrected motion);
//      save()/restore()     the model's own state for checkpoints.
//    The Euler predictor-corrector of Liang & Sun uses this: predict x(t_{n+1}), advance the flow
//    along the predicted path, correct, commit (or reject and advance again).
// Loads are per wing plus body, about the body CM O, in body axes, as force and moment
// coefficients (0.5ρU²S, 0.5ρU²Sc) — see eom.hpp Load.
#include <iosfwd>
#include <string>

#include "flight/eom.hpp"

namespace flapsim::flight {

// The body motion over one step: linear in velocity, rate and position, spherical-linear in
// attitude, between two states.
struct BodyPath {
  double t0 = 0, t1 = 0;
  BodyState x0, x1;
  BodyState at(double t) const;
};

class AeroModel {
 public:
  virtual ~AeroModel() = default;
  virtual std::string name() const = 0;
  virtual bool stateful() const = 0;
  // Stateless models only (a stateful model throws RunError).
  virtual Loads evaluate(double t, const BodyState& x) = 0;
  // Stepping protocol.
  virtual Loads start(double t0, const BodyState& x0) = 0;
  virtual Loads advance(const BodyPath& path) = 0;
  virtual void commit() = 0;
  virtual void reject() = 0;
  virtual void save(std::ostream& out) const = 0;
  virtual void restore(std::istream& in) = 0;
  // What the last committed step cost the model's inner solve: its iterations summed over every
  // advance of the step, rejected ones included (the CFD bridge: pseudo-iterations of the
  // predictor and the corrector). -1: the model has no inner iteration.
  virtual long step_iterations() const { return -1; }
};

// A stateless model gets the stepping protocol for free: advance() evaluates at the end of the
// path; there is no state to commit, reject, save or restore.
class StatelessAeroModel : public AeroModel {
 public:
  bool stateful() const override { return false; }
  Loads start(double t0, const BodyState& x0) override { return evaluate(t0, x0); }
  Loads advance(const BodyPath& p) override { return evaluate(p.t1, p.x1); }
  void commit() override {}
  void reject() override {}
  void save(std::ostream&) const override {}
  void restore(std::istream&) override {}
};

// No air (conservation tests, vacuum drops).
class NoAero : public StatelessAeroModel {
 public:
  explicit NoAero(std::size_t nwings) : n_(nwings) {}
  std::string name() const override { return "none"; }
  Loads evaluate(double, const BodyState&) override { Loads l; l.wings.resize(n_); return l; }
 private:
  std::size_t n_;
};

}  // namespace flapsim::flight
