// The scratch memory behind fleet::contour_workspace. Internal.
#pragma once

#include <array>
#include <cstdint>

#include "fleet/flying_edges.h"
#include "fleet/mesh.h"
#include "flying_edges/fe3d_context.h"

namespace fleet {

/// What the scratch holds after a whole single-value Flying Edges 3D call: the changed-rows path
/// (fleet/changed_rows.h) updates it only for a volume of this layout, at this value, with these
/// arrays, from the mesh of these sizes.
struct previous_extraction {
  bool valid = false;
  scalar_type type = scalar_type::float32;
  int components = 1, component = 0;
  std::array<std::int64_t, 3> dims{};
  detail::grid_geometry geometry{};
  double value = 0;
  bool normals = false, gradients = false, scalars = false, edge_ids = false;
  bool reverse_winding = false;
  std::int64_t points = 0, cells = 0;
};

struct contour_workspace::impl {
  buffer<std::uint64_t> inside_bits;
  buffer<detail::row_meta> rows;
  buffer<std::int64_t> point_base;
  buffer<std::int64_t> tri_base;
  buffer<std::uint8_t> row_state;
  buffer<std::uint64_t> row_cases;
  detail::case_lists cases;
  /// The changed-rows path's own: the previous call's first ids, and which rows of cells it
  /// re-extracts.
  buffer<std::int64_t> previous_point_base, previous_tri_base;
  buffer<std::uint8_t> dirty;
  previous_extraction previous;
};

}  // namespace fleet
