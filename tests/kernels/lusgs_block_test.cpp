// Block LU-SGS kernels (kernels/lusgs_K.hpp): the SIMD kernels against their scalar twins on
// random smooth data (≤ 1e-12 relative, as every kernel: docs/conventions.md, issue 2), the Jacobian split
// against the right-hand side's |A| (flux_fds_face, itself checked against the
// eigen-decomposition in SimdTwins), and the 4×4 inverse.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "kernels/dualtime_K.hpp"
#include "kernels/lusgs_K.hpp"
#include "kernels/viscous_K.hpp"

using namespace flapsim::kernels;

namespace {

// One line of n nodes with a neighbour on each side: fields indexed −1 … n.
struct LineData {
  static constexpr int n = 21;      // not a multiple of any SIMD width: padded lanes run too
  static constexpr int slack = 16;  // what the padded lanes read and write past the line
  std::vector<std::vector<double>> f;
  explicit LineData(int count, unsigned seed) {
    std::mt19937 g(seed);
    std::uniform_real_distribution<double> U(-1, 1);
    for (int c = 0; c < count; ++c) {
      double a = U(g), b = U(g), k = 0.3 + 0.2 * U(g);
      std::vector<double> vals(n + 2 + slack);
      for (int i = 0; i < n + 2; ++i) vals[std::size_t(i)] = a + b * std::sin(k * i + c);
      f.push_back(std::move(vals));
    }
  }
  double* p(int c) { return f[std::size_t(c)].data() + 1; }
};

// Fields: 0-3 q, 4-7 Δq, 8-11 acc, 12 1/J (positive), 13-24 three metrics, 25-27 r_d; in single
// precision, as the block sweep keeps them: acc and the three directions' Jacobian coefficients
// (written by the kernel under test), indexed −1 … n + slack.
struct Setup {
  LineData d{28, 11};
  Q4 q, dq;
  Q4f acc;
  Metric m[3];
  JacCoeffs jc[3];
  std::vector<std::vector<float>> f = std::vector<std::vector<float>>(16, std::vector<float>(LineData::n + 2 + LineData::slack, 0.0f));
  float* pf(int c) { return f[std::size_t(c)].data() + 1; }
  Setup() {
    for (int i = -1; i <= LineData::n; ++i) d.p(12)[i] = 1.5 + 0.5 * d.p(12)[i];
    q = {d.p(0), d.p(1), d.p(2), d.p(3)};
    dq = {d.p(4), d.p(5), d.p(6), d.p(7)};
    for (int c = 0; c < 4; ++c)
      for (int i = -1; i <= LineData::n; ++i) pf(c)[i] = float(d.p(8 + c)[i]);
    acc = {pf(0), pf(1), pf(2), pf(3)};
    for (int dir = 0; dir < 3; ++dir) m[dir] = {d.p(13 + 4 * dir), d.p(14 + 4 * dir), d.p(15 + 4 * dir), d.p(16 + 4 * dir)};
    for (int dir = 0; dir < 3; ++dir) jc[dir] = JacCoeffs{{pf(4 + 4 * dir), pf(5 + 4 * dir), pf(6 + 4 * dir), pf(7 + 4 * dir)}};
    std::vector<double> jac(LineData::n + 2);
    for (int i = -1; i <= LineData::n; ++i) jac[std::size_t(i + 1)] = 1.0 / d.p(12)[i];
    for (int dir = 0; dir < 3; ++dir)   // r_d from the solver's own kernel: r ≥ ρ, as in use
      spectral_node(scalar{}, q.shift(-1), m[dir].shift(-1), jac.data(), 10.0, 0.01, d.p(25 + dir) - 1, LineData::n + 2);
  }
  // The coefficients as the sweep keeps them: i also at −1 and n (the recurrences' neighbours).
  template <class Tag>
  void jacobians(Tag tag) {
    lusgs_block_jacobian_coeffs(tag, q.shift(-1), m[0].shift(-1), 10.0, 0.05, jc[0].shift(-1), LineData::n + 2);
    for (int dir = 1; dir < 3; ++dir) lusgs_block_jacobian_coeffs(tag, q, m[dir], 10.0, 0.05, jc[dir], LineData::n);
  }
};

// Over the line's n nodes (the padded lanes past it are scratch).
template <class T>
double worst_rel(const std::vector<std::vector<T>>& a, const std::vector<std::vector<T>>& b) {
  double m = 0, s = 0;
  for (std::size_t c = 0; c < a.size(); ++c)
    for (std::size_t i = 0; i < std::size_t(LineData::n); ++i) {
      m = std::max(m, std::fabs(double(a[c][i]) - double(b[c][i])));
      s = std::max(s, std::fabs(double(a[c][i])));
    }
  return m / s;
}

// The block kernels compute in single precision (ε = 6e-8), SIMD and scalar twin alike; they differ
// by where GCC fuses products into FMAs: at most half an ulp per operation along chains of about
// 40 operations (the Sylvester coefficients, the 4×4 inverse, the product M = D⁻¹ Â), times the
// inverse's condition (≲ 4 on this data): 1e-5 (measured: 0.5–3e-7).
constexpr double float_twin_tol = 1e-5;

template <class Arch>
void check_twins() {
  Setup st;
  const std::size_t n = LineData::n;
  for (double sign : {+1.0, -1.0}) {
    std::vector<std::vector<float>> out[2];
    for (int t = 0; t < 2; ++t) {
      out[t].assign(4, std::vector<float>(n + LineData::slack, 0.25f));
      Q4fw acc{out[t][0].data(), out[t][1].data(), out[t][2].data(), out[t][3].data()};
      auto run = [&](auto tag) {
        st.jacobians(tag);
        lusgs_block_neighbour(tag, sign, -sign, st.q, st.m[1], st.d.p(26), st.jc[1], st.dq, 10.0, acc, n);
      };
      if (t == 0) run(scalar{}); else run(Arch{});
    }
    EXPECT_LE(worst_rel(out[0], out[1]), float_twin_tol) << "lusgs_block_neighbour, sign " << sign;
  }
  for (int face = 0; face < 2; ++face)   // solver.viscous_diagonal "node" and "face"
  for (int s : {+1, -1})
    for (double act0 : {1.0, 0.0}) {
      const bool from_dq = s < 0 && act0 > 0;   // both forms of b
      std::vector<std::vector<float>> out[2];
      for (int t = 0; t < 2; ++t) {   // outputs: M (16), b (4), D⁻¹ (16)
        out[t].assign(36, std::vector<float>(n + LineData::slack, 0.0f));
        LineCoeffsF c;
        for (int e = 0; e < 16; ++e) c.m[e] = out[t][std::size_t(e)].data();
        for (int e = 0; e < 4; ++e) c.b[e] = out[t][std::size_t(16 + e)].data();
        float* dinv[16];
        for (int e = 0; e < 16; ++e) dinv[e] = out[t][std::size_t(20 + e)].data();
        BlockDiag bd{{st.m[0], st.m[1], st.m[2]}, {st.d.p(25), st.d.p(26), st.d.p(27)}, {st.jc[0], st.jc[1], st.jc[2]},
                     {act0, 1.0, 1.0}, st.d.p(12), 0.01, 1.5};
        if (face == 1) {   // a^dd: a positive field varying along the line (one line: all strides 1)
          for (int dir = 0; dir < 3; ++dir) {
            bd.avisc[dir] = st.d.p(12);
            bd.stride[dir] = 1;
          }
          bd.face_inv_re = 0.01;
        }
        auto run = [&](auto tag) {
          st.jacobians(tag);
          lusgs_block_diag_inverse(tag, st.q, bd, 10.0, dinv, n);
          lusgs_block_line_coeffs(tag, s, from_dq, st.q, bd, dinv, st.acc, st.dq, 10.0, c, n);
        };
        if (t == 0) run(scalar{}); else run(Arch{});
      }
      EXPECT_LE(worst_rel(out[0], out[1]), float_twin_tol) << "lusgs_block_diag_inverse + line_coeffs, s " << s << ", i active " << act0 << ", face " << face;
    }
}

}  // namespace

TEST(LusgsBlock, BuildArchitectureMatchesScalarTwin) { check_twins<arch>(); }

#ifdef FLAPSIM_HAVE_AVX2
TEST(LusgsBlock, Avx2FmaMatchesScalarTwin) { check_twins<arch_avx2>(); }
#endif

TEST(LusgsBlock, SplitMatchesRightHandSideAbsJacobian) {
  // Â⁺ − Â⁻ applied to x is |A| x; flux_fds_face gives ΔE⁺ − ΔE⁻ = |A|(q_R − q_L) at the mean
  // state, so at q_L,R = q ∓ x/2 the two must agree (moving grid: S_t ≠ 0; entropy bound on).
  const double beta = 7.0, sx = 0.5, sy = -0.3, sz = 0.8, stt = -0.4, ent = 0.1;
  const double q[4] = {0.1, 0.3, -0.2, 0.5}, x[4] = {0.01, -0.02, 0.03, 0.015};
  double qL[4], qR[4];
  for (int k = 0; k < 4; ++k) { qL[k] = q[k] - x[k] / 2; qR[k] = q[k] + x[k] / 2; }
  double msx[1] = {sx}, msy[1] = {sy}, msz[1] = {sz}, mst[1] = {stt}, out[8];
  Metric m{msx, msy, msz, mst};
  FaceDiff F{{&out[0], &out[1], &out[2], &out[3]}, {&out[4], &out[5], &out[6], &out[7]}};
  flux_fds_face(scalar{}, Q4{&qL[0], &qL[1], &qL[2], &qL[3]}, Q4{&qR[0], &qR[1], &qR[2], &qR[3]}, m, m, F, 1,
                FdsParams{beta, 1.0 / 3, ent});
  AcJacobian<double> a(beta, Dir<double>{sx, sy, sz, stt}, q[1], q[2], q[3], ent);
  const State<double> xs{x[0], x[1], x[2], x[3]}, sp = a.split_apply(+1.0, xs), sm = a.split_apply(-1.0, xs);
  const double yp[4] = {sp.p, sp.u, sp.v, sp.w}, ym[4] = {sm.p, sm.u, sm.v, sm.w};
  double M[16];
  a.split_matrix(1.0, 0.0, M);   // ½(A + |A|) as a matrix must act as split_apply(+1)
  for (int r = 0; r < 4; ++r) {
    EXPECT_NEAR(yp[r] - ym[r], out[r] - out[4 + r], 1e-15) << r;
    EXPECT_NEAR(yp[r], out[r], 1e-15) << r;   // and ½(A + |A|)x is ΔE⁺
    EXPECT_NEAR(M[4 * r] * x[0] + M[4 * r + 1] * x[1] + M[4 * r + 2] * x[2] + M[4 * r + 3] * x[3], yp[r], 1e-15) << r;
  }
}

TEST(LusgsBlock, JacobianFromKeptCoefficientsIsTheFreshOne) {
  // The sweeps build each node's Jacobian from the coefficients kept in the first forward sweep
  // (JacCoeffs, single precision like the whole block left-hand side): its split matrix must be
  // the one the eigenvalues give afresh, on a moving grid with the entropy bound active (|U| < δρ)
  // and not.
  for (float ent : {0.05f, 0.9f}) {
    double q[4] = {0.2, 0.35, -0.15, 0.4}, cs[4] = {0.6, -0.25, 0.7, -0.3};
    float a0, a1, a2, rho;
    Metric m{&cs[0], &cs[1], &cs[2], &cs[3]};
    JacCoeffs jc{{&a0, &a1, &a2, &rho}};
    lusgs_block_jacobian_coeffs(scalar{}, Q4{&q[0], &q[1], &q[2], &q[3]}, m, 10.0, ent, jc, 1);
    const Dir<float> S{float(cs[0]), float(cs[1]), float(cs[2]), float(cs[3])};
    AcJacobian<float> fresh(10.0f, S, float(q[1]), float(q[2]), float(q[3]), ent),
        kept = jacobian_from(10.0f, S, float(q[1]), float(q[2]), float(q[3]), jc, 0);
    float F[16], K[16];
    fresh.split_matrix(-1.0f, 0.125f, F);
    kept.split_matrix(-1.0f, 0.125f, K);
    for (int e = 0; e < 16; ++e) EXPECT_FLOAT_EQ(K[e], F[e]) << e << ", entropy " << ent;
    EXPECT_FLOAT_EQ(kept.rho, fresh.rho);
  }
}

TEST(LusgsBlock, Inverse4TimesMatrixIsIdentity) {
  // A non-symmetric block of the kind D is: Σ|A_d| plus a diagonal.
  AcJacobian<double> a(10.0, Dir<double>{0.7, -0.2, 0.4, 0.3}, 0.5, -0.6, 0.2, 0.0), b(10.0, Dir<double>{-0.1, 0.9, 0.3, -0.2}, 0.5, -0.6, 0.2, 0.0);
  double A[16], B[16], D[16], Di[16];
  a.split_matrix(0.0, 0.3, A);
  b.split_matrix(0.0, 0.0, B);
  for (int e = 0; e < 16; ++e) D[e] = A[e] + B[e];
  inverse4(D, Di);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += D[4 * r + k] * Di[4 * k + c];
      EXPECT_NEAR(s, r == c ? 1.0 : 0.0, 1e-13) << r << "," << c;
    }
}

// solver.viscous_diagonal = "face": the left-hand side's viscous diagonal along a direction is the
// residual's own, −∂V/∂φ_m of viscous_node = (a_{m−1/2} + a_{m+1/2})/Re, i.e. the node form 2a_m/Re
// plus viscous_face_excess. V is linear in φ, so a unit change of u at node m gives the entry
// exactly (to rounding). Along a geometric a (stretched cells: the face form larger) and a concave
// one (the excess clamped to 0, the node form kept).
TEST(LusgsBlock, FaceViscousDiagonalIsTheResidualsOwn) {
  const int n = 24, pad = 64;
  const double re = 250.0;
  auto check = [&](auto a_of, bool convex) {
    std::vector<double> a(n + pad, 0.0), zero(n + pad, 0.0), u(n + pad, 0.0), res(n + pad, 0.0);   // res: R_p, untouched
    for (int i = 0; i < n + 2; ++i) a[std::size_t(i)] = a_of(i - 1);
    const double* A = a.data() + 1;   // node 0 at index 1: node −1 readable
    const ViscCoef c{{A, zero.data() + 1, zero.data() + 1, zero.data() + 1, zero.data() + 1, zero.data() + 1}};
    const long s[3] = {1, 0, 0};
    const bool act[3] = {true, false, false};
    for (int m = 2; m < n - 2; ++m) {
      std::fill(u.begin(), u.end(), 0.0);
      u[std::size_t(m + 1)] = 1.0;
      const Q4 q{zero.data() + 1, u.data() + 1, zero.data() + 1, zero.data() + 1};
      std::vector<double> ru(n + pad, 0.0), rv(n + pad, 0.0), rw(n + pad, 0.0);
      const Q4w rr{res.data() + 1, ru.data() + 1, rv.data() + 1, rw.data() + 1};
      viscous_node(scalar{}, q, c, s, act, rr, std::size_t(n), 1.0 / re);
      const double entry = ru[std::size_t(m + 1)];   // ∂R_u/∂u_m (R = −V/Re, so positive)
      const double excess = viscous_face_excess<double>(A + m, 1, 1.0 / re);
      if (convex) {
        EXPECT_NEAR(2.0 * A[m] / re + excess, entry, 1e-12 * entry) << "node " << m;
        EXPECT_GT(excess, 0.0) << "node " << m;
      } else {   // the residual's entry below the node form's: that is kept
        EXPECT_LT(entry, 2.0 * A[m] / re) << "node " << m;
        EXPECT_EQ(excess, 0.0) << "node " << m;
      }
    }
  };
  check([](int i) { return 1e-3 * std::pow(1.3, i); }, true);
  check([](int i) { return 1.0 + 0.05 * i - 0.001 * i * i; }, false);
}
