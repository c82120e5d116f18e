// Marching-cubes case tables for Flying Edges 3D (VTK's own triangulation, renumbered into
// Fleet's corners and edges by scripts/gen_case_tables; see case_tables.cpp) and marching-squares
// tables for Flying Edges 2D (derived from a pixel's geometry).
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
  std::uint8_t triangles = 0;              ///< 0..5
  std::uint16_t edge_mask = 0;             ///< bit e set when edge e is crossed
  std::array<std::uint8_t, 15> edges{};    ///< 3 edge ids per triangle
};

/// The 256 cases: vtkMarchingCubesTriangleCases in this numbering, the triangles and their
/// vertex order as vtkMarchingCubes and vtkFlyingEdges3D emit them. Triangles are oriented with
/// their right-hand normal pointing from inside (>= value) to outside. Ambiguous faces are
/// resolved by separating inside corners (each inside corner of an ambiguous face is cut off on
/// its own), the same choice on both sides of every face, so the surface is watertight.
const std::array<cube_case, 256>& cube_cases() noexcept;

/// cube_cases() with each triangle's last two edges swapped: the same triangles, the opposite
/// orientation (contour_options::reverse_winding).
const std::array<cube_case, 256>& cube_cases_reversed() noexcept;

/// Marching squares, for Flying Edges 2D. Pixel corners are numbered like voxel corners in the
/// plane of the image's two axes (a, b): corner c sits at (c & 1, (c >> 1) & 1), and a case
/// index has bit c set when corner c is inside; with x-edge cases ec(row) as above, the case of
/// a pixel is ec(b0) | ec(b1) << 2. Edges: 0 and 1 run along a (at b = 0 and b = 1), 2 and 3
/// along b (at a = 0 and a = 1).
inline constexpr std::array<std::array<std::uint8_t, 2>, 4> kSquareEdgeCorners{{
    {0, 1}, {2, 3}, {0, 2}, {1, 3}}};

struct square_case {
  std::uint8_t segments = 0;          ///< 0, 1 or 2
  std::array<std::uint8_t, 4> edges{};  ///< 2 edge ids per segment, start then end
};

/// The 16 cases. Each segment runs with the inside (>= value) on its left in the (a, b) plane,
/// so closed contours turn counter-clockwise around inside regions. An ambiguous pixel (inside
/// corners on a diagonal) gets two segments, each cutting off one inside corner, listed in the
/// order of those corners: the choice vtkFlyingEdges2D and vtkMarchingSquares make, and the one
/// cube_cases() makes on every face, so a slice of a volume is contoured consistently.
const std::array<square_case, 16>& square_cases() noexcept;

}  // namespace fleet::detail
