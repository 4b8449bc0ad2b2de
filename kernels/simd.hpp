#pragma once
// The SIMD architecture is chosen at build time from the compiler flags (-march=native gives
// AVX-512 on the project machine, FLAPSIM_NATIVE=OFF gives SSE2). Every kernel is ONE template
// on an architecture tag: instantiated with an xsimd arch it is the SIMD kernel, with
// kernels::scalar it is its scalar twin (same source, plain doubles). Tests also instantiate
// the kernels for fma3<avx2> where the flags allow, so AVX-512 and AVX2 are both exercised.
#include <cmath>
#include <cstddef>

#include <xsimd/xsimd.hpp>

namespace flapsim::kernels {

using arch = xsimd::default_arch;
using batch = xsimd::batch<double, arch>;
inline constexpr std::size_t simd_width = batch::size;
inline constexpr std::size_t alignment = 64;   // bytes; every field line starts on a cache line

#if defined(__AVX2__) && defined(__FMA__)
#define FLAPSIM_HAVE_AVX2 1
using arch_avx2 = xsimd::fma3<xsimd::avx2>;
#endif

struct scalar {};   // architecture tag of the scalar twins

const char* simd_arch_name();

// The value type a kernel computes with for a given architecture tag.
template <class Arch> struct vec_of { using type = xsimd::batch<double, Arch>; };
template <> struct vec_of<scalar> { using type = double; };
template <class Arch> using vec_t = typename vec_of<Arch>::type;
template <class Arch> inline constexpr std::size_t width_of = vec_t<Arch>::size;
template <> inline constexpr std::size_t width_of<scalar> = 1;

// Uniform load/store/math for batches and doubles, so one kernel body serves both.
namespace v {
template <class V> inline V load(const double* p) {
  if constexpr (std::is_same_v<V, double>) return *p;
  else return V::load_unaligned(p);
}
inline void store(double* p, double x) { *p = x; }
template <class A> inline void store(double* p, const xsimd::batch<double, A>& x) { x.store_unaligned(p); }
inline double sqrt(double x) { return std::sqrt(x); }
template <class A> inline auto sqrt(const xsimd::batch<double, A>& x) { return xsimd::sqrt(x); }
inline double abs(double x) { return std::fabs(x); }
template <class A> inline auto abs(const xsimd::batch<double, A>& x) { return xsimd::abs(x); }
inline double max(double a, double b) { return a > b ? a : b; }
inline double min(double a, double b) { return a < b ? a : b; }
template <class A> inline auto min(const xsimd::batch<double, A>& a, const xsimd::batch<double, A>& b) { return xsimd::min(a, b); }
template <class A> inline auto max(const xsimd::batch<double, A>& a, const xsimd::batch<double, A>& b) { return xsimd::max(a, b); }
inline double hmax(double a) { return a; }
template <class A> inline double hmax(const xsimd::batch<double, A>& a) {
  alignas(64) double t[xsimd::batch<double, A>::size];
  a.store_aligned(t);
  double m = t[0];
  for (std::size_t i = 1; i < xsimd::batch<double, A>::size; ++i) m = t[i] > m ? t[i] : m;
  return m;
}
inline double hsum(double a) { return a; }
template <class A> inline double hsum(const xsimd::batch<double, A>& a) { return xsimd::hadd(a); }
}  // namespace v

// Runs body(V{}, i) over i in [0, n): full SIMD batches, then a scalar tail with doubles.
template <class Arch, class F>
inline void simd_for(std::size_t n, F&& body) {
  std::size_t i = 0;
  if constexpr (!std::is_same_v<Arch, scalar>) {
    using B = vec_t<Arch>;
    for (; i + B::size <= n; i += B::size) body(B{}, i);
  }
  for (; i < n; ++i) body(0.0, i);
}

// round_up(n, W) of the build's SIMD width: the entries simd_for_padded touches.
inline constexpr std::size_t padded_count(std::size_t n) { return (n + simd_width - 1) / simd_width * simd_width; }

// Runs body(V{}, i) over i in [0, round_up(n, W)) in full SIMD batches: no scalar tail, whose
// per-node cost is that of a whole batch (a 62-node line: 7 batches and 6 scalar passes). The
// caller guarantees that every array the body reads or writes holds round_up(n, W) entries from
// its start and that nothing reads the extra lanes' results (line buffers with slack; field
// reads that run into the ghosts and padding of the line). The scalar twin runs over n.
template <class Arch, class F>
inline void simd_for_padded(std::size_t n, F&& body) {
  if constexpr (std::is_same_v<Arch, scalar>) {
    for (std::size_t i = 0; i < n; ++i) body(0.0, i);
  } else {
    using B = vec_t<Arch>;
    for (std::size_t i = 0; i < n; i += B::size) body(B{}, i);
  }
}

}  // namespace flapsim::kernels
