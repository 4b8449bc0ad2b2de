#pragma once
// Wall loads of one block (docs/numerics.md §12): pressure and viscous force, moment about a given
// point and the aerodynamic power, integrated node by node over the wall faces with the
// surface vector n dA = ±S^d (earth-frame metrics; + on a low face, − on a high face: into
// the fluid) and trapezoidal weights (½ on the edges of a non-periodic face direction).
// Non-dimensional: force in ρU²c², moment in ρU²c³, power in ρU³c².
#include <array>

#include "flow/block.hpp"

namespace flapsim::flow {

struct Loads {
  std::array<double, 3> force{0, 0, 0}, force_p{0, 0, 0}, force_v{0, 0, 0}, moment{0, 0, 0};
  double power = 0;   // P = −∮ t·u_w dA (rate of work done by the body on the fluid, with sign)
  void add(const Loads& o);
};

// Traction t = σ·n, σ = −p I + (1/Re)(∇u + ∇uᵀ); wall velocity u_w from the block's motion.
// Over the solid nodes of every face: a wall face, or the wall sub-face of a face (a wing's
// planform inside its sheet, FaceBc::part).
Loads wall_loads(const Block& b, double re, const std::array<double, 3>& ref);

}  // namespace flapsim::flow
