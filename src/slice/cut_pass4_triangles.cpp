// Pass 4 of the plane cut, the triangles: each cut cell's triangles (VTK's marching-cubes
// triangles in the cut's axis order, cut_cases.h) with the ids of the points on its edges,
// which follow from the rows' first ids and the closed-form ranks of the crossed edges
// (cut_context.h).
#include "slice/cut_passes.h"

namespace fleet::detail::slice {
namespace {

template <class Id>
void write_triangles(const cut_context& c, Id* cells) {
  const auto& cases = *c.cases;
  const std::int64_t nx = c.nx;
  sliced_for(c.opt->cancel, c.cell_rows, rows_per_task(c, 4096, 2048), [&](std::int64_t b, std::int64_t e) {
    for_rows(c.cbands, c.nz - 1, b, e, [&](std::int64_t r, std::int64_t j, std::int64_t k) {
      const std::int64_t qi[4] = {c.row_at(j, k), c.row_at(j + 1, k), c.row_at(j, k + 1),
                                  c.row_at(j + 1, k + 1)};
      const row_class* const q[4] = {&c.rows[qi[0]], &c.rows[qi[1]], &c.rows[qi[2]], &c.rows[qi[3]]};
      std::int64_t pb[4];
      for (int n = 0; n < 4; ++n) pb[n] = c.point_base[qi[n]];
      // First id of the y-edge points of rows 0 and 2 (after their x-point), of the z-edge
      // points of rows 0 and 1.
      const std::int64_t y0 = pb[0] + (q[0]->m < nx - 1), y2 = pb[2] + (q[2]->m < nx - 1);
      const std::int64_t z0 = pb[0] + q[0]->zoff, z1 = pb[1] + q[1]->zoff;
      const edge_set ey0 = crossed(*q[0], *q[1], nx), ey2 = crossed(*q[2], *q[3], nx);
      const edge_set ez0 = crossed(*q[0], *q[2], nx), ez1 = crossed(*q[1], *q[3], nx);
      std::int64_t xl, xr;
      cell_trim(q, nx, xl, xr);
      Id* out = cells + 3 * c.tri_base[r];
      // The rows' classes as locals: the id stores below could alias them (both int32), and
      // the compiler would read all four again after every triangle.
      const row_class lq[4] = {*q[0], *q[1], *q[2], *q[3]};
      const row_class* const ql[4] = {&lq[0], &lq[1], &lq[2], &lq[3]};
      for (std::int64_t i = xl; i < xr; ++i) {
        const cube_case& cc = cases[cell_case(ql, i)];
        if (cc.triangles == 0) continue;
        const std::int64_t id[12] = {pb[0], pb[1], pb[2], pb[3],
                                     y0 + ey0.rank(i), y0 + ey0.rank(i + 1),
                                     y2 + ey2.rank(i), y2 + ey2.rank(i + 1),
                                     z0 + ez0.rank(i), z0 + ez0.rank(i + 1),
                                     z1 + ez1.rank(i), z1 + ez1.rank(i + 1)};
        const std::uint8_t* v = cc.edges.data();
        for (int t = 0; t < cc.triangles; ++t, v += 3, out += 3) {
          out[0] = static_cast<Id>(id[v[0]]);
          out[1] = static_cast<Id>(id[v[1]]);
          out[2] = static_cast<Id>(id[v[2]]);
        }
      }
    });
  });
}

}  // namespace

void generate_triangles(const cut_context& c, const mesh_buffers& out) {
  if (out.cells64)
    write_triangles(c, out.cells64);
  else
    write_triangles(c, out.cells32);
}

}  // namespace fleet::detail::slice
