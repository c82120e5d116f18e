// Playback of a series of volumes (simulation steps, 4D CT and MR) with the iso-surface of each
// step: a session that holds a few steps in memory, loads the next ones on a background thread in
// the direction of play, and answers request(step, value) with that step's surface. Both the step
// and the iso value can be scrubbed. The core stays free of I/O: the steps come from a callback
// that fills a buffer with a step's samples (fleet's series readers, a simulation's memory, a
// network stream).
//
// With a frame budget the session picks, per request, the finest uniform factor (1, 2, 4, 8) whose
// predicted extraction fits, with the interactive mode's cost model and choice
// (fleet/interactive.h, interactive_options::frame_budget): the same calibration, margins and
// hysteresis, fitted once for the series (every step has the same dims and type).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>

#include "fleet/flying_edges.h"
#include "fleet/interactive.h"
#include "fleet/mesh.h"
#include "fleet/volume.h"

namespace fleet {

/// Fills @p samples (exactly @p bytes: the layout's sample_count() * components values of its
/// type, contiguous, x fastest, components interleaved) with step @p step's samples. Called on
/// the session's prefetch thread, or on the thread that called request() when the step is not
/// held; at most one call at a time per thread, and possibly one on each at once (for different
/// steps). May throw: the exception reaches the request() that needed the step.
using step_loader = std::function<void(std::int64_t step, void* samples, std::size_t bytes)>;

/// Options of a playback_session.
struct playback_options {
  /// Most bytes of step samples the session holds (the shown step, the ones loaded ahead and the
  /// most recent ones behind); 0 (the default) means 4 steps. At least 2 steps are held whatever
  /// the budget: the shown one and the next.
  std::uint64_t memory_budget = 0;
  /// Steps to load ahead of the last requested one in the direction of play (the sign of the
  /// last step change), as far as the memory budget allows (one slot stays for the shown step).
  int prefetch = 2;
  /// Prefetch wraps from the last step to the first (and back), as a looping player does.
  bool loop = true;
  /// Seconds for a request's extraction (e.g. 0.0111); 0: full resolution always.
  double frame_budget = 0.0;
  bool compute_normals = true;
  bool compute_gradients = false;
  bool compute_scalars = false;
  /// Keeps a row_minmax per held step and level, built by the step's first extraction at that
  /// level (contour_options::build_ranges, no extra read), so that scrubbing the value on a step
  /// skips the rows that cannot hold the surface.
  bool skip_rows = true;
  /// As contour_options::memory_limit, for each extraction's output and scratch.
  std::uint64_t memory_limit = 0;
  /// Changed rows only: when the prefetch thread loads a step next to one it holds, it also marks
  /// the x-rows whose samples differ between the two (find_changed_rows, on that thread alone),
  /// and a request for that step at the value and level of the last request there, which was
  /// for the neighbour, re-extracts only what those rows reach (flying_edges_3d_changed_rows,
  /// fleet/changed_rows.h): the same surface, bitwise, from a fraction of the work when few rows
  /// change. Every other request is a full extraction. Relies on the loader giving a step the
  /// same samples every time it loads it (as Fleet's series readers do).
  bool changed_rows = true;
};

/// One surface delivered by a playback_session.
struct playback_result {
  /// The request it answers: 1 for the first request(), then 2, 3, ...
  std::uint64_t generation = 0;
  std::int64_t step = 0;
  double value = 0.0;
  /// The factor used ({1, 1, 1} for full resolution).
  sample_rate rate{1, 1, 1};
  /// The factor's predicted seconds (0 without a frame budget).
  double predicted_seconds = 0.0;
  /// Whether the step was already held (loaded ahead, or by an earlier request) when asked for.
  bool was_held = false;
  /// Whether the surface came from the changed-rows path (playback_options::changed_rows);
  /// stats.rows_reused then counts the rows of cells it copied rather than extracted.
  bool changed_rows_only = false;
  contour_stats stats;
  /// The surface, in the world coordinates of the layout. The session reuses a mesh's memory for
  /// a later result once every copy of this pointer is gone.
  std::shared_ptr<const triangle_mesh> mesh;
};

/// A playback session over a series of @p steps volumes of one layout (core API, no VTK, no I/O).
///
/// request(step, value) returns the surface of exactly that step at that value, extracted on the
/// calling thread from the step's samples (loaded on the calling thread when the prefetch thread
/// has not loaded it yet; waited for when it is loading it). Requests are serialized, so results
/// come in request order; a newer request retargets the prefetch at once (steps loaded for an
/// older direction are kept if there is room, never delivered for another step).
///
/// Threading: request() may be called from any thread; the prefetch thread calls the loader; the
/// extraction runs on the SMP backend in force on the calling thread. The destructor waits for a
/// load in progress to return, then joins the thread.
class playback_session {
public:
  /// @p layout: the steps' type, components, component, dims, extent, origin, spacing and
  /// direction (its data and increments are ignored: steps are contiguous).
  /// @throw fleet::error for an invalid layout (volume_view::validate() with any data), a
  ///        dimension < 2, steps < 1, a null loader, a frame budget that is negative or not
  ///        finite, or a negative prefetch.
  playback_session(const volume_view& layout, std::int64_t steps, step_loader load,
                   playback_options options = {});
  ~playback_session();
  playback_session(const playback_session&) = delete;
  playback_session& operator=(const playback_session&) = delete;

  /// The surface of step @p step at @p value. Sets the direction of play from the step before
  /// (+1 or -1; a jump keeps the sign of the jump) and posts the prefetch of the steps after it.
  /// @throw fleet::error for a step outside [0, steps) or a non-finite value; what the loader
  ///        throws for the step; what flying_edges_3d throws.
  playback_result request(std::int64_t step, double value);

  std::int64_t steps() const noexcept;
  /// +1 or -1: the direction the prefetch loads in.
  int direction() const noexcept;
  /// Steps held now (loaded or being loaded), and their bytes.
  std::size_t held_steps() const;
  std::uint64_t held_bytes() const;
  /// Calls of the loader so far, on either thread.
  std::uint64_t loads() const noexcept;
  /// Waits up to @p timeout_seconds until the prefetch thread has nothing left to load (for
  /// tests and benchmarks); returns whether it is idle.
  bool wait_prefetch(double timeout_seconds);

private:
  struct impl;
  std::unique_ptr<impl> impl_;
};

}  // namespace fleet
