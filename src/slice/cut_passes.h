// The passes of the plane cut, each a free function over the shared context (cut_context.h);
// plane_cut.cpp runs them in order. Internal.
#pragma once

#include <cstdint>

#include "fleet/mesh.h"
#include "slice/cut_context.h"

namespace fleet::detail::slice {

/// Pass 0 (serial, a few products per slice): the band of rows of cells that the plane can
/// reach in each slice of cells (c.cbands, nz - 1 of them), and the band of x-rows that bound
/// them in each slice (c.xbands, nz), with their compact first indices; sets c.x_rows and
/// c.cell_rows. The bands are conservative: a row of cells outside them is proven uncut (the
/// plane function is beyond a bound of its rounding error over the whole row), so the passes
/// below give exactly what classifying every row would.
void find_bands(cut_context& c);

/// Pass 1: classifies every x-row of the bands from its two end values (row_class).
void classify_rows(cut_context& c);

/// Pass 2: the points of every x-row (its x-edge crossing, its crossed y- and z-edges) into
/// c.point_base and rows[].zoff, and the triangles of every row of cells into c.tri_base.
/// Returns the cut cells.
std::int64_t count_rows(cut_context& c);

/// Pass 4, the untyped half: the triangles of every row of cells, into out.cells32 or
/// out.cells64, at the ids of pass 3 (c.point_base and c.tri_base scanned).
void generate_triangles(const cut_context& c, const mesh_buffers& out);

}  // namespace fleet::detail::slice
