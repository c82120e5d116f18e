// The triangles of one cell, as flying_edges_3d writes them: for adapters that map a pick back
// to an extracted mesh (vtkFleetSurfacePicker finds the output's cell id with it). Internal.
#pragma once

#include <array>
#include <cstdint>

#include "fleet/volume.h"

namespace fleet::detail {

/// Writes the triangles of cell @p cell (its lower corner, counted from the view's first sample;
/// each in [0, dims - 2]) of @p volume's surface at @p value into @p out, bitwise the points
/// flying_edges_3d writes, in its order; returns their number (0 to 5).
/// @pre volume is valid (volume_view::validate()) with dims >= 2, value is finite.
int cell_triangles(const volume_view& volume, double value, const std::int64_t cell[3],
                   std::array<std::array<float, 3>, 3> out[5]);

}  // namespace fleet::detail
