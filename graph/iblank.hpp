#pragma once
// Block::iblank marks every node of an overset block (docs/overset.md): 1 field (solved),
// 0 hole (inside a body or its margin), -1 receiver (interpolated from a donor cell of another
// block). Only field nodes are updated.
namespace flapsim::graph {

inline constexpr signed char ib_hole = 0, ib_field = 1, ib_receiver = -1;

}  // namespace flapsim::graph
