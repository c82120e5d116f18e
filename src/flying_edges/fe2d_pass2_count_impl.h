// Pass 2 of Flying Edges 2D: for each row of pixels, combine the two classified rows around it,
// trim the row to the pixels the contour can cross, and count the crossings of its b-edges and
// its segments (LDAV 2015, section 4.2, in the plane). Pass 1 is the 3D core's pass 1 on the
// image seen as a volume one slice deep (pass1_classify_impl.h). Internal.
#pragma once

#include <bit>

#include "flying_edges/bits.h"
#include "flying_edges/fe3d_context.h"
#include "flying_edges/pass2_count_impl.h"

namespace fleet::detail::FLEET_FE_ISA {

/// Pixels [xl, xr) of the pixel row between rows j and j + 1 that can hold the contour (the
/// union of both rows' trims, widened where the rows disagree on an end sample).
inline void pixel_trim(const row_meta& r0, const row_meta& r1, std::int64_t edges,
                       std::int64_t& xl, std::int64_t& xr) {
  const row_meta* r[4] = {&r0, &r1, &r0, &r1};
  cell_trim(r, edges, xl, xr);
}

/// Counts the b-edge crossings (rows[j].ypts) and the segments (seg_count[j]) of pixel rows
/// [row_begin, row_end), and records each row's trim in rows[j].cell_xl / cell_xr.
/// A pixel's crossings number 0, 2 or 4, so its segments are half its crossings; summed over a
/// row that is (a-crossings below + above + 2 * b-crossings - those on the first and last
/// b-edge, which only one pixel has) / 2, and needs no per-pixel work at all.
template <class T>
void fe2d_pass2_count(fe3d_context<T>& c, std::int64_t row_begin, std::int64_t row_end) {
  const std::int64_t na = c.nx, edges = na - 1;
  for (std::int64_t j = row_begin; j < row_end; ++j) {
    row_meta& m0 = c.rows[j];
    const row_meta& m1 = c.rows[j + 1];
    std::int64_t xl, xr;
    pixel_trim(m0, m1, edges, xl, xr);
    m0.cell_xl = static_cast<std::int32_t>(xl);
    m0.cell_xr = static_cast<std::int32_t>(xr);
    if (xl >= xr) {
      m0.ypts = 0;
      c.tri_base[j] = 0;
      continue;
    }
    // Crossed b-edges lie in [xl, xr] (proof: outside the trim both rows are constant, and
    // equal, or the trim would have been widened), so whole words over that span suffice.
    const std::uint64_t* b0 = c.row_bits(j);
    const std::uint64_t* b1 = c.row_bits(j + 1);
    std::int64_t y = 0;
    const std::int64_t w_end = std::min<std::int64_t>(xr >> 6, (na - 1) >> 6);
    for (std::int64_t w = xl >> 6; w <= w_end; ++w) y += std::popcount(b0[w] ^ b1[w]);
    const std::int64_t first = static_cast<std::int64_t>((m0.first_inside ^ m1.first_inside) & 1);
    const std::int64_t last =
        static_cast<std::int64_t>(((m0.first_inside ^ m1.first_inside) >> 1) & 1);
    m0.ypts = static_cast<std::int32_t>(y);
    c.tri_base[j] = (std::int64_t{m0.xpts} + m1.xpts + 2 * y - first - last) / 2;
  }
}

}  // namespace fleet::detail::FLEET_FE_ISA
