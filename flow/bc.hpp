#pragma once
// Boundary conditions applied after every pseudo-iteration (explicit, numerics.md §9), each face
// by its row of the table in bc.cpp (flow/bc_kind.hpp; the kinds and what each sets are listed
// there and in docs/numerics.md, "Boundary conditions"); then the ghost layers.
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
