// Interactive slices: a plane that the user moves through a volume (a controller's pose, a
// slider), re-cut on a background thread as it moves.
//
// request(origin, normal) returns at once; the session's thread cuts the newest plane with
// fleet::cut_plane, first at a coarse factor (a strided view, every k-th sample in place) that
// the frame budget picks so that the cut is ready within the budget, then at full resolution; a
// newer request cancels the older full-resolution cut (within one slice of rows) and drops the
// requests the thread had not started. latest() hands over the newest finished cut without
// waiting. Results reach the caller in request order: once a cut of request g was handed over,
// none of a request older than g is.
//
// The frame budget reuses the iso-value sessions' cost model (interactive.h): a level's time is
// predicted as c + a * rows + b * triangles (rows: the x-rows the cut visits, which like its
// triangles grow with the cut's area and shrink with the factor squared), fitted from cuts timed
// on this machine, with the level's own recent cuts and margin, and the same hysteresis.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <utility>

#include "fleet/interactive.h"
#include "fleet/mesh.h"
#include "fleet/plane_cut.h"
#include "fleet/volume.h"

namespace fleet {

/// Options of a slice_session.
struct slice_options {
  /// The factor of the coarse cut when frame_budget is 0 ({1, 1, 1}: full resolution at once).
  sample_rate preview_rate{4, 4, 4};
  /// Seconds from a request to its coarse cut (e.g. 0.0111). When > 0 the session picks, for
  /// each request, the finest uniform factor among 1, 2, 4 and 8 (those that leave at least 2
  /// samples per axis) predicted, times the level's margin, to fit; the coarsest when none
  /// does (interactive_options::frame_budget: the same cost model, margins and hysteresis; the
  /// constructor cuts every level twice to warm it and fit the model).
  double frame_budget = 0.0;
  /// Cut the plane at full resolution after each coarse cut.
  bool refine = true;
  /// As plane_cut_options: the data on the cut's points, the plane's normal on them.
  bool compute_scalars = true;
  bool compute_normals = false;
  /// Most bytes each cut's output and scratch may take (plane_cut_options::memory_limit).
  std::uint64_t memory_limit = 0;
};

/// One cut delivered by a slice_session.
struct slice_result {
  /// The request it answers: 1 for the first request(), then 2, 3, ...
  std::uint64_t generation = 0;
  /// The plane, as requested.
  std::array<double, 3> origin{}, normal{};
  /// The factor used ({1, 1, 1}: full resolution).
  sample_rate rate{1, 1, 1};
  bool full_resolution() const noexcept { return rate[0] == 1 && rate[1] == 1 && rate[2] == 1; }
  /// The factor's predicted seconds (0 without a frame budget, and for the full cut that
  /// follows a coarse one) and what the cut took.
  double predicted_seconds = 0.0;
  plane_cut_stats stats;
  /// Seconds from the request to the cut's end (its wait for the thread included).
  double latency_seconds = 0.0;
  /// The cut, in the volume's world coordinates (a strided view keeps them). The session reuses
  /// the mesh's memory once every copy of this pointer is gone.
  std::shared_ptr<const triangle_mesh> mesh;
};

/// A background, cancellable plane-cut session over one volume (core API, no VTK).
///
/// Threading: every member may be called from any thread (request() is meant for the UI
/// thread; it never waits for a cut). The session's thread uses the SMP backend and thread count
/// in force on the thread that called request(). The destructor cancels the running cut and
/// joins the thread.
class slice_session {
public:
  /// Keeps @p volume (its samples must outlive the session and not change). With a frame
  /// budget, cuts every level twice through the volume's centre (an oblique plane) to warm its
  /// scratch and meshes and to fit the cost model.
  /// @throw fleet::error for an invalid view, a dimension < 2, a non-finite or negative budget,
  ///        a preview factor < 1 or one leaving an axis with fewer than 2 samples; what
  ///        cut_plane throws for the warm-up cuts.
  explicit slice_session(const volume_view& volume, slice_options options = {});
  ~slice_session();
  slice_session(const slice_session&) = delete;
  slice_session& operator=(const slice_session&) = delete;

  /// Asks for the cut by the plane through @p origin with normal @p normal (world coordinates,
  /// any length); returns its generation at once. Cancels the previous request's full cut and
  /// drops a request not started yet.
  /// @throw fleet::error for a non-finite origin or a non-finite or zero normal.
  std::uint64_t request(const std::array<double, 3>& origin, const std::array<double, 3>& normal);
  /// The newest finished cut not handed over yet, if any (never waits); a cut of a request
  /// older than one already handed over is never returned. A failure of the background cut
  /// (other than cancellation) is rethrown here, once.
  std::optional<slice_result> latest();
  /// Waits up to @p timeout_seconds for the newest request's last cut (the full one, or the
  /// coarse one when it is all the request gets) and returns it, or what latest() would when
  /// the time ran out (possibly nothing).
  std::optional<slice_result> wait(double timeout_seconds);

  /// The generation of the newest request (0 before the first).
  std::uint64_t requested() const noexcept;
  /// Requests dropped before their first cut, and full cuts cancelled or finished too late.
  std::uint64_t cancelled_count() const noexcept;
  /// The factor the frame budget would pick for @p budget_seconds now (the last plane's
  /// triangle and row counts), and its predicted seconds; the preview factor and 0 without a
  /// budget.
  std::pair<sample_rate, double> choose_rate(double budget_seconds) const;

private:
  struct impl;  // the levels, the cost model, the mesh pools and the thread
  std::unique_ptr<impl> impl_;
};

}  // namespace fleet
