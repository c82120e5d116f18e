// fleet._fleet.cut_plane and fleet._fleet.pick: the core's plane cut and ray pick on an array read
// in place, placed in the world as extract() places it.
#pragma once

#include <array>
#include <cstdint>
#include <limits>

#include "extract.h"

namespace fleet::python {

/// What one cut_plane call asks for.
struct cut_request {
  std::array<double, 3> point{0, 0, 0}, normal{0, 0, 1};    ///< the plane, world coordinates
  std::array<double, 9> matrix{1, 0, 0, 0, 1, 0, 0, 0, 1};  ///< placement, as request
  std::array<double, 3> offset{0, 0, 0};
  std::array<int, 3> sample_rate{1, 1, 1};  ///< in array-axis order
  bool normals = false, scalars = true;
  call_settings call;
  std::uint64_t memory_limit = 0;
};

/// The triangles where the plane cuts @p v's cells (fleet::cut_plane), wound with their right-hand
/// normal along -normal in the world, as a dict of arrays owning the mesh's buffers (extract()'s
/// keys; scalars of the input's dtype).
/// @throw ValueError (bad input, a zero normal), MemoryError, KeyboardInterrupt, fleet.Cancelled.
py::dict cut_plane(const array_volume& v, const cut_request& r);

/// The first hit of the ray (world origin and direction) on the surface fleet.contour extracts
/// at @p value, as a dict (point, distance, normal, face_normal, cell in array-axis order,
/// barycentric, front_face), or None.
/// @throw ValueError (bad input).
/// What fleet.pick and fleet.pick_label report of a triangle hit, in the array's terms: point,
/// distance, the cell as an array index (from the core's @p core_cell), and the face normal and
/// side as the array's triangles are wound (mirrored placements reverse them).
py::dict triangle_hit_dict(const array_volume& av, const volume_view& v,
                           const std::array<double, 9>& matrix, const std::array<double, 3>& point,
                           double distance, const std::array<std::int64_t, 3>& core_cell,
                           const std::array<double, 3>& face_normal,
                           const std::array<double, 3>& barycentric, bool front_face);

py::object pick(const array_volume& v, double value, const std::array<double, 3>& origin,
                const std::array<double, 3>& direction, double max_distance,
                const std::array<double, 9>& matrix, const std::array<double, 3>& offset);

}  // namespace fleet::python
