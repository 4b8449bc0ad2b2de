#pragma once
// Grid quality of one structured block (the figures of grids/quality.json).
// Jacobians are in index space. The cell Jacobian is det ∂(x,y,z)/∂(i,j,k) of the trilinear
// map at the cell centre (the four edges in each index direction averaged): the cell volume.
// Corner Jacobians e_i·(e_j × e_k) (the three cell edges leaving a corner in +i, +j, +k) are
// checked too: they must not be negative, and are zero only where the topology forces it -
// at the end of a collapsed sheet (the wall folds back by 180°) and on a polar axis.
#include <array>
#include <optional>
#include <vector>

#include "kernels/grid.hpp"

namespace flapsim::meshgen {

// The wall of a block: the j = 0 face for k0 <= k <= k1 (all i). Wing grids continue past root
// and tip with a collapsed sheet, which is not wall; the sphere's wall is the whole j = 0 face.
struct WallFace {
  int k0 = 0, k1 = -1;          // k1 < k0: no wall
  bool periodic_i = false;      // i = 0 and i = ni − 1 coincide (O-grid cut)
};

struct WallNode {
  int i, k;
  double nonorthogonality_deg;  // angle between the first j-line and the surface normal
  double first_layer;           // |r(i,1,k) − r(i,0,k)|
};

// Per wall node (i = 0 .. ni − 2 when periodic, else all i; k0 <= k <= k1). The surface
// normal is r_i × r_k by central differences (one-sided at block edges); nodes where it
// vanishes (a collapsed axis) are left out.
std::vector<WallNode> wall_nodes(const kernels::GridPoints& g, const WallFace& wall);

struct Stats { double min = 0, mean = 0, max = 0; };

struct Quality {
  std::array<int, 3> dims{};
  long cells = 0;
  double min_jacobian = 0, max_jacobian = 0;   // cell Jacobians (see above)
  long nonpositive_cells = 0;                  // cells whose Jacobian is <= 0
  long negative_corners = 0;                   // corner Jacobians < 0 (a folded cell)
  double max_skew_deg = 0;                     // largest |90° − angle| between edges at a
                                               // corner (corners degenerate by topology skipped)
  std::optional<Stats> wall_nonorthogonality_deg, wall_first_layer;   // empty without a wall
  std::array<double, 3> max_stretching_ratio{};  // max(h_{n+1}/h_n, h_n/h_{n+1}) per direction
};

// The figures behind Quality's extremes, per cell and per point, for the grid files
// (i fastest): the cell Jacobian, the cell's largest corner skew |90° − angle| (0 where every
// corner is degenerate by topology), and at each point the stretching ratio of the two
// spacings meeting there along i, j and k (1 at a line's ends, across the cut when periodic).
struct QualityFields {
  std::vector<double> jacobian, skew_deg;   // (ni−1)(nj−1)(nk−1)
  std::vector<double> stretching;           // 3 per point
};

Quality measure(const kernels::GridPoints& g, const WallFace& wall = {}, QualityFields* fields = nullptr);

// Mean spacing in the outermost j layer: the cube root of the cell volumes of the cells
// touching j = nj − 1 (the cell size a background grid has to match there).
double outer_cell_size(const kernels::GridPoints& g);

}  // namespace flapsim::meshgen
