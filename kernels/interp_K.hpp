#pragma once
// Trilinear interpolation of p, u, v, w from donor cells to overset receivers (docs/numerics.md
// §10.3): q_r = Σ_m w_m q(base_r + corner_m), m = 0..7 the cell corners. The donor search
// precomputes, per receiver r, the storage index of the donor cell's base node and the eight
// weights (stored SoA: w[m][r]); this kernel is a batch of gathers, one receiver per lane,
// writing packed values out[c][r] that the caller scatters to the receiver block.
#include <cstddef>
#include <cstdint>

#include "kernels/simd.hpp"

namespace flapsim::kernels {

// Corner m of a cell: bit 0 → +i, bit 1 → +j, bit 2 → +k (storage strides 1, ld, sk).
inline void cell_corners(long ld, long sk, long off[8]) {
  for (int m = 0; m < 8; ++m) off[m] = (m & 1) + ((m >> 1) & 1) * ld + ((m >> 2) & 1) * sk;
}

// Trilinear weights of local coordinates (a, b, c) ∈ [0, 1]³ in the corner order above.
inline void trilinear_weights(const double s[3], double w[8]) {
  for (int m = 0; m < 8; ++m)
    w[m] = ((m & 1) ? s[0] : 1 - s[0]) * (((m >> 1) & 1) ? s[1] : 1 - s[1]) * (((m >> 2) & 1) ? s[2] : 1 - s[2]);
}

namespace detail {
template <class V> inline V gather(const double* src, const std::int64_t* base, long off) {
  if constexpr (std::is_same_v<V, double>) return src[*base + off];
  else {
    using A = typename V::arch_type;
    using I = xsimd::batch<std::int64_t, A>;
    return V::gather(src, I::load_unaligned(base) + I(std::int64_t(off)));
  }
}
}  // namespace detail

// out[c][r] = Σ_m w[m][r] src[c][base[r] + corner[m]], r ∈ [0, n).
template <class Arch>
inline void interp_trilinear(Arch, const double* const src[4], const long corner[8], const std::int64_t* base,
                             const double* const w[8], double* const out[4], std::size_t n) {
  simd_for<Arch>(n, [&](auto tag, std::size_t r) {
    using V = decltype(tag);
    V wm[8];
    for (int m = 0; m < 8; ++m) wm[m] = v::load<V>(w[m] + r);
    for (int c = 0; c < 4; ++c) {
      V acc = wm[0] * detail::gather<V>(src[c], base + r, corner[0]);
      for (int m = 1; m < 8; ++m) acc = acc + wm[m] * detail::gather<V>(src[c], base + r, corner[m]);
      v::store(out[c] + r, acc);
    }
  });
}

}  // namespace flapsim::kernels
