#pragma once
// Hole cutting and fringes (docs/overset.md, "Hole cutting"): nodes of a block inside another
// block's body (or within the hole margin of its wall) become holes; the nodes next to holes
// and the outer layers of overset faces become receivers.
#include <array>
#include <vector>

#include "flow/block.hpp"
#include "graph/bin_index.hpp"
#include "graph/iblank.hpp"

namespace flapsim::graph {

// Per block, which faces are overset boundaries (their outer `fringe_layers` node layers are
// receivers interpolated from other blocks).
using OversetFaces = std::array<bool, 6>;

// The wall surfaces of every body block, kept in their block frames (built once).
class HoleCutter {
 public:
  using P3 = std::array<double, 3>;
  // The walls are the solid nodes of each face (a wall face, or a wing's planform: the wall
  // sub-face of its sheet, flow::FaceBc::part). margin: holes reach this far out of a wall
  // (block-frame distance).
  HoleCutter(const std::vector<flow::Block>& blocks, double margin);
  // Sets iblank to field or hole on every block at the blocks' current positions.
  void cut(std::vector<flow::Block>& blocks) const;

 private:
  struct Wall {                                   // one wall face of a body block, block frame
    int block = -1;
    std::vector<P3> x, n;                         // wall nodes, unit normals into the fluid
    BinIndex bins;                                // bins of wall nodes
  };
  std::vector<Wall> walls_;
  double margin_ = 0;
  bool inside_body(const Wall& w, const P3& pb) const;
};

// Receivers: non-hole nodes within `layers` index steps (in every direction, diagonals
// included: the viscous cross terms) of a hole, and the outer `layers` of overset faces.
void mark_fringes(flow::Block& b, const OversetFaces& faces, int layers);

}  // namespace flapsim::graph
