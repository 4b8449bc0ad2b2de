#include "graph/exchange.hpp"

#include "kernels/interp_K.hpp"

namespace flapsim::graph {

void DonorList::clear() {
  recv.clear();
  base.clear();
  for (auto& a : w) a.clear();
}

void DonorList::add(long r, const flow::Block& donor_block, const Donor& d) {
  double wt[8];
  kernels::trilinear_weights(d.s, wt);
  recv.push_back(r);
  base.push_back(donor_block.L.at(d.i, d.j, d.k));
  for (int m = 0; m < 8; ++m) w[std::size_t(m)].push_back(wt[m]);
}

void gather(DonorList& l, const std::vector<flow::Block>& blocks) {
  const std::size_t n = l.size();
  if (n == 0) return;
  const flow::Block& D = blocks[std::size_t(l.donor)];
  for (auto& a : l.buf) a.resize(n);
  const double* src[4] = {D.q[0], D.q[1], D.q[2], D.q[3]};
  const double* w[8];
  for (int m = 0; m < 8; ++m) w[m] = l.w[std::size_t(m)].data();
  double* out[4] = {l.buf[0].data(), l.buf[1].data(), l.buf[2].data(), l.buf[3].data()};
  long corner[8];
  kernels::cell_corners(D.L.ld, D.L.sk, corner);
  kernels::interp_trilinear(kernels::arch{}, src, corner, l.base.data(), w, out, n);
}

void scatter(const DonorList& l, std::vector<flow::Block>& blocks) {
  const std::size_t n = l.size();
  if (n == 0) return;
  flow::Block& R = blocks[std::size_t(l.receiver)];
  for (int c = 0; c < 4; ++c) {
    double* q = R.q[c];
    const double* v = l.buf[std::size_t(c)].data();
    for (std::size_t r = 0; r < n; ++r) q[l.recv[r]] = v[r];
  }
}

}  // namespace flapsim::graph
