// The plane cut's case tables for rows along y or z, built once from cube_cases() (cut_cases.h).
#include "slice/cut_cases.h"

namespace fleet::detail::slice {
namespace {

/// cube_cases() in the cut's numbering: cut corner c (bit a of c along cut axis a) is the view
/// corner with that bit along view axis p[a].
std::array<cube_case, 256> permuted_cases(int rows, bool reversed) {
  const std::array<int, 3> p = cut_axes(rows);
  int view_corner[8];
  for (int c = 0; c < 8; ++c) {
    view_corner[c] = 0;
    for (int a = 0; a < 3; ++a) view_corner[c] |= ((c >> a) & 1) << p[a];
  }
  // The view's edge e is the cut's edge with the same two corners.
  int cut_edge[12];
  for (int e = 0; e < 12; ++e)
    for (int f = 0; f < 12; ++f) {
      const int a = view_corner[kEdgeCorners[std::size_t(f)][0]];
      const int b = view_corner[kEdgeCorners[std::size_t(f)][1]];
      const auto& ve = kEdgeCorners[std::size_t(e)];
      if ((a == ve[0] && b == ve[1]) || (a == ve[1] && b == ve[0])) cut_edge[e] = f;
    }
  const auto& view = reversed ? cube_cases_reversed() : cube_cases();
  std::array<cube_case, 256> out{};
  for (int k = 0; k < 256; ++k) {
    int v = 0;
    for (int c = 0; c < 8; ++c) v |= ((k >> c) & 1) << view_corner[c];
    const cube_case& from = view[std::size_t(v)];
    cube_case& to = out[std::size_t(k)];
    to.triangles = from.triangles;
    for (int n = 0; n < 3 * from.triangles; ++n)
      to.edges[std::size_t(n)] = static_cast<std::uint8_t>(cut_edge[from.edges[std::size_t(n)]]);
    for (int e = 0; e < 12; ++e)
      if (from.edge_mask >> e & 1u)
        to.edge_mask = static_cast<std::uint16_t>(to.edge_mask | 1u << cut_edge[e]);
  }
  return out;
}

}  // namespace

std::array<int, 3> cut_axes(int rows) noexcept {
  if (rows == 1) return {1, 0, 2};
  if (rows == 2) return {2, 0, 1};
  return {0, 1, 2};
}

const std::array<cube_case, 256>& cut_cases(int rows, bool reversed) noexcept {
  if (rows == 0) return reversed ? cube_cases_reversed() : cube_cases();
  static const std::array<cube_case, 256> tables[2][2] = {
      {permuted_cases(1, false), permuted_cases(1, true)},
      {permuted_cases(2, false), permuted_cases(2, true)}};
  return tables[rows - 1][reversed ? 1 : 0];
}

}  // namespace fleet::detail::slice
