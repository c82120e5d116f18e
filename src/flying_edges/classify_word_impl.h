// Classification of samples against a contour value, 64 at a time: shared by the 2D and 3D
// cores, compiled in each instruction set's copy of the driver (it is included after the target
// pragma, inside the FLEET_FE_ISA namespace). Internal.
#pragma once

#include <emmintrin.h>
#include <immintrin.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

namespace fleet::detail::FLEET_FE_ISA {

#if FLEET_FE_AVX512
/// The lanes of the @p lanes mask (one bit per integer of T) loaded from @p p, zero elsewhere,
/// and those among them that are >= @p t, one bit per lane.
template <class T>
std::uint64_t integer_at_least(const T* p, std::uint64_t lanes, T t) noexcept {
  constexpr bool sign = std::is_signed_v<T>;
  if constexpr (sizeof(T) == 1) {
    const __m512i x = _mm512_maskz_loadu_epi8(lanes, p), v = _mm512_set1_epi8(static_cast<char>(t));
    return sign ? _mm512_mask_cmp_epi8_mask(lanes, x, v, _MM_CMPINT_NLT)
                : _mm512_mask_cmp_epu8_mask(lanes, x, v, _MM_CMPINT_NLT);
  } else if constexpr (sizeof(T) == 2) {
    const auto k = static_cast<__mmask32>(lanes);
    const __m512i x = _mm512_maskz_loadu_epi16(k, p), v = _mm512_set1_epi16(static_cast<short>(t));
    return sign ? _mm512_mask_cmp_epi16_mask(k, x, v, _MM_CMPINT_NLT)
                : _mm512_mask_cmp_epu16_mask(k, x, v, _MM_CMPINT_NLT);
  } else if constexpr (sizeof(T) == 4) {
    const auto k = static_cast<__mmask16>(lanes);
    const __m512i x = _mm512_maskz_loadu_epi32(k, p), v = _mm512_set1_epi32(static_cast<int>(t));
    return sign ? _mm512_mask_cmp_epi32_mask(k, x, v, _MM_CMPINT_NLT)
                : _mm512_mask_cmp_epu32_mask(k, x, v, _MM_CMPINT_NLT);
  } else {
    const auto k = static_cast<__mmask8>(lanes);
    const __m512i x = _mm512_maskz_loadu_epi64(k, p);
    const __m512i v = _mm512_set1_epi64(static_cast<long long>(t));
    return sign ? _mm512_mask_cmp_epi64_mask(k, x, v, _MM_CMPINT_NLT)
                : _mm512_mask_cmp_epu64_mask(k, x, v, _MM_CMPINT_NLT);
  }
}
#endif

#if FLEET_FE_AVX512
/// inside_word in mask registers: one compare per vector of samples (a masked load past the
/// end of a short segment, which never faults), its lanes' bits put together in the word.
template <class T>
std::uint64_t inside_word_avx512(const T* s, std::int64_t n, T threshold) {
  constexpr int kLanes = 64 / sizeof(T);
  std::uint64_t w = 0;
  for (int v = 0; v < 64 / kLanes; ++v) {
    const std::int64_t left = n - v * kLanes;
    if (left <= 0) break;
    const std::uint64_t lanes = left >= kLanes ? ~std::uint64_t{0} : (std::uint64_t{1} << left) - 1;
    const T* p = s + v * kLanes;
    std::uint64_t m;
    if constexpr (std::is_same_v<T, float>) {
      const auto k = static_cast<__mmask16>(lanes);
      m = _mm512_mask_cmp_ps_mask(k, _mm512_maskz_loadu_ps(k, p), _mm512_set1_ps(threshold),
                                  _CMP_GE_OQ);  // ordered: NaN is never inside
    } else if constexpr (std::is_same_v<T, double>) {
      const auto k = static_cast<__mmask8>(lanes);
      m = _mm512_mask_cmp_pd_mask(k, _mm512_maskz_loadu_pd(k, p), _mm512_set1_pd(threshold),
                                  _CMP_GE_OQ);
    } else {
      static_assert(std::is_integral_v<T>);
      m = integer_at_least(p, lanes, threshold);
    }
    w |= m << (v * kLanes);
  }
  return w;
}
#endif

/// Inside flags of n <= 64 contiguous samples as a word. The comparison loop is branch-free so
/// that the compiler vectorizes it (with AVX2 in the AVX2 copy of the driver). The flags are
/// gathered into bits with SSE2's movemask (the AVX-512 copy compares into mask registers
/// instead).
template <class T>
FLEET_FE_CLONES std::uint64_t inside_word(
    const T* __restrict s, std::int64_t n, T threshold) {
#if FLEET_FE_AVX512
  return inside_word_avx512(s, n, threshold);
#else
  alignas(16) std::uint8_t f[64];
  if (n == 64) {
    for (int k = 0; k < 64; ++k) f[k] = s[k] >= threshold ? 0x80 : 0;
  } else {
    for (int k = 0; k < 64; ++k) f[k] = (k < n && s[k] >= threshold) ? 0x80 : 0;
  }
  std::uint64_t w = 0;
  for (int q = 0; q < 4; ++q) {
    const __m128i v = _mm_load_si128(reinterpret_cast<const __m128i*>(f + 16 * q));
    w |= static_cast<std::uint64_t>(static_cast<std::uint32_t>(_mm_movemask_epi8(v)) & 0xffffu)
         << (16 * q);
  }
  return w;
#endif
}

/// {min, max} of n <= 64 contiguous samples, exactly as row_minmax defines them: a NaN makes the
/// minimum -infinity and leaves the maximum that of the other samples (-infinity if all are
/// NaN). A full segment runs on 32-byte vectors (GCC's vector extensions: AVX2 registers in the
/// AVX2 copy, pairs of SSE2 ones in the baseline), whose lanes are combined once at the end. (A
/// single running minimum is a chain the compiler may not vectorize for floats, since
/// reordering it could change which of -0 and +0 it returns.)
template <class T>
FLEET_FE_CLONES void segment_range(const T* __restrict s, std::int64_t n, T& lo_out, T& hi_out) {
  constexpr bool fp = std::is_floating_point_v<T>;
  constexpr T lo0 = fp ? std::numeric_limits<T>::infinity() : std::numeric_limits<T>::max();
  constexpr T hi0 = fp ? -std::numeric_limits<T>::infinity() : std::numeric_limits<T>::lowest();
  T lo = lo0, hi = hi0;
  bool nan = false;
  if (n == 64) {
    typedef T vec __attribute__((vector_size(32)));
    constexpr int kLanes = 32 / sizeof(T);
    vec vlo = vec{} + lo0, vhi = vec{} + hi0;
    decltype(vlo != vlo) vnan{};
    for (int k = 0; k < 64; k += kLanes) {
      vec x;
      std::memcpy(&x, s + k, sizeof x);
      vlo = x < vlo ? x : vlo;  // NaN compares false: leaves lo and hi alone
      vhi = x > vhi ? x : vhi;
      if constexpr (fp) vnan |= x != x;
    }
    for (int l = 0; l < kLanes; ++l) {
      lo = vlo[l] < lo ? vlo[l] : lo;
      hi = vhi[l] > hi ? vhi[l] : hi;
      if constexpr (fp) nan |= vnan[l] != 0;
    }
  } else {
    for (std::int64_t k = 0; k < n; ++k) {
      const T x = s[k];
      lo = x < lo ? x : lo;
      hi = x > hi ? x : hi;
      if constexpr (fp) nan |= x != x;
    }
  }
  lo_out = nan ? -std::numeric_limits<T>::infinity() : lo;
  hi_out = hi;
}

/// Samples 64 w .. 64 w + 63 (fewer at the row's end) of the row starting at @p p, whose samples
/// are @p sx apart, as contiguous values: in place when sx is 1, else (multi-component data, or a
/// strided low-resolution view) gathered into @p block, so that the loops over them are
/// vectorized. The block's tail past the row's end is zero.
template <class T>
const T* contiguous_segment(const T* p, std::int64_t sx, std::int64_t nx, std::int64_t w,
                            T* block) {
  if (sx == 1) return p + 64 * w;
  const std::int64_t n = std::min<std::int64_t>(64, nx - 64 * w);
  const T* q = p + 64 * w * sx;
  for (std::int64_t b = 0; b < n; ++b) block[b] = q[b * sx];
  for (std::int64_t b = n; b < 64; ++b) block[b] = T{};
  return block;
}

/// A row's {min, max} in @p ro[0], ro[1] from those of its @p words segments after them
/// (row_minmax's layout; a NaN segment's -infinity carries over).
template <class T>
void row_range_from_segments(T* ro, std::int64_t words) {
  T lo = ro[2], hi = ro[3];
  for (std::int64_t w = 1; w < words; ++w) {
    lo = ro[2 + 2 * w] < lo ? ro[2 + 2 * w] : lo;
    hi = ro[3 + 2 * w] > hi ? ro[3 + 2 * w] : hi;
  }
  ro[0] = lo;
  ro[1] = hi;
}

}  // namespace fleet::detail::FLEET_FE_ISA
