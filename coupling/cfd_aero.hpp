#pragma once
// The flow solver as flight/'s aerodynamic model (docs/coupling.md, "The CFD aerodynamic
// model"): a stateful AeroModel on the stepping protocol. It owns the insect's multi-block flow
// solver; the wing grids follow the body along the path the integrator predicts (body × wing
// kinematics), the background translates with the body origin. advance() marches the flow one
// physical step along the path; reject() puts the flow back where the last commit left it, so the
// Euler predictor-corrector of Liang & Sun (2013, ESM §S3.1) can re-run the step along the
// corrected path; save()/restore() carry the flow in the flight checkpoint.
#include <iosfwd>
#include <memory>
#include <vector>

#include "common/case.hpp"
#include "coupling/hover_run.hpp"
#include "flight/aero.hpp"
#include "graph/multiblock.hpp"

namespace flapsim::coupling {

class CfdAero : public flight::AeroModel {
 public:
  // From a CFD flight case (aero.model = "cfd"): its [mesh], [flow], [solver], [overset], [bc]
  // tables as the hover runs read them (read_hover_case). The wings follow `kinematics` (the
  // flight layer's insect, whose α_d, α_u, φ̄ a trim changes; it must outlive the model), or the
  // case's own insect when null.
  CfdAero(Case& c, int threads, const flight::Insect* kinematics = nullptr);
  ~CfdAero() override;
  std::string name() const override { return "cfd"; }
  bool stateful() const override { return true; }
  flight::Loads evaluate(double t, const flight::BodyState& x) override;   // RunError: stateful
  flight::Loads start(double t0, const flight::BodyState& x0) override;
  flight::Loads advance(const flight::BodyPath& path) override;
  void commit() override;
  void reject() override;
  void save(std::ostream& out) const override;
  void restore(std::istream& in) override;
  long step_iterations() const override { return step_iterations_; }

  const graph::MultiBlockSolver& solver() const { return *s_; }
  const flow::PseudoReport& last_report() const { return report_; }

 private:
  struct Path;        // the body's path over the current step, shared with the motion laws
  struct Levels;      // the flow at the last commit
  std::shared_ptr<Path> path_;
  HoverCase hc_;
  std::unique_ptr<graph::MultiBlockSolver> s_;
  std::unique_ptr<Levels> committed_;
  flow::PseudoReport report_;
  long pending_iterations_ = 0, step_iterations_ = 0;   // since the last commit; of the step it committed
  flight::Loads loads() const;
  void keep();      // committed_ = the flow now
  void put_back();  // the flow = committed_
};

}  // namespace flapsim::coupling
