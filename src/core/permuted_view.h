// A volume view with its axes taken in another order: the same samples at the same points of
// the world, for a pass that wants another axis to run along (Flying Edges 2D's image plane,
// the plane cut's rows). Internal.
#pragma once

#include <array>

#include "fleet/volume.h"

namespace fleet::detail {

/// @p v with axis q of the result being axis @p from[q] of @p v (a permutation of 0, 1, 2):
/// dims, increments, extent, spacing and the direction's columns follow; index (i, j, k) of the
/// result is the sample of @p v at the permuted index, at the same world position.
inline volume_view permuted_view(const volume_view& v, const std::array<int, 3>& from) {
  const auto inc = v.effective_increments();
  volume_view p = v;
  for (int q = 0; q < 3; ++q) {
    p.dims[q] = v.dims[from[q]];
    p.increments[q] = inc[from[q]];
    p.extent_begin[q] = v.extent_begin[from[q]];
    p.spacing[q] = v.spacing[from[q]];
    for (int r = 0; r < 3; ++r) p.direction[3 * r + q] = v.direction[3 * r + from[q]];
  }
  return p;
}

}  // namespace fleet::detail
