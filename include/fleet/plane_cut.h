// Plane cuts (slices) of a volume on raw arrays: the triangles where a plane cuts the cells of a
// volume view, with the volume's scalars (and any other point arrays) interpolated onto them,
// as vtkFlyingEdgesPlaneCutter makes them.
//
// vtkFlyingEdgesPlaneCutter is Flying Edges (Schroeder, Maynard, Geveci, LDAV 2015) over the
// signed distance to the plane, which it never evaluates at every sample: along an x-row the
// distance is linear, so the row's two end values tell which x-edge (if any) the plane crosses.
// Fleet goes one step further and does not visit the rows the plane cannot reach either: the
// distance is linear in the row and slice indices too, so the band of rows of cells that the
// plane can cut is known, slice by slice, from a few products; only those rows are classified,
// counted and generated. The work grows with the cells the plane crosses (its area), not with
// the volume.
//
// Rows: VTK's run along x, and so do Fleet's unless the plane faces x (|N_x| the largest
// component of its normal in index space, by 5%); then along y or z (plane_cut_stats::row_axis).
// A plane facing x crosses every x-row once, a cell in each of a quarter million rows at 512^3,
// which along y or z is a few thousand long rows (3.4 times faster there; oblique planes facing
// x 1.2 to 1.8 times). The row axis and the other two, in order, take the roles of x, y and z
// below; the marching-cubes cases are VTK's for the view's own corners.
//
// Classification (VTK's, kept exactly so that the two give the same polygons): with d(i, j, k)
// the plane's function in index space (the world plane mapped through the view's origin,
// spacing, direction and extent), a row whose end values are both >= 0 lies wholly "above",
// both < 0 wholly "below". Otherwise it holds one crossing, in cell
// m = min(floor(|dL| (nx - 1) / (|dL| + |dR|)), nx - 2), and samples 0..m are on the side of its
// first sample, m+1..nx-1 on the other. A sample exactly on the plane (d = 0) is therefore above
// when it ends a row or its row lies in the plane, and otherwise on the side of the row's first
// sample. With rows along x this gives vtkFlyingEdgesPlaneCutter's points and
// triangles, in its order; with rows along y or z the same points and triangles in another
// order, except where the plane passes exactly through samples inside rows: there the same
// welded surface (such a sample may fall on the other side of VTK's x-row rule, which moves its
// coincident points to other edges and splits the cells around it otherwise). The triangles
// are VTK's marching-cubes triangles (the same table as flying_edges_3d) with "above" as inside:
// their right-hand normal points to the side the plane normal points away from (-normal), as
// VTK's.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "fleet/flying_edges.h"  // fleet::cancelled
#include "fleet/mesh.h"
#include "fleet/volume.h"

namespace fleet {

/// Which plane to cut by and which arrays to produce. Defaults are vtkFlyingEdgesPlaneCutter's
/// (and vtkPlane's: origin 0, normal +z).
struct plane_cut_options {
  /// A point of the plane, in world coordinates (finite).
  std::array<double, 3> origin{0.0, 0.0, 0.0};
  /// The plane's normal, in world coordinates (finite, not zero; any length).
  std::array<double, 3> normal{0.0, 0.0, 1.0};
  /// Per-point normal: the unit plane normal, negated (vtkFlyingEdgesPlaneCutter's ComputeNormals).
  bool compute_normals = false;
  /// Per-point value of the view's component, interpolated along the cut edge, of the input's
  /// scalar type (integers truncated toward zero, as VTK's cutter does).
  bool compute_scalars = true;
  /// Each triangle's last two vertices swapped, at no cost: the opposite orientation, for a
  /// caller whose placement mirrors the index space (as contour_options::reverse_winding).
  bool reverse_winding = false;
  /// Extra point arrays interpolated onto the cut points (one tuple per sample each), as
  /// contour_options::interpolate: float64 stays float64, every other type gives float32.
  std::vector<point_array_view> interpolate;
  /// Optional progress report and cancellation, as contour_options::progress: called on the
  /// calling thread between passes; returning false throws fleet::cancelled.
  std::function<bool(double fraction)> progress;
  /// Optional cancellation flag read (relaxed) by every task before each slice of work (a few
  /// thousand rows); once set, the call throws fleet::cancelled. Must outlive the call.
  const std::atomic<bool>* cancel = nullptr;
  /// Most bytes the call may allocate for its output and, separately, its scratch memory; 0 means
  /// what the machine has available (as contour_options::memory_limit).
  std::uint64_t memory_limit = 0;
};

/// What a plane cut did.
struct plane_cut_stats {
  std::int64_t points = 0;
  std::int64_t cells = 0;
  /// x-rows whose classification was computed, and rows of cells visited (the band the plane
  /// can reach, a little wider): the work, which grows with the cut's area.
  std::int64_t rows_visited = 0;
  std::int64_t cell_rows_visited = 0;
  /// Cells the plane cuts (those that gave at least one triangle).
  std::int64_t cut_cells = 0;
  /// The axis the rows ran along (0 x, 1 y, 2 z): x unless the plane faces x (see above), so
  /// that such a plane is a few long rows, not a cell in each of many.
  int row_axis = 0;
  double seconds_classify = 0, seconds_count = 0, seconds_allocate = 0, seconds_generate = 0;
  double seconds_total = 0;
};

/// Scratch memory of cut_plane(): a few words per slice and about 20 bytes per visited row.
/// Keeping one across cuts (a plane that moves) avoids allocating it again.
/// Not thread-safe: one call at a time per workspace.
class plane_cut_workspace {
public:
  plane_cut_workspace();
  ~plane_cut_workspace();
  plane_cut_workspace(plane_cut_workspace&&) noexcept;
  plane_cut_workspace& operator=(plane_cut_workspace&&) noexcept;
  /// Frees the scratch memory.
  void release() noexcept;
  /// Bytes held.
  std::size_t bytes() const noexcept;

  struct impl;
  impl& get() noexcept { return *impl_; }

private:
  std::unique_ptr<impl> impl_;
};

/// Cuts @p volume by the plane of @p options into triangles, written once into @p sink (which is
/// asked for exactly the right sizes after counting). Points are where the plane crosses the
/// grid's edges (one point per crossed edge, shared by its cells), in world coordinates;
/// scalars, normals and attributes as the options say. A plane that misses the volume gives an
/// empty output (the sink is still asked, for 0 points and 0 cells).
/// Runs on the SMP backend in force on the calling thread (fleet/smp.h); the output is bitwise
/// identical on every backend and thread count.
/// @pre volume.dims are all >= 2.
/// @throw fleet::error for an invalid view (volume_view::validate()), a dimension < 2, an x
///        dimension above 2^31 - 1, a non-finite origin or normal, a zero normal (or one whose
///        image in index space is not finite), an attribute array with no data or no component,
///        or an output or scratch memory larger than options.memory_limit
///        (fleet::memory_limit_error); fleet::cancelled; whatever the sink's allocate() throws.
///        Nothing is written to the sink on error, except that allocate() has been called when
///        the error comes from a later step (cancellation).
/// @param workspace scratch memory to reuse, or null for a temporary one.
plane_cut_stats cut_plane(const volume_view& volume, const plane_cut_options& options,
                          mesh_sink& sink, plane_cut_workspace* workspace = nullptr);

}  // namespace fleet
