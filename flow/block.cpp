#include "flow/block.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include <tbb/parallel_for.h>

#include "common/error.hpp"
#include "kernels/metrics_K.hpp"
#include "kernels/motion_K.hpp"

namespace flapsim::flow {

using kernels::Layout;

// Ghost filling along one direction for every line of a box-shaped array (used for the
// 3-ghost coordinate box and for the 2-ghost field layout alike).
template <class At>
static void for_lines(int dir, const int n[3], int g, At&& line) {
  int a = (dir + 1) % 3, b = (dir + 2) % 3;
  tbb::parallel_for(-g, n[b] + g, [&](int jb) {
    for (int ja = -g; ja < n[a] + g; ++ja) line(a, ja, b, jb);
  });
}

Block make_block(const kernels::GridPoints& gp, const std::array<FaceBc, 6>& bc, const std::string& file) {
  Block b;
  b.name = gp.name;
  b.bc = bc;
  int n[3] = {gp.ni, gp.nj, gp.nk};
  int ng0[3] = {gp.ni, gp.nj, gp.nk};
  for (int d = 0; d < 3; ++d) {
    bool per_lo = bc[face_id(d, 0)].type->ghost == Ghost::periodic, per_hi = bc[face_id(d, 1)].type->ghost == Ghost::periodic;
    if (per_lo != per_hi)
      throw InputError(file, "bc", "periodic on both faces of a direction (block " + gp.name + ", direction " + std::to_string(d) + ")");
    if (per_lo) {
      if (n[d] < 2) throw InputError(file, "grid", "at least 2 points in a periodic direction (the last repeats the first)");
      n[d] -= 1;
      int idx0[3] = {0, 0, 0}, idx1[3] = {0, 0, 0};
      idx1[d] = ng0[d] - 1;
      auto p0 = gp.at(idx0[0], idx0[1], idx0[2]), p1 = gp.at(idx1[0], idx1[1], idx1[2]);
      b.period[d] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
    } else if (n[d] < 3) {
      throw InputError(file, "grid", "at least 3 points in a non-periodic direction (block " + gp.name + ")");
    }
  }
  // Axis faces: every line of the face along one tangential direction (the ring, periodic)
  // collapses to a point; the ring direction is stored for the BC.
  double ext = 0;
  for (int c = 0; c < 3; ++c) {
    double lo = 1e300, hi = -1e300;
    for (int k = 0; k < gp.nk; ++k)
      for (int j = 0; j < gp.nj; ++j)
        for (int i = 0; i < gp.ni; ++i) { lo = std::min(lo, gp.at(i, j, k)[c]); hi = std::max(hi, gp.at(i, j, k)[c]); }
    ext = std::max(ext, hi - lo);
  }
  for (int f = 0; f < 6; ++f) {
    if (!bc[std::size_t(f)].type->collapsed) continue;
    const int d = f / 2, edge = f % 2 == 0 ? 0 : ng0[d] - 1;
    for (int a : {(d + 1) % 3, (d + 2) % 3}) {
      const int t = 3 - d - a;
      bool collapsed = true;
      for (int jt = 0; jt < ng0[t] && collapsed; ++jt)
        for (int ja = 1; ja < ng0[a] && collapsed; ++ja) {
          int i0[3], i1[3];
          i0[d] = i1[d] = edge; i0[t] = i1[t] = jt; i0[a] = 0; i1[a] = ja;
          auto p0 = gp.at(i0[0], i0[1], i0[2]), p1 = gp.at(i1[0], i1[1], i1[2]);
          double s = 0;
          for (int c = 0; c < 3; ++c) s += (p1[c] - p0[c]) * (p1[c] - p0[c]);
          collapsed = std::sqrt(s) <= 1e-10 * ext;
        }
      if (collapsed) { b.ring[std::size_t(f)] = a; break; }
    }
    if (b.ring[std::size_t(f)] < 0 || bc[std::size_t(face_id(b.ring[std::size_t(f)], 0))].type->ghost != Ghost::periodic)
      throw InputError(file, "bc", std::string("an axis face whose nodes collapse along a periodic direction (block ") + gp.name + ", face " +
                                       std::to_string(f) + ")");
  }
  // Sub-faces (block.hpp, FaceBc) and slits (Ghost::fold; docs/numerics.md, "Slit").
  auto tangential = [](int d, int a) { return a != d && a >= 0 && a < 3; };
  for (int f = 0; f < 6; ++f) {
    const FaceBc& fb = bc[std::size_t(f)];
    const int d = f / 2;
    const std::string where = " (block " + gp.name + ", face " + std::to_string(f) + ")";
    if (fb.part != nullptr) {
      if (!tangential(d, fb.part_dir) || (d != 0 && fb.part_dir == 0))
        throw InputError(file, "bc", "a sub-face range along a tangential direction other than i" + where);
      for (Bc r : {fb.type, fb.part})
        if (r->collapsed || r->ghost == Ghost::periodic)
          throw InputError(file, "bc", "no axis or periodic row on a face split into sub-faces" + where);
    }
    if (fb.type->ghost != Ghost::fold && (fb.part == nullptr || fb.part->ghost != Ghost::fold)) continue;
    for (int a : {(d + 1) % 3, (d + 2) % 3})
      if (bc[std::size_t(face_id(a, 0))].type->ghost == Ghost::periodic && b.period[a] == std::array<double, 3>{0, 0, 0}) b.fold[std::size_t(f)] = a;
    if (b.fold[std::size_t(f)] < 0)
      throw InputError(file, "bc", "a slit face with a closed periodic tangential direction (an O around the section)" + where);
  }
  auto mirror = [&](int f, int t) { const int np = n[b.fold[std::size_t(f)]]; return ((np - t) % np + np) % np; };
  // The row of face f on the line with index idx (tangential components, ghosts clamped).
  auto row_at = [&](int f, const int idx[3]) {
    const FaceBc& fb = bc[std::size_t(f)];
    if (fb.part == nullptr) return fb.type;
    return fb.row(std::clamp(idx[fb.part_dir], 0, n[fb.part_dir] - 1));
  };
  for (int f = 0; f < 6; ++f) {   // a slit's paired nodes must be one point
    if (b.fold[std::size_t(f)] < 0) continue;
    const int d = f / 2, a = (d + 1) % 3, c = (d + 2) % 3, p = b.fold[std::size_t(f)];
    for (int jc = 0; jc < n[c]; ++jc)
      for (int ja = 0; ja < n[a]; ++ja) {
        int idx[3];
        idx[d] = f % 2 == 0 ? 0 : n[d] - 1; idx[a] = ja; idx[c] = jc;
        if (row_at(f, idx)->ghost != Ghost::fold) continue;
        int mi[3] = {idx[0], idx[1], idx[2]};
        mi[p] = mirror(f, idx[p]);
        auto p0 = gp.at(idx[0], idx[1], idx[2]), p1 = gp.at(mi[0], mi[1], mi[2]);
        double s2 = 0;
        for (int e = 0; e < 3; ++e) s2 += (p1[e] - p0[e]) * (p1[e] - p0[e]);
        if (!(std::sqrt(s2) <= 1e-10 * ext)) {
          std::ostringstream o;
          o << "a slit whose paired nodes coincide (block " << gp.name << ", face " << f << ", node (" << idx[0] << ", " << idx[1]
            << ", " << idx[2] << ") is " << std::sqrt(s2) << " from its mirror)";
          throw InputError(file, "grid", o.str());
        }
      }
  }
  // Zero-thickness rows of a slit face that another row sets (a wing's root and tip stations,
  // where the wall closes onto the sheet): every node coincides with its mirror, so for the
  // coordinates the face is the sheet there too and the ghosts fold. The metrics of the sheet's
  // nodes next to such a row read its ghosts (S^i, S^k through the cross derivatives): with
  // extrapolated ghosts they came from another geometry than the mirror metrics copied below
  // the sheet, and Σ δ S = 0 failed there by 4 % (free stream not preserved).
  std::array<std::vector<char>, 6> sheet_row;
  for (int f = 0; f < 6; ++f) {
    if (b.fold[std::size_t(f)] < 0) continue;
    const int d = f / 2, p = b.fold[std::size_t(f)], q = 3 - d - p;
    sheet_row[std::size_t(f)].assign(std::size_t(n[q]), 1);
    for (int jq = 0; jq < n[q]; ++jq)
      for (int jp = 0; jp < n[p] && sheet_row[std::size_t(f)][std::size_t(jq)]; ++jp) {
        int idx[3], mi[3];
        idx[d] = mi[d] = f % 2 == 0 ? 0 : n[d] - 1; idx[q] = mi[q] = jq; idx[p] = jp; mi[p] = mirror(f, jp);
        auto p0 = gp.at(idx[0], idx[1], idx[2]), p1 = gp.at(mi[0], mi[1], mi[2]);
        double s2 = 0;
        for (int e = 0; e < 3; ++e) s2 += (p1[e] - p0[e]) * (p1[e] - p0[e]);
        if (!(std::sqrt(s2) <= 1e-10 * ext)) sheet_row[std::size_t(f)][std::size_t(jq)] = 0;
      }
  }
  auto coord_ghost = [&](int f, const int idx[3]) {
    const Ghost t = row_at(f, idx)->ghost;
    if (t == Ghost::fold || b.fold[std::size_t(f)] < 0) return t;
    const int q = 3 - f / 2 - b.fold[std::size_t(f)];
    return sheet_row[std::size_t(f)][std::size_t(std::clamp(idx[q], 0, n[q] - 1))] ? Ghost::fold : t;
  };
  auto on_axis = [&](int i, int j, int k) {
    const int idx[3] = {i, j, k};
    for (int f = 0; f < 6; ++f)
      if (b.ring[std::size_t(f)] >= 0 && idx[f / 2] == (f % 2 == 0 ? 0 : n[f / 2] - 1)) return f;
    return -1;
  };
  b.L = Layout(n[0], n[1], n[2]);
  // Coordinates on a box with three ghost layers (metrics need two derivative levels).
  kernels::Box box{{n[0], n[1], n[2]}, 3};
  std::array<std::vector<double>, 3> X;
  for (auto& c : X) c.assign(std::size_t(box.size()), 0.0);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        auto p = gp.at(i, j, k);
        for (int c = 0; c < 3; ++c) X[c][std::size_t(box.at(i, j, k))] = p[c];
      }
  const int G = 3;
  for (int d = 0; d < 3; ++d) {
    for_lines(d, n, G, [&](int a, int ja, int bb, int jb) {
      auto at = [&](int m) { int idx[3]; idx[d] = m; idx[a] = ja; idx[bb] = jb; return std::size_t(box.at(idx[0], idx[1], idx[2])); };
      for (int side = 0; side < 2; ++side) {
        const int f = face_id(d, side);
        int lidx[3];
        lidx[d] = 0; lidx[a] = ja; lidx[bb] = jb;
        const Ghost t = coord_ghost(f, lidx);
        int edge = side == 0 ? 0 : n[d] - 1, dirn = side == 0 ? -1 : 1;
        // slit: layer g outside is layer g inside the mirror line
        auto mirror_at = [&](int m) {
          int idx[3];
          idx[d] = m; idx[a] = ja; idx[bb] = jb;
          idx[b.fold[std::size_t(f)]] = mirror(f, idx[b.fold[std::size_t(f)]]);
          return std::size_t(box.at(idx[0], idx[1], idx[2]));
        };
        std::array<double, 3> nrm{0, 0, 0};
        if (t == Ghost::mirror) {   // plane normal from the first grid line off the plane
          double s = 0;
          for (int c = 0; c < 3; ++c) { nrm[c] = X[c][at(edge - dirn)] - X[c][at(edge)]; s += nrm[c] * nrm[c]; }
          for (auto& v : nrm) v /= std::sqrt(s);
        }
        for (int g = 1; g <= G; ++g) {
          int m = edge + dirn * g;
          for (int c = 0; c < 3; ++c) {
            double v;
            if (t == Ghost::periodic) v = X[c][at(side == 0 ? m + n[d] : m - n[d])] + (side == 0 ? -1 : 1) * b.period[d][c];
            else if (t == Ghost::fold) v = X[c][mirror_at(edge - dirn * g)];
            else if (t == Ghost::mirror) {
              double dd = 0;
              for (int e = 0; e < 3; ++e) dd += (X[e][at(edge - dirn * g)] - X[e][at(edge)]) * nrm[e];
              v = X[c][at(edge - dirn * g)] - 2 * dd * nrm[c];
            } else v = 2 * X[c][at(m - dirn)] - X[c][at(m - 2 * dirn)];
            X[c][at(m)] = v;
          }
        }
      }
    });
  }
  auto M = kernels::metrics_conservative(box, X);
  kernels::Box mb{{n[0], n[1], n[2]}, 2};
  // A slit's ends (the nodes that are their own mirror: a zero-thickness section's leading and
  // trailing edges) are branch points of the map: r along the fold direction vanishes there, so
  // 1/J = 0 (to round-off) by topology. Their S^l stay as computed, so the metric identity holds
  // at their neighbours; the slit row sets their values (docs/numerics.md, "Slit").
  std::vector<std::array<int, 3>> degenerate;   // (i, j, k), filled below
  auto slit_end = [&](int i, int j, int k) {
    const int idx[3] = {i, j, k};
    for (int f = 0; f < 6; ++f)
      if (b.fold[std::size_t(f)] >= 0 && idx[f / 2] == (f % 2 == 0 ? 0 : n[f / 2] - 1) &&
          mirror(f, idx[b.fold[std::size_t(f)]]) == idx[b.fold[std::size_t(f)]])
        return true;
    return false;
  };
  const double vol_zero = 1e-12 * ext * ext * ext;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        double& v = M.vol[std::size_t(mb.at(i, j, k))];
        if (!(v > 0) && std::fabs(v) <= vol_zero && slit_end(i, j, k)) {
          v = 0.0;
          degenerate.push_back({i, j, k});
          continue;
        }
        if (!(v > 0) && on_axis(i, j, k) < 0) {
          std::ostringstream o;
          o << "a positive Jacobian in every cell (block " << gp.name << ", node (" << i << ", " << j << ", " << k
            << ") has 1/J = " << v << "; is the grid left-handed?)";
          throw InputError(file, "grid", o.str());
        }
      }
  const Layout& L = b.L;
  b.xb = kernels::FieldSet(L, 3);
  b.x = kernels::FieldSet(L, 3);
  b.Sb = kernels::FieldSet(L, 9);
  b.S = kernels::FieldSet(L, 12);
  b.geo = kernels::FieldSet(L, 8);
  for (int k = -2; k < n[2] + 2; ++k)
    for (int j = -2; j < n[1] + 2; ++j)
      for (int i = -2; i < n[0] + 2; ++i) {
        long o = L.at(i, j, k);
        for (int c = 0; c < 3; ++c) b.xb[c][o] = X[c][std::size_t(box.at(i, j, k))];
        // metrics valid on [-1, n]; the outer ghost layer takes its neighbour's value
        int ii = std::clamp(i, -1, n[0]), jj = std::clamp(j, -1, n[1]), kk = std::clamp(k, -1, n[2]);
        std::size_t m = std::size_t(mb.at(ii, jj, kk));
        for (int d = 0; d < 3; ++d)
          for (int c = 0; c < 3; ++c) b.Sb[3 * d + c][o] = M.S[d][c][m];
        double vol = M.vol[m];
        b.geo[1][o] = vol;
        b.geo[0][o] = vol != 0 ? 1.0 / vol : 0.0;
      }
  // Periodic directions: ghosts are exact copies of their partners (metrics and volume).
  for (int d = 0; d < 3; ++d) {
    if (!b.periodic(d)) continue;
    for_lines(d, n, 2, [&](int a, int ja, int bb, int jb) {
      auto at = [&](int m) { int idx[3]; idx[d] = m; idx[a] = ja; idx[bb] = jb; return L.at(idx[0], idx[1], idx[2]); };
      for (int g = 1; g <= 2; ++g) {
        long lo = at(-g), lop = at(n[d] - g), hi = at(n[d] - 1 + g), hip = at(g - 1);
        for (int c = 0; c < 9; ++c) { b.Sb[c][lo] = b.Sb[c][lop]; b.Sb[c][hi] = b.Sb[c][hip]; }
        for (int c = 0; c < 2; ++c) { b.geo[c][lo] = b.geo[c][lop]; b.geo[c][hi] = b.geo[c][hip]; }
      }
    });
  }
  // Slit faces: the ghost layers are the mirror lines' nodes with ξ^d and ξ^p reversed, so
  // S^d and S^p change sign there, S of the third direction and 1/J do not.
  for (int f = 0; f < 6; ++f) {
    if (b.fold[std::size_t(f)] < 0) continue;
    const int d = f / 2, p = b.fold[std::size_t(f)], side = f % 2;
    const int edge = side == 0 ? 0 : n[d] - 1, dirn = side == 0 ? -1 : 1;
    for_lines(d, n, 2, [&](int a, int ja, int bb, int jb) {
      int idx[3];
      idx[d] = 0; idx[a] = ja; idx[bb] = jb;
      if (row_at(f, idx)->ghost != Ghost::fold) return;
      for (int g = 1; g <= 2; ++g) {
        idx[d] = edge + dirn * g;
        const long og = L.at(idx[0], idx[1], idx[2]);
        int mi[3] = {idx[0], idx[1], idx[2]};
        mi[d] = edge - dirn * g;
        mi[p] = mirror(f, idx[p]);
        const long os = L.at(mi[0], mi[1], mi[2]);
        for (int l = 0; l < 3; ++l)
          for (int c = 0; c < 3; ++c) b.Sb[3 * l + c][og] = (l == 3 - d - p ? 1.0 : -1.0) * b.Sb[3 * l + c][os];
        for (int c = 0; c < 2; ++c) b.geo[c][og] = b.geo[c][os];
      }
    });
  }
  // Axis nodes (ghosts along the face included): the limits of the degenerate metrics. The area
  // vectors of the face direction and of the other tangential one vanish (they contain the
  // ring tangent r_ring = 0), so do 1/J and J·S·S (both go like the distance to the axis).
  for (int k = -2; k < n[2] + 2; ++k)
    for (int j = -2; j < n[1] + 2; ++j)
      for (int i = -2; i < n[0] + 2; ++i) {
        const int f = on_axis(i, j, k);
        if (f < 0) continue;
        const long o = L.at(i, j, k);
        b.geo[0][o] = b.geo[1][o] = 0.0;
        for (int d = 0; d < 3; ++d)
          if (d != b.ring[std::size_t(f)])
            for (int c = 0; c < 3; ++c) b.Sb[3 * d + c][o] = 0.0;
      }
  // a^{lm} = J Ŝ^l·Ŝ^m (rotation invariant, so computed once in the block frame)
  const int pairs[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
  for (long o = 0; o < L.size; ++o)
    for (int p = 0; p < 6; ++p) {
      int l = pairs[p][0], m = pairs[p][1];
      double dot = 0;
      for (int c = 0; c < 3; ++c) dot += b.Sb[3 * l + c][o] * b.Sb[3 * m + c][o];
      b.geo[2 + p][o] = b.geo[0][o] * dot;
    }
  auto solved = [&](int f) { return bc[std::size_t(f)].type->solved || (bc[std::size_t(f)].part != nullptr && bc[std::size_t(f)].part->solved); };
  for (int d = 0; d < 3; ++d) {
    b.lo[d] = solved(face_id(d, 0)) ? 0 : 1;
    b.hi[d] = n[d] - (solved(face_id(d, 1)) ? 0 : 1);
  }
  // Nodes of a solved face that its other row, or a slit's degenerate end, sets.
  auto fix = [&](long o) {
    if (b.fixed.empty()) b.fixed.assign(std::size_t(L.size), 0);
    b.fixed[std::size_t(o)] = 1;
  };
  for (int f = 0; f < 6; ++f) {
    const FaceBc& fb = bc[std::size_t(f)];
    if (fb.part == nullptr || !solved(f)) continue;
    const int d = f / 2, a = (d + 1) % 3, c = (d + 2) % 3;
    for (int jc = 0; jc < n[c]; ++jc)
      for (int ja = 0; ja < n[a]; ++ja) {
        int idx[3];
        idx[d] = f % 2 == 0 ? 0 : n[d] - 1; idx[a] = ja; idx[c] = jc;
        if (!fb.row(idx)->solved) fix(L.at(idx[0], idx[1], idx[2]));
      }
  }
  for (const auto& e : degenerate) {
    const long o = L.at(e[0], e[1], e[2]);
    fix(o);
    if (e[0] >= b.lo[0] && e[0] + 1 < n[0] && e[1] >= b.lo[1] && e[1] < b.hi[1] && e[2] >= b.lo[2] && e[2] < b.hi[2])
      b.sheet_ends.push_back(o);
  }
  bool closed = false, open = false;
  for (auto& f : bc)
    for (Bc r : {f.type, f.part})
      if (r != nullptr) {
        closed = closed || r->solid;
        open = open || r->holds_pressure;
      }
  if (closed && !open)
    b.pin = b.L.at((b.lo[0] + b.hi[0]) / 2, (b.lo[1] + b.hi[1]) / 2, (b.lo[2] + b.hi[2]) / 2);
  for (auto* f : {&b.q, &b.qn, &b.qnm1, &b.res, &b.dq}) *f = kernels::FieldSet(L, 4);
  b.r = kernels::FieldSet(L, 3);
  apply_motion(b, RigidMotion{});
  return b;
}

void apply_motion(Block& b, const RigidMotion& m) {
  double R[9];
  for (int a = 0; a < 3; ++a)
    for (int c = 0; c < 3; ++c) R[3 * a + c] = m.R[a][c];
  const double* xb[3] = {b.xb[0], b.xb[1], b.xb[2]};
  const double* Sb[9];
  for (int c = 0; c < 9; ++c) Sb[c] = b.Sb[c];
  double* x[3] = {b.x[0], b.x[1], b.x[2]};
  double* S[12];
  for (int c = 0; c < 12; ++c) S[c] = b.S[c];
  const long plane = b.L.sk;   // one k-plane (with ghosts) per task
  tbb::parallel_for(long(0), b.L.size / plane, [&](long kp) {
    const long o = kp * plane;
    const double* xbo[3] = {xb[0] + o, xb[1] + o, xb[2] + o};
    const double* Sbo[9];
    for (int c = 0; c < 9; ++c) Sbo[c] = Sb[c] + o;
    double* xo[3] = {x[0] + o, x[1] + o, x[2] + o};
    double* So[12];
    for (int c = 0; c < 12; ++c) So[c] = S[c] + o;
    kernels::rigid_motion(kernels::arch{}, xbo, Sbo, R, m.X0.data(), m.V0.data(), m.omega.data(), xo, So, std::size_t(plane));
  });
  b.motion = m;
}

void fill_ghosts(Block& b, kernels::FieldSet& f) {
  const Layout& L = b.L;
  int n[3] = {L.ni, L.nj, L.nk};
  for (int d = 0; d < 3; ++d) {
    for_lines(d, n, 2, [&](int a, int ja, int bb, int jb) {
      auto at = [&](int m) { int idx[3]; idx[d] = m; idx[a] = ja; idx[bb] = jb; return L.at(idx[0], idx[1], idx[2]); };
      for (int side = 0; side < 2; ++side) {
        const int fi = face_id(d, side);
        const FaceBc& fb = b.bc[std::size_t(fi)];
        int lidx[3];
        lidx[d] = 0; lidx[a] = ja; lidx[bb] = jb;
        const Ghost t = fb.part == nullptr ? fb.type->ghost : fb.row(std::clamp(lidx[fb.part_dir], 0, n[fb.part_dir] - 1))->ghost;
        int edge = side == 0 ? 0 : n[d] - 1, dirn = side == 0 ? -1 : 1;
        long oe = at(edge);
        auto mirror_at = [&](int m) {   // slit: the mirror line's node
          const int p = b.fold[std::size_t(fi)], np = n[p];
          int idx[3];
          idx[d] = m; idx[a] = ja; idx[bb] = jb;
          idx[p] = ((np - idx[p]) % np + np) % np;
          return L.at(idx[0], idx[1], idx[2]);
        };
        double nx = 0, ny = 0, nz = 0;
        if (t == Ghost::mirror) {
          nx = b.S[4 * d][oe]; ny = b.S[4 * d + 1][oe]; nz = b.S[4 * d + 2][oe];
          double s = std::sqrt(nx * nx + ny * ny + nz * nz);
          nx /= s; ny /= s; nz /= s;
        }
        for (int g = 1; g <= 2; ++g) {
          long og = at(edge + dirn * g);
          long src = t == Ghost::periodic ? at(side == 0 ? n[d] - g : g - 1)
                   : t == Ghost::mirror ? at(edge - dirn * g) : t == Ghost::fold ? mirror_at(edge - dirn * g) : oe;
          for (int c = 0; c < 4; ++c) f[c][og] = f[c][src];
          if (t == Ghost::mirror) {
            double un = f[1][og] * nx + f[2][og] * ny + f[3][og] * nz;
            f[1][og] -= 2 * un * nx; f[2][og] -= 2 * un * ny; f[3][og] -= 2 * un * nz;
          }
        }
      }
    });
  }
}

}  // namespace flapsim::flow
