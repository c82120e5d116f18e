// The core's memory budget: what an output or a scratch buffer will take, what the machine can
// give, and the check that turns "too much" into a clear error before anything is allocated.
// Internal.
#pragma once

#include <cstdint>
#include <string>

#include "fleet/mesh.h"

namespace fleet::detail {

/// Bytes of memory the system could give now without swapping: MemAvailable from
/// /proc/meminfo (free and reclaimable pages), plus the blocks Fleet's own cache holds for
/// reuse. Falls back to the free physical pages when /proc/meminfo cannot be read.
std::uint64_t available_memory_bytes() noexcept;

/// Bytes a sink allocates for @p layout (points, normals, gradients, scalars, attributes and
/// the connectivity with the ids it will get), saturating instead of overflowing.
std::uint64_t output_bytes(const mesh_layout& layout) noexcept;

/// @p limit when non-zero, else available_memory_bytes().
std::uint64_t effective_memory_limit(std::uint64_t limit) noexcept;

/// @throw fleet::memory_limit_error (a fleet::error) naming @p what, both sizes and the option
///        that raises the limit (@p setting; none when null), when @p bytes is more than
///        effective_memory_limit(@p limit).
void check_memory(std::uint64_t bytes, std::uint64_t limit, const std::string& what,
                  const char* setting = "contour_options::memory_limit");

/// a * b, or UINT64_MAX when that overflows.
std::uint64_t saturating_mul(std::uint64_t a, std::uint64_t b) noexcept;

}  // namespace fleet::detail
