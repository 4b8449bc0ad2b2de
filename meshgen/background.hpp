#pragma once
// Stretched Cartesian background grid (docs/numerics.md §11.6). Frame: axes parallel to the earth
// frame (x forward, y right, z down), origin at the body's centre of mass; the grid only
// translates with it. Unit: the mean chord c.
// Per axis: a uniform core of spacing h0 over the near field [near_lo, near_hi] (the region
// the wing grids sweep), then geometric stretching on each side out to far_distance beyond
// the core. Each axis is stored as a 1-D coordinate array so that a donor lookup is a binary
// search per axis.
#include <array>
#include <string>
#include <vector>

#include "kernels/grid.hpp"

namespace flapsim::meshgen {

struct BackgroundSpec {
  std::array<int, 3> n{97, 97, 97};
  std::array<double, 3> near_lo{-5.5, -5.5, -3.0}, near_hi{5.5, 5.5, 3.0};   // c
  double spacing = 0.3;          // h0 in the near field (c); see outer_cell_size()
  double far_distance = 20.0;    // from the near-field box to the outer boundary (c)
  double max_ratio = 1.25;       // largest allowed neighbouring-spacing ratio
};

struct AxisLayout {
  int core = 0, low = 0, high = 0;   // intervals: uniform core, stretched below and above it
  double h = 0;                      // core spacing (the near-field length over `core`)
  double ratio_low = 1, ratio_high = 1;
};

// The split of n − 1 intervals on axis d; throws std::invalid_argument when it is impossible
// (check() says why in words).
AxisLayout axis_layout(const BackgroundSpec& s, int d);
// Empty when the spec can be built, else what is wrong (for the case reader's messages).
std::string check(const BackgroundSpec& s, int d);

struct Background {
  kernels::GridPoints grid;
  std::array<std::vector<double>, 3> axis;
  std::array<AxisLayout, 3> layout;
};

Background background_grid(const BackgroundSpec& s, std::string name = "background");

}  // namespace flapsim::meshgen
