// Extra point arrays interpolated onto output points (contour_options::interpolate, and the same
// option of cut_plane and label_surfaces): their checks, their output layout and the functions
// each generating pass calls per point. The functions are compiled once, in the baseline
// instruction set, whichever copy of a pass calls them. Internal.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fleet/mesh.h"
#include "fleet/volume.h"

namespace fleet::detail {

/// Interpolates one point array onto an edge: out[out_id] = a[id0] + t (a[id1] - a[id0]), in
/// double, then rounded to the output's type (float64 for a float64 array, else float32: integer
/// arrays are promoted, as VTK's attribute lists promote them).
using attribute_fn = void (*)(const void* in, int components, std::int64_t id0, std::int64_t id1,
                              double t, void* out, std::int64_t out_id);

/// One array as a pass reads it: the tuple of sample (i, j, k) starts at value
/// i inc[0] + j inc[1] + k inc[2] of data.
struct attribute_binding {
  const void* data;
  int components;
  std::array<std::int64_t, 3> inc;  // in values
  attribute_fn interpolate;
  std::size_t out_tuple_bytes;  // one output tuple: components values of the output's type
};

/// @throw fleet::error naming the array for one with no data or no components.
void check_point_arrays(const std::vector<point_array_view>& arrays);

/// For each of @p arrays, appends its output entry to @p layout (name, type as attribute_fn
/// says, components) and its binding to @p bindings, for a volume of @p nx by @p ny by any
/// samples (an array with zero increments is contiguous, x fastest).
/// @pre check_point_arrays(@p arrays) passed (each caller's option check runs it).
void bind_point_arrays(const std::vector<point_array_view>& arrays, std::int64_t nx,
                       std::int64_t ny, std::vector<mesh_layout::attribute>& layout,
                       std::vector<attribute_binding>& bindings);

}  // namespace fleet::detail
