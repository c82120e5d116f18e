// Flying Edges isosurface extraction on raw arrays.
//
// Schroeder, Maynard, Geveci, "Flying Edges: A High-Performance Scalable Isosurface Algorithm",
// IEEE LDAV 2015. Four passes over the volume, each parallel over rows of x-edges:
//   1. classify every x-edge of every row against the contour value and trim the row to the
//      range of cells that can hold the surface;
//   2. from the four x-edge rows around each row of cells, count the y- and z-edge crossings and
//      the triangles of that row;
//   3. an exclusive prefix sum over the per-row counts gives every row its first point and
//      triangle id; the sink is asked once for buffers of exactly the right size;
//   4. generate points (and normals, gradients, scalars, attributes) and triangles in place.
// Because each row's ids come from the prefix sum, the output is bitwise identical on every SMP
// backend and thread count.
//
// Conventions (the same as vtkFlyingEdges3D and vtkMarchingCubes):
//  - a sample is "inside" when its value is >= the contour value;
//  - triangles are oriented so that their normal (right-hand rule) points towards decreasing
//    scalar values;
//  - gradients are central differences in world units (one-sided at the volume's border),
//    rotated by the direction matrix; normals are the negated, normalized gradient;
//  - with several contour values, the output holds each value's surface in turn, in the order
//    given; points are not shared between values.
//
// NaN policy: a NaN sample is never inside (it compares false with every contour value). On an
// edge with a NaN or infinite end the crossing is placed where the interpolation parameter,
// clamped to [0, 1], puts it, and at the edge's midpoint when the parameter is itself NaN, so no
// output coordinate is ever NaN. Normals whose gradient is not finite or zero are (0, 0, 0).
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "fleet/mesh.h"
#include "fleet/volume.h"

namespace fleet {

class row_minmax;
namespace detail {
struct row_minmax_access;
}

/// What to extract and which arrays to produce. Defaults are vtkFlyingEdges3D's.
struct contour_options {
  /// Contour values; at least one.
  std::vector<double> values;
  bool compute_normals = true;
  bool compute_gradients = false;
  /// Per-point scalar equal to the contour value, of the input's scalar type.
  bool compute_scalars = true;
  /// Per-point id of the grid edge the point lies on (mesh_layout::edge_ids): for the edge from
  /// sample (i, j, k) of the view (counted from its first sample) one step along axis a,
  /// 3 * (i + dims[0] * (j + dims[1] * k)) + a. Two calls on views of the same samples give a
  /// point on the same edge the same id, which is how pieces of a distributed run are welded.
  bool compute_edge_ids = false;
  /// Write each triangle's last two vertices swapped: the same triangles, oriented the other
  /// way (right-hand normals from outside to inside), at no cost. For a caller whose placement
  /// mirrors the index space (a direction of negative determinant, an array whose axes are
  /// read in reversed order) and who wants the world orientation that VTK gives unmirrored.
  bool reverse_winding = false;
  /// For a view that is a piece of a larger volume (a distributed run): the faces beyond which
  /// the larger volume has one more sample, readable through the view's increments (index -1
  /// along axis a for halo_below[a], index dims[a] for halo_above[a]). Gradients and normals on
  /// such a face take central differences through that sample, exactly as in the whole volume,
  /// instead of one-sided ones. Only the view's own cells are extracted either way.
  /// @pre the halo samples exist and are readable (they cannot be checked).
  std::array<bool, 3> halo_below{false, false, false};
  std::array<bool, 3> halo_above{false, false, false};
  /// Extra point arrays interpolated onto the contour points (one tuple per sample each). The
  /// output of a float64 array is float64; of any other type, float32 (integers are promoted,
  /// as vtkFlyingEdges3D does).
  std::vector<point_array_view> interpolate;
  /// Optional progress report and cancellation: called on the calling thread between passes
  /// (several times per contour value) with the fraction of the work done, rising to 1. Returning
  /// false cancels the call, which then throws fleet::cancelled before the next pass starts.
  std::function<bool(double fraction)> progress;
  /// Optional cancellation flag, for a caller on another thread (fleet/interactive.h's
  /// progressive_contour uses it). Every task of every pass reads it (relaxed) before each slice
  /// of work (about 16 K samples in passes 1 and 2; in pass 4 a tile of at most about half a
  /// million cells, or a whole slice of cells when neither normals nor gradients are computed),
  /// so once it is set the call throws fleet::cancelled after at most one such slice per thread,
  /// not at the end of a pass. Must outlive the call.
  const std::atomic<bool>* cancel = nullptr;
  /// Optional per-row value ranges of exactly this volume (row_minmax): pass 1 then skips, without
  /// reading their samples, the rows (and 64-sample segments) whose range shows that every sample
  /// is on one side of the contour value. The output is identical with and without it.
  const row_minmax* ranges = nullptr;
  /// Optional, with ranges null: pass 1 of the first contour value also computes this volume's
  /// row_minmax into *build_ranges, from the samples it reads anyway (instead of the separate
  /// read of the whole volume that row_minmax's constructor makes), and the later values of the
  /// call already skip rows with it. Whatever the object held is replaced. Once pass 1 has
  /// finished it matches(volume), even if a later step fails; before that it is left empty.
  /// Its bytes count against memory_limit, as the scratch memory does. The output is the same
  /// with and without it.
  row_minmax* build_ranges = nullptr;
  /// Most bytes the call may allocate, for its output (what the sink is asked for: points,
  /// arrays and connectivity) and, separately, for its scratch memory; 0 (the default) means
  /// what the machine has available when the call starts (MemAvailable plus Fleet's own cache
  /// of freed blocks). The output size is known after counting: a larger one is refused then
  /// with fleet::error, before the sink allocates anything, instead of the process being killed.
  std::uint64_t memory_limit = 0;
};

/// Thrown when contour_options::progress asked to stop. The sink's buffers (if allocate() was
/// called) hold an unspecified part of the output.
class cancelled : public error {
public:
  cancelled() : error("fleet: contouring cancelled") {}
};

/// What a contouring call did.
struct contour_stats {
  std::int64_t points = 0;
  std::int64_t cells = 0;
  /// Wall time of each pass, in seconds.
  double seconds_classify = 0, seconds_count = 0, seconds_allocate = 0, seconds_generate = 0;
  double seconds_total = 0;
  /// x-rows (summed over the contour values) that pass 1 classified from row_minmax alone,
  /// without reading their samples.
  std::int64_t rows_skipped = 0;
  /// Rows of cells whose points and triangles flying_edges_3d_changed_rows (fleet/changed_rows.h)
  /// copied from the previous output instead of extracting them; 0 for every other call.
  std::int64_t rows_reused = 0;
};

/// The smallest and largest sample of every x-row (j, k) of a volume (the contoured component),
/// and of every 64-sample segment of it, computed once so that re-extraction at another contour
/// value can skip the rows, and the segments of the rows it crosses, that cannot hold the
/// surface, without reading them (contour_options::ranges). A NaN sample never counts as
/// inside, so a row or segment that holds one is never classified as all inside.
/// Memory: two samples of the volume's type per row plus two per 64 samples (a 512^3 float
/// volume: 18 MiB, 1/32 of the volume).
class row_minmax {
public:
  row_minmax() = default;
  /// Reads every sample of @p volume once, in parallel on the current SMP backend. The view is
  /// kept (not its samples): the samples must not change while this object is used with them.
  /// @p memory_limit is the most bytes the ranges may take (bytes() after construction), 0 (the
  /// default) meaning what the machine has available, as contour_options::memory_limit.
  /// @throw fleet::error for an invalid view (volume_view::validate()), or, before anything is
  ///        allocated, for ranges larger than the limit; std::bad_alloc.
  explicit row_minmax(const volume_view& volume, std::uint64_t memory_limit = 0);
  /// True when @p volume is the view this was computed for (same data, type, component, dims
  /// and increments).
  bool matches(const volume_view& volume) const noexcept;
  /// Rows (dims[1] * dims[2]); 0 for a default-constructed object.
  std::int64_t rows() const noexcept { return rows_; }
  /// Bytes held.
  std::size_t bytes() const noexcept { return ranges_.size(); }
  /// Row r = k * dims[1] + j at value offset r * (2 + 2 * ceil(dims[0] / 64)): the row's
  /// {min, max}, then each 64-sample segment's {min, max}, as values of the volume's scalar type
  /// (a NaN-holding float row or segment has min = -infinity; an all-NaN one max = -infinity).
  const void* data() const noexcept { return ranges_.data(); }

private:
  friend struct detail::row_minmax_access;  // the core's fused build (contour_options::build_ranges)
  volume_view view_{};
  std::int64_t rows_ = 0;
  buffer<std::byte> ranges_;
};

/// Scratch memory of the core: one inside bit per sample, about 50 bytes per x-row and a byte
/// per cut cell (under a byte per sample for rows of 100 samples or more). Keeping one across
/// calls on volumes of the same size avoids allocating and page-faulting it again.
/// Not thread-safe: one call at a time per workspace.
class contour_workspace {
public:
  contour_workspace();
  ~contour_workspace();
  contour_workspace(contour_workspace&&) noexcept;
  contour_workspace& operator=(contour_workspace&&) noexcept;
  /// Frees the scratch memory (the next call allocates it again).
  void release() noexcept;
  /// Bytes held.
  std::size_t bytes() const noexcept;

  struct impl;
  impl& get() noexcept { return *impl_; }

private:
  std::unique_ptr<impl> impl_;
};

/// Gets the process ready for its first extraction while it does something else (reads or
/// makes its volume), and returns at once: starts the SMP backend's threads (smp::warm_up())
/// and, on a thread of its own, faults in @p bytes of memory into the cache that extractions
/// take their scratch and output from (detail::stock_block_cache()), so that the first call does
/// not wait for fresh pages (about 0.1 to 10 ms a 2 MiB page on the project's VMs), then runs a
/// few small extractions on the calling thread's backend, so that it finds the code and the
/// workers' stacks paged in. Only the first call in a process does this; the memory stays the
/// process's until detail::trim_block_cache(); exit() stops the thread at the next 2 MiB of the
/// stock or the next small extraction and waits for that (a few ms at most).
/// Never throws.
void prepare_first_extraction(std::size_t bytes = std::size_t{16} << 20) noexcept;

/// Extracts triangles of the iso-surfaces of @p volume at @p options.values into @p sink.
/// Runs on the SMP backend in force on the calling thread (fleet/smp.h).
/// @pre volume.dims are all >= 2 (a volume one sample thick is a 2D image: use flying_edges_2d).
/// @throw fleet::error for an invalid view (volume_view::validate()), a dimension < 2, no
///        contour values, a non-finite contour value, an attribute array with a bad layout,
///        options.ranges computed for another view, or an output or scratch memory larger than
///        options.memory_limit; fleet::cancelled (see options.progress and options.cancel);
///        whatever the sink's allocate() throws. Nothing is written to the sink on error, except
///        that allocate() has been called when the error comes from a later step.
/// @param workspace scratch memory to reuse, or null for a temporary one.
contour_stats flying_edges_3d(const volume_view& volume, const contour_options& options,
                              mesh_sink& sink, contour_workspace* workspace = nullptr);

}  // namespace fleet
