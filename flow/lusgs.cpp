// LU-SGS sweeps over a block (kernels/lusgs_K.hpp) on a fixed partition into chunks along j or
// k, whichever has more solved planes. Chunks sweep concurrently; the
// coupling across a chunk interface is dropped from the left-hand side (block Jacobi), so the
// result depends on the chunk count (a case parameter) and never on the thread count. With the
// block split, solver.sweeps > 1 adds symmetric block Gauss–Seidel sweeps (docs/numerics.md).
#include <algorithm>
#include <array>
#include <type_traits>
#include <vector>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "flow/sweeps.hpp"
#include "kernels/lusgs_K.hpp"

namespace flapsim::flow {

using namespace kernels;

namespace {
// Per-thread buffers: the accumulated neighbour terms and the recurrence coefficients of a
// line, and (block split) D⁻¹ and the three directions' Jacobian coefficients of every line of
// the chunk the thread sweeps — a chunk is swept start to end by one task, so the buffer never
// mixes chunks. T: the precision the split's left-hand side computes in (double for the scalar
// split, float for the block split: kernels/lusgs_K.hpp), W its SIMD lanes.
template <class T>
struct Line {
  using vec = std::vector<T, xsimd::aligned_allocator<T, 64>>;
  static constexpr long W = long(std::is_same_v<T, float> ? fsimd_width : simd_width);
  vec buf, dinv, jac;
  std::conditional_t<std::is_same_v<T, float>, Q4fw, Q4w> acc;
  LineCoeffsT<T> c;
  long ld = 0, lj = 0;
  void ensure(long ld_, long lines_dinv) {
    ld = ld_ + W;         // the padded SIMD lanes of a line (kernels/lusgs_K.hpp)
    lj = ld + 2 * W;      // the i coefficients also at i = −1 and n, from an aligned origin
    if (long(buf.size()) < 24 * ld) buf.assign(std::size_t(24 * ld), T(0));
    if (long(dinv.size()) < 16 * ld * lines_dinv) dinv.assign(std::size_t(16 * ld * lines_dinv), T(0));
    if (long(jac.size()) < 12 * lj * lines_dinv) jac.assign(std::size_t(12 * lj * lines_dinv), T(0));
    T* p = buf.data();
    acc = {p, p + ld, p + 2 * ld, p + 3 * ld};
    for (int e = 0; e < 16; ++e) c.m[e] = p + (4 + e) * ld;
    for (int e = 0; e < 4; ++e) c.b[e] = p + (20 + e) * ld;
  }
  void dinv_line(long line, T* out[16]) {
    for (int e = 0; e < 16; ++e) out[e] = dinv.data() + (16 * line + e) * ld;
  }
  JacCoeffs jac_line(long line, int d) {
    static_assert(std::is_same_v<T, float>, "the Jacobian coefficients are the block split's");
    T* p = jac.data() + (12 * line + 4 * d) * lj + W;
    return {{p, p + lj, p + 2 * lj, p + 3 * lj}};
  }
};

template <class T>
Line<T>& thread_line() {
  static tbb::enumerable_thread_specific<Line<T>> tls;
  return tls.local();
}

// One chunk as its task sees it: the block, the j-k range and the thread's line buffers.
template <class T>
struct Chunk {
  Block& b;
  const FlowParams& prm;
  Line<T>& line;
  int klo, khi, jlo, jhi;
  std::size_t n;   // nodes of a line (solved i range)
  long lines() const { return long(khi - klo) * (jhi - jlo); }
  long line_index(int j, int k) const { return long(k - klo) * (jhi - jlo) + (j - jlo); }
};

// The two splits of the neighbour Jacobians (docs/numerics.md "The implicit operator") as
// policies of one sweep (sweep_chunks): each gives what a neighbour line adds to the
// accumulated right-hand side (neighbour; the neighbour line's index in the chunk and the shift
// along i name its Jacobian coefficients) and, from its diagonal (1/D or D⁻¹), the coefficients
// of a line's i-recurrence (coeffs), which the sweep then solves (lusgs_line_solve).
// ScalarSplit: Ã± = ½(A ± r I) and the scalar D = (1 + 1/CFL) Σ_d r_d [+ b0 (1/J)/Δt] (kernels/lusgs_K.hpp).
class ScalarSplit {
 public:
  using T = double;
  using Chunk = flow::Chunk<T>;
  static constexpr bool gauss_seidel = false;   // the scalar-split kernels have no GS form
  ScalarSplit(const Block& b, const FlowParams& prm, const TimeTerm& tt)
      : diag0_{{b.r[0], b.r[1], b.r[2]}, b.geo[1], 1.0 + 1.0 / prm.cfl, tt.b0} {}
  static long dinv_lines(const Chunk&) { return 0; }
  // acc += Ã^sign Δq of the neighbour line at o_nb in direction d (w is always 1 here: only
  // the Gauss–Seidel sweeps weigh by −1)
  void neighbour(Chunk& c, double sign, double /*w*/, int d, long o_nb, long /*line_nb*/, long /*di*/) const {
    Block& b = c.b;
    lusgs_neighbour(arch{}, sign, b.qv(b.q, o_nb), b.metric(d, o_nb), b.r[d] + o_nb, b.qv(b.dq, o_nb), c.prm.beta, c.line.acc, c.n);
  }
  // The recurrence of the line at o from acc (direction s: +1 forward, −1 backward).
  void coeffs(Chunk& c, int s, bool /*from_dq*/, bool /*first*/, int /*j*/, int /*k*/, long o) const {
    Block& b = c.b;
    const auto& acc = c.line.acc;
    LusgsDiag d = diag0_;
    for (auto& r : d.r) r += o;
    d.vol += o;
    lusgs_line_coeffs(arch{}, s, b.qv(b.q, o), b.metric(0, o), d, Q4{acc.p, acc.u, acc.v, acc.w}, b.qv(b.dq, o), c.prm.beta, c.line.c, c.n);
  }

 private:
  const LusgsDiag diag0_;
};

// BlockSplit: Â± = ½(A ± |A|) ± ν I and a 4×4 D; D⁻¹ of every line of the chunk is kept for the
// Gauss–Seidel sweeps (solver.sweeps > 1). Its two kernel calls stay out of line, with sign,
// weight and direction as run-time values (noipa): specialised on the constant ±1 of a call
// site, GCC contracts a different set of a·b + c into FMAs (-ffp-contract=fast, its default)
// and the last bits of Δq change.
class BlockSplit {
 public:
  using T = float;
  using Chunk = flow::Chunk<T>;
  static constexpr bool gauss_seidel = true;
  BlockSplit(const Block& b, const FlowParams& prm, const TimeTerm& tt)
      : act_{double(direction_active(b, 0)), double(direction_active(b, 1)), double(direction_active(b, 2))},
        inv_cfl_(1.0 / prm.cfl), b0_(tt.b0) {}
  static long dinv_lines(const Chunk& c) { return c.lines(); }
  // acc += w Â^sign Δq of the neighbour line at o_nb in direction d (chunk line line_nb, shifted
  // by di along i)
  [[gnu::noipa]] void neighbour(Chunk& c, double sign, double w, int d, long o_nb, long line_nb, long di) const {
    Block& b = c.b;
    lusgs_block_neighbour(arch{}, sign, w, b.qv(b.q, o_nb), b.metric(d, o_nb), b.r[d] + o_nb, c.line.jac_line(line_nb, d).shift(di),
                          b.qv(b.dq, o_nb), c.prm.beta, c.line.acc, c.n);
  }
  // The recurrence of line (j, k) at o from acc (from_dq: the backward LU-SGS sweep's D Δq*
  // term). The line's Jacobian coefficients and D⁻¹ are computed in the first forward sweep
  // (first), then reused: every neighbour a sweep reads was swept forward before it.
  [[gnu::noipa]] void coeffs(Chunk& c, int s, bool from_dq, bool first, int j, int k, long o) const {
    Block& b = c.b;
    const auto& acc = c.line.acc;
    const long line = c.line_index(j, k);
    BlockDiag bd{{b.metric(0, o), b.metric(1, o), b.metric(2, o)}, {b.r[0] + o, b.r[1] + o, b.r[2] + o},
                       {c.line.jac_line(line, 0), c.line.jac_line(line, 1), c.line.jac_line(line, 2)},
                       {act_[0], act_[1], act_[2]}, b.geo[1] + o, inv_cfl_, b0_};
    if (c.prm.viscous_face_diagonal) {
      const ViscCoef vc = b.visc(o);
      for (int d = 0; d < 3; ++d) {
        bd.avisc[d] = vc.a[d];
        bd.stride[d] = b.L.stride(d);
      }
      bd.face_inv_re = 1.0 / c.prm.re;
    }
    float* dinv[16];
    c.line.dinv_line(line, dinv);
    if (first) {
      // i: the line and its two ends' neighbours (i = −1, n), which the recurrences couple to
      lusgs_block_jacobian_coeffs(arch{}, b.qv(b.q, o - 1), b.metric(0, o - 1), c.prm.beta, c.prm.entropy, bd.jc[0].shift(-1), c.n + 2);
      for (int d = 1; d < 3; ++d)
        if (act_[d] != 0.0) lusgs_block_jacobian_coeffs(arch{}, b.qv(b.q, o), b.metric(d, o), c.prm.beta, c.prm.entropy, bd.jc[d], c.n);
      lusgs_block_diag_inverse(arch{}, b.qv(b.q, o), bd, c.prm.beta, dinv, c.n);
    }
    lusgs_block_line_coeffs(arch{}, s, from_dq, b.qv(b.q, o), bd, dinv, Q4f(acc), b.qv(b.dq, o), c.prm.beta, c.line.c, c.n);
  }

 private:
  const double act_[3];
  const double inv_cfl_, b0_;
};

// LU-SGS, (D + L) D⁻¹ (D + U) Δq = −R*, line by line over the chunks of direction `split`
// (j = 1 or k = 2), with the split of the Jacobians given by the policy Split.
template <class Split>
void sweep_chunks(Block& b, const FlowParams& prm, const Split& sp, int split, int nch) {
  const Layout& L = b.L;
  const int slo = b.lo[split], shi = b.hi[split];
  const std::size_t n = std::size_t(b.hi[0] - b.lo[0]);
  // An inactive i direction needs no special case: r_0 = 0 there and the recurrence couples to
  // the (zero) ghost Δq.
  const bool act[3] = {direction_active(b, 0), direction_active(b, 1), direction_active(b, 2)};
  tbb::parallel_for(0, nch, [&](int ci) {
    int c0 = slo + int(long(shi - slo) * ci / nch), c1 = slo + int(long(shi - slo) * (ci + 1) / nch);
    const int klo = split == 2 ? c0 : b.lo[2], khi = split == 2 ? c1 : b.hi[2];
    const int jlo = split == 1 ? c0 : b.lo[1], jhi = split == 1 ? c1 : b.hi[1];
    using T = typename Split::T;
    typename Split::Chunk c{b, prm, thread_line<T>(), klo, khi, jlo, jhi, n};
    c.line.ensure(L.ld, Split::dinv_lines(c));
    T* const A[4] = {c.line.acc.p, c.line.acc.u, c.line.acc.v, c.line.acc.w};
    // Overset: non-field nodes (holes, receivers) get dq = 0 after each line, so later lines
    // and q += dq see no correction there (within a line the i-coupling sees their transient
    // dq*, which changes only the LHS, i.e. convergence, never the converged answer).
    auto unmask = [&](long o) {
      if (b.iblank.empty() && b.fixed.empty()) return;
      for (std::size_t i = 0; i < n; ++i)
        if (!b.solved_node(o + long(i)))
          for (int v = 0; v < 4; ++v) b.dq[v][o + long(i)] = 0.0;
    };
    auto minus_res = [&](long o) {
      for (int v = 0; v < 4; ++v) {
        const double* r = b.res[v] + o;
        T* a = A[v];
        for (std::size_t i = 0; i < n; ++i) a[i] = T(-r[i]);
      }
    };
    // The lower (+) or upper (−) j and k neighbours inside the chunk, weight w.
    auto lines_jk = [&](double sign, double w, int j, int k, long o) {
      if (sign > 0) {
        if (act[1] && j > jlo) sp.neighbour(c, +1.0, w, 1, o - L.ld, c.line_index(j - 1, k), 0);
        if (act[2] && k > klo) sp.neighbour(c, +1.0, w, 2, o - L.sk, c.line_index(j, k - 1), 0);
      } else {
        if (act[1] && j < jhi - 1) sp.neighbour(c, -1.0, w, 1, o + L.ld, c.line_index(j + 1, k), 0);
        if (act[2] && k < khi - 1) sp.neighbour(c, -1.0, w, 2, o + L.sk, c.line_index(j, k + 1), 0);
      }
    };
    const int sweeps = Split::gauss_seidel ? prm.sweeps : 1;
    for (int sweep = 0; sweep < sweeps; ++sweep) {
      const bool gs = Split::gauss_seidel && sweep > 0;   // later sweeps: symmetric block Gauss–Seidel from the last Δq
      // forward: (D + L) Δq* = −R*   [GS: − U Δq_old on the right]
      for (int k = klo; k < khi; ++k)
        for (int j = jlo; j < jhi; ++j) {
          long o = L.at(b.lo[0], j, k);
          minus_res(o);
          lines_jk(+1.0, 1.0, j, k, o);
          if (gs) {
            lines_jk(-1.0, -1.0, j, k, o);
            if (act[0]) sp.neighbour(c, -1.0, -1.0, 0, o + 1, c.line_index(j, k), +1);
          }
          sp.coeffs(c, +1, false, sweep == 0, j, k, o);
          lusgs_line_solve(+1, c.line.c, b.qw(b.dq, o), n);
          unmask(o);
        }
      // backward: (D + U) Δq = D Δq*   [GS: D Δq = −R* + L Δq − U Δq]
      for (int k = khi - 1; k >= klo; --k)
        for (int j = jhi - 1; j >= jlo; --j) {
          long o = L.at(b.lo[0], j, k);
          if (gs) {
            minus_res(o);
            lines_jk(+1.0, 1.0, j, k, o);
            if (act[0]) sp.neighbour(c, +1.0, 1.0, 0, o - 1, c.line_index(j, k), -1);
            lines_jk(-1.0, -1.0, j, k, o);
          } else {
            for (int v = 0; v < 4; ++v) std::fill(A[v], A[v] + n, T(0));
            lines_jk(-1.0, 1.0, j, k, o);
          }
          sp.coeffs(c, -1, !gs, false, j, k, o);
          lusgs_line_solve(-1, c.line.c, b.qw(b.dq, o), n);
          unmask(o);
        }
    }
  });
}
}  // namespace

void lusgs_solve(Block& b, const FlowParams& prm, const TimeTerm& tt) {
  const Layout& L = b.L;
  // Chunked direction: of j and k the one with more solved planes (ties: k), so the dropped
  // coupling across the chunk interfaces touches the fewest nodes. Split along the few planes
  // of an extruded quasi-2-D block, every node sat next to an interface and the explicit
  // inter-plane coupling grew a spanwise mode until the steady run diverged (the overset
  // cylinder at Re 40, docs/overset.md "Chunks across an extruded direction").
  const int nj_solved = b.hi[1] - b.lo[1], nk_solved = b.hi[2] - b.lo[2];
  const int split = (nk_solved >= 2 && nk_solved >= nj_solved) ? 2 : 1;
  const int nch = std::max(1, std::min(prm.chunks, b.hi[split] - b.lo[split]));

  // A slit's ends (1/J = 0, S = 0: Block::sheet_ends, docs/numerics.md "Slit") sit in the lines,
  // but the |A| of a zero metric is 0/0. Their Δq is zeroed after each line, so only the
  // left-hand side sees them: it takes the metrics of the next node along i for the sweeps.
  // An end at i = 0 of a periodic i direction (an O-grid's cut) has an image in the ghost layer,
  // i = n_i, which the backward sweep's last node of the line takes as its i + 1 neighbour: it
  // borrows too (else M = −D⁻¹ Â⁻ of a zero metric is NaN there, and with it the whole line).
  std::vector<long> ends = b.sheet_ends;
  if (b.periodic(0))
    for (long o : b.sheet_ends)
      if ((o - L.origin) % L.ld == 0) ends.push_back(o + L.ni);
  std::vector<std::array<double, 12>> ends_saved(ends.size());
  for (std::size_t e = 0; e < ends.size(); ++e)
    for (int c = 0; c < 12; ++c) {
      ends_saved[e][std::size_t(c)] = b.S[c][ends[e]];
      b.S[c][ends[e]] = b.S[c][(e < b.sheet_ends.size() ? ends[e] : ends[e] - L.ni) + 1];
    }
  // The split of the Jacobians is chosen once; the sweep is the same for both.
  if (prm.implicit == Implicit::block_lusgs)
    sweep_chunks(b, prm, BlockSplit(b, prm, tt), split, nch);
  else
    sweep_chunks(b, prm, ScalarSplit(b, prm, tt), split, nch);
  for (std::size_t e = 0; e < ends.size(); ++e)
    for (int c = 0; c < 12; ++c) b.S[c][ends[e]] = ends_saved[e][std::size_t(c)];
  // Closed domain: the pressure level stays where it was (a uniform shift is invisible to the
  // momentum and continuity residuals).
  if (b.pin >= 0) {
    const double shift = b.dq[0][b.pin];
    tbb::parallel_for(b.lo[2], b.hi[2], [&](int k) {
      for (int j = b.lo[1]; j < b.hi[1]; ++j)
        for (int i = b.lo[0]; i < b.hi[0]; ++i) b.dq[0][L.at(i, j, k)] -= shift;
    });
  }
}

void lusgs_update(Block& b, const FlowParams& prm, const TimeTerm& tt) {
  lusgs_solve(b, prm, tt);
  const Layout& L = b.L;
  const std::size_t n = std::size_t(b.hi[0] - b.lo[0]);
  // q += Δq on the solved nodes (after the sweeps: the LHS Jacobians are all at q^m).
  tbb::parallel_for(b.lo[2], b.hi[2], [&](int k) {
    for (int j = b.lo[1]; j < b.hi[1]; ++j) {
      long o = L.at(b.lo[0], j, k);
      for (int c = 0; c < 4; ++c) {
        double* q = b.q[c] + o;
        const double* d = b.dq[c] + o;
        simd_for<arch>(n, [&](auto tag, std::size_t i) {
          using V = decltype(tag);
          v::store(q + i, v::load<V>(q + i) + v::load<V>(d + i));
        });
      }
    }
  });
}

}  // namespace flapsim::flow
