// Instruction sets the contouring core is compiled for, and the run-time choice among them.
// Internal (tests use set_isa to check that every copy gives the same output).
#pragma once

#include "fleet/flying_edges.h"
#include "fleet/flying_edges_2d.h"
#include "flying_edges/workspace_impl.h"

namespace fleet::detail {

enum class isa { generic, avx2, avx512, best };

/// The copy flying_edges_3d() and flying_edges_2d() run: the best the CPU supports, at most the
/// one set_isa() or $FLEET_ISA (generic, avx2) asked for.
isa selected_isa() noexcept;
/// The best copy flying_edges_3d() and flying_edges_2d() may run: isa::generic forces the
/// baseline copy, isa::avx2 the AVX2 copy where the CPU has it (not the AVX-512 one), isa::best
/// (or avx512) lets the CPU decide. Not thread-safe against running contours (tests only).
void set_isa(isa i) noexcept;

/// compute_ranges in the copy selected_isa() picks.
void compute_row_ranges(const volume_view& volume, void* out);

// Each instruction set's copy of the core (fe_isa_*.cpp) has the same entry points, in its own
// namespace: compute_ranges (row_minmax's ranges of a validated volume, laid out as
// row_minmax::data()), run_3d, run_3d_changed (fleet/changed_rows.h, checked by the caller), and run_2d (on an image relabelled so that its normal axis, checked
// by the caller, is the collapsed one).
#define FLEET_DECLARE_ISA_COPY(ns)                                                               \
  namespace ns {                                                                                 \
  void compute_ranges(const volume_view& volume, void* out);                                     \
  contour_stats run_3d(const volume_view& volume, const contour_options& options,                \
                       mesh_sink& sink, contour_workspace::impl& ws);                            \
  contour_stats run_3d_changed(const volume_view& volume, const contour_options& options,        \
                               const std::uint8_t* changed, const triangle_mesh& previous,       \
                               mesh_sink& sink, contour_workspace::impl& ws);                    \
  contour_stats run_2d(const volume_view& image, int normal_axis,                                \
                       const contour_2d_options& options, mesh_sink& sink,                       \
                       contour_workspace::impl& ws);                                             \
  }
FLEET_DECLARE_ISA_COPY(generic)
FLEET_DECLARE_ISA_COPY(avx2)
FLEET_DECLARE_ISA_COPY(avx512)
#undef FLEET_DECLARE_ISA_COPY

}  // namespace fleet::detail
