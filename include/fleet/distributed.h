// Splitting one volume's extraction into pieces (one per MPI rank, or any other worker) whose
// union is exactly the surface of the whole volume: the same points (bitwise), normals and
// triangles, nothing duplicated, no crack. No MPI here: the decomposition, the contouring of one
// piece and the welding of pieces are plain functions, so that they can be tested without a
// launcher and reused by any transport (src/mpi/ is one).
//
// The scheme. The volume's cells are split into boxes. A piece owns the cells of its box and
// contours only those, on the samples of its box (cells + 1 on each axis) plus a one-sample halo
// on every face it shares with another piece, which the gradients read so that normals on a seam
// equal the whole volume's (contour_options::halo_below/above). Every point carries the global id
// of the grid edge it lies on (contour_options::compute_edge_ids, in whole-volume indices), and
// a point on a seam, which both pieces generate, is owned by exactly one of them: the piece whose
// cells hold the edge's first sample (clamped into the last cell on the volume's upper faces).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "fleet/flying_edges.h"
#include "fleet/mesh.h"
#include "fleet/volume.h"

namespace fleet::distributed {

/// A box of samples or cells: [begin, end) on each axis, counted from the volume's first sample.
struct box {
  std::array<std::int64_t, 3> begin{0, 0, 0};
  std::array<std::int64_t, 3> end{0, 0, 0};
  std::int64_t size(int axis) const noexcept { return end[axis] - begin[axis]; }
  std::int64_t count() const noexcept { return size(0) * size(1) * size(2); }
  // Written out: the public headers are C++17 (no defaulted comparisons).
  friend bool operator==(const box& a, const box& b) noexcept {
    return a.begin == b.begin && a.end == b.end;
  }
  friend bool operator!=(const box& a, const box& b) noexcept { return !(a == b); }
};

/// How the cells are split.
enum class decomposition {
  /// Slabs along z (the slowest axis, so that each piece is one contiguous range of a raw file):
  /// cell layers as even as integers allow.
  slab,
  /// A grid of px x py x pz boxes with px py pz = pieces, chosen to minimize the seam area (the
  /// halo samples read twice; a cut across x, which splits every row, counts double), cells
  /// split as evenly as integers allow on each axis.
  block,
};

/// "slab" or "block".
const char* decomposition_name(decomposition d) noexcept;
/// Parses "slab" or "block".
/// @throw fleet::error for anything else.
decomposition parse_decomposition(const std::string& name);

/// One piece of a decomposition.
struct piece {
  int index = 0;
  /// The cells it owns and contours.
  box cells;
  /// The samples its cells use: cells.begin to cells.end + 1.
  box samples() const noexcept;
  /// samples() grown by one sample on every face that is not on the volume's border: what the
  /// piece must read.
  box read_box(const std::array<std::int64_t, 3>& dims) const noexcept;
};

/// Splits the cells of a volume of @p dims samples into @p pieces boxes.
/// @pre dims >= 2 on every axis.
/// @throw fleet::error when pieces < 1 or there are fewer cells to split than pieces along the
///        chosen axes (a slab needs a cell layer per piece).
std::vector<piece> decompose(const std::array<std::int64_t, 3>& dims, int pieces,
                             decomposition how);

/// A piece's part of the surface, ready to be written or welded.
struct piece_mesh {
  /// Points (with the arrays asked for) and triangles, as flying_edges_3d writes them; its
  /// edge_ids hold whole-volume edge ids (3 * (I + NX (J + NY K)) + axis), plus
  /// n * 3 NX NY NZ for the points of the n-th contour value (counted from 0).
  triangle_mesh mesh;
  /// Per point: 1 where another piece owns the point (VTK's vtkGhostType DUPLICATEPOINT), else 0.
  buffer<std::uint8_t> ghost;
  contour_stats stats;
};

/// Contours piece @p p of a volume of @p dims samples. @p read is a view of the samples of
/// p.read_box(dims) (as read from a file or generated), placed in the world as the whole volume
/// is: its extent_begin is the whole volume's plus read_box.begin. @p options as for
/// flying_edges_3d; compute_edge_ids and the halos are set here.
/// @throw fleet::error when @p read does not have the read box's dims or options.interpolate
///        is not empty; what flying_edges_3d throws.
void contour_piece(const volume_view& read, const std::array<std::int64_t, 3>& dims,
                   const piece& p, const contour_options& options, piece_mesh& out);

/// Welds pieces into one mesh: every owned point once (pieces in order, each piece's owned points
/// in its order), triangles renumbered through the global edge ids. With every piece of a
/// decomposition, the result holds exactly the whole volume's points and triangles.
/// @throw fleet::error when a triangle refers to an edge no piece owns (pieces missing) or two
///        pieces own the same edge.
triangle_mesh weld(const std::vector<const piece_mesh*>& pieces);

}  // namespace fleet::distributed
