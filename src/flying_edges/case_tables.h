// Marching-cubes case tables for Flying Edges 3D, derived at start-up from first principles (see
// case_tables.cpp), not copied from any other code.
//
// Voxel corners are numbered as VTK numbers a voxel's points: corner c sits at
// (c & 1, (c >> 1) & 1, (c >> 2) & 1). A case index has bit c set when corner c is inside
// (value >= contour value). With Flying Edges' x-edge cases ec(row) = inside(left) |
// inside(right) << 1, the case of the cell is ec(y0,z0) | ec(y1,z0) << 2 | ec(y0,z1) << 4 |
// ec(y1,z1) << 6, which is exactly this numbering.
//
// Edges: 0-3 run along x (at (y,z) = (0,0), (1,0), (0,1), (1,1)); 4-7 along y (at (x,z) = (0,0),
// (1,0), (0,1), (1,1)); 8-11 along z (at (x,y) = (0,0), (1,0), (0,1), (1,1)).
#pragma once

#include <array>
#include <cstdint>

namespace fleet::detail {

/// The two corners of each edge, lower corner first.
inline constexpr std::array<std::array<std::uint8_t, 2>, 12> kEdgeCorners{{
    {0, 1}, {2, 3}, {4, 5}, {6, 7},  // x
    {0, 2}, {1, 3}, {4, 6}, {5, 7},  // y
    {0, 4}, {1, 5}, {2, 6}, {3, 7},  // z
}};

struct cube_case {
  std::uint8_t triangles = 0;              ///< 0..5 (up to 4 in practice with this table)
  std::uint16_t edge_mask = 0;             ///< bit e set when edge e is crossed
  std::array<std::uint8_t, 15> edges{};    ///< 3 edge ids per triangle
};

/// The 256 cases. Triangles are oriented with their right-hand normal pointing from inside
/// (>= value) to outside. Ambiguous faces are resolved by separating inside corners (each
/// inside corner of an ambiguous face is cut off on its own), which is the same choice on both
/// sides of every face, so the surface is watertight.
const std::array<cube_case, 256>& cube_cases() noexcept;

/// Marching-squares cases for one square face, for Flying Edges 2D (added with the 2D core).

}  // namespace fleet::detail
