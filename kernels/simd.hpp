#pragma once
// The SIMD architecture is chosen at build time from the compiler flags (-march=native gives
// AVX-512 on the project machine, FLAPSIM_NATIVE=OFF gives SSE2). Every kernel is ONE template
// on an architecture tag: instantiated with an xsimd arch it is the SIMD kernel, with
// kernels::scalar it is its scalar twin (same source, plain doubles). Tests also instantiate
// the kernels for fma3<avx2> where the flags allow, so AVX-512 and AVX2 are both exercised.
#include <cmath>
#include <cstddef>

#include <type_traits>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif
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
// T = float: single precision over the same registers (twice the lanes), which the block LU-SGS
// left-hand side computes in (docs/numerics.md "The implicit operator"), reading the double
// fields converted.
template <class Arch, class T = double> struct vec_of { using type = xsimd::batch<T, Arch>; };
template <class T> struct vec_of<scalar, T> { using type = T; };
template <class Arch, class T = double> using vec_t = typename vec_of<Arch, T>::type;
template <class Arch> inline constexpr std::size_t width_of = vec_t<Arch>::size;
template <> inline constexpr std::size_t width_of<scalar> = 1;

inline constexpr std::size_t fsimd_width = vec_t<arch, float>::size;

// W float lanes from W consecutive doubles (rounded to nearest).
template <class A>
inline xsimd::batch<float, A> load_float_from(const double* p) {
  using VF = xsimd::batch<float, A>;
#if defined(__AVX512F__)
  if constexpr (VF::size == 16) {
    const __m256 lo = _mm512_cvtpd_ps(_mm512_loadu_pd(p)), hi = _mm512_cvtpd_ps(_mm512_loadu_pd(p + 8));
    return VF(_mm512_castpd_ps(_mm512_insertf64x4(_mm512_castps_pd(_mm512_castps256_ps512(lo)), _mm256_castps_pd(hi), 1)));
  } else
#endif
#if defined(__AVX__)
  if constexpr (VF::size == 8) {
    const __m128 lo = _mm256_cvtpd_ps(_mm256_loadu_pd(p)), hi = _mm256_cvtpd_ps(_mm256_loadu_pd(p + 4));
    return VF(_mm256_set_m128(hi, lo));
  } else
#endif
  {
    alignas(64) float t[VF::size];
    for (std::size_t k = 0; k < VF::size; ++k) t[k] = float(p[k]);
    return VF::load_aligned(t);
  }
}

template <class T> struct is_float_batch : std::false_type {};
template <class A> struct is_float_batch<xsimd::batch<float, A>> : std::true_type {};

// Uniform load/store/math for batches and scalars, so one kernel body serves both; a float
// value (batch or scalar) loads from double storage by conversion.
namespace v {
template <class V> inline V load(const double* p) {
  if constexpr (std::is_same_v<V, double>) return *p;
  else if constexpr (std::is_same_v<V, float>) return float(*p);
  else if constexpr (is_float_batch<V>::value) return load_float_from<typename V::arch_type>(p);
  else return V::load_unaligned(p);
}
template <class V> inline V load(const float* p) {
  if constexpr (std::is_same_v<V, float>) return *p;
  else return V::load_unaligned(p);
}
inline void store(double* p, double x) { *p = x; }
inline void store(float* p, float x) { *p = x; }
template <class A> inline void store(double* p, const xsimd::batch<double, A>& x) { x.store_unaligned(p); }
template <class A> inline void store(float* p, const xsimd::batch<float, A>& x) { x.store_unaligned(p); }
inline double sqrt(double x) { return std::sqrt(x); }
inline float sqrt(float x) { return std::sqrt(x); }
template <class T, class A> inline auto sqrt(const xsimd::batch<T, A>& x) { return xsimd::sqrt(x); }
inline double abs(double x) { return std::fabs(x); }
inline float abs(float x) { return std::fabs(x); }
template <class T, class A> inline auto abs(const xsimd::batch<T, A>& x) { return xsimd::abs(x); }
inline double max(double a, double b) { return a > b ? a : b; }
inline double min(double a, double b) { return a < b ? a : b; }
inline float max(float a, float b) { return a > b ? a : b; }
inline float min(float a, float b) { return a < b ? a : b; }
template <class T, class A> inline auto min(const xsimd::batch<T, A>& a, const xsimd::batch<T, A>& b) { return xsimd::min(a, b); }
template <class T, class A> inline auto max(const xsimd::batch<T, A>& a, const xsimd::batch<T, A>& b) { return xsimd::max(a, b); }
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

// Runs body(V{}, i) over i in [0, round_up(n, W)) in full SIMD batches of T (W lanes: the build's
// simd_width for double, fsimd_width for float): no scalar tail, whose per-node cost is that of a
// whole batch (a 62-node line: 7 batches and 6 scalar passes). The caller guarantees that every
// array the body reads or writes holds round_up(n, W) entries from its start and that nothing
// reads the extra lanes' results (line buffers with slack; field reads that run into the ghosts
// and padding of the line, and with float lanes possibly into the next line's ghosts:
// kernels/field.hpp). The scalar twin runs over n, in T.
template <class Arch, class T = double, class F>
inline void simd_for_padded(std::size_t n, F&& body) {
  if constexpr (std::is_same_v<Arch, scalar>) {
    for (std::size_t i = 0; i < n; ++i) body(T(0), i);
  } else {
    using B = vec_t<Arch, T>;
    for (std::size_t i = 0; i < n; i += B::size) body(B{}, i);
  }
}

}  // namespace flapsim::kernels
