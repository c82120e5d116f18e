// The core's way into a row_minmax, for the fused build of contour_options::build_ranges: pass 1
// of Flying Edges 3D fills the ranges while it classifies. Internal (src/ only).
#pragma once

#include <cstdint>

#include "fleet/flying_edges.h"

namespace fleet::detail {

struct row_minmax_access {
  /// Values per row in row_minmax::data() for rows of @p nx samples: the row's {min, max}, then
  /// one {min, max} per 64-sample segment.
  static constexpr std::int64_t stride(std::int64_t nx) noexcept {
    return 2 + 2 * ((nx + 63) / 64);
  }
  /// Empties @p r and sizes its storage for @p volume (validated by the caller), within
  /// @p memory_limit (contour_options::memory_limit's meaning); returns the storage, laid out as
  /// row_minmax::data() documents, for the caller to fill.
  /// @param setting the option that sets the limit, for the error message.
  /// @throw fleet::error past the limit (before allocating); std::bad_alloc.
  static void* prepare(row_minmax& r, const volume_view& volume, std::uint64_t memory_limit,
                       const char* setting);
  /// Declares the storage that prepare() returned filled: @p r now matches(@p volume).
  static void publish(row_minmax& r, const volume_view& volume) noexcept;
};

}  // namespace fleet::detail
