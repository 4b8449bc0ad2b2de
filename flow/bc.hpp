#pragma once
// Boundary conditions applied after every pseudo-iteration (explicit, numerics.md §9), each face
// by its row of the table in bc.cpp (flow/bc_kind.hpp): moving no-slip walls with the wall
// pressure from the normal momentum equation, characteristic far field (with the grid velocity
// of a moving far-field face), symmetry, axis (ring means at collapsed pole lines); then the
// ghost layers (periodic copies, mirror images).
#include <array>

#include "flow/block.hpp"
#include "flow/sweeps.hpp"

namespace flapsim::flow {

struct FarState {
  double p = 0.0;
  std::array<double, 3> u{0, 0, 0};
};

void apply_bcs(Block& b, const FlowParams& prm, const FarState& far);

}  // namespace flapsim::flow
