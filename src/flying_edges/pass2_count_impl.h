// Pass 2 of Flying Edges 3D: for each row of cells, combine the four x-edge rows around it into
// cell cases, and count the y- and z-edge crossings and the triangles (LDAV 2015, section 4.2).
// Internal; included by flying_edges_3d.cpp.
#pragma once

#include <algorithm>

#include "flying_edges/fe3d_context.h"

namespace fleet::detail {

/// The cells of row (j, k) that can hold the surface: the union of the four x-edge rows' trims,
/// widened to the volume's end where the rows disagree on the state of their first (or last)
/// sample, since then every cell up to the first (from the last) crossing is cut by a y- or
/// z-edge.
inline void cell_trim(const row_meta* r[4], std::int64_t edges, std::int64_t& xl,
                      std::int64_t& xr) {
  xl = edges;
  xr = 0;
  for (int q = 0; q < 4; ++q) {
    xl = std::min<std::int64_t>(xl, r[q]->xl);
    xr = std::max<std::int64_t>(xr, r[q]->xr);
  }
  const int s0 = r[0]->first_inside;
  bool left_differs = false, right_differs = false;
  for (int q = 1; q < 4; ++q) {
    left_differs |= ((r[q]->first_inside ^ s0) & 1) != 0;
    right_differs |= ((r[q]->first_inside ^ s0) & 2) != 0;
  }
  if (left_differs) xl = 0;
  if (right_differs) xr = edges;
}

inline int bit(unsigned v, int b) noexcept { return static_cast<int>((v >> b) & 1u); }

template <class T>
void pass2_count(fe3d_context<T>& c, std::int64_t cell_row_begin, std::int64_t cell_row_end) {
  const std::int64_t edges = c.nx - 1;
  const auto& cases = cube_cases();
  const std::int64_t cell_rows_y = c.ny - 1;
  for (std::int64_t cr = cell_row_begin; cr < cell_row_end; ++cr) {
    const std::int64_t j = cr % cell_rows_y, k = cr / cell_rows_y;
    const std::int64_t r0 = c.row_index(j, k), r1 = c.row_index(j + 1, k),
                       r2 = c.row_index(j, k + 1), r3 = c.row_index(j + 1, k + 1);
    const row_meta* m[4] = {&c.rows[r0], &c.rows[r1], &c.rows[r2], &c.rows[r3]};
    std::int64_t xl, xr;
    cell_trim(m, edges, xl, xr);
    row_meta& own = c.rows[r0];
    if (xl >= xr) continue;
    own.cell_xl = static_cast<std::int32_t>(xl);
    own.cell_xr = static_cast<std::int32_t>(xr);
    const std::uint8_t* e0 = c.xcases + r0 * edges;
    const std::uint8_t* e1 = c.xcases + r1 * edges;
    const std::uint8_t* e2 = c.xcases + r2 * edges;
    const std::uint8_t* e3 = c.xcases + r3 * edges;
    std::int64_t tris = 0, y0 = 0, z0 = 0, y2 = 0, z1 = 0;
    unsigned mask = 0;
    for (std::int64_t i = xl; i < xr; ++i) {
      const unsigned cc = e0[i] | (e1[i] << 2) | (e2[i] << 4) | (e3[i] << 6);
      const cube_case& cs = cases[cc];
      tris += cs.triangles;
      mask = cs.edge_mask;
      y0 += bit(mask, 4);
      z0 += bit(mask, 8);
      y2 += bit(mask, 6);
      z1 += bit(mask, 10);
    }
    if (xr == edges) {  // the cell at the volume's +x end also owns its +x edges
      y0 += bit(mask, 5);
      z0 += bit(mask, 9);
      y2 += bit(mask, 7);
      z1 += bit(mask, 11);
    }
    own.ypts = static_cast<std::int32_t>(y0);
    own.zpts = static_cast<std::int32_t>(z0);
    c.tri_base[r0] = tris;
    // The rows on the volume's +y and +z faces start no row of cells: their y- and z-edges are
    // counted (and later generated) by the row of cells below them, which alone touches them.
    if (k == c.nz - 2) c.rows[r2].ypts = static_cast<std::int32_t>(y2);
    if (j == c.ny - 2) c.rows[r1].zpts = static_cast<std::int32_t>(z1);
  }
}

}  // namespace fleet::detail
