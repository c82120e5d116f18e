// Bit-parallel helpers over rows of inside flags (64 samples a word). Internal.
#pragma once

#include <cstdint>

namespace fleet::detail {

/// Word w of a row shifted one sample to the left: bit i is the flag of sample 64 w + i + 1.
inline std::uint64_t next_sample(const std::uint64_t* row, std::int64_t w) noexcept {
  return (row[w] >> 1) | (row[w + 1] << 63);
}

/// Bits [0, n) set, for n in [0, 64].
inline std::uint64_t low_bits(std::int64_t n) noexcept {
  return n >= 64 ? ~std::uint64_t{0} : ((std::uint64_t{1} << n) - 1);
}

/// Mask of the positions in word w that are below @p limit.
inline std::uint64_t positions_below(std::int64_t w, std::int64_t limit) noexcept {
  const std::int64_t first = w * 64;
  if (limit <= first) return 0;
  return low_bits(limit - first);
}

}  // namespace fleet::detail
