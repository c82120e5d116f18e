// A 2D image (a view one sample thick along one axis) seen as a volume one sample deep along
// axis 2: what Flying Edges 2D and the label contours of an image (label_contours_2d) run on.
// Internal.
#pragma once

#include "core/permuted_view.h"
#include "fleet/volume.h"

namespace fleet::detail {

/// @p v with its axes relabelled so that axis 2 is the collapsed one @p n and axes 0 and 1 are
/// the image's (a, b) in their original order. Index (i, j, 0) of the result is the sample of
/// @p v at the same place, and lies at the same point of the world.
inline volume_view image_as_plane(const volume_view& v, int n) {
  const int a = n == 0 ? 1 : 0, b = n == 2 ? 1 : 2;
  return permuted_view(v, {a, b, n});
}

}  // namespace fleet::detail
