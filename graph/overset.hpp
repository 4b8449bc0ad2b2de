#pragma once
// Overset (Chimera) connectivity between moving blocks (docs/numerics.md §10): donor search,
// hole cutting, two fringe layers of receivers, orphans, and the donor -> receiver lists the
// exchange interpolates from every pseudo-iteration (kernels/interp_K.hpp).
//
// Block::iblank marks every node: 1 field (solved), 0 hole (inside a body or its margin),
// -1 receiver (interpolated from a donor cell of another block). Only field nodes are updated.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "flow/block.hpp"

namespace flapsim::graph {

inline constexpr signed char ib_hole = 0, ib_field = 1, ib_receiver = -1;

// A donor cell for one point: base node (i, j, k) of the cell in the donor block, local
// coordinates s ∈ [0, 1]³, and its quality: 0 all eight corners field points, 1 some corners
// are receivers (chained interpolation, accepted when nothing better exists), 2 an orphan's
// fallback (the nearest cell, local coordinates clamped to the cell).
struct Donor {
  bool found = false;
  int block = -1;
  int i = 0, j = 0, k = 0;
  double s[3] = {0, 0, 0};
  int quality = 3;
  double size = 0;   // cell volume (finer donors win ties)
  double miss = 0;   // quality 2: distance from the point to the clamped position
};

// Search structure of one block, built once in the block's own frame (the grid is rigid
// there); a query point is mapped into the block frame with the block's current motion.
// A block whose block-frame grid is Cartesian (axis-aligned, per-axis coordinates) is searched
// analytically by a binary search per axis; any other block by a stencil walk from a hint cell
// (the previous update's cell, or a cell of the point's bin) with Newton inversions of the
// trilinear map (graph/locate.hpp), falling back to every cell of the point's bin.
class DonorSearch {
 public:
  explicit DonorSearch(const flow::Block& b);
  bool cartesian() const { return cartesian_; }
  // Best donor cell in block b (index `self`) for earth-frame point p; hint: the cell this
  // block gave at the last update. With fallback, a point in no valid cell gets the nearest
  // candidate cell, clamped. bound: the best donor of the other blocks so far; when no cell
  // of this block can beat it (its bin holds no finer cell), nothing is searched. located:
  // where the walk ended (the next update's hint), untouched when there was no walk.
  Donor find(const flow::Block& b, int self, const std::array<double, 3>& p, const Donor* hint, bool fallback,
             const Donor* bound = nullptr, Donor* located = nullptr) const;
  // The reference search: Newton in every cell of the point's bin whose bounding box holds
  // it (find() gives the same donor; the walk only saves the inversions).
  Donor find_in_bin(const flow::Block& b, int self, const std::array<double, 3>& p) const;
  // Block-frame coordinates of an earth-frame point: x̂ = Rᵀ(x − X0).
  static std::array<double, 3> to_block(const flow::Block& b, const std::array<double, 3>& p);

 private:
  bool cartesian_ = false;
  std::array<std::vector<double>, 3> axis_;   // Cartesian: node coordinates per axis
  int ncell_[3] = {0, 0, 0};                  // cells per direction (periodic: n, else n − 1)
  std::array<double, 3> lo_{}, hi_{};         // block-frame bounding box
  int nb_[3] = {1, 1, 1};
  std::array<double, 3> bh_{};                // bin size
  std::vector<std::int32_t> start_, cells_;   // CSR: cells overlapping each bin
  std::vector<double> min_size_;              // per bin: the smallest cell size listed
  std::vector<std::array<double, 6>> box_;    // cell bounding boxes (min xyz, max xyz)
  enum class WalkEnd { inside, outside, lost };
  void cell_ijk(std::int32_t c, int& i, int& j, int& k) const {
    i = int(c % ncell_[0]); j = int((c / ncell_[0]) % ncell_[1]); k = int(c / (long(ncell_[0]) * ncell_[1]));
  }
  int quality(const flow::Block& b, int i, int j, int k) const;
  bool in_box(int i, int j, int k, const std::array<double, 3>& pb) const;
  bool try_cell(const flow::Block& b, int i, int j, int k, const std::array<double, 3>& pb, Donor& d) const;
  long bin_of_point(const std::array<double, 3>& pb) const;
  void scan_bin(const flow::Block& b, int self, long bin, const std::array<double, 3>& pb, Donor& best) const;
  WalkEnd walk(const flow::Block& b, const std::array<double, 3>& pb, int c[3], double s[3]) const;
};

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
inline void exchange(DonorList& l, std::vector<flow::Block>& blocks) { gather(l, blocks); scatter(l, blocks); }

struct OversetOptions {
  double hole_margin = 0.0;   // blank points closer than this to a body wall (block-frame distance, c)
  int fringe_layers = 2;      // receivers around holes and at overset faces (3rd-order stencil: 2)
  long max_orphans = 0;       // more orphans than this: RunError naming block and point
};

// Per block, which faces are overset boundaries (their outer `fringe_layers` node layers are
// receivers interpolated from other blocks).
using OversetFaces = std::array<bool, 6>;

struct ConnectivityStats {
  long holes = 0, receivers = 0, orphans = 0, reentered = 0, chained = 0;
  std::vector<std::string> orphan_notes;   // the first few orphans: block, node, position
};

// The connectivity of a set of blocks: built once (search structures, wall surfaces in the
// body frames), updated every physical step after the blocks moved.
class Connectivity {
 public:
  // wall_k: per block, the k range [k0, k1] of the wall on a j or i wall face (wing grids:
  // past root and tip the j = 0 face is a sheet, not wall; meshgen::WallFace); empty or
  // k1 < k0: the whole face.
  Connectivity(const std::vector<flow::Block>& blocks, std::vector<OversetFaces> faces, OversetOptions opt,
               std::vector<std::array<int, 2>> wall_k = {});
  // Hole cutting, fringes, donor search (warm-started), orphans; points that leave a hole get
  // q, qn and qnm1 interpolated from their donors. Sets Block::iblank. Throws RunError when
  // orphans exceed the threshold or a receiver finds no candidate donor at all.
  void update(std::vector<flow::Block>& blocks);
  // Hole cutting alone (for the benchmark): sets iblank to field/hole on every block.
  void cut_holes(std::vector<flow::Block>& blocks);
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
  struct Wall {                                   // one wall face of a body block, block frame
    int block = -1;
    std::vector<std::array<double, 3>> x, n;      // wall nodes, unit normals into the fluid
    std::array<double, 3> lo{}, hi{};
    int nb[3] = {1, 1, 1};
    std::array<double, 3> bh{};
    std::vector<std::int32_t> start, nodes;       // bins of wall nodes
  };
  std::vector<OversetFaces> faces_;
  OversetOptions opt_;
  std::vector<std::unique_ptr<DonorSearch>> search_;
  std::vector<Wall> walls_;
  std::vector<DonorList> links_;
  std::vector<std::vector<long>> recv_;            // receivers per block (storage index)
  std::vector<std::vector<Donor>> donors_;         // their donors
  std::vector<std::vector<Donor>> hints_;          // per receiver and block: the last walk's cell (warm start)
  std::vector<std::vector<signed char>> prev_iblank_;
  ConnectivityStats stats_;
  bool inside_body(const Wall& w, const std::array<double, 3>& pb) const;
  // Best donor over the other blocks, the block `first` tried first (its donor bounds the
  // search of the others); hints and located: one entry per block, or null.
  Donor best_donor(const std::vector<flow::Block>& blocks, int self, long o, const Donor* hints, int first, bool fallback,
                   Donor* located) const;
};

}  // namespace flapsim::graph
