#pragma once
// The overset exchange (docs/overset.md, "Exchange"): per ordered pair of blocks, the
// receivers and their donor cells packed for the trilinear interpolation kernel
// (kernels/interp_K.hpp), run every pseudo-iteration.
#include <array>
#include <cstdint>
#include <vector>

#include "flow/block.hpp"
#include "graph/donor_search.hpp"

namespace flapsim::graph {

// One donor block -> one receiver block: everything the exchange needs, packed for the kernel.
struct DonorList {
  int donor = -1, receiver = -1;
  std::vector<long> recv;                        // receiver storage index
  std::vector<std::int64_t> base;                // donor cell base storage index
  std::array<kernels::aligned_vector, 8> w;      // trilinear weights, w[m][r]
  std::array<kernels::aligned_vector, 4> buf;    // interpolated p u v w, packed
  std::size_t size() const { return recv.size(); }
  void clear();
  void add(long r, const flow::Block& donor_block, const Donor& d);
};

// The exchange of one link in two halves: gather interpolates the donor's q into l.buf (the
// SIMD kernel; reads only the donor), scatter writes l.buf into the receivers' q.
void gather(DonorList& l, const std::vector<flow::Block>& blocks);
void scatter(const DonorList& l, std::vector<flow::Block>& blocks);

}  // namespace flapsim::graph
