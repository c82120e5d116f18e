// Surfaces of a label map (a segmented volume): every requested label's closed surface, in one
// pass over the volume whatever the number of labels. A drop-in for vtkDiscreteFlyingEdges3D.
//
// The four passes of Flying Edges (Schroeder, Maynard, Geveci, LDAV 2015; fleet/flying_edges.h),
// run once for all labels instead of once per label:
//   1. classify every x-row: where its label changes first and last (the row's trim), and, when
//      the labels are "all present" or a range, which labels the row holds;
//   2. count, per row, each label's crossings on the row's x-, y- and z-edges and each label's
//      triangles in the row of cells it starts, as a sparse (label, counts) list per row;
//   3. prefix sums over those lists, label by label in output order, give every (row, label) its
//      first point and triangle id; the sink is asked once for buffers of exactly the right size;
//   4. generate points and triangles in place.
// The ids come from the prefix sums, so the output is bitwise identical on every SMP backend and
// thread count.
//
// What a label's surface is (vtkDiscreteFlyingEdges3D's and vtkDiscreteMarchingCubes'): a sample
// is inside label L's region when its value == L. Every voxel edge whose two ends have different
// values and one end == L holds one point of L's surface, at the edge's midpoint; each voxel
// gives the marching-cubes triangles of its case for L, from the table Fleet's core shares with
// vtkMarchingCubes (case_tables.h), oriented with their right-hand normal pointing out of L's
// region. Points are not shared between labels: a boundary between labels 3 and 5 is in both
// surfaces, with its own points in each.
//
// Passes 2 and 4 read only the cells and edges near a label change (pass 1 lists each row's
// changes along x), so the cost follows the surface, not the volume or the number of labels.
//
// The shared-boundary form (label_options::shared_boundaries, as VTK 9.3's vtkSurfaceNets3D
// gives it): every boundary between two different values once, with the pair of labels on its
// two sides as a per-triangle array (larger first), oriented out of the larger label; points
// shared by every triangle that meets them. VTK's triangle table is not complement-symmetric
// (120 of the 256 cases, those with an ambiguous face, triangulate the complement differently),
// so a shared face cannot be both labels' per-label triangles: a cell with two values gets the
// triangles of the larger one's case; a cell with three or more values a fan from its centre
// over the boundary lines on its faces (docs/labels.md, "Shared boundaries", says what then
// holds exactly).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "fleet/flying_edges.h"
#include "fleet/mesh.h"
#include "fleet/volume.h"

namespace fleet {

/// Which labels get a surface.
enum class label_selection : std::uint8_t {
  /// Every value present in the volume except label_options::background, ascending.
  all,
  /// label_options::labels, in the order given (repeats after the first are ignored).
  list,
  /// Every value present in [range_first, range_last], ascending (the background included when
  /// it lies in the range).
  range,
};

/// What to extract and which arrays to produce. Array defaults are vtkDiscreteFlyingEdges3D's.
struct label_options {
  label_selection select = label_selection::all;
  /// For label_selection::list: at least one, each finite. A label the volume's type cannot hold
  /// exactly (2.5 in an integer map, 300 in uint8) is kept, with an empty surface.
  std::vector<double> labels;
  /// For label_selection::range: finite, range_first <= range_last.
  double range_first = 0, range_last = 0;
  /// Never given a surface by label_selection::all.
  double background = 0;
  /// Normals and gradients as vtkDiscreteFlyingEdges3D computes them: the gradient of the label
  /// values (central differences in world units, one-sided at the volume's border, rotated by
  /// the direction matrix) at the edge's two ends, averaged; the normal is the negated,
  /// normalized gradient, (0, 0, 0) where the gradient is zero. Being the gradient of the label
  /// values, it points from the larger label to the smaller, so on a label's boundary with a
  /// larger one it points into the label, not out of it (as in VTK).
  bool compute_normals = true;
  bool compute_gradients = false;
  /// Per-point scalar equal to the point's label, of the input's scalar type. Not written in the
  /// shared-boundary form (a point there lies between labels): the cell pairs replace it.
  bool compute_scalars = true;
  /// The shared-boundary form instead of one surface per label: every boundary face between two
  /// different values, at least one of them a selected label, once, with a per-triangle pair of
  /// the values on its two sides (mesh_layout::cell_labels, of the input's type, the larger
  /// first; a NaN side of a float map counts as the smaller and is written as NaN), the
  /// triangle's right-hand normal pointing out of the larger. Triangles of a cell with two
  /// values are the marching-cubes triangles of the larger value's corners; a cell with three
  /// or more gets points at the centres of itself and of its faces with three or more values,
  /// and a fan of triangles from its centre. Points are shared: each crossed edge, face centre
  /// and cell centre once, in row order. label_surfaces_result::point_offsets and cell_offsets
  /// are then empty (the output is not split by label).
  bool shared_boundaries = false;
  /// Extra point arrays interpolated onto each label's points (vtkDiscreteFlyingEdges3D's
  /// InterpolateAttributes): one tuple per sample each, as contour_options::interpolate; a
  /// point's tuple is the mean of its edge's two ends' (first end + 0.5 (second - first), in
  /// double), float64 for a float64 array and float32 for any other. Per-label surfaces of a 3D
  /// volume only: refused with shared_boundaries and by label_contours_2d.
  std::vector<point_array_view> interpolate;
  /// As contour_options::progress: called between passes with the fraction done; false cancels.
  std::function<bool(double fraction)> progress;
  /// As contour_options::cancel: read by every task before each row of work.
  const std::atomic<bool>* cancel = nullptr;
  /// As contour_options::memory_limit (0: what the machine has available), for the output and,
  /// separately, for the scratch memory.
  std::uint64_t memory_limit = 0;
};

/// Where each label's surface lies in the output.
struct label_surfaces_result {
  contour_stats stats;
  /// The labels given a surface (possibly empty), in output order.
  std::vector<double> labels;
  /// Label n's points are [point_offsets[n], point_offsets[n + 1]) and its triangles
  /// [cell_offsets[n], cell_offsets[n + 1]); labels.size() + 1 entries each.
  std::vector<std::int64_t> point_offsets, cell_offsets;
};

/// Scratch memory of label_surfaces: about 48 bytes per x-row, 4 bytes per label change along
/// x, 40 bytes per (row, label) pair that has a surface and 12 per (cell with more than one
/// label, requested label) on it (about 6 bytes per output triangle), these two in blocks of
/// 64 KiB growing to 4 MiB per task, and, per task, about 100 bytes per label. Keeping one
/// across calls avoids allocating and faulting it in again. Not thread-safe: one call at a time
/// per workspace.
class label_workspace {
public:
  label_workspace();
  ~label_workspace();
  label_workspace(label_workspace&&) noexcept;
  label_workspace& operator=(label_workspace&&) noexcept;
  /// Frees the scratch memory.
  void release() noexcept;
  /// Bytes held.
  std::size_t bytes() const noexcept;

  struct impl;
  impl& get() noexcept { return *impl_; }

private:
  std::unique_ptr<impl> impl_;
};

/// Extracts the surface of every requested label of @p labels into @p sink, label after label in
/// output order (label_surfaces_result), as vtkDiscreteFlyingEdges3D does with one contour value
/// per label. Triangles (mesh_layout::vertices_per_cell 3), float points, optional normals,
/// gradients and scalars (of the volume's type). Runs on the SMP backend in force on the calling
/// thread, one pass over the volume for all labels.
/// @pre labels.dims are all >= 2.
/// Float maps: values are compared with ==, so any value is a label, -0 and +0 are the same one,
/// and a NaN sample belongs to no label (it is outside every region, as in VTK) and is never
/// listed by label_selection::all.
/// @throw fleet::error for an invalid view (volume_view::validate()), a dimension < 2, an empty
///        or non-finite label list, a non-finite or reversed range, a non-finite background, an
///        interpolated array with no data or components, or with shared_boundaries, an
///        output or scratch memory larger than options.memory_limit (fleet::memory_limit_error);
///        fleet::cancelled (options.progress, options.cancel); whatever the sink's allocate()
///        throws. Nothing is written to the sink on error, except that allocate() has been called
///        when the error comes from a later step.
/// @param workspace scratch memory to reuse, or null for a temporary one.
label_surfaces_result label_surfaces(const volume_view& labels, const label_options& options,
                                     mesh_sink& sink, label_workspace* workspace = nullptr);

/// The contour lines of every requested label of a 2D label image, as vtkDiscreteFlyingEdges2D
/// gives them with one contour value per label: label after label in output order, line
/// segments (mesh_layout::vertices_per_cell 2) between the midpoints of the pixel edges whose
/// ends differ and one end holds the label, the marching-squares segments of each pixel's case
/// for the label (flying_edges_2d's table), running with the label on their left in the image's
/// (a, b) plane (fleet/flying_edges_2d.h: a and b are the image's two axes in order), each
/// label's points its own and shared by its segments; float points at origin + direction *
/// (spacing * index), the collapsed axis included; the label as point scalars
/// (compute_scalars). No normals or gradients (compute_normals and compute_gradients are
/// ignored). One pass over the image for all labels; the same selection, background, NaN
/// rules, memory bound, progress, cancellation and determinism as label_surfaces.
/// @pre exactly one of image.dims is 1 and the other two are >= 2 (image_normal_axis() >= 0).
/// @throw fleet::error for an invalid view, a view that is not one sample thick along exactly
///        one axis, options.shared_boundaries, options.interpolate not empty, and as
///        label_surfaces otherwise.
label_surfaces_result label_contours_2d(const volume_view& image, const label_options& options,
                                        mesh_sink& sink, label_workspace* workspace = nullptr);

}  // namespace fleet
