#include "graph/overset.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <tbb/parallel_for.h>

#include "common/error.hpp"
#include "flow/locate.hpp"
#include "kernels/interp_K.hpp"

namespace flapsim::graph {

using kernels::Layout;
using P3 = std::array<double, 3>;

namespace {

int wrap(int i, int n) { return ((i % n) + n) % n; }

// Donor a beats donor b: found, then better quality, then (orphans) the nearer, then the finer
// cell; exact ties by block
// and cell index, so the choice does not depend on the order cells and blocks are tried.
bool better(const Donor& a, const Donor& b) {
  if (a.found != b.found) return a.found;
  if (a.quality != b.quality) return a.quality < b.quality;
  if (a.miss != b.miss) return a.miss < b.miss;   // orphan fallbacks: the nearest wins
  if (a.size != b.size) return a.size < b.size;
  if (a.block != b.block) return a.block < b.block;
  if (a.k != b.k) return a.k < b.k;
  if (a.j != b.j) return a.j < b.j;
  return a.i < b.i;
}

P3 node(const kernels::FieldSet& x, long o) { return {x[0][o], x[1][o], x[2][o]}; }

// Uniform bins over a box: about `per_bin` items per bin, at most 128 per axis.
void bin_layout(const P3& lo, const P3& hi, long items, double per_bin, int nb[3], P3& bh) {
  double ext[3], vol = 1;
  for (int d = 0; d < 3; ++d) { ext[d] = std::max(hi[d] - lo[d], 1e-12); vol *= ext[d]; }
  double h = std::cbrt(vol / std::max(1.0, double(items) / per_bin));
  for (int d = 0; d < 3; ++d) {
    nb[d] = std::clamp(int(std::ceil(ext[d] / h)), 1, 128);
    bh[d] = ext[d] / nb[d];
  }
}

int bin_of(double x, double lo, double h, int n) { return std::clamp(int(std::floor((x - lo) / h)), 0, n - 1); }

// Distance from point p to the box [lo, hi].
double box_distance(const double* lo, const double* hi, const P3& p) {
  double d2 = 0;
  for (int d = 0; d < 3; ++d) {
    const double e = std::max({lo[d] - p[std::size_t(d)], 0.0, p[std::size_t(d)] - hi[d]});
    d2 += e * e;
  }
  return std::sqrt(d2);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// DonorSearch

P3 DonorSearch::to_block(const flow::Block& b, const P3& p) {
  const auto& m = b.motion;
  P3 r{p[0] - m.X0[0], p[1] - m.X0[1], p[2] - m.X0[2]}, q;
  for (int c = 0; c < 3; ++c) q[c] = m.R[0][c] * r[0] + m.R[1][c] * r[1] + m.R[2][c] * r[2];
  return q;
}

DonorSearch::DonorSearch(const flow::Block& b) {
  const Layout& L = b.L;
  const int n[3] = {L.ni, L.nj, L.nk};
  for (int d = 0; d < 3; ++d) ncell_[d] = b.periodic(d) ? n[d] : n[d] - 1;
  // Cartesian in its own frame: coordinate c depends on index c only, strictly increasing.
  cartesian_ = !b.periodic(0) && !b.periodic(1) && !b.periodic(2);
  for (int d = 0; d < 3 && cartesian_; ++d) {
    axis_[d].resize(std::size_t(n[d]));
    for (int m = 0; m < n[d]; ++m) {
      int idx[3] = {0, 0, 0};
      idx[d] = m;
      axis_[d][std::size_t(m)] = b.xb[d][L.at(idx[0], idx[1], idx[2])];
      if (m > 0 && !(axis_[d][std::size_t(m)] > axis_[d][std::size_t(m - 1)])) cartesian_ = false;
    }
  }
  if (cartesian_) {
    const double tol = 1e-12 * (1 + std::fabs(axis_[0].back() - axis_[0].front()) + std::fabs(axis_[1].back() - axis_[1].front()) +
                                std::fabs(axis_[2].back() - axis_[2].front()));
    for (int k = 0; k < n[2] && cartesian_; ++k)
      for (int j = 0; j < n[1] && cartesian_; ++j)
        for (int i = 0; i < n[0]; ++i) {
          long o = L.at(i, j, k);
          if (std::fabs(b.xb[0][o] - axis_[0][std::size_t(i)]) > tol || std::fabs(b.xb[1][o] - axis_[1][std::size_t(j)]) > tol ||
              std::fabs(b.xb[2][o] - axis_[2][std::size_t(k)]) > tol) { cartesian_ = false; break; }
        }
  }
  if (cartesian_) {
    for (int d = 0; d < 3; ++d) { lo_[d] = axis_[d].front(); hi_[d] = axis_[d].back(); }
    return;
  }
  for (auto& a : axis_) a.clear();
  // Bins of cell bounding boxes (block frame; periodic cells reach into the ghost copies).
  long corner[8];
  kernels::cell_corners(L.ld, L.sk, corner);
  const long ncells = long(ncell_[0]) * ncell_[1] * ncell_[2];
  auto& box = box_;
  box.resize(static_cast<std::size_t>(ncells));
  lo_ = {1e300, 1e300, 1e300};
  hi_ = {-1e300, -1e300, -1e300};
  for (int k = 0; k < ncell_[2]; ++k)
    for (int j = 0; j < ncell_[1]; ++j)
      for (int i = 0; i < ncell_[0]; ++i) {
        auto& bx = box[std::size_t(i + long(ncell_[0]) * (j + long(ncell_[1]) * k))];
        long o = L.at(i, j, k);
        for (int d = 0; d < 3; ++d) { bx[d] = 1e300; bx[3 + d] = -1e300; }
        for (long c : corner)
          for (int d = 0; d < 3; ++d) {
            double v = b.xb[d][o + c];
            bx[d] = std::min(bx[d], v);
            bx[3 + d] = std::max(bx[3 + d], v);
          }
        for (int d = 0; d < 3; ++d) { lo_[d] = std::min(lo_[d], bx[d]); hi_[d] = std::max(hi_[d], bx[3 + d]); }
      }
  bin_layout(lo_, hi_, ncells, 4.0, nb_, bh_);
  const long nbins = long(nb_[0]) * nb_[1] * nb_[2];
  start_.assign(std::size_t(nbins + 1), 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::int32_t> fill(start_.begin(), start_.end() - 1);
    if (pass == 1) cells_.resize(std::size_t(start_.back()));
    for (long c = 0; c < ncells; ++c) {
      const auto& bx = box[std::size_t(c)];
      int a[3], z[3];
      for (int d = 0; d < 3; ++d) {
        a[d] = bin_of(bx[d], lo_[d], bh_[d], nb_[d]);
        z[d] = bin_of(bx[3 + d], lo_[d], bh_[d], nb_[d]);
      }
      for (int kb = a[2]; kb <= z[2]; ++kb)
        for (int jb = a[1]; jb <= z[1]; ++jb)
          for (int ib = a[0]; ib <= z[0]; ++ib) {
            long bin = ib + long(nb_[0]) * (jb + long(nb_[1]) * kb);
            if (pass == 0) ++start_[std::size_t(bin + 1)];
            else cells_[std::size_t(fill[std::size_t(bin)]++)] = std::int32_t(c);
          }
    }
    if (pass == 0)
      for (long bin = 0; bin < nbins; ++bin) start_[std::size_t(bin + 1)] += start_[std::size_t(bin)];
  }
  min_size_.assign(std::size_t(nbins), 1e300);
  for (long bin = 0; bin < nbins; ++bin)
    for (auto t = start_[std::size_t(bin)]; t < start_[std::size_t(bin + 1)]; ++t) {
        int i, j, k;
      cell_ijk(cells_[std::size_t(t)], i, j, k);
      min_size_[std::size_t(bin)] = std::min(min_size_[std::size_t(bin)], b.geo[1][L.at(i, j, k)]);
    }
}

int DonorSearch::quality(const flow::Block& b, int i, int j, int k) const {
  if (b.iblank.empty()) return 0;
  const Layout& L = b.L;
  int q = 0;
  for (int m = 0; m < 8; ++m) {
    int ii = wrap(i + (m & 1), L.ni), jj = wrap(j + ((m >> 1) & 1), L.nj), kk = wrap(k + ((m >> 2) & 1), L.nk);
    signed char t = b.iblank[std::size_t(L.at(ii, jj, kk))];
    if (t == ib_hole) return 3;   // never interpolate from holes (numerics.md §10.4)
    if (t == ib_receiver) q = 1;
  }
  return q;
}

bool DonorSearch::in_box(int i, int j, int k, const P3& pb) const {
  const auto& bx = box_[std::size_t(i + long(ncell_[0]) * (j + long(ncell_[1]) * k))];
  for (int c = 0; c < 3; ++c) {
    const double eps = 1e-9 * (bx[3 + c] - bx[c]);
    if (pb[c] < bx[c] - eps || pb[c] > bx[3 + c] + eps) return false;
  }
  return true;
}

bool DonorSearch::try_cell(const flow::Block& b, int i, int j, int k, const P3& pb, Donor& d) const {
  if (!in_box(i, j, k, pb)) return false;   // cheap rejection before the Newton inversion
  double s[3];
  if (!flow::invert_trilinear(b.xb, b.L, i, j, k, pb, s, 1e-9)) return false;
  d.found = true;
  d.i = i; d.j = j; d.k = k;
  for (int c = 0; c < 3; ++c) d.s[c] = s[c];
  d.quality = quality(b, i, j, k);
  d.size = b.geo[1][b.L.at(i, j, k)];
  return d.quality < 3;
}

long DonorSearch::bin_of_point(const P3& pb) const {
  int bc[3];
  for (int d = 0; d < 3; ++d) bc[d] = bin_of(pb[d], lo_[d], bh_[d], nb_[d]);
  return bc[0] + long(nb_[0]) * (bc[1] + long(nb_[1]) * bc[2]);
}

void DonorSearch::scan_bin(const flow::Block& b, int self, long bin, const P3& pb, Donor& best) const {
  for (auto t = start_[std::size_t(bin)]; t < start_[std::size_t(bin + 1)]; ++t) {
    int i, j, k;
    cell_ijk(cells_[std::size_t(t)], i, j, k);
    Donor d;
    d.block = self;
    if (try_cell(b, i, j, k, pb, d) && better(d, best)) best = d;
  }
}

// Stencil walk: Newton in cell c gives the point's local coordinates s; a coordinate outside
// [0, 1] names the neighbour to step to (floor(s), at most 3 cells a step). Ends inside (c
// holds the point, s clamped), outside (the point lies beyond a face of the block: the step
// would leave it through a non-periodic face and no other step is left) or lost (no
// converged Newton step, or no end within the step limit).
DonorSearch::WalkEnd DonorSearch::walk(const flow::Block& b, const P3& pb, int c[3], double s[3]) const {
  constexpr double tol = 1e-9;
  constexpr int max_steps = 12;
  for (int step = 0; step < max_steps; ++step) {
    if (!flow::TrilinearCell(b.xb, b.L, c[0], c[1], c[2]).solve(pb, s)) return WalkEnd::lost;
    int next[3];
    bool in = true, moved = false;
    for (int d = 0; d < 3; ++d) {
      int m = 0;
      if (s[d] < -tol) m = std::max(-3, int(std::floor(s[d])));
      else if (s[d] > 1 + tol) m = std::min(3, int(std::floor(s[d])));
      in = in && m == 0;
      next[d] = c[d] + m;
      if (b.periodic(d)) next[d] = wrap(next[d], ncell_[d]);
      else next[d] = std::clamp(next[d], 0, ncell_[d] - 1);
      moved = moved || next[d] != c[d];
    }
    if (in) {
      for (int d = 0; d < 3; ++d) s[d] = std::clamp(s[d], 0.0, 1.0);
      return WalkEnd::inside;
    }
    if (!moved) return WalkEnd::outside;
    for (int d = 0; d < 3; ++d) c[d] = next[d];
  }
  return WalkEnd::lost;
}

Donor DonorSearch::find_in_bin(const flow::Block& b, int self, const P3& p) const {
  Donor best;
  if (cartesian_) return find(b, self, p, nullptr, false);
  const P3 pb = to_block(b, p);
  for (int d = 0; d < 3; ++d)
    if (pb[d] < lo_[d] || pb[d] > hi_[d]) return best;
  scan_bin(b, self, bin_of_point(pb), pb, best);
  return best;
}

Donor DonorSearch::find(const flow::Block& b, int self, const P3& p, const Donor* hint, bool fallback, const Donor* bound,
                        Donor* located) const {
  const P3 pb = to_block(b, p);
  Donor best;
  if (cartesian_) {
    int c[3];
    double s[3];
    bool inside = true;
    for (int d = 0; d < 3; ++d) {
      const auto& a = axis_[d];
      const double eps = 1e-10 * (a.back() - a.front());
      inside = inside && pb[d] >= a.front() - eps && pb[d] <= a.back() + eps;
      c[d] = std::clamp(int(std::upper_bound(a.begin(), a.end(), pb[d]) - a.begin()) - 1, 0, int(a.size()) - 2);
      s[d] = std::clamp((pb[d] - a[std::size_t(c[d])]) / (a[std::size_t(c[d] + 1)] - a[std::size_t(c[d])]), 0.0, 1.0);
    }
    if (!inside && !fallback) return best;
    best.block = self;
    best.i = c[0]; best.j = c[1]; best.k = c[2];
    for (int d = 0; d < 3; ++d) best.s[d] = s[d];
    best.quality = quality(b, c[0], c[1], c[2]);
    best.size = b.geo[1][b.L.at(c[0], c[1], c[2])];
    best.found = best.quality < 3;
    if (!inside) {
      best.quality = 2;
      double m2 = 0;
      for (int d = 0; d < 3; ++d) {
        const auto& a = axis_[d];
        const double x = a[std::size_t(c[d])] + s[d] * (a[std::size_t(c[d] + 1)] - a[std::size_t(c[d])]) - pb[d];
        m2 += x * x;
      }
      best.miss = std::sqrt(m2);
    }
    if (best.found || !fallback) return best;
    // fallback: the nearest neighbour cell with no hole corner, clamped
    double bd = 1e300;
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          int cc[3] = {c[0] + di, c[1] + dj, c[2] + dk};
          bool ok = true;
          for (int d = 0; d < 3; ++d) ok = ok && cc[d] >= 0 && cc[d] <= int(axis_[d].size()) - 2;
          if (!ok || quality(b, cc[0], cc[1], cc[2]) == 3) continue;
          double dist = 0, ss[3];
          for (int d = 0; d < 3; ++d) {
            const auto& a = axis_[d];
            ss[d] = std::clamp((pb[d] - a[std::size_t(cc[d])]) / (a[std::size_t(cc[d] + 1)] - a[std::size_t(cc[d])]), 0.0, 1.0);
            double x = a[std::size_t(cc[d])] + ss[d] * (a[std::size_t(cc[d] + 1)] - a[std::size_t(cc[d])]);
            dist += (x - pb[d]) * (x - pb[d]);
          }
          if (dist < bd) {
            bd = dist;
            best.found = true; best.quality = 2;
            best.i = cc[0]; best.j = cc[1]; best.k = cc[2];
            for (int d = 0; d < 3; ++d) best.s[d] = ss[d];
            best.size = b.geo[1][b.L.at(cc[0], cc[1], cc[2])];
            best.miss = std::sqrt(dist);
          }
        }
    return best;
  }
  bool inside = true;
  for (int d = 0; d < 3; ++d) inside = inside && pb[d] >= lo_[d] && pb[d] <= hi_[d];
  if (!inside && !fallback) return best;
  const long bin = bin_of_point(pb);
  if (inside) {
    // Every cell holding the point is listed in its bin: when none there is finer than a
    // quality-0 donor of another block, none can beat it (better(): quality, size, block).
    if (bound && bound->found && bound->quality == 0 &&
        (min_size_[std::size_t(bin)] > bound->size || (min_size_[std::size_t(bin)] == bound->size && self > bound->block)))
      return best;
    // The walk starts at the hint, else at the first cell of the bin whose box holds the
    // point (none: the point is in no cell of this block).
    int c[3] = {-1, -1, -1};
    if (hint && hint->found && hint->block == self) {
      const int h[3] = {hint->i, hint->j, hint->k};
      for (int d = 0; d < 3; ++d) c[d] = b.periodic(d) ? wrap(h[d], ncell_[d]) : std::clamp(h[d], 0, ncell_[d] - 1);
    } else
      for (auto t = start_[std::size_t(bin)]; t < start_[std::size_t(bin + 1)] && c[0] < 0; ++t) {
        int i, j, k;
        cell_ijk(cells_[std::size_t(t)], i, j, k);
        if (in_box(i, j, k, pb)) { c[0] = i; c[1] = j; c[2] = k; }
      }
    if (c[0] >= 0) {
      double s[3];
      const WalkEnd end = walk(b, pb, c, s);
      if (located) {
        located->found = true; located->block = self;
        located->i = c[0]; located->j = c[1]; located->k = c[2];
      }
      if (end == WalkEnd::inside) {
        // The containing cell, and its neighbours across the faces the point lies on (they
        // hold it too: the best of them wins, as in the bin search).
        Donor d;
        d.block = self;
        d.found = true;
        d.i = c[0]; d.j = c[1]; d.k = c[2];
        for (int e = 0; e < 3; ++e) d.s[e] = s[e];
        d.quality = quality(b, c[0], c[1], c[2]);
        d.size = b.geo[1][b.L.at(c[0], c[1], c[2])];
        if (d.quality < 3) best = d;
        constexpr double on_face = 1e-6;
        int lo[3], hi[3];
        for (int e = 0; e < 3; ++e) {
          lo[e] = s[e] < on_face ? -1 : 0;
          hi[e] = s[e] > 1 - on_face ? 1 : 0;
        }
        for (int dk = lo[2]; dk <= hi[2]; ++dk)
          for (int dj = lo[1]; dj <= hi[1]; ++dj)
            for (int di = lo[0]; di <= hi[0]; ++di) {
              if (di == 0 && dj == 0 && dk == 0) continue;
              int n[3] = {c[0] + di, c[1] + dj, c[2] + dk};
              bool ok = true;
              for (int e = 0; e < 3; ++e) {
                if (b.periodic(e)) n[e] = wrap(n[e], ncell_[e]);
                else ok = ok && n[e] >= 0 && n[e] < ncell_[e];
              }
              Donor nd;
              nd.block = self;
              if (ok && try_cell(b, n[0], n[1], n[2], pb, nd) && better(nd, best)) best = nd;
            }
      } else if (end == WalkEnd::lost)
        scan_bin(b, self, bin, pb, best);
    }
  }
  if (best.found || !fallback) return best;
  // Orphan fallback (numerics.md §10.6 (2)): the candidate cell nearest to the point, with
  // its local coordinates clamped to [0, 1]³ (no extrapolation). The clamped point lies in
  // the cell's box, so a cell whose box is farther than the nearest so far (here or in the
  // other blocks: bound) cannot win, nor can the bins of a shell r around the point's bin,
  // which lie at least (r − 1) bin sizes away: the search stops there.
  double cut = bound && bound->found && bound->quality == 2 ? bound->miss : 1e300;
  if (box_distance(lo_.data(), hi_.data(), pb) > cut) return best;
  int bc[3];
  for (int d = 0; d < 3; ++d) bc[d] = bin_of(pb[d], lo_[d], bh_[d], nb_[d]);
  auto nearest_in = [&](long bn) {
    for (auto t = start_[std::size_t(bn)]; t < start_[std::size_t(bn + 1)]; ++t) {
      int i, j, k;
      cell_ijk(cells_[std::size_t(t)], i, j, k);
      const auto& bx = box_[std::size_t(cells_[std::size_t(t)])];
      if (box_distance(&bx[0], &bx[3], pb) > cut || quality(b, i, j, k) == 3) continue;
      flow::CellHit h;
      if (!flow::invert_trilinear(b.xb, b.L, i, j, k, pb, h.s, 1e30)) continue;
      h.i = i; h.j = j; h.k = k;
      double dist = 0;
      for (int d = 0; d < 3; ++d) {
        double x = flow::interpolate(b.L, b.xb[d], h) - pb[d];
        dist += x * x;
      }
      Donor d;
      d.found = true; d.block = self; d.quality = 2;
      d.i = i; d.j = j; d.k = k;
      for (int e = 0; e < 3; ++e) d.s[e] = h.s[e];
      d.size = b.geo[1][b.L.at(i, j, k)];
      d.miss = std::sqrt(dist);
      if (better(d, best)) {
        best = d;
        cut = std::min(cut, d.miss);
      }
    }
  };
  const int rmax = std::max({nb_[0], nb_[1], nb_[2]});
  const double bin_min = std::min({bh_[0], bh_[1], bh_[2]});
  for (int r = 0; r <= rmax && (r - 1) * bin_min <= cut; ++r)
    for (int kb = bc[2] - r; kb <= bc[2] + r; ++kb)
      for (int jb = bc[1] - r; jb <= bc[1] + r; ++jb)
        for (int ib = bc[0] - r; ib <= bc[0] + r; ++ib) {
          if (std::max({std::abs(kb - bc[2]), std::abs(jb - bc[1]), std::abs(ib - bc[0])}) != r) continue;
          if (ib < 0 || jb < 0 || kb < 0 || ib >= nb_[0] || jb >= nb_[1] || kb >= nb_[2]) continue;
          nearest_in(ib + long(nb_[0]) * (jb + long(nb_[1]) * kb));
        }
  return best;
}

// ---------------------------------------------------------------------------------------------
// Donor lists and the exchange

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

// ---------------------------------------------------------------------------------------------
// Connectivity

Connectivity::Connectivity(const std::vector<flow::Block>& blocks, std::vector<OversetFaces> faces, OversetOptions opt,
                           std::vector<std::array<int, 2>> wall_k)
    : faces_(std::move(faces)), opt_(opt) {
  const int nb = int(blocks.size());
  faces_.resize(std::size_t(nb), OversetFaces{});
  for (const auto& b : blocks) search_.push_back(std::make_unique<DonorSearch>(b));
  for (int bi = 0; bi < nb; ++bi) {
    const flow::Block& b = blocks[std::size_t(bi)];
    const Layout& L = b.L;
    for (int f = 0; f < 6; ++f) {
      if (!b.bc[std::size_t(f)].type->solid) continue;
      const int d = f / 2, side = f % 2, a = (d + 1) % 3, c = (d + 2) % 3;
      Wall w;
      w.block = bi;
      const int edge = side == 0 ? 0 : L.n(d) - 1, in = side == 0 ? 1 : -1;
      for (int jc = 0; jc < L.n(c); ++jc)
        for (int ja = 0; ja < L.n(a); ++ja) {
          int idx[3];
          idx[d] = edge; idx[a] = ja; idx[c] = jc;
          if (d != 2 && std::size_t(bi) < wall_k.size() && wall_k[std::size_t(bi)][1] >= wall_k[std::size_t(bi)][0] &&
              (idx[2] < wall_k[std::size_t(bi)][0] || idx[2] > wall_k[std::size_t(bi)][1]))
            continue;
          long o = L.at(idx[0], idx[1], idx[2]);
          P3 x = node(b.xb, o), y = node(b.xb, o + in * L.stride(d)), nrm;
          double s = 0;
          for (int e = 0; e < 3; ++e) { nrm[e] = y[e] - x[e]; s += nrm[e] * nrm[e]; }
          for (auto& v : nrm) v /= std::sqrt(s);
          w.x.push_back(x);
          w.n.push_back(nrm);
        }
      w.lo = {1e300, 1e300, 1e300};
      w.hi = {-1e300, -1e300, -1e300};
      for (auto& x : w.x)
        for (int e = 0; e < 3; ++e) { w.lo[e] = std::min(w.lo[e], x[e]); w.hi[e] = std::max(w.hi[e], x[e]); }
      bin_layout(w.lo, w.hi, long(w.x.size()), 2.0, w.nb, w.bh);
      const long nbins = long(w.nb[0]) * w.nb[1] * w.nb[2];
      std::vector<long> bin(w.x.size());
      w.start.assign(std::size_t(nbins + 1), 0);
      for (std::size_t t = 0; t < w.x.size(); ++t) {
        int ib[3];
        for (int e = 0; e < 3; ++e) ib[e] = bin_of(w.x[t][e], w.lo[e], w.bh[e], w.nb[e]);
        bin[t] = ib[0] + long(w.nb[0]) * (ib[1] + long(w.nb[1]) * ib[2]);
        ++w.start[std::size_t(bin[t] + 1)];
      }
      for (long t = 0; t < nbins; ++t) w.start[std::size_t(t + 1)] += w.start[std::size_t(t)];
      std::vector<std::int32_t> fill(w.start.begin(), w.start.end() - 1);
      w.nodes.resize(w.x.size());
      for (std::size_t t = 0; t < w.x.size(); ++t) w.nodes[std::size_t(fill[std::size_t(bin[t])]++)] = std::int32_t(t);
      walls_.push_back(std::move(w));
    }
  }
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

// Inside the body (or within the hole margin of its wall): the signed distance to the nearest
// wall node along that node's normal, (x̂ − x̂_w)·n̂, is below the margin. The nearest node is
// searched in growing shells of wall bins until one is found, plus one more shell.
bool Connectivity::inside_body(const Wall& w, const P3& pb) const {
  const double reach = opt_.hole_margin;
  for (int e = 0; e < 3; ++e)
    if (pb[e] < w.lo[e] - reach || pb[e] > w.hi[e] + reach) return false;
  int c[3];
  for (int e = 0; e < 3; ++e) c[e] = bin_of(pb[e], w.lo[e], w.bh[e], w.nb[e]);
  double bd = 1e300;
  int bt = -1, found_at = -1;
  const int rmax = std::max({w.nb[0], w.nb[1], w.nb[2]});
  for (int r = 0; r <= rmax; ++r) {
    if (found_at >= 0 && r > found_at + 1) break;
    for (int kb = c[2] - r; kb <= c[2] + r; ++kb)
      for (int jb = c[1] - r; jb <= c[1] + r; ++jb)
        for (int ib = c[0] - r; ib <= c[0] + r; ++ib) {
          if (std::max({std::abs(kb - c[2]), std::abs(jb - c[1]), std::abs(ib - c[0])}) != r) continue;
          if (ib < 0 || jb < 0 || kb < 0 || ib >= w.nb[0] || jb >= w.nb[1] || kb >= w.nb[2]) continue;
          long bin = ib + long(w.nb[0]) * (jb + long(w.nb[1]) * kb);
          for (auto t = w.start[std::size_t(bin)]; t < w.start[std::size_t(bin + 1)]; ++t) {
            const P3& x = w.x[std::size_t(w.nodes[std::size_t(t)])];
            double d2 = (x[0] - pb[0]) * (x[0] - pb[0]) + (x[1] - pb[1]) * (x[1] - pb[1]) + (x[2] - pb[2]) * (x[2] - pb[2]);
            if (d2 < bd) { bd = d2; bt = w.nodes[std::size_t(t)]; if (found_at < 0) found_at = r; }
          }
        }
  }
  if (bt < 0) return false;
  const P3 &x = w.x[std::size_t(bt)], &n = w.n[std::size_t(bt)];
  return (pb[0] - x[0]) * n[0] + (pb[1] - x[1]) * n[1] + (pb[2] - x[2]) * n[2] < opt_.hole_margin;
}

void Connectivity::cut_holes(std::vector<flow::Block>& blocks) {
  for (int bi = 0; bi < int(blocks.size()); ++bi) {
    flow::Block& b = blocks[std::size_t(bi)];
    const Layout& L = b.L;
    b.iblank.assign(std::size_t(L.size), ib_field);
    for (const Wall& w : walls_) {
      if (w.block == bi) continue;
      const flow::Block& body = blocks[std::size_t(w.block)];
      tbb::parallel_for(0, L.nk, [&](int k) {
        for (int j = 0; j < L.nj; ++j)
          for (int i = 0; i < L.ni; ++i) {
            long o = L.at(i, j, k);
            if (b.iblank[std::size_t(o)] == ib_hole) continue;
            if (inside_body(w, DonorSearch::to_block(body, node(b.x, o)))) b.iblank[std::size_t(o)] = ib_hole;
          }
      });
    }
  }
}

// Receivers: non-hole nodes within `fringe_layers` index steps (in every direction, diagonals
// included: the viscous cross terms) of a hole, and the outer layers of overset faces.
static void mark_fringes(flow::Block& b, const OversetFaces& faces, int layers) {
  const Layout& L = b.L;
  const int n[3] = {L.ni, L.nj, L.nk};
  const long np = L.points();
  std::vector<unsigned char> near(static_cast<std::size_t>(np), 0), tmp;
  auto dense = [&](int i, int j, int k) { return std::size_t(i + long(n[0]) * (j + long(n[1]) * k)); };
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) near[dense(i, j, k)] = b.iblank[std::size_t(L.at(i, j, k))] == ib_hole;
  for (int d = 0; d < 3; ++d) {   // separable dilation (Chebyshev distance <= layers)
    tmp = near;
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) {
          if (!tmp[dense(i, j, k)]) continue;
          for (int s = -layers; s <= layers; ++s) {
            int c[3] = {i, j, k};
            c[d] += s;
            if (b.periodic(d)) c[d] = wrap(c[d], n[d]);
            else if (c[d] < 0 || c[d] >= n[d]) continue;
            near[dense(c[0], c[1], c[2])] = 1;
          }
        }
  }
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        signed char& t = b.iblank[std::size_t(L.at(i, j, k))];
        if (t == ib_hole) continue;
        bool r = near[dense(i, j, k)];
        const int c[3] = {i, j, k};
        for (int f = 0; f < 6 && !r; ++f) {
          if (!faces[std::size_t(f)]) continue;
          int d = f / 2, dist = f % 2 == 0 ? c[d] : n[d] - 1 - c[d];
          r = dist < layers;
        }
        if (r) t = ib_receiver;
      }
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
  flow::CellHit h;
  h.found = true; h.i = best.i; h.j = best.j; h.k = best.k;
  for (int c = 0; c < 3; ++c) h.s[c] = best.s[c];
  for (int c = 0; c < 4; ++c) q[c] = flow::interpolate(D.L, D.q[c], h);
  return true;
}

void Connectivity::search_donors(std::vector<flow::Block>& blocks) {
  const int nb = int(blocks.size());
  stats_.orphans = stats_.chained = stats_.receivers = 0;
  stats_.orphan_notes.clear();
  for (auto& l : links_) l.clear();
  for (int bi = 0; bi < int(blocks.size()); ++bi) {
    flow::Block& b = blocks[std::size_t(bi)];
    const Layout& L = b.L;
    std::vector<long> recv;
    for (int k = 0; k < L.nk; ++k)
      for (int j = 0; j < L.nj; ++j)
        for (int i = 0; i < L.ni; ++i)
          if (b.iblank[std::size_t(L.at(i, j, k))] == ib_receiver) recv.push_back(L.at(i, j, k));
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
      if (orphan[t]) {
        ++stats_.orphans;
        long rel = o - L.origin;
        int k = int(rel / L.sk), j = int((rel - k * L.sk) / L.ld), i = int(rel - k * L.sk - j * L.ld);
        std::ostringstream m;
        m << "block " << b.name << ", node (" << i << ", " << j << ", " << k << ") at (" << b.x[0][o] << ", " << b.x[1][o]
          << ", " << b.x[2][o] << ")";
        if (!don[t].found)
          throw RunError("overset: no donor cell in any block for " + m.str() + " (does the block overlap the others?)");
        if (stats_.orphan_notes.size() < 5) stats_.orphan_notes.push_back(m.str() + ": orphan, nearest cell clamped");
        if (stats_.orphans > opt_.max_orphans)
          throw RunError("overset: more than " + std::to_string(opt_.max_orphans) + " orphans (receivers with no valid donor), first: " +
                         stats_.orphan_notes.front());
      }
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
  // Nodes that were holes and are back in the solution (field or receiver) get every stored
  // level interpolated from a donor (DESIGN.md "Lessons"): q, qn, qnm1.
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
          flow::CellHit h;
          h.found = true; h.i = d.i; h.j = d.j; h.k = d.k;
          for (int c = 0; c < 3; ++c) h.s[c] = d.s[c];
          for (int c = 0; c < 4; ++c) {
            b.q[c][o] = flow::interpolate(D.L, D.q[c], h);
            b.qn[c][o] = flow::interpolate(D.L, D.qn[c], h);
            b.qnm1[c][o] = flow::interpolate(D.L, D.qnm1[c], h);
          }
        }
  }
}

}  // namespace flapsim::graph
