// Pass 1 of the plane cut: each x-row of the bands classified from its two end values, as
// vtkFlyingEdgesPlaneCutter classifies its x-edges (fleet/plane_cut.h): no sample of the row is
// read and the plane is evaluated twice per row.
#include <cmath>

#include "slice/cut_passes.h"

namespace fleet::detail::slice {

void classify_rows(cut_context& c) {
  const index_plane P = c.plane;
  const std::int64_t nx = c.nx, cells = nx - 1;
  const double right = double(nx - 1);
  sliced_for(c.opt->cancel, c.x_rows, 8192, [&](std::int64_t b, std::int64_t e) {
    for_rows(c.xbands, c.nz, b, e, [&](std::int64_t r, std::int64_t j, std::int64_t k) {
      const double vl = P.eval(0.0, double(j), double(k));
      const double vr = P.eval(right, double(j), double(k));
      row_class& row = c.rows[r];
      if (vl >= 0.0 && vr >= 0.0) {  // also vl == vr == 0: a row in the plane is above
        row.m = static_cast<std::int32_t>(nx - 1);
        row.cl = 1;
      } else if (vl < 0.0 && vr < 0.0) {
        row.m = static_cast<std::int32_t>(nx - 1);
        row.cl = 0;
      } else {
        // The crossed cell where the straight line between the end values crosses 0, computed
        // as VTK computes it (so a sample exactly on the plane goes to the same side).
        const double a = std::abs(vl), bb = std::abs(vr);
        const double q = (a * double(cells)) / (a + bb);
        std::int64_t m = q >= 0.0 ? static_cast<std::int64_t>(std::min(q, double(cells))) : 0;
        if (m >= cells) m = cells - 1;
        row.m = static_cast<std::int32_t>(m);
        row.cl = vl >= 0.0 ? 1 : 0;
      }
    });
  });
}

}  // namespace fleet::detail::slice
