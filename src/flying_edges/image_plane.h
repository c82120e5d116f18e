// A 2D image (a view one sample thick along one axis) seen as a volume one sample deep along
// axis 2: what Flying Edges 2D and the label contours of an image (label_contours_2d) run on.
// Internal.
#pragma once

#include "fleet/volume.h"

namespace fleet::detail {

/// @p v with its axes relabelled so that axis 2 is the collapsed one @p n and axes 0 and 1 are
/// the image's (a, b) in their original order. Index (i, j, 0) of the result is the sample of
/// @p v at the same place, and lies at the same point of the world.
inline volume_view image_as_plane(const volume_view& v, int n) {
  const int a = n == 0 ? 1 : 0, b = n == 2 ? 1 : 2;
  const int from[3] = {a, b, n};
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
