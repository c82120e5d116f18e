// Pass 2 of the plane cut: points per x-row and triangles per row of cells, from the rows'
// classifications alone (no sample is read). A row's crossed y- and z-edges are two intervals
// known in closed form (cut_context.h: crossed()); only the cells between the rows' steps are
// visited for their cases.
#include <atomic>

#include "slice/cut_passes.h"

namespace fleet::detail::slice {

std::int64_t count_rows(cut_context& c) {
  const std::int64_t nx = c.nx, ny = c.ny, nz = c.nz;
  sliced_for(c.opt->cancel, c.x_rows, 4096, [&](std::int64_t b, std::int64_t e) {
    for_rows(c.xbands, nz, b, e, [&](std::int64_t r, std::int64_t j, std::int64_t k) {
      const row_class& row = c.rows[r];
      std::int64_t n = row.m < nx - 1 ? 1 : 0;
      // A partner row outside the bands bounds no row of cells the plane reaches, so no edge
      // between the two is crossed.
      if (j + 1 < ny)
        if (const std::int64_t o = c.row_at(j + 1, k); o >= 0) n += crossed(row, c.rows[o], nx).count();
      c.rows[r].zoff = static_cast<std::int32_t>(n);
      if (k + 1 < nz)
        if (const std::int64_t o = c.row_at(j, k + 1); o >= 0) n += crossed(row, c.rows[o], nx).count();
      c.point_base[r] = n;
    });
  });

  const auto& cases = *c.cases;
  std::atomic<std::int64_t> cut_cells{0};
  sliced_for(c.opt->cancel, c.cell_rows, rows_per_task(c, 8192, 2048), [&](std::int64_t b, std::int64_t e) {
    std::int64_t cut = 0;
    for_rows(c.cbands, nz - 1, b, e, [&](std::int64_t r, std::int64_t j, std::int64_t k) {
      const row_class* const q[4] = {&c.rows[c.row_at(j, k)], &c.rows[c.row_at(j + 1, k)],
                                     &c.rows[c.row_at(j, k + 1)], &c.rows[c.row_at(j + 1, k + 1)]};
      std::int64_t xl, xr, tris = 0;
      cell_trim(q, nx, xl, xr);
      for (std::int64_t i = xl; i < xr; ++i) {
        const std::int64_t n = cases[cell_case(q, i)].triangles;
        tris += n;
        cut += n > 0;
      }
      c.tri_base[r] = tris;
    });
    cut_cells.fetch_add(cut, std::memory_order_relaxed);
  });
  return cut_cells.load();
}

}  // namespace fleet::detail::slice
