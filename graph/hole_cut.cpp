#include "graph/hole_cut.hpp"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>


namespace flapsim::graph {

using kernels::Layout;
using P3 = HoleCutter::P3;

namespace {
P3 node(const kernels::FieldSet& x, long o) { return {x[0][o], x[1][o], x[2][o]}; }
int wrap(int i, int n) { return ((i % n) + n) % n; }
}  // namespace

HoleCutter::HoleCutter(const std::vector<flow::Block>& blocks, double margin)
    : margin_(margin) {
  const int nb = int(blocks.size());
  for (int bi = 0; bi < nb; ++bi) {
    const flow::Block& b = blocks[std::size_t(bi)];
    const Layout& L = b.L;
    for (int f = 0; f < 6; ++f) {
      const flow::FaceBc& fb = b.bc[std::size_t(f)];
      if (!fb.solid()) continue;   // a wall face, or a face with a wall sub-face
      const int d = f / 2, side = f % 2, a = (d + 1) % 3, c = (d + 2) % 3;
      Wall w;
      w.block = bi;
      const int edge = side == 0 ? 0 : L.n(d) - 1, in = side == 0 ? 1 : -1;
      for (int jc = 0; jc < L.n(c); ++jc)
        for (int ja = 0; ja < L.n(a); ++ja) {
          int idx[3];
          idx[d] = edge; idx[a] = ja; idx[c] = jc;
          if (!fb.row(idx)->solid) continue;
          long o = L.at(idx[0], idx[1], idx[2]);
          P3 x = node(b.xb, o), y = node(b.xb, o + in * L.stride(d)), nrm;
          double s = 0;
          for (int e = 0; e < 3; ++e) { nrm[e] = y[e] - x[e]; s += nrm[e] * nrm[e]; }
          for (auto& v : nrm) v /= std::sqrt(s);
          w.x.push_back(x);
          w.n.push_back(nrm);
        }
      P3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
      for (auto& x : w.x)
        for (int e = 0; e < 3; ++e) { lo[e] = std::min(lo[e], x[e]); hi[e] = std::max(hi[e], x[e]); }
      auto at = [&](long t) { return w.x[std::size_t(t)]; };
      w.bins = BinIndex(lo, hi, long(w.x.size()), 2.0, at, at);
      walls_.push_back(std::move(w));
    }
  }
}

// Inside the body (or within the hole margin of its wall): the signed distance to the nearest
// wall node along that node's normal, (x̂ − x̂_w)·n̂, is below the margin. The nearest node is
// searched in growing shells of wall bins until one is found, plus one more shell.
bool HoleCutter::inside_body(const Wall& w, const P3& pb) const {
  const double reach = margin_;
  const P3 &lo = w.bins.lo(), &hi = w.bins.hi();
  for (int e = 0; e < 3; ++e)
    if (pb[e] < lo[e] - reach || pb[e] > hi[e] + reach) return false;
  double bd = 1e300;
  int bt = -1, found_at = -1, shell = 0;
  w.bins.for_shells(
      pb,
      [&](int r) {
        shell = r;
        return !(found_at >= 0 && r > found_at + 1);
      },
      [&](long bin) {
        for (const std::int32_t* t = w.bins.begin(bin); t != w.bins.end(bin); ++t) {
          const P3& x = w.x[std::size_t(*t)];
          double d2 = (x[0] - pb[0]) * (x[0] - pb[0]) + (x[1] - pb[1]) * (x[1] - pb[1]) + (x[2] - pb[2]) * (x[2] - pb[2]);
          if (d2 < bd) { bd = d2; bt = *t; if (found_at < 0) found_at = shell; }
        }
      });
  if (bt < 0) return false;
  const P3 &x = w.x[std::size_t(bt)], &n = w.n[std::size_t(bt)];
  return (pb[0] - x[0]) * n[0] + (pb[1] - x[1]) * n[1] + (pb[2] - x[2]) * n[2] < margin_;
}

void HoleCutter::cut(std::vector<flow::Block>& blocks) const {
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
            if (inside_body(w, body.motion.to_local(node(b.x, o)))) b.iblank[std::size_t(o)] = ib_hole;
          }
      });
    }
  }
}

void mark_fringes(flow::Block& b, const OversetFaces& faces, int layers) {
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

}  // namespace flapsim::graph
