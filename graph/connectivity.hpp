#pragma once
// Overset (Chimera) connectivity between moving blocks (numerics.md §10, docs/overset.md):
// hole cutting and fringes (graph/hole_cut.hpp), donor search (graph/donor_search.hpp),
// orphans, and the donor -> receiver lists the exchange interpolates from every
// pseudo-iteration (graph/exchange.hpp).
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "flow/block.hpp"
#include "graph/donor_search.hpp"
#include "graph/exchange.hpp"
#include "graph/hole_cut.hpp"

namespace flapsim::graph {

struct OversetOptions {
  double hole_margin = 0.0;   // blank points closer than this to a body wall (block-frame distance, c)
  int fringe_layers = 2;      // receivers around holes and at overset faces (3rd-order stencil: 2)
  long max_orphans = 0;       // more orphans than this: RunError naming block and point
};

struct ConnectivityStats {
  long holes = 0, receivers = 0, orphans = 0, reentered = 0, chained = 0;
  std::vector<std::string> orphan_notes;   // the first few orphans: block, node, position
};

// The connectivity of a set of blocks: built once (search structures, wall surfaces in the
// body frames), updated every physical step after the blocks moved.
class Connectivity {
 public:
  Connectivity(const std::vector<flow::Block>& blocks, std::vector<OversetFaces> faces, OversetOptions opt);
  // Hole cutting, fringes, donor search (warm-started), orphans; points that leave a hole get
  // q, qn and qnm1 interpolated from their donors. Sets Block::iblank. Throws RunError when
  // orphans exceed the threshold or a receiver finds no candidate donor at all.
  void update(std::vector<flow::Block>& blocks);
  // Hole cutting alone (for the benchmark): sets iblank to field/hole on every block.
  void cut_holes(std::vector<flow::Block>& blocks) { holes_.cut(blocks); }
  // Donor search alone for the current receivers (for the benchmark).
  void search_donors(std::vector<flow::Block>& blocks);
  std::vector<DonorList>& links() { return links_; }   // every ordered pair (donor, receiver)
  const ConnectivityStats& stats() const { return stats_; }
  // Receivers of block b (storage indices, ascending) and their donors from the last update.
  const std::vector<long>& receivers(int b) const { return recv_[std::size_t(b)]; }
  const std::vector<Donor>& donors(int b) const { return donors_[std::size_t(b)]; }
  int link_index(int donor, int receiver) const;
  // p, u, v, w at an earth-frame point from the best donor cell of any block (probes);
  // false where no block has a valid cell there.
  bool sample(const std::vector<flow::Block>& blocks, const std::array<double, 3>& p, double q[4]) const;

 private:
  std::vector<OversetFaces> faces_;
  OversetOptions opt_;
  std::vector<std::unique_ptr<DonorSearch>> search_;
  HoleCutter holes_;
  std::vector<DonorList> links_;
  std::vector<std::vector<long>> recv_;            // receivers per block (storage index)
  std::vector<std::vector<Donor>> donors_;         // their donors
  std::vector<std::vector<Donor>> hints_;          // per receiver and block: the last walk's cell (warm start)
  std::vector<std::vector<signed char>> prev_iblank_;
  ConnectivityStats stats_;
  // Best donor over the other blocks, the block `first` tried first (its donor bounds the
  // search of the others); hints and located: one entry per block, or null.
  Donor best_donor(const std::vector<flow::Block>& blocks, int self, long o, const Donor* hints, int first, bool fallback,
                   Donor* located) const;
  void note_orphan(const flow::Block& b, long o, const Donor& d);
  void reenter(std::vector<flow::Block>& blocks);
};

}  // namespace flapsim::graph
