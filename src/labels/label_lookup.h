// The map from a label value to its output position, read at every label change of the volume.
// Internal.
#pragma once

#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>

namespace fleet::detail {

/// Bits of a value that compare equal exactly when the values do (-0 and +0 alike; NaN never
/// reaches the map: it equals nothing).
template <class T>
std::uint64_t label_bits(T v) noexcept {
  if constexpr (std::is_floating_point_v<T>) {
    if (v == T(0)) return 0;
    if constexpr (sizeof(T) == 4) {
      std::uint32_t b;
      std::memcpy(&b, &v, 4);
      return b;
    } else {
      std::uint64_t b;
      std::memcpy(&b, &v, 8);
      return b;
    }
  } else {
    return static_cast<std::uint64_t>(static_cast<std::make_unsigned_t<T>>(v));
  }
}

/// Output position of each requested label, -1 for any other value. 8- and 16-bit types use a
/// direct table; wider ones an open-addressing hash table at most half full, so a lookup is a
/// multiply and a probe or two whatever the number of labels.
template <class T>
class label_lookup {
public:
  static constexpr bool direct = std::is_integral_v<T> && sizeof(T) <= 2;

  /// Maps labels[n] to pos[n]. @pre no value repeats, none is NaN, pos.size() == labels.size().
  void build(const std::vector<T>& labels, const std::vector<std::int32_t>& pos) {
    if constexpr (direct) {
      table_.assign(std::size_t(1) << (8 * sizeof(T)), -1);
      for (std::size_t n = 0; n < labels.size(); ++n)
        table_[static_cast<std::make_unsigned_t<T>>(labels[n])] = pos[n];
    } else {
      int log2 = 4;
      while ((std::size_t(1) << log2) < 2 * labels.size()) ++log2;
      shift_ = 64 - log2;
      mask_ = (std::uint64_t(1) << log2) - 1;
      keys_.assign(mask_ + 1, 0);
      table_.assign(mask_ + 1, -1);
      for (std::size_t n = 0; n < labels.size(); ++n) {
        const std::uint64_t k = label_bits(labels[n]);
        std::uint64_t h = slot(k);
        while (table_[h] >= 0) h = (h + 1) & mask_;
        keys_[h] = k;
        table_[h] = pos[n];
      }
    }
  }

  std::int32_t operator()(T v) const noexcept {
    if constexpr (direct) {
      return table_[static_cast<std::make_unsigned_t<T>>(v)];
    } else {
      if constexpr (std::is_floating_point_v<T>)
        if (v != v) return -1;
      const std::uint64_t k = label_bits(v);
      for (std::uint64_t h = slot(k);; h = (h + 1) & mask_) {
        const std::int32_t n = table_[h];
        if (n < 0 || keys_[h] == k) return n;
      }
    }
  }

private:
  std::uint64_t slot(std::uint64_t k) const noexcept {
    return ((k ^ (k >> 29)) * 0x9E3779B97F4A7C15ull) >> shift_;
  }
  std::vector<std::int32_t> table_;
  std::vector<std::uint64_t> keys_;
  int shift_ = 60;
  std::uint64_t mask_ = 15;
};

}  // namespace fleet::detail
