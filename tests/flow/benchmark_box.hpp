#pragma once
// The block of the pseudo-iteration benchmarks (bench/pseudo_iteration_bench.cpp): a curved,
// clustered box with far field on four faces, a wall at j = 0 and a sliding wall at j = n (u = 1),
// and its far-field state.
#include <array>
#include <string>

#include "flow/bc.hpp"
#include "flow/block.hpp"
#include "meshgen/boxes.hpp"

namespace flapsim::tests {

inline flow::Block benchmark_box(std::array<int, 3> n, const std::string& name) {
  meshgen::BoxSpec bs;
  bs.n = n;
  bs.cluster = {0.5, 0.5, 0.5};
  bs.wave = 0.04;
  std::array<flow::FaceBc, 6> bc;
  for (auto& f : bc) f.type = flow::bc_kind("farfield");
  bc[2].type = flow::bc_kind("wall");
  bc[3].type = flow::bc_kind("wall");
  bc[3].slip = {1, 0, 0};
  return flow::make_block(meshgen::box(bs, name), bc, name);
}

inline flow::FarState benchmark_far() {
  flow::FarState far;
  far.u = {0.2, 0.0, 0.1};
  return far;
}

}  // namespace flapsim::tests
