// Pass 0 of the plane cut: the bands of rows the plane can reach, slice by slice, found
// analytically (the plane function is linear in the row and slice indices), so that the rows it
// cannot reach are never visited.
#include <algorithm>
#include <cmath>
#include <limits>

#include "slice/cut_passes.h"

namespace fleet::detail::slice {
namespace {

/// Rows of cells j in [0, ny - 1) where  lo + nj * j <= margin  and  hi + nj * j >= -margin
/// (lo, hi: the least and greatest plane value over row of cells 0 of the slice), widened by
/// one row on each side against the rounding of this very computation; [j0, j1) half-open.
void cell_rows_reached(double lo, double hi, double nj, double margin, std::int64_t ny,
                       std::int64_t& j0, std::int64_t& j1) {
  const double last = static_cast<double>(ny - 2);
  double a, b;
  if (nj == 0.0) {
    const bool reached = !(lo > margin) && !(hi < -margin);  // NaN counts as reached
    j0 = 0;
    j1 = reached ? ny - 1 : 0;
    return;
  }
  if (nj > 0) {
    a = (-margin - hi) / nj;
    b = (margin - lo) / nj;
  } else {
    a = (margin - lo) / nj;
    b = (-margin - hi) / nj;
  }
  a = std::ceil(a) - 1.0;
  b = std::floor(b) + 1.0;
  if (std::isnan(a)) a = 0.0;
  if (std::isnan(b)) b = last;
  a = std::max(a, 0.0);
  b = std::min(b, last);
  if (a > b) {
    j0 = j1 = 0;
    return;
  }
  j0 = static_cast<std::int64_t>(a);
  j1 = static_cast<std::int64_t>(b) + 1;
}

}  // namespace

void find_bands(cut_context& c) {
  const index_plane& P = c.plane;
  const double dims[3] = {double(c.nx), double(c.ny), double(c.nz)};
  // A bound on the rounding error of any plane evaluation over the volume: a few ulps of the
  // largest terms, with a wide safety factor (a wider band costs a row or two, never exactness).
  double scale = 0;
  for (int a = 0; a < 3; ++a) scale += std::abs(P.N[a]) * (dims[a] + std::abs(P.C[a]));
  const double margin = 64.0 * std::numeric_limits<double>::epsilon() * scale +
                        std::numeric_limits<double>::min();
  const double g = -(P.N[0] * P.C[0] + P.N[1] * P.C[1] + P.N[2] * P.C[2]);
  const double x_ext = P.N[0] * double(c.nx - 1);
  const double lo_xy = std::min(0.0, x_ext) + std::min(0.0, P.N[1]);
  const double hi_xy = std::max(0.0, x_ext) + std::max(0.0, P.N[1]);

  std::int64_t cell_rows = 0;
  for (std::int64_t k = 0; k + 1 < c.nz; ++k) {
    const double z0 = P.N[2] * double(k), z1 = P.N[2] * double(k + 1);
    band& b = c.cbands[k];
    cell_rows_reached(g + lo_xy + std::min(z0, z1), g + hi_xy + std::max(z0, z1), P.N[1], margin,
                      c.ny, b.j0, b.j1);
    b.first = cell_rows;
    cell_rows += b.j1 - b.j0;
  }
  // x-rows: those that bound a row of cells of the slice of cells below or above (j and j + 1).
  std::int64_t x_rows = 0;
  for (std::int64_t k = 0; k < c.nz; ++k) {
    std::int64_t j0 = c.ny, j1 = 0;
    for (std::int64_t s = k - 1; s <= k; ++s) {
      if (s < 0 || s + 1 >= c.nz) continue;
      const band& cb = c.cbands[s];
      if (cb.j1 == cb.j0) continue;
      j0 = std::min(j0, cb.j0);
      j1 = std::max(j1, cb.j1 + 1);
    }
    band& b = c.xbands[k];
    if (j1 <= j0) j0 = j1 = 0;
    b.j0 = j0;
    b.j1 = j1;
    b.first = x_rows;
    x_rows += j1 - j0;
  }
  c.x_rows = x_rows;
  c.cell_rows = cell_rows;
}

}  // namespace fleet::detail::slice
