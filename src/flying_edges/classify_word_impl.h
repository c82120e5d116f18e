// Classification of samples against a contour value, 64 at a time: shared by the 2D and 3D
// cores, compiled in each instruction set's copy of the driver (it is included after the target
// pragma, inside the FLEET_FE_ISA namespace). Internal.
#pragma once

#include <emmintrin.h>

#include <cstdint>

namespace fleet::detail::FLEET_FE_ISA {

/// Inside flags of n <= 64 contiguous samples as a word. The comparison loop is branch-free so
/// that the compiler vectorizes it (with AVX2 in the AVX2 copy of the driver). The flags are
/// gathered into bits with SSE2's movemask.
template <class T>
FLEET_FE_CLONES std::uint64_t inside_word(
    const T* __restrict s, std::int64_t n, T threshold) {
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
}

}  // namespace fleet::detail::FLEET_FE_ISA
