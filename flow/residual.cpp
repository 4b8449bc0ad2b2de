// R* = Σ_d δ_d(E − E_v) + (1/J) BDF(q) − source, and the spectral radii r_d (docs/numerics.md §3-6).
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "flow/sweeps.hpp"
#include "kernels/viscous_K.hpp"

namespace flapsim::flow {

using namespace kernels;

bool direction_active(const Block& b, int d) { return !(b.L.n(d) == 1 && b.periodic(d)); }

namespace {

// Face rows: 8 arrays (ΔE⁺ p u v w, ΔE⁻ p u v w) of `len` doubles per slot.
struct FaceRows {
  aligned_vector buf, keep;   // keep: the fifth-order correction's per-node weight (five_weights)
  std::vector<int> lo, hi;    // a march's face_range per row (March), kept so a step allocates nothing
  long len = 0;
  int slots = 0;
  void ensure(long len_, int slots_) {
    if (len_ * slots_ * 8 > long(buf.size())) buf.assign(std::size_t(len_ * slots_ * 8), 0.0);
    len = len_; slots = slots_;
  }
  FaceDiff slot(int s) {
    double* p = buf.data() + long(s) * 8 * len;
    return {{p, p + len, p + 2 * len, p + 3 * len}, {p + 4 * len, p + 5 * len, p + 6 * len, p + 7 * len}};
  }
};

// Faces f (between nodes f and f+1) that use only real data; others copy the nearest
// real face (second order next to physical boundaries, docs/numerics.md §4.3 option (a)).
// `idx`: the row's tangential indices (a face split into sub-faces has one row per line).
void face_range(const Block& b, int d, const int idx[3], int& flo, int& fhi) {
  const int n = b.L.n(d);
  flo = -b.bc[face_id(d, 0)].row(idx)->reach;
  fhi = n - 2 + b.bc[face_id(d, 1)].row(idx)->reach;
}

FdsParams fds_params(const FlowParams& p) { return {p.beta, p.kappa, p.entropy, p.low_floor, p.low_scale, p.upwind_order}; }

// Index m of a periodic direction of n nodes brought into [0, n).
int periodic_image(int m, int n) { return ((m % n) + n) % n; }

// The face a node stencil reads at index f (faces f between nodes f and f + 1): itself inside
// [flo, fhi]; outside, in a periodic direction of n nodes its periodic image (the fifth-order
// stencil reaches one face past the two ghost layers), else the nearest real face.
int face_source(int f, int flo, int fhi, bool periodic, int n) {
  if (f >= flo && f <= fhi) return f;
  return periodic ? periodic_image(f, n) : std::clamp(f, flo, fhi);
}

// Whether node m's fifth-order stencil (faces m − 3 … m + 2) is all real faces.
bool five_ok(int m, int flo, int fhi, bool periodic) { return periodic || (m - 3 >= flo && m + 2 <= fhi); }

// Neighbouring spacings along a direction may differ by at most this factor where the
// fifth-order correction applies: its weights are a uniform grid's in index space, and on the
// overset sphere's background, stretched by 1.2 per cell, it diverged at CFL 100 where the
// cylinder's (1.1) converges (docs/numerics.md, "Fifth-order upwinding").
constexpr double kFiveStretch = 1.15;

// Block::smooth5[d]: a node is smooth when its six spacings along d (nodes m − 3 … m + 3, ghost
// layers and their extrapolated coordinates included) grow by at most kFiveStretch from one to
// the next; every node along a periodic direction (its images are not neighbours in space, and
// the periodic grids here are uniform). Once per block: the block-frame coordinates are fixed.
void five_smooth(Block& b, int d) {
  const Layout& L = b.L;
  Block::Smooth5& sm = b.smooth5[std::size_t(d)];
  if (!sm.line.empty()) return;
  sm.line.assign(std::size_t(L.nj) * std::size_t(L.nk), 1);
  if (b.periodic(d)) return;
  sm.node.assign(std::size_t(L.size), 1);
  const long s = L.stride(d);
  const int n = L.n(d);
  tbb::parallel_for(0, L.nk, [&](int k) {
    for (int j = 0; j < L.nj; ++j)
      for (int i = 0; i < L.ni; ++i) {
        const int md = d == 0 ? i : d == 1 ? j : k;
        const long o = L.at(i, j, k);
        auto h = [&](int t) {   // spacing between nodes m + t and m + t + 1, inside the two ghost layers
          const int a = std::clamp(md + t, -2, n + 1), c = std::clamp(md + t + 1, -2, n + 1);
          const long oa = o + long(a - md) * s, oc = o + long(c - md) * s;
          double q = 0;
          for (int x = 0; x < 3; ++x) q += (b.xb[x][oc] - b.xb[x][oa]) * (b.xb[x][oc] - b.xb[x][oa]);
          return std::sqrt(q);
        };
        bool ok = true;
        double prev = h(-3);
        for (int t = -2; t <= 2 && ok; ++t) {
          const double cur = h(t);
          ok = cur <= kFiveStretch * prev && prev <= kFiveStretch * cur;
          prev = cur;
        }
        if (!ok) {   // each (j, k) line is written by the task of its k only
          sm.node[std::size_t(o)] = 0;
          sm.line[std::size_t(j) + std::size_t(L.nj) * std::size_t(k)] = 0;
        }
      }
  });
}

// The fifth-order correction's weight for n nodes of the row starting at storage index o
// (stride 1 along i) on i-line (j, k): 0 where the grid is not smooth along d (Block::smooth5)
// or where the stencil (three nodes each way along d, `node(i, t)` the storage index of the t-th
// neighbour of node i) reaches an overset hole (iblank 0, graph/iblank.hpp; a hole keeps stale
// values), 1 elsewhere. With two fringe layers the hole rule drops the first solved node beside
// the fringe: it keeps the κ-scheme. Null when every weight is 1; a smooth line of a block
// without holes costs no pass.
template <class Node>
const double* five_weights(const Block& b, int d, FaceRows& fr, int j, int k, long o, std::size_t n, Node node) {
  const Block::Smooth5& sm = b.smooth5[std::size_t(d)];
  const bool smooth_line = sm.line[std::size_t(j) + std::size_t(b.L.nj) * std::size_t(k)] != 0;
  if (smooth_line && b.iblank.empty()) return nullptr;
  if (fr.keep.size() < n) fr.keep.assign(n, 1.0);
  bool all = true;
  for (std::size_t i = 0; i < n; ++i) {
    bool ok = smooth_line || sm.node[std::size_t(o + long(i))] != 0;
    if (!b.iblank.empty())
      for (int t = 1; t <= 3; ++t) ok = ok && b.iblank[std::size_t(node(i, -t))] != 0 && b.iblank[std::size_t(node(i, t))] != 0;
    fr.keep[i] = ok ? 1.0 : 0.0;
    all = all && ok;
  }
  return all ? nullptr : fr.keep.data();
}

}  // namespace

// The i-direction faces and node residuals of line (j, k).
template <class Arch>
static void pass_i_line(Block& b, const FdsParams& fp, FaceRows& fr, int j, int k) {
  const Layout& L = b.L;
  const bool five = fp.order == 5, per = b.periodic(0);
  const int extra = five ? 1 : 0;   // faces the stencil reads beyond the κ-scheme's, each side
  const int idx[3] = {0, j, k};
  int flo, fhi;
  face_range(b, 0, idx, flo, fhi);
  fr.ensure(L.ld + 8, 1);
  const FaceDiff F = fr.slot(0).shift(3);   // face f at F.shift(f), f = −3 … ni + 1
  long o = L.at(0, j, k);
  Q4 q = b.qv(b.q, o);
  Metric m = b.metric(0, o);
  flux_fds_face(Arch{}, q.shift(flo), q.shift(flo + 1), m.shift(flo), m.shift(flo + 1),
                F.shift(flo), std::size_t(fhi - flo + 1), fp);
  for (int f = -2 - extra; f <= L.ni + extra; ++f) {
    int src = face_source(f, flo, fhi, per, L.ni);
    if (src == f) continue;
    for (double* const* a : {&F.plus.p, &F.plus.u, &F.plus.v, &F.plus.w, &F.minus.p, &F.minus.u, &F.minus.v, &F.minus.w})
      (*a)[f] = (*a)[src];
  }
  const Q4w res = b.qw(b.res, o);
  flux_fds_node(Arch{}, q, m, 1, F.shift(-2), F.shift(-1), F, F.shift(1), res, std::size_t(L.ni), fp);
  if (five) {   // the nodes whose six faces are real
    int m0 = 0, m1 = L.ni;
    while (m0 < m1 && !five_ok(m0, flo, fhi, per)) ++m0;
    while (m1 > m0 && !five_ok(m1 - 1, flo, fhi, per)) --m1;
    if (m1 > m0) {
      const FaceDiff f6[6] = {F.shift(m0 - 3), F.shift(m0 - 2), F.shift(m0 - 1), F.shift(m0), F.shift(m0 + 1), F.shift(m0 + 2)};
      const double* keep = five_weights(b, 0, fr, j, k, o + m0, std::size_t(m1 - m0), [&](std::size_t i, int t) {
        const int ii = m0 + int(i) + t;   // inside the ghost layers, or a periodic image
        return o + (per ? periodic_image(ii, L.ni) : ii);
      });
      flux_fds_node5(Arch{}, f6, res.shift(m0), std::size_t(m1 - m0), fp, keep);
    }
  }
}

// The faces and node residuals along d = 1 or 2, marched along d with a ring of face rows (four
// for the κ-scheme, eight for the fifth-order stencil's six). A march covers the rows `lines`
// (i-rows at tangential index t = 0 … lines − 1: k for d = 1, j for d = 2) of every node m it is
// stepped to; d = 2 marches whole planes (a ring of face planes), so that the residual of a plane is
// finished while its fields are in cache.
template <class Arch>
class March {
 public:
  March(Block& b, int d, const FdsParams& fp, FaceRows& ring, FaceRows& scratch, int t0, int lines)
      : b_(b), d_(d), fp_(fp), ring_(ring), scratch_(scratch), t0_(t0), lines_(lines), n_(b.L.n(d)), s_(b.L.stride(d)),
        five_(fp.order == 5), per_(b.periodic(d)), lo_(ring.lo), hi_(ring.hi) {
    lo_.resize(std::size_t(lines));
    hi_.resize(std::size_t(lines));
    for (int l = 0; l < lines; ++l) {
      const int idx[3] = {0, d == 1 ? 0 : t0 + l, d == 1 ? t0 + l : 0};
      face_range(b, d, idx, lo_[std::size_t(l)], hi_[std::size_t(l)]);
    }
    ring_.ensure(b.L.ld, (five_ ? 8 : 4) * lines);
  }
  // The faces a march from node m0 reads before its first step.
  void start(int m0) {
    if (five_) face(m0 - 3);
    face(m0 - 2); face(m0 - 1); face(m0);
    if (five_) face(m0 + 1);
  }
  // Node m's residual along d (the faces up to m + 3/2, or m + 5/2, computed here).
  void step(int m) {
    face(m + (five_ ? 2 : 1));
    for (int l = 0; l < lines_; ++l) {
      const int t = t0_ + l;
      const long o = row(m, t);
      const Q4w res = b_.qw(b_.res, o);
      const std::size_t ni = std::size_t(b_.L.ni);
      flux_fds_node(Arch{}, b_.qv(b_.q, o), b_.metric(d_, o), s_, slot(m - 2, l), slot(m - 1, l), slot(m, l), slot(m + 1, l), res, ni, fp_);
      if (five_ && five_ok(m, lo_[std::size_t(l)], hi_[std::size_t(l)], per_)) {
        const FaceDiff f6[6] = {slot(m - 3, l), slot(m - 2, l), slot(m - 1, l), slot(m, l), slot(m + 1, l), slot(m + 2, l)};
        const double* keep = five_weights(b_, d_, scratch_, d_ == 1 ? m : t, d_ == 1 ? t : m, o, ni, [&](std::size_t i, int tt) {
          const int mm = m + tt;   // inside the ghost layers, or a periodic image
          return row(per_ ? periodic_image(mm, n_) : mm, t) + long(i);
        });
        flux_fds_node5(Arch{}, f6, res, ni, fp_, keep);
      }
    }
  }

 private:
  long row(int m, int t) const { return d_ == 1 ? b_.L.at(0, m, t) : b_.L.at(0, t, m); }
  FaceDiff slot(int f, int l) { return ring_.slot((five_ ? (f + 16) & 7 : (f + 8) & 3) * lines_ + l); }
  void face(int f) {
    for (int l = 0; l < lines_; ++l) {
      const long o = row(face_source(f, lo_[std::size_t(l)], hi_[std::size_t(l)], per_, n_), t0_ + l);
      Q4 q = b_.qv(b_.q, o);
      Metric m = b_.metric(d_, o);
      flux_fds_face(Arch{}, q, q.shift(s_), m, m.shift(s_), slot(f, l), std::size_t(b_.L.ni), fp_);
    }
  }
  Block& b_;
  const int d_;
  const FdsParams& fp_;
  FaceRows& ring_;
  FaceRows& scratch_;   // the fifth-order weights' row
  const int t0_, lines_, n_;
  const long s_;
  const bool five_, per_;
  std::vector<int>& lo_;
  std::vector<int>& hi_;   // face_range of each row (in the ring's buffer)
};

// Viscous, physical-time and source terms, spectral radii and the norms of plane k (each after
// the plane's convection is complete). acc: the plane's norms, in j order; defect: Σ R_p, Σ 1/J.
template <class Arch>
static void finish_plane(Block& b, const FlowParams& prm, const TimeTerm& tt, int k, ResNorms& acc, std::array<double, 2>& defect) {
  const Layout& L = b.L;
  const long strides[3] = {1, L.ld, L.sk};
  const double inv_re = 1.0 / prm.re;
  const bool unsteady = tt.b0 != 0.0;
  const bool act[3] = {direction_active(b, 0), direction_active(b, 1), direction_active(b, 2)};
  for (int j = 0; j < L.nj; ++j) {
    long o = L.at(0, j, k);
    const std::size_t n = std::size_t(L.ni);
    Q4w res = b.qw(b.res, o);
    viscous_node(Arch{}, b.qv(b.q, o), b.visc(o), strides, act, res, n, inv_re);
    if (unsteady) bdf_node(Arch{}, b.qv(b.q, o), b.qv(b.qn, o), b.qv(b.qnm1, o), b.geo[1] + o, tt.b0, tt.b1, tt.b2, res, n);
    if (b.has_source)
      for (int c = 0; c < 4; ++c) {
        double* r = b.res[c] + o;
        const double* sc = b.src[c] + o;
        simd_for<Arch>(n, [&](auto tag, std::size_t i) {
          using V = decltype(tag);
          v::store(r + i, v::load<V>(r + i) - v::load<V>(sc + i));
        });
      }
    for (int d = 0; d < 3; ++d) {
      if (act[d]) spectral_node(Arch{}, b.qv(b.q, o), b.metric(d, o), b.geo[0] + o, prm.beta, inv_re, b.r[d] + o, n);
      else std::fill(b.r[d] + o, b.r[d] + o + L.ni, 0.0);
    }
    // A slit's ends (1/J = 0 and S = 0: docs/numerics.md, "Slit") are set by their row, but
    // sit in the LU-SGS lines; their neighbour's radii keep the line's diagonal regular (their
    // Δq is zeroed after the line, so the value does not reach the solution).
    if (!b.fixed.empty())
      for (int i = 0; i + 1 < L.ni; ++i)
        if (b.fixed[std::size_t(o + i)] != 0 && b.geo[1][o + i] == 0.0)
          for (int d = 0; d < 3; ++d) b.r[d][o + i] = b.r[d][o + i + 1];
    if (j >= b.lo[1] && j < b.hi[1] && k >= b.lo[2] && k < b.hi[2]) {
      long os = o + b.lo[0];
      // overset holes and receivers (graph/iblank.hpp), nodes a boundary row sets (Block::fixed)
      if (!b.iblank.empty() || !b.fixed.empty())
        for (int i = b.lo[0]; i < b.hi[0]; ++i)
          if (!b.solved_node(o + i))
            for (int c = 0; c < 4; ++c) b.res[c][o + i] = 0.0;
      if (b.pin >= 0)
        for (int i = b.lo[0]; i < b.hi[0]; ++i) {
          defect[0] += b.res[0][o + i];
          defect[1] += b.geo[1][o + i];
        }
      else acc.add(residual_norms(Arch{}, b.qv(b.res, os), b.geo[0] + os, std::size_t(b.hi[0] - b.lo[0])));
    }
  }
}

// Planes marched per task at least (the k march's start recomputes three face planes).
constexpr int kSlabPlanes = 8;

// One pass over memory: the block is cut into slabs of k planes, one task each, and each slab is
// marched plane by plane: a plane's i, j and k convection, then its viscous, time and source
// terms, radii and norms, while its fields are still in cache (each of the four used to stream
// the whole block). Every node's sums run in the same order as term-by-term passes would, and a
// face at a slab's edge is computed from the same data by both slabs, so the result does not
// depend on the slab count (nor, then, on the thread count).
template <class Arch>
ResNorms residual(Block& b, const FlowParams& prm, const TimeTerm& tt) {
  static tbb::enumerable_thread_specific<FaceRows> tls_rows, tls_ring;   // scratch, allocated once per thread
  const Layout& L = b.L;
  if (prm.upwind_order == 5)
    for (int d = 0; d < 3; ++d) five_smooth(b, d);
  const FdsParams fp = fds_params(prm);
  const bool act[3] = {direction_active(b, 0), direction_active(b, 1), direction_active(b, 2)};
  std::vector<ResNorms> slots(std::size_t(L.nk));
  std::vector<std::array<double, 2>> defect(std::size_t(L.nk), {0.0, 0.0});   // Σ R_p, Σ 1/J
  const int slabs = std::clamp(L.nk / kSlabPlanes, 1, 2 * tbb::this_task_arena::max_concurrency());
  tbb::parallel_for(0, slabs, [&](int s) {
    const int k0 = int(long(L.nk) * s / slabs), k1 = int(long(L.nk) * (s + 1) / slabs);
    FaceRows& rows = tls_rows.local();
    FaceRows& ring = tls_ring.local();
    std::optional<March<Arch>> mk;
    if (act[2]) {
      mk.emplace(b, 2, fp, ring, rows, 0, L.nj);
      mk->start(k0);
    }
    for (int k = k0; k < k1; ++k) {
      for (int j = 0; j < L.nj; ++j)   // only node rows are ever read
        for (int c = 0; c < 4; ++c)    // the padded SIMD lanes too (kernels/simd.hpp), so they never accumulate
          std::fill(b.res[c] + L.at(0, j, k), b.res[c] + L.at(0, j, k) + long(padded_count(std::size_t(L.ni))), 0.0);
      if (act[0])
        for (int j = 0; j < L.nj; ++j) pass_i_line<Arch>(b, fp, rows, j, k);
      if (act[1]) {
        March<Arch> mj(b, 1, fp, rows, rows, k, 1);   // its ring in the i rows' buffer (done with)
        mj.start(0);
        for (int j = 0; j < L.nj; ++j) mj.step(j);
      }
      if (act[2]) mk->step(k);
      finish_plane<Arch>(b, prm, tt, k, slots[std::size_t(k)], defect[std::size_t(k)]);
    }
  });
  if (b.pin >= 0) {   // closed domain: project R_p, then the norms (fixed-order sums)
    double sr = 0, sv = 0;
    for (auto& d : defect) { sr += d[0]; sv += d[1]; }
    const double shift = sr / sv;
    tbb::parallel_for(b.lo[2], b.hi[2], [&](int k) {
      ResNorms acc;
      for (int j = b.lo[1]; j < b.hi[1]; ++j) {
        long os = L.at(b.lo[0], j, k);
        for (int i = 0; i < b.hi[0] - b.lo[0]; ++i) b.res[0][os + i] -= shift * b.geo[1][os + i];
        acc.add(residual_norms(Arch{}, b.qv(b.res, os), b.geo[0] + os, std::size_t(b.hi[0] - b.lo[0])));
      }
      slots[std::size_t(k)] = acc;
    });
  }
  ResNorms total;
  for (auto& s : slots) total.add(s);
  return total;
}

template ResNorms residual<kernels::arch>(Block&, const FlowParams&, const TimeTerm&);
template ResNorms residual<kernels::scalar>(Block&, const FlowParams&, const TimeTerm&);

}  // namespace flapsim::flow
