// The core's way into a value_index (contour_options::by_value): the buckets that pass 1 of
// Flying Edges 3D reads to find the samples that changed side. Internal (src/ only).
#pragma once

#include <cstdint>

#include "fleet/flying_edges.h"

namespace fleet::detail {

struct value_index_access {
  /// The padded inside-flag layout an index addresses: rows of this many 64-bit words (as
  /// fe3d_context::row_words), sample i of row r at bit r * 64 * words + i.
  static constexpr std::int64_t row_words(std::int64_t nx) noexcept { return (nx + 63) / 64 + 1; }

  static std::uint64_t id(const value_index& x) noexcept { return x.id_; }
  static std::int64_t buckets(const value_index& x) noexcept { return x.buckets_; }
  /// The bucket of value @p v: monotone in v, so that a sample in a bucket above v's is above v.
  static std::int64_t bucket(const value_index& x, double v) noexcept {
    const double b = (v - x.lo_) * x.scale_;
    if (!(b >= 0.0)) return 0;
    if (b >= static_cast<double>(x.buckets_)) return x.buckets_ - 1;
    return static_cast<std::int64_t>(b);
  }
  /// Offsets of buckets' lists in order(): bucket b holds entries [starts[b], starts[b + 1]).
  static const std::uint64_t* starts(const value_index& x) noexcept { return x.starts_.data(); }
  /// Inside-flag bit addresses of the listed samples, by bucket, ascending within each.
  static const std::uint32_t* order(const value_index& x) noexcept { return x.order_.data(); }
};

}  // namespace fleet::detail
