// A planar jet leaving a short box (3 jet widths) through an outlet ("outflow") and through a
// far-field face with u∞ = 0, the hover downwash in 2-D (docs/numerics.md, "Outlet"). A free jet
// is at the ambient pressure (thin-shear-layer theory: ∂p/∂y = O(δ/x) across it, so p ≈ p∞ on
// its axis): the far field's characteristic p + λ₋u_n = p∞ instead makes the leaving jet pay
// ≈ |λ₋|u_n of pressure, which holds it back inside the box.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "flow/bc.hpp"
#include "flow/flow_solver.hpp"
#include "meshgen/boxes.hpp"

using namespace flapsim;
using namespace flapsim::flow;

namespace {

// Planar jet of width 1, speed 1 entering at x = 0 (smoothed top hat), Re = 50 on its width.
double jet(double y) { return 0.5 * (1.0 - std::tanh((std::fabs(y) - 0.5) / 0.1)); }

FlowSolver jet_box(double length, const char* exit) {
  meshgen::BoxSpec bs;
  const double h = 0.1;
  bs.n = {int(std::lround(length / h)) + 1, 41, 2};
  bs.lo = {0, -2, 0};
  bs.hi = {length, 2, h};
  std::array<FaceBc, 6> bc;   // i_lo Dirichlet: the jet and a plate around it at p = p∞
  bc[1].type = bc_kind(exit);
  bc[2].type = bc[3].type = bc_kind("farfield");
  bc[4].type = bc[5].type = bc_kind("periodic");
  FlowParams prm;
  prm.re = 20;
  FlowSolver s(make_block(meshgen::box(bs, "jet"), bc, "jet"), prm, FarState{}, PrescribedMotion{}, 2);
  s.set_field([](double x, double y, double) { return std::array<double, 4>{0, x < 1e-9 ? jet(y) : 0.0, 0, 0}; });
  PseudoControl pc;
  pc.max_iterations = 3000;
  pc.tolerance = 1e-8;
  pc.tol_div = 1e-6;
  EXPECT_TRUE(s.solve_steady(pc).converged) << exit << ", length " << length;
  return s;
}

}  // namespace

TEST(OutflowVerify, JetLeavesAShortBoxAtAmbientPressureThroughTheOutletNotThroughTheFarField) {
  // Figures on the jet axis at x = 2.5 (interior, half a width before the exit), in units of the
  // inlet dynamic pressure ½U² and speed U. Measured (h = 0.1, Re = 20): outlet p = −0.023,
  // u = 0.67; far field p = 0.72, u = 0.34 (on the exit plane itself: 0 and 0.64 against 0.92 and 0.15) (docs/numerics.md, "Outlet").
  FlowSolver far = jet_box(3.0, "farfield"), out = jet_box(3.0, "outflow");
  auto axis = [](const FlowSolver& s, int c) { const Block& b = s.block(); return b.q[c][b.L.at(25, 20, 0)]; };
  std::printf("x = 2.5 on the axis: outflow p/(U^2/2) %.4f u/U %.4f | farfield p/(U^2/2) %.4f u/U %.4f\n", axis(out, 0) / 0.5, axis(out, 1),
              axis(far, 0) / 0.5, axis(far, 1));
  // Ambient within 5 % of ½U² (the jet's own pressure defect at Re = 20 is below that); the far
  // field's back-pressure is an order of magnitude larger, and it slows the jet.
  EXPECT_LT(std::fabs(axis(out, 0)) / 0.5, 0.05);
  EXPECT_GT(axis(far, 0) / 0.5, 0.5);
  EXPECT_GT(axis(out, 1), axis(far, 1));
}
