#include "graph/connectivity.hpp"

#include <algorithm>
#include <sstream>

#include <tbb/parallel_for.h>

#include "common/error.hpp"
#include "flow/locate.hpp"

namespace flapsim::graph {

using kernels::Layout;
using P3 = std::array<double, 3>;

namespace {
P3 node(const kernels::FieldSet& x, long o) { return {x[0][o], x[1][o], x[2][o]}; }

flow::CellHit cell_hit(const Donor& d) {
  flow::CellHit h;
  h.found = true; h.i = d.i; h.j = d.j; h.k = d.k;
  for (int c = 0; c < 3; ++c) h.s[c] = d.s[c];
  return h;
}

// Receivers of a block, storage indices ascending.
std::vector<long> receivers_of(const flow::Block& b) {
  const Layout& L = b.L;
  std::vector<long> recv;
  for (int k = 0; k < L.nk; ++k)
    for (int j = 0; j < L.nj; ++j)
      for (int i = 0; i < L.ni; ++i)
        if (b.iblank[std::size_t(L.at(i, j, k))] == ib_receiver) recv.push_back(L.at(i, j, k));
  return recv;
}
}  // namespace

Connectivity::Connectivity(const std::vector<flow::Block>& blocks, std::vector<OversetFaces> faces, OversetOptions opt)
    : faces_(std::move(faces)), opt_(opt), holes_(blocks, opt.hole_margin) {
  const int nb = int(blocks.size());
  faces_.resize(std::size_t(nb), OversetFaces{});
  for (const auto& b : blocks) search_.push_back(std::make_unique<DonorSearch>(b));
  for (int d = 0; d < nb; ++d)
    for (int r = 0; r < nb; ++r)
      if (d != r) {
        DonorList l;
        l.donor = d;
        l.receiver = r;
        links_.push_back(std::move(l));
      }
  recv_.resize(std::size_t(nb));
  donors_.resize(std::size_t(nb));
  hints_.resize(std::size_t(nb));
  prev_iblank_.resize(std::size_t(nb));
}

int Connectivity::link_index(int donor, int receiver) const {
  const int nb = int(recv_.size());
  return donor * (nb - 1) + (receiver < donor ? receiver : receiver - 1);
}

Donor Connectivity::best_donor(const std::vector<flow::Block>& blocks, int self, long o, const Donor* hints, int first, bool fallback,
                               Donor* located) const {
  const P3 p = node(blocks[std::size_t(self)].x, o);
  Donor best;
  const int nb = int(blocks.size());
  for (int t = -1; t < nb; ++t) {
    const int d = t < 0 ? first : t;
    if (d < 0 || d == self || (t >= 0 && d == first)) continue;
    Donor c = search_[std::size_t(d)]->find(blocks[std::size_t(d)], d, p, hints ? &hints[d] : nullptr, fallback, &best,
                                            located ? &located[d] : nullptr);
    if (c.found && better(c, best)) best = c;
  }
  return best;
}

bool Connectivity::sample(const std::vector<flow::Block>& blocks, const P3& p, double q[4]) const {
  Donor best;
  for (int d = 0; d < int(blocks.size()); ++d) {
    Donor c = search_[std::size_t(d)]->find(blocks[std::size_t(d)], d, p, nullptr, false, &best);
    if (c.found && better(c, best)) best = c;
  }
  if (!best.found) return false;
  const flow::Block& D = blocks[std::size_t(best.block)];
  const flow::CellHit h = cell_hit(best);
  for (int c = 0; c < 4; ++c) q[c] = flow::interpolate(D.L, D.q[c], h);
  return true;
}

void Connectivity::search_donors(std::vector<flow::Block>& blocks) {
  const int nb = int(blocks.size());
  stats_.orphans = stats_.chained = stats_.receivers = 0;
  stats_.orphan_notes.clear();
  for (auto& l : links_) l.clear();
  for (int bi = 0; bi < int(blocks.size()); ++bi) {
    const flow::Block& b = blocks[std::size_t(bi)];
    std::vector<long> recv = receivers_of(b);
    std::vector<Donor> don(recv.size());
    std::vector<Donor> hint(recv.size() * std::size_t(nb));
    std::vector<char> orphan(recv.size(), 0);
    const auto& prev_r = recv_[std::size_t(bi)];
    const auto& prev_d = donors_[std::size_t(bi)];
    const auto& prev_h = hints_[std::size_t(bi)];
    tbb::parallel_for(std::size_t(0), recv.size(), [&](std::size_t t) {
      Donor* h = &hint[t * std::size_t(nb)];
      int first = -1;   // the block that gave the last donor: most likely the best again
      auto it = std::lower_bound(prev_r.begin(), prev_r.end(), recv[t]);
      if (it != prev_r.end() && *it == recv[t]) {
        const std::size_t u = std::size_t(it - prev_r.begin());
        std::copy_n(&prev_h[u * std::size_t(nb)], nb, h);
        first = prev_d[u].block;
      }
      don[t] = best_donor(blocks, bi, recv[t], h, first, false, h);
      if (!don[t].found) {
        orphan[t] = 1;
        don[t] = best_donor(blocks, bi, recv[t], h, first, true, nullptr);
      }
    });
    for (std::size_t t = 0; t < recv.size(); ++t) {
      const long o = recv[t];
      if (orphan[t]) note_orphan(b, o, don[t]);
      if (don[t].quality == 1) ++stats_.chained;
      const Donor& d = don[t];
      links_[std::size_t(link_index(d.block, bi))].add(o, blocks[std::size_t(d.block)], d);
    }
    stats_.receivers += long(recv.size());
    recv_[std::size_t(bi)] = std::move(recv);
    donors_[std::size_t(bi)] = std::move(don);
    hints_[std::size_t(bi)] = std::move(hint);
  }
}

// An orphan (no valid donor cell: the nearest cell, clamped) is counted and the first few
// noted; none at all, or more than max_orphans, is a RunError naming the node.
void Connectivity::note_orphan(const flow::Block& b, long o, const Donor& d) {
  const Layout& L = b.L;
  ++stats_.orphans;
  long rel = o - L.origin;
  int k = int(rel / L.sk), j = int((rel - k * L.sk) / L.ld), i = int(rel - k * L.sk - j * L.ld);
  std::ostringstream m;
  m << "block " << b.name << ", node (" << i << ", " << j << ", " << k << ") at (" << b.x[0][o] << ", " << b.x[1][o] << ", "
    << b.x[2][o] << ")";
  if (!d.found) throw RunError("overset: no donor cell in any block for " + m.str() + " (does the block overlap the others?)");
  if (stats_.orphan_notes.size() < 5) stats_.orphan_notes.push_back(m.str() + ": orphan, nearest cell clamped");
  if (stats_.orphans > opt_.max_orphans)
    throw RunError("overset: more than " + std::to_string(opt_.max_orphans) + " orphans (receivers with no valid donor), first: " +
                   stats_.orphan_notes.front());
}

void Connectivity::update(std::vector<flow::Block>& blocks) {
  const int nb = int(blocks.size());
  for (int bi = 0; bi < nb; ++bi) prev_iblank_[std::size_t(bi)] = blocks[std::size_t(bi)].iblank;
  cut_holes(blocks);
  stats_.holes = 0;
  for (int bi = 0; bi < nb; ++bi) {
    flow::Block& b = blocks[std::size_t(bi)];
    mark_fringes(b, faces_[std::size_t(bi)], opt_.fringe_layers);
    stats_.holes += long(std::count(b.iblank.begin(), b.iblank.end(), ib_hole));
  }
  search_donors(blocks);
  reenter(blocks);
}

// Nodes that were holes and are back in the solution (field or receiver) get every stored
// level interpolated from a donor (docs/conventions.md "Lessons"): q, qn, qnm1.
void Connectivity::reenter(std::vector<flow::Block>& blocks) {
  const int nb = int(blocks.size());
  stats_.reentered = 0;
  for (int bi = 0; bi < nb; ++bi) {
    flow::Block& b = blocks[std::size_t(bi)];
    const auto& prev = prev_iblank_[std::size_t(bi)];
    if (prev.empty()) continue;
    const Layout& L = b.L;
    for (int k = 0; k < L.nk; ++k)
      for (int j = 0; j < L.nj; ++j)
        for (int i = 0; i < L.ni; ++i) {
          const long o = L.at(i, j, k);
          if (prev[std::size_t(o)] != ib_hole || b.iblank[std::size_t(o)] == ib_hole) continue;
          ++stats_.reentered;
          Donor d = best_donor(blocks, bi, o, nullptr, -1, false, nullptr);
          if (!d.found) d = best_donor(blocks, bi, o, nullptr, -1, true, nullptr);
          if (!d.found)
            throw RunError("overset: block " + b.name + ", node (" + std::to_string(i) + ", " + std::to_string(j) + ", " +
                           std::to_string(k) + ") left a hole but has no donor cell");
          const flow::Block& D = blocks[std::size_t(d.block)];
          const flow::CellHit h = cell_hit(d);
          for (int c = 0; c < 4; ++c) {
            b.q[c][o] = flow::interpolate(D.L, D.q[c], h);
            b.qn[c][o] = flow::interpolate(D.L, D.qn[c], h);
            b.qnm1[c][o] = flow::interpolate(D.L, D.qnm1[c], h);
          }
        }
  }
}

}  // namespace flapsim::graph
