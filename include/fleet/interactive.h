// Interactive mode: low-resolution surfaces while the user drags an iso-value slider, the full
// surface as soon as it is ready, and a frame budget (a VR frame lasts 11.1 ms at 90 fps).
//
//  - strided_view(): every k-th sample along each axis, in place (no copy): the view's increments
//    times k, its spacing times k, the same origin and direction;
//  - volume_pyramid: box-averaged levels (the mean of each k0 x k1 x k2 block), built once per
//    volume on first use and kept;
//  - progressive_contour: request(value) returns the low-resolution surface at once and computes
//    the full one on a background thread; a newer request cancels older work within a slice of
//    work (contour_options::cancel); poll() hands over only the newest request's full surface;
//  - frame budget: progressive_contour picks the finest factor whose predicted time (a cost model
//    measured on this machine) fits the budget, and says which one it used.
//
// Re-extraction when only the value changes is fast: every level carries a row_minmax
// (fleet/flying_edges.h), so pass 1 skips the rows that cannot hold the new surface, and the
// scratch memory and output meshes are reused.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <utility>

#include "fleet/flying_edges.h"
#include "fleet/mesh.h"
#include "fleet/smp.h"
#include "fleet/volume.h"

namespace fleet {

/// Downsampling factors along x, y, z; each >= 1 ({1, 1, 1} is full resolution).
using sample_rate = std::array<int, 3>;

/// Samples per axis of a volume of @p dims downsampled by @p rate in strided mode:
/// (n - 1) / k + 1, i.e. fine samples 0, k, 2k, ... up to the last that fits. When k does not
/// divide n - 1, the last partial coarse cell (fewer than k fine cells) is left out, so the
/// coarse bounds lie inside the fine ones and fall short of them by less than one coarse cell.
/// That is what vtkExtractVOI does with a sample rate (IncludeBoundary off).
/// @throw fleet::error if a factor is < 1 or a dimension < 1.
std::array<std::int64_t, 3> strided_dims(const std::array<std::int64_t, 3>& dims, sample_rate rate);

/// Samples per axis of the box-averaged level: n / k (whole blocks only; the partial block at the
/// end is left out, so the coarse bounds fall short of the fine ones by less than one coarse cell
/// at each end).
/// @throw fleet::error if a factor is < 1 or a dimension < 1.
std::array<std::int64_t, 3> averaged_dims(const std::array<std::int64_t, 3>& dims, sample_rate rate);

/// Every k-th sample of @p volume along each axis, without copying: dims strided_dims(), the
/// increments times k, the spacing times k, the same data pointer, direction, type and
/// component. Its extent_begin is 0 and its origin is the world position of the first sample
/// (origin + direction * spacing * extent_begin: for the default extent_begin of 0 the origin is
/// unchanged), so every coarse sample lies exactly where its fine sample does. Contouring it gives,
/// triangle for triangle, the surface of the volume that vtkExtractVOI with this sample rate
/// produces.
/// @throw fleet::error for an invalid view (volume_view::validate()) or a factor < 1.
volume_view strided_view(const volume_view& volume, sample_rate rate);

/// Copies the contoured component of every sample of @p view into @p out (resized to fit:
/// sample_count() values of view.type), contiguous, x fastest, in parallel on the SMP backend;
/// returns the view of the copy: the same type, dims, extent, origin, spacing and direction, one
/// component. For a strided_view() of a large volume, whose samples lie k apart in rows k apart:
/// contouring the copy gives the same triangles, bitwise, reading contiguous rows of 1/k^3 of
/// the bytes instead.
/// @throw fleet::error for an invalid view, or (before @p out grows) for a copy larger than
///        @p memory_limit (0: the memory available, as contour_options::memory_limit);
///        std::bad_alloc.
volume_view compact_copy(const volume_view& view, buffer<std::byte>& out,
                         std::uint64_t memory_limit = 0);

/// How a low-resolution level is made.
enum class downsample_mode {
  strided,   ///< every k-th sample (in place, or a compact copy: interactive_options::strided_copy)
  averaged,  ///< mean of each k-block (volume_pyramid: smoother, costs memory and a build)
};

/// Box-averaged levels of one volume, built on first use and kept. Level k holds, at coarse
/// sample (I, J, K), the mean of the fine samples [I k0, I k0 + k0) x [J k1, ...) x [K k2, ...):
/// summed in double in x-fastest order, divided by k0 k1 k2, stored as float64 for a float64
/// volume and as float32 for every other type. The mean of a block represents the block's
/// centre, so the level's origin is moved by (k - 1) / 2 fine spacings along each axis (through
/// the direction matrix): the surface lies where the averaged data put it, not shifted by half a
/// block. Spacing is times k, direction unchanged. NaN samples make their block's mean NaN.
///
/// Threading: level() may be called from several threads; a level is built once (by the first
/// caller, in parallel on its SMP backend) and the views it returns stay valid for the life of
/// the pyramid.
class volume_pyramid {
public:
  /// Keeps @p volume (the view, not a copy of its samples: they must outlive the pyramid and
  /// not change). Builds nothing yet. @p memory_limit is the most bytes one level may take
  /// (checked by level() before it allocates the level), 0 (the default) meaning what the
  /// machine has available when the level is built, as contour_options::memory_limit.
  /// @throw fleet::error for an invalid view.
  explicit volume_pyramid(const volume_view& volume, std::uint64_t memory_limit = 0);
  ~volume_pyramid();
  volume_pyramid(const volume_pyramid&) = delete;
  volume_pyramid& operator=(const volume_pyramid&) = delete;

  /// The full-resolution view given to the constructor.
  const volume_view& full() const noexcept { return full_; }
  /// The averaged level for @p rate ({1, 1, 1}: full()); built on the first call for that rate.
  /// A level holds one float32 (float64 for a float64 volume) per averaged sample.
  /// @throw fleet::error if a factor is < 1 or averaged_dims() has an axis < 2 (nothing to
  ///        contour), or, before anything is allocated, if the level would take more than the
  ///        memory limit; std::bad_alloc.
  volume_view level(sample_rate rate);
  /// Bytes held by the built levels.
  std::size_t bytes() const;

private:
  struct impl;  // the built levels and their lock
  volume_view full_;
  std::unique_ptr<impl> impl_;
};

/// Options of a progressive_contour session.
struct interactive_options {
  downsample_mode mode = downsample_mode::strided;
  /// In strided mode, each coarse level's samples are copied once, by the constructor, into a
  /// compact buffer of its own (compact_copy(): 1/k^3 of the volume's samples, of its type; the
  /// contoured component only), which the level's extractions then read: the same surfaces,
  /// bitwise, several times faster on volumes larger than the caches. false: every level reads
  /// the volume in place (strided_view()) and the session holds no copy.
  bool strided_copy = true;
  /// The factor of the immediate surface when frame_budget is 0.
  sample_rate preview_rate{4, 4, 4};
  /// Seconds for the immediate surface (e.g. 0.0111). When > 0 the session picks, for each
  /// request, the finest uniform factor among 1, 2, 4 and 8 (those that leave at least 2 samples
  /// per axis; also preview_rate when it is uniform) whose predicted time, times a margin, fits;
  /// the coarsest when none fits.
  /// - Prediction: c + a * samples + b * triangles, fitted from extractions timed on this
  ///   machine (two calibration extractions at the coarsest factors on the first request, then
  ///   every extraction the session runs); or, where less, the fastest of the level's own last
  ///   8 requests, for the triangles it would make now (until 3 were timed, its warm
  ///   extraction in the constructor counts too).
  /// - Warm-up: so that neither the first request nor the first to pick a finer level pays for
  ///   faulting in that level's scratch and a mesh large enough for its surface, the
  ///   constructor extracts every level but the full one twice into one of the session's meshes
  ///   and gives a second mesh as much room, at a value in the middle of the data; the full one
  ///   too when the others were quick enough (the finest within half the budget).
  /// - Margin: how much slower than predicted the level's requests ran, the 90th percentile
  ///   of measured over predicted time of its last 16 (between 1 and 2; 1.2 until 8 were
  ///   timed), so that a machine whose speed swings gets coarser levels rather than missed
  ///   frames. Once the level went unpicked for 32 requests, what its margin has above 1.2
  ///   halves every 32 more, so that one slow spell does not keep it out for good.
  /// - Hysteresis: a request goes finer than the previous one only to a level predicted, with
  ///   the margin, to take at most 85% of the budget, the finest such one (no flip-flopping).
  /// - Memory: a level whose surface does not fit in the mesh the request would write into
  ///   also counts the fresh memory it would fault in: twice the whole surface's bytes (a buffer
  ///   that cannot grow in place moves to fresh pages, and their cost varies), at
  ///   detail::fresh_memory_seconds_per_byte or at the larger cost a request that grew has
  ///   shown since (faulting in a large surface can take longer than extracting it). Where
  ///   that alone keeps a level out, the request takes a coarser one, and then the session's
  ///   grower thread (at idle priority) grows a spare mesh for the finer level
  ///   (triangle_mesh::reserve), so that a later request can pick it within the budget; it
  ///   also grows one for the level just picked when no spare has room for that level's
  ///   surface (the caller holding results). The grower waits while a request runs (at most
  ///   20 ms at a time). While a growth is posted or running, no level that needs growth fits.
  double frame_budget = 0.0;
  /// Compute the full-resolution surface on the background thread after each request (when the
  /// immediate surface was not already full resolution).
  bool refine = true;
  bool compute_normals = true;
  bool compute_gradients = false;
  bool compute_scalars = false;
  /// Per-row min/max metadata on every level (computed once per level), so that pass 1 skips
  /// rows that cannot hold the surface.
  bool skip_rows = true;
  /// Most bytes each of the session's allocations may take: an averaged pyramid level
  /// (volume_pyramid), a level's row metadata (row_minmax), and each extraction's output and
  /// scratch (contour_options::memory_limit). 0 (the default): what the machine has available
  /// at the time. A larger allocation is refused with fleet::error before it is made.
  std::uint64_t memory_limit = 0;
};

/// One surface delivered by a progressive_contour.
struct interactive_result {
  /// The request it answers: 1 for the first request(), then 2, 3, ...
  std::uint64_t generation = 0;
  double value = 0.0;
  /// The factor used ({1, 1, 1} for full resolution).
  sample_rate rate{1, 1, 1};
  bool full_resolution() const noexcept { return rate[0] == 1 && rate[1] == 1 && rate[2] == 1; }
  /// The factor's predicted seconds (0 when no budget was set: the extraction's, and the growth
  /// of the mesh it wrote into where that mesh had no room for it) and what it took.
  double predicted_seconds = 0.0;
  contour_stats stats;
  /// The surface, in the full volume's world coordinates. The session reuses a mesh's memory
  /// for a later result once every copy of this pointer is gone.
  std::shared_ptr<const triangle_mesh> mesh;
};

/// A progressive, cancellable extraction session over one volume (core API, no VTK).
///
/// request(v) extracts the low-resolution surface on the calling thread and returns it; the
/// full-resolution surface of v is then computed on the session's own background thread and
/// handed over by poll() or wait(). A newer request cancels the older background work (it stops
/// within one slice of about 16 K samples per thread, see contour_options::cancel) and its result
/// is never delivered: after request() returned generation g, poll() and wait() return nothing
/// older than g, so results reach the caller in request order.
///
/// Threading: request(), poll() and wait() may be called from any thread (they are serialized);
/// the background thread uses the SMP backend and thread count in force on the thread that
/// called request(), as the immediate extraction does. With a frame budget a second thread, at
/// idle priority, grows spare meshes (interactive_options::frame_budget). The destructor cancels
/// the background work and joins the threads.
class progressive_contour {
public:
  /// Computes the row metadata (and, in averaged mode, the pyramid levels) the session needs: a
  /// read of the volume per level; with a frame budget, also extracts the levels the budget may
  /// pick (see interactive_options::frame_budget). The samples must outlive the session and not
  /// change.
  /// @throw fleet::error for an invalid view, a dimension < 2, or a preview factor < 1 or one
  ///        that leaves an axis with fewer than 2 samples; for a level or its row metadata
  ///        beyond options.memory_limit; what flying_edges_3d throws for those extractions.
  explicit progressive_contour(const volume_view& volume, interactive_options options = {});
  ~progressive_contour();
  progressive_contour(const progressive_contour&) = delete;
  progressive_contour& operator=(const progressive_contour&) = delete;

  /// Extracts the surface at @p value at the preview factor (or the one the frame budget
  /// picks) and returns it; schedules the full-resolution surface (options.refine) and cancels
  /// the previous request's background work.
  /// @throw fleet::error for a non-finite value; what flying_edges_3d throws.
  interactive_result request(double value);
  /// The newest request's full-resolution result, if it is ready and was not taken yet.
  std::optional<interactive_result> poll();
  /// Waits up to @p timeout_seconds for the newest request's full-resolution result; returns
  /// it (once), or nothing when the time ran out or nothing is scheduled. A failure of the
  /// background extraction (other than cancellation) is rethrown here.
  std::optional<interactive_result> wait(double timeout_seconds);

  /// Background extractions that a newer request dropped (not started yet) or cancelled
  /// (running, or finished but not yet handed over).
  std::uint64_t cancelled_count() const noexcept;
  /// Seconds from a request that cancelled a running background extraction to that
  /// extraction's stop, the largest seen (0 when none was ever cancelled while running).
  double max_cancel_latency() const noexcept;
  /// The factor the frame budget would pick now for @p budget_seconds among the levels the
  /// session holds (calibrating on the first call if needed, at @p value), and its predicted
  /// time. @throw fleet::error for a non-finite value.
  std::pair<sample_rate, double> choose_rate(double budget_seconds, double value);
  /// How much slower than predicted the session's requests ran, whichever level they were at:
  /// the 90th percentile of measured over predicted time of its last 32 (1.2 until 8 were
  /// timed), in [1, 2]. The budget itself multiplies each level's prediction by the level's own
  /// (interactive_options::frame_budget).
  double budget_margin() const;

private:
  struct impl;  // the levels, the cost model, the mesh pools and the session's threads
  std::unique_ptr<impl> impl_;
};

}  // namespace fleet
