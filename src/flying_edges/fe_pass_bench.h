// Each pass of the Flying Edges cores run alone, on state that the earlier passes prepared: the
// entry point of the per-pass microbenchmarks (bench/bench_flying_edges.cpp, issue 5) and of the
// test that passes run alone give the surface of a whole call. Internal: not installed, not part
// of Fleet's API (that is include/fleet/); reached through src/ as an include directory.
//
// The passes are the drivers' own member functions (fe3d_driver_impl.h, fe2d_driver_impl.h),
// compiled in each instruction set's translation unit (fe_isa_*.cpp, which also compile
// fe_pass_bench_impl.h), so a pass timed alone is the very machine code a whole call runs, in
// the copy flying_edges_3d() and flying_edges_2d() would pick.
#pragma once

#include <cstdint>
#include <memory>

#include "fleet/flying_edges.h"
#include "fleet/flying_edges_2d.h"
#include "fleet/mesh.h"

namespace fleet::detail {

/// One contour value's Flying Edges state for one volume (or image), with each pass callable
/// alone on it. The constructor (make_fe3d_passes, make_fe2d_passes) runs every pass once, in
/// order, so the sink then holds the whole surface and every pass may run next.
///
/// What each pass overwrites, and so what must be put back before another one runs:
/// - classify() (pass 1) resets the per-row results of passes 2 and 3, as in a whole call:
///   recount() before count(), prefix_sums_and_allocate() or generate() runs again;
/// - count() (pass 2) reads only pass 1's results, so it may be repeated; it leaves some rows'
///   first triangle ids as counts: recount() before pass 3 or 4;
/// - prefix_sums_and_allocate() (pass 3) scans pass 2's per-row triangle counts in place:
///   restore_counts() (a plain copy) before each repetition;
/// - generate() (pass 4) writes only the output, so it may be repeated as is.
///
/// Not thread-safe: one thread calls it (each pass runs on the SMP layer's current backend and
/// thread count). The volume's samples and the sink must outlive it.
class fe_passes {
public:
  virtual ~fe_passes() = default;

  /// Pass 1: classifies every sample against the contour value and trims each row.
  virtual void classify() = 0;
  /// Pass 2: counts each row of cells' (pixels') crossings and triangles (segments).
  virtual void count() = 0;
  /// Pass 3: prefix sums of the per-row counts into first ids, the memory check and the sink's
  /// allocation of exactly the output's size (as a whole call does them).
  virtual void prefix_sums_and_allocate() = 0;
  /// Puts back the per-row triangle (segment) counts of pass 2, which pass 3 scans in place.
  virtual void restore_counts() = 0;
  /// Pass 4: writes every point and triangle (segment) into the sink's buffers.
  virtual void generate() = 0;
  /// Passes 1, 2 and 3 again: the state the constructor left, ready for pass 3 or 4.
  virtual void recount() = 0;

  /// Points and triangles (segments) of the surface.
  std::int64_t points() const noexcept { return points_; }
  std::int64_t cells() const noexcept { return cells_; }
  /// Samples of the volume (image): what pass 1 reads.
  std::int64_t samples() const noexcept { return samples_; }

protected:
  std::int64_t points_ = 0, cells_ = 0, samples_ = 0;
};

/// Prepares @p volume and options.values[0] for the passes of Flying Edges 3D alone, in the
/// instruction-set copy flying_edges_3d() would run, into @p sink (allocated once here, and
/// again by each prefix_sums_and_allocate()).
/// @throw fleet::error as flying_edges_3d() does, and when @p options holds other than one
///        contour value.
std::unique_ptr<fe_passes> make_fe3d_passes(const volume_view& volume,
                                            const contour_options& options, mesh_sink& sink);

/// The same for Flying Edges 2D on @p image (one sample thick along one axis).
/// @throw fleet::error as flying_edges_2d() does, and when @p options holds other than one
///        contour value.
std::unique_ptr<fe_passes> make_fe2d_passes(const volume_view& image,
                                            const contour_2d_options& options, mesh_sink& sink);

// Each instruction set's copy (fe_pass_bench_impl.h), on input already checked; @p normal_axis
// is the image's collapsed axis.
#define FLEET_DECLARE_ISA_PASSES(ns)                                                             \
  namespace ns {                                                                                 \
  std::unique_ptr<fe_passes> make_fe3d_passes(const volume_view& volume,                         \
                                              const contour_options& options, mesh_sink& sink);  \
  std::unique_ptr<fe_passes> make_fe2d_passes(const volume_view& image, int normal_axis,         \
                                              const contour_2d_options& options,                 \
                                              mesh_sink& sink);                                  \
  }
FLEET_DECLARE_ISA_PASSES(generic)
FLEET_DECLARE_ISA_PASSES(avx2)
FLEET_DECLARE_ISA_PASSES(avx512)
#undef FLEET_DECLARE_ISA_PASSES

}  // namespace fleet::detail
