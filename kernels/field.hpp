#pragma once
// Struct-of-arrays storage of one structured block: every variable is one contiguous,
// 64-byte aligned array with two ghost layers on every face, i fastest, each i-line padded to a
// multiple of 8 doubles so every line starts on a cache line (docs/conventions.md "Precision and field storage").
#include <array>
#include <cstddef>
#include <vector>

#include <xsimd/xsimd.hpp>

namespace flapsim::kernels {

inline constexpr int ng = 2;   // ghost layers: the 5-point third-order upwind stencil

struct Layout {
  int ni = 0, nj = 0, nk = 0;   // points without ghosts
  long ld = 0;                  // j stride (padded line length)
  long sk = 0;                  // k stride
  long size = 0;                // doubles per array
  long origin = 0;              // storage index of point (0, 0, 0)

  Layout() = default;
  Layout(int ni_, int nj_, int nk_) : ni(ni_), nj(nj_), nk(nk_) {
    // a multiple of 8 with room for the padded SIMD lanes of a whole line (simd_for_padded):
    // round_up(ni, 8) nodes plus the ghosts, so a double line's last batch stays in its own
    // storage. The block LU-SGS's 16 float lanes (AVX-512) may read up to 16 entries past it,
    // into the next line's ghosts: still inside the array, since every solved line is followed by
    // ng ghost lines (ng · ld ≥ 16 entries), and the lanes read there are never used.
    ld = ((((ni + 7) / 8) * 8 + 2 * ng + 7) / 8) * 8;
    sk = ld * (nj + 2 * ng);
    size = sk * (nk + 2 * ng);
    origin = ng + ng * ld + ng * sk;
  }
  long at(int i, int j, int k) const { return origin + i + j * ld + long(k) * sk; }
  long stride(int dir) const { return dir == 0 ? 1 : dir == 1 ? ld : sk; }
  int n(int dir) const { return dir == 0 ? ni : dir == 1 ? nj : nk; }
  long points() const { return long(ni) * nj * nk; }
};

using aligned_vector = std::vector<double, xsimd::aligned_allocator<double, 64>>;

// A set of `count` arrays of one layout, zero-initialised.
struct FieldSet {
  Layout L;
  std::vector<aligned_vector> a;
  FieldSet() = default;
  FieldSet(const Layout& l, int count) : L(l), a(std::size_t(count), aligned_vector(std::size_t(l.size), 0.0)) {}
  double* operator[](int c) { return a[std::size_t(c)].data(); }
  const double* operator[](int c) const { return a[std::size_t(c)].data(); }
  int count() const { return int(a.size()); }
};

}  // namespace flapsim::kernels
