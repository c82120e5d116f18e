// The index-to-world geometry of a view (fe3d_context.h's grid_geometry), built once per call.
#include "flying_edges/fe3d_context.h"

namespace fleet::detail {

grid_geometry make_grid_geometry(const volume_view& v) {
  grid_geometry g{};
  const auto& D = v.direction;
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col) g.A[3 * r + col] = D[3 * r + col] * v.spacing[col];
  for (int r = 0; r < 3; ++r) {
    g.offset[r] = v.origin[r];
    g.base[r] = static_cast<double>(v.extent_begin[r]);
  }
  // Gradients transform with the inverse transpose of the direction matrix (the spacing is
  // already in the differences); for a rotation that is the matrix itself.
  const double det = D[0] * (D[4] * D[8] - D[5] * D[7]) - D[1] * (D[3] * D[8] - D[5] * D[6]) +
                     D[2] * (D[3] * D[7] - D[4] * D[6]);
  const double cof[9] = {D[4] * D[8] - D[5] * D[7], -(D[3] * D[8] - D[5] * D[6]),
                         D[3] * D[7] - D[4] * D[6], -(D[1] * D[8] - D[2] * D[7]),
                         D[0] * D[8] - D[2] * D[6], -(D[0] * D[7] - D[1] * D[6]),
                         D[1] * D[5] - D[2] * D[4], -(D[0] * D[5] - D[2] * D[3]),
                         D[0] * D[4] - D[1] * D[3]};
  for (int n = 0; n < 9; ++n) g.G[n] = cof[n] / det;  // (D^-1)^T = cof(D) / det
  for (int a = 0; a < 3; ++a) {
    g.inv_h[a] = 1.0 / v.spacing[a];
    g.inv_h2[a] = 0.5 / v.spacing[a];
  }
  g.diagonal = v.axis_aligned();
  // The pattern is checked on A and G as computed (a product or quotient may underflow), so
  // that the permutation path's products are exactly the general path's nonzero terms.
  g.permutation = !g.diagonal;
  for (int r = 0; r < 3; ++r) {
    int nonzero = 0;
    for (int col = 0; col < 3; ++col)
      if (g.A[3 * r + col] != 0.0) {
        g.perm[r] = col;
        ++nonzero;
      }
    if (nonzero != 1) g.permutation = false;
  }
  for (int r = 0; r < 3 && g.permutation; ++r)
    for (int col = 0; col < 3; ++col)
      if ((g.G[3 * r + col] != 0.0) != (col == g.perm[r])) g.permutation = false;
  if (!g.permutation)
    for (int r = 0; r < 3; ++r) g.perm[r] = r;
  return g;
}

}  // namespace fleet::detail
