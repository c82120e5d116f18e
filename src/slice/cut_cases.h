// The marching-cubes cases of the plane cut in the order of its rows' axis (fleet/plane_cut.h):
// with rows along y or z the cut's corners and edges are the view's under a permutation of
// the axes, and these tables are VTK's cases of the view's own corners written in the cut's
// numbering, so that every cell gets VTK's triangles, in VTK's winding, whichever axis the
// rows run along. Internal.
#pragma once

#include <array>

#include "flying_edges/case_tables.h"

namespace fleet::detail::slice {

/// The view's axes in the cut's order for rows along view axis @p rows (0, 1 or 2): axis a of
/// the cut is axis cut_axes(rows)[a] of the view.
std::array<int, 3> cut_axes(int rows) noexcept;

/// The cases for rows along view axis @p rows (0, 1 or 2; the cut's axes are then the view's
/// (x, y, z), (y, x, z) or (z, x, y)), each triangle's last two vertices swapped when
/// @p reversed. Along x: cube_cases() (or cube_cases_reversed()) itself.
const std::array<cube_case, 256>& cut_cases(int rows, bool reversed) noexcept;

}  // namespace fleet::detail::slice
