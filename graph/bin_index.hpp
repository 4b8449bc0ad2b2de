#pragma once
// A uniform bin index over a box (docs/overset.md, "Donor search"): every item (a cell's
// bounding box, a wall node) is listed in each bin its box overlaps, in ascending item order,
// and queries visit the bins around a point in growing shells. Donor search and hole cutting
// both use it.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

namespace flapsim::graph {

class BinIndex {
 public:
  using P3 = std::array<double, 3>;
  BinIndex() = default;
  // Bins over [lo, hi] holding about `per_bin` items each (at most 128 per axis); item t covers
  // the box [box_lo(t), box_hi(t)] (a point: the same twice).
  template <class Lo, class Hi>
  BinIndex(const P3& lo, const P3& hi, long items, double per_bin, Lo&& box_lo, Hi&& box_hi);

  const P3& lo() const { return lo_; }
  const P3& hi() const { return hi_; }
  const P3& bin_size() const { return bh_; }
  // Bin coordinate of x along axis d (clamped to the grid).
  int bin_of(int d, double x) const { return std::clamp(int(std::floor((x - lo_[d]) / bh_[d])), 0, nb_[d] - 1); }
  long bin_of(const P3& p) const { return index(bin_of(0, p[0]), bin_of(1, p[1]), bin_of(2, p[2])); }
  long index(int ib, int jb, int kb) const { return ib + long(nb_[0]) * (jb + long(nb_[1]) * kb); }
  long bins() const { return long(nb_[0]) * nb_[1] * nb_[2]; }
  // The items of a bin: [begin, end).
  const std::int32_t* begin(long bin) const { return items_.data() + start_[std::size_t(bin)]; }
  const std::int32_t* end(long bin) const { return items_.data() + start_[std::size_t(bin + 1)]; }

  // The shells of bins around the bin of p: shell r holds the bins at Chebyshev distance r
  // (in bins), visited in ascending k, j, i. For r = 0, 1, … while go_on(r): visit(bin) for
  // every bin of shell r inside the grid.
  template <class GoOn, class Visit>
  void for_shells(const P3& p, GoOn&& go_on, Visit&& visit) const;

 private:
  P3 lo_{}, hi_{}, bh_{};
  int nb_[3] = {1, 1, 1};
  std::vector<std::int32_t> start_, items_;   // CSR: items of each bin
  void layout(long items, double per_bin);
};

template <class Lo, class Hi>
BinIndex::BinIndex(const P3& lo, const P3& hi, long items, double per_bin, Lo&& box_lo, Hi&& box_hi) : lo_(lo), hi_(hi) {
  layout(items, per_bin);
  start_.assign(std::size_t(bins() + 1), 0);
  // Two passes over the items: count per bin, then fill (ascending item order in every bin).
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::int32_t> fill(start_.begin(), start_.end() - 1);
    if (pass == 1) items_.resize(std::size_t(start_.back()));
    for (long t = 0; t < items; ++t) {
      const P3 a = box_lo(t), z = box_hi(t);
      int ia[3], iz[3];
      for (int d = 0; d < 3; ++d) { ia[d] = bin_of(d, a[d]); iz[d] = bin_of(d, z[d]); }
      for (int kb = ia[2]; kb <= iz[2]; ++kb)
        for (int jb = ia[1]; jb <= iz[1]; ++jb)
          for (int ib = ia[0]; ib <= iz[0]; ++ib) {
            const long bin = index(ib, jb, kb);
            if (pass == 0) ++start_[std::size_t(bin + 1)];
            else items_[std::size_t(fill[std::size_t(bin)]++)] = std::int32_t(t);
          }
    }
    if (pass == 0)
      for (long bin = 0; bin < bins(); ++bin) start_[std::size_t(bin + 1)] += start_[std::size_t(bin)];
  }
}

template <class GoOn, class Visit>
void BinIndex::for_shells(const P3& p, GoOn&& go_on, Visit&& visit) const {
  const int c[3] = {bin_of(0, p[0]), bin_of(1, p[1]), bin_of(2, p[2])};
  const int rmax = std::max({nb_[0], nb_[1], nb_[2]});
  for (int r = 0; r <= rmax && go_on(r); ++r)
    for (int kb = std::max(c[2] - r, 0); kb <= std::min(c[2] + r, nb_[2] - 1); ++kb)
      for (int jb = std::max(c[1] - r, 0); jb <= std::min(c[1] + r, nb_[1] - 1); ++jb) {
        // Inside the shell's k and j faces only the two i ends belong to it.
        const bool face = std::abs(kb - c[2]) == r || std::abs(jb - c[1]) == r;
        for (int ib = c[0] - r; ib <= c[0] + r; ib += face || r == 0 ? 1 : 2 * r)
          if (ib >= 0 && ib < nb_[0]) visit(index(ib, jb, kb));
      }
}

}  // namespace flapsim::graph
