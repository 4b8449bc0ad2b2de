// Trilinear interpolation kernel (kernels/interp_K.hpp): the SIMD batch equals its scalar twin
// to <= 1e-12 relative (docs/conventions.md), and it reproduces every trilinear field of the index
// coordinates exactly (to round-off, 1e-13 absolute here) - linear fields in particular.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "kernels/field.hpp"
#include "kernels/interp_K.hpp"

using namespace flapsim::kernels;

namespace {

struct Receivers {
  Layout L{13, 11, 9};
  FieldSet q{L, 4};
  std::vector<std::int64_t> base;
  std::vector<std::array<double, 3>> s, cell;
  std::array<std::vector<double>, 8> w;
  std::size_t n = 37;   // not a multiple of the SIMD width: the tail runs too
  explicit Receivers(unsigned seed) {
    std::mt19937 g(seed);
    std::uniform_real_distribution<double> U(0, 1);
    for (auto& a : w) a.resize(n);
    for (std::size_t r = 0; r < n; ++r) {
      int i = int(U(g) * (L.ni - 1)), j = int(U(g) * (L.nj - 1)), k = int(U(g) * (L.nk - 1));
      double loc[3] = {U(g), U(g), U(g)}, wr[8];
      trilinear_weights(loc, wr);
      for (int m = 0; m < 8; ++m) w[std::size_t(m)][r] = wr[m];
      base.push_back(L.at(i, j, k));
      s.push_back({loc[0], loc[1], loc[2]});
      cell.push_back({double(i), double(j), double(k)});
    }
  }
  template <class Arch> std::array<std::vector<double>, 4> run() {
    std::array<std::vector<double>, 4> out;
    double* o[4];
    for (int c = 0; c < 4; ++c) { out[std::size_t(c)].assign(n, 0.0); o[c] = out[std::size_t(c)].data(); }
    const double* src[4] = {q[0], q[1], q[2], q[3]};
    const double* wp[8];
    for (int m = 0; m < 8; ++m) wp[m] = w[std::size_t(m)].data();
    long corner[8];
    cell_corners(L.ld, L.sk, corner);
    interp_trilinear(Arch{}, src, corner, base.data(), wp, o, n);
    return out;
  }
};

}  // namespace

TEST(InterpKernel, SimdEqualsScalarOnRandomData) {
  Receivers S(3);
  std::mt19937 g(11);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int c = 0; c < 4; ++c)
    for (long o = 0; o < S.L.size; ++o) S.q[c][o] = U(g);
  auto a = S.run<scalar>();
  auto check = [&](const std::array<std::vector<double>, 4>& b) {
    for (int c = 0; c < 4; ++c)
      for (std::size_t r = 0; r < S.n; ++r)
        EXPECT_LE(std::fabs(a[std::size_t(c)][r] - b[std::size_t(c)][r]), 1e-12 * std::max(1.0, std::fabs(a[std::size_t(c)][r])));
  };
  check(S.run<arch>());
#ifdef FLAPSIM_HAVE_AVX2
  check(S.run<arch_avx2>());
#endif
}

TEST(InterpKernel, ExactForTrilinearAndLinearFields) {
  Receivers S(5);
  // variable c: a linear field for c < 3, a full trilinear one (with the ijk term) for c = 3
  auto f = [](int c, double i, double j, double k) {
    double lin = 0.3 + 0.7 * i - 1.1 * j + 0.45 * k + 0.1 * c;
    return c < 3 ? lin * (c + 1) : lin + 0.05 * i * j * k - 0.2 * i * k;
  };
  for (int k = -2; k < S.L.nk + 2; ++k)
    for (int j = -2; j < S.L.nj + 2; ++j)
      for (int i = -2; i < S.L.ni + 2; ++i)
        for (int c = 0; c < 4; ++c) S.q[c][S.L.at(i, j, k)] = f(c, i, j, k);
  auto out = S.run<arch>();
  for (std::size_t r = 0; r < S.n; ++r)
    for (int c = 0; c < 4; ++c) {
      double exact = f(c, S.cell[r][0] + S.s[r][0], S.cell[r][1] + S.s[r][1], S.cell[r][2] + S.s[r][2]);
      EXPECT_NEAR(out[std::size_t(c)][r], exact, 1e-13 * std::max(1.0, std::fabs(exact))) << "receiver " << r << " var " << c;
    }
}
