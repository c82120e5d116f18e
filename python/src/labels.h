// fleet._fleet.label_surfaces: every label's surface of a label map held in a numpy array.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "extract.h"

namespace fleet::python {

/// What one label_surfaces call asks for, in the array's axis order.
struct label_request {
  /// "all" (every label present but the background), "list" (labels, in order) or "range"
  /// (every label present in [range[0], range[1]]).
  std::string select = "all";
  std::vector<double> labels;
  std::array<double, 2> range{0, 0};
  double background = 0;
  /// World = matrix * (array index, axis 0 first) + offset; matrix row-major.
  std::array<double, 9> matrix{1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::array<double, 3> offset{0, 0, 0};
  bool normals = true, gradients = false, scalars = true;
  /// Every boundary once, with its label pair (label_options::shared_boundaries).
  bool shared = false;
  call_settings call;
  std::uint64_t memory_limit = 0;
};

/// The surfaces of @p v's labels (fleet::label_surfaces), triangles facing out of each label's
/// region in the world, as a dict of arrays owning the mesh's buffers (as extract()) plus
/// labels (the labels in output order), point_offsets and cell_offsets (label n's points and
/// triangles are [offsets[n], offsets[n + 1])); with r.shared, cell_labels ((m, 2), the values
/// on either side of each triangle, larger first, of the input's dtype) and empty offsets.
/// @throw ValueError (bad input), MemoryError, KeyboardInterrupt, fleet.Cancelled, what
///        progress raises.
py::dict label_surfaces(const array_volume& v, const label_request& r);

/// The first hit of a ray on the surfaces label_surfaces(v, r) would extract (r's selection and
/// placement; its array and call settings unused), as a dict, or None.
py::object pick_label(const array_volume& v, const label_request& r,
                      const std::array<double, 3>& origin, const std::array<double, 3>& direction,
                      double max_distance);

}  // namespace fleet::python
