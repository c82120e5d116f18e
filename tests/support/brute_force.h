// Brute-force contouring references for Fleet's tests and fuzzers, written from the
// definitions (per pixel or voxel, no rows, no bits, no prefix sums, no shared tables):
//  - brute_force_lines: marching squares on any plane view, points per crossed edge, segments
//    oriented with the inside on their left;
//  - brute_force_cells: for a volume, every crossed edge's point and each cell's triangle count
//    (crossed edges minus twice the loops they form on the cell's faces).
// Knows nothing of Fleet's internals; reads volume_view only.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <vector>

#include "fleet/volume.h"
#include "support/line_compare.h"

namespace fleet::test {

/// Sample @p idx (in values from v.data) as double.
double value_at(const fleet::volume_view& v, std::int64_t idx);

/// Marching squares on an image one sample thick along one axis (see the .cpp for the rules).
plain_lines brute_force_lines(const fleet::volume_view& v, const std::vector<double>& values);

/// What contouring a volume must give, cell by cell.
struct cell_reference {
  /// One point per crossed edge per value, in world coordinates, in no particular order.
  std::vector<std::array<double, 3>> points;
  /// Triangles per cell (i, j, k, value index), only cells with any.
  std::map<std::array<std::int64_t, 4>, int> triangles;
  std::int64_t total_triangles = 0;
};

/// The reference for @p v (dims >= 2 each) at @p values. A face with all four edges crossed
/// (inside corners on a diagonal) joins each inside corner's two edges, as the 2D rule does.
cell_reference brute_force_cells(const fleet::volume_view& v, const std::vector<double>& values);

}  // namespace fleet::test
