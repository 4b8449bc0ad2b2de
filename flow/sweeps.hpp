#pragma once
// Block-level drivers of the kernels for one pseudo-iteration: the unsteady residual R*
// (convection, viscous terms, BDF2 term, source), the spectral radii, the LU-SGS sweeps and the
// update. Parallel over lines/planes with oneTBB inside the caller's task_arena; every result
// is independent of the thread count (fixed partition into chunks, fixed-order reductions).
#include "flow/block.hpp"
#include "kernels/dualtime_K.hpp"

namespace flapsim::flow {

// Implicit pseudo-time operator: LU-SGS with the spectral-radius split (scalar diagonal) or
// with the flux-Jacobian split (4×4 block diagonal), kernels/lusgs_K.hpp.
enum class Implicit { lusgs, block_lusgs };

struct FlowParams {
  double beta = 10.0;        // artificial compressibility
  double re = 100.0;         // Reynolds number
  double kappa = 1.0 / 3.0;  // upwind-biased scheme parameter (1/3: third order)
  double entropy = 0.0;      // entropy fix on the shear eigenvalue
  // Convection's upwinding: 0 the flux-difference splitting's |A|; > 0 the low-dissipation
  // |A| with the normal velocity damped at the flow speed, this the floor of that speed
  // (kernels/flux_fds_K.hpp, docs/numerics.md)
  double low_floor = 0.0;
  double low_scale = 1.0;    // low-dissipation: the momentum rows' explicit dissipation × this (the implicit keeps |A|)
  int upwind_order = 3;      // 3: the κ-scheme; 5: fifth-order upwind-biased where the stencil is real (kernels/flux_fds_K.hpp)
  double cfl = 100.0;        // pseudo-time CFL (LU-SGS diagonal 1 + 1/CFL)
  int chunks = 2;            // LU-SGS sub-domains per block (lagged coupling between them)
  Implicit implicit = Implicit::block_lusgs;
  int sweeps = 1;            // symmetric sweeps per pseudo-iteration (block split; 1: LU-SGS)
  // Block split: the viscous diagonal of D from the residual's face coefficients,
  // ½(a_{m−1} + 2a_m + a_{m+1})/Re per direction, instead of the node's 2a_m/Re (solver.viscous_diagonal = "face")
  bool viscous_face_diagonal = false;
};

// BDF coefficients already divided by Δt; all zero for a steady case.
struct TimeTerm {
  double b0 = 0, b1 = 0, b2 = 0;
};

// R* into b.res and b.r; returns the norms over the solved nodes (J-scaled).
template <class Arch>
kernels::ResNorms residual(Block& b, const FlowParams& prm, const TimeTerm& tt);

// LU-SGS: b.dq from b.res (the sweeps and the closed domain's pressure pin); q, b.res and b.r
// are read, not written. As a map from b.res to b.dq it is linear: the Newton–Krylov
// preconditioner (flow/newton_krylov.cpp).
void lusgs_solve(Block& b, const FlowParams& prm, const TimeTerm& tt);
// LU-SGS: b.dq from b.res; then q += dq on the solved nodes.
void lusgs_update(Block& b, const FlowParams& prm, const TimeTerm& tt);

// Directions that carry no variation (one point, periodic) are skipped by the flux sweeps.
bool direction_active(const Block& b, int d);

}  // namespace flapsim::flow
