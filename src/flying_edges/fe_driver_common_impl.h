// What the Flying Edges 2D and 3D drivers share, for one instruction set: the baseline headers
// their passes use, pass 1 (the 2D driver runs the 3D core's on an image one sample deep), the
// grid geometry, the scratch checks, the output allocation and the count-allocate-generate run.
// Included by fe3d_driver_impl.h and fe2d_driver_impl.h inside each fe_isa_*.cpp. Internal.
#pragma once

#ifndef FLEET_FE_ISA
#error "define FLEET_FE_ISA (the instruction set's namespace) before including this file"
#endif

#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/memory_limit.h"
#include "core/scalar_dispatch.h"
#include "fleet/flying_edges.h"
#include "fleet/smp.h"
#include "flying_edges/fe3d_context.h"
#include "flying_edges/workspace_impl.h"
#include "flying_edges/row_minmax_access.h"

#include <immintrin.h>

#include <algorithm>
#include <bit>

// Every header the passes include is included here first, before the target pragma below, so
// that none of their inline code is compiled for AVX2.
#include "flying_edges/bits.h"
#include "flying_edges/crossing.h"
#include "flying_edges/cut_cell_cases.h"

// Code between FLEET_FE_TARGET_BEGIN and FLEET_FE_TARGET_END is this instruction set's own copy,
// in its own namespace: code from the headers above stays baseline, so the linker can never pick
// an AVX2 copy of a shared inline function for the baseline path.
#ifdef FLEET_FE_TARGET
#define FLEET_FE_TARGET_BEGIN _Pragma("GCC push_options") FLEET_FE_TARGET
#define FLEET_FE_TARGET_END _Pragma("GCC pop_options")
#else
#define FLEET_FE_TARGET_BEGIN
#define FLEET_FE_TARGET_END
#endif

FLEET_FE_TARGET_BEGIN

#include "flying_edges/pass1_classify_impl.h"

namespace fleet::detail::FLEET_FE_ISA {
namespace {

using clock = std::chrono::steady_clock;
double seconds_since(clock::time_point t0) {
  return std::chrono::duration<double>(clock::now() - t0).count();
}

grid_geometry make_geometry(const volume_view& v) { return make_grid_geometry(v); }

/// Bytes of the per-row scratch (all but the cut cells' case lists, whose size depends on the
/// surface) for @p rows rows of @p row_words words.
std::uint64_t row_scratch_bytes(std::int64_t rows, std::int64_t row_words) {
  const std::uint64_t r = static_cast<std::uint64_t>(rows);
  return saturating_mul(saturating_mul(r, static_cast<std::uint64_t>(row_words)), 8) +
         saturating_mul(r, sizeof(row_meta) + 2 * sizeof(std::int64_t) + 1 + sizeof(std::uint64_t));
}

/// Refuses per-row scratch memory (inside bits, row records, two id arrays, row states, case-list
/// offsets) beyond @p limit, counting only what the workspace does not hold already.
void check_scratch(const contour_workspace::impl& ws, std::int64_t rows, std::int64_t row_words,
                   std::uint64_t limit) {
  const std::uint64_t need = row_scratch_bytes(rows, row_words);
  const std::uint64_t held = ws.inside_bits.capacity() * 8 + ws.rows.capacity() * sizeof(row_meta) +
                             (ws.point_base.capacity() + ws.tri_base.capacity()) * 8 +
                             ws.row_state.capacity() + ws.row_cases.capacity() * sizeof(std::uint64_t);
  if (need > held) check_memory(need - held, limit, "the scratch memory");
}

/// Rows per task: enough samples (about 16 K) that a task outweighs its scheduling.
std::int64_t row_grain(std::int64_t nx) { return std::max<std::int64_t>(1, 16384 / nx); }

/// Pass 3's allocation for either driver: checks @p layout's bytes against @p memory_limit,
/// asks @p sink for it once, and checks and trims what the sink gave (arrays the layout does not
/// ask for are nulled, 32-bit ids dropped where 64-bit ones were given).
/// @throw fleet::error past the limit, for incomplete buffers, or for 32-bit ids that cannot
///        hold the points.
mesh_buffers allocate_checked(mesh_sink& sink, const mesh_layout& layout,
                              std::uint64_t memory_limit) {
  check_memory(output_bytes(layout), memory_limit,
               "the output (" + std::to_string(layout.points) + " points, " +
                   std::to_string(layout.cells) + " cells)");
  mesh_buffers out = sink.allocate(layout);
  if (layout.points > 0 &&
      (!out.points || (layout.normals && !out.normals) || (layout.gradients && !out.gradients) ||
       (layout.scalars && !out.scalars) || (layout.edge_ids && !out.edge_ids) ||
       out.attributes.size() < layout.attributes.size() || (!out.cells32 && !out.cells64)))
    throw error("fleet: mesh sink returned incomplete buffers");
  if (!out.cells64 && layout.points > std::numeric_limits<std::int32_t>::max())
    throw error("fleet: " + std::to_string(layout.points) +
                " points need 64-bit connectivity, but the sink gave 32-bit ids");
  if (!layout.normals) out.normals = nullptr;
  if (!layout.gradients) out.gradients = nullptr;
  if (!layout.scalars) out.scalars = nullptr;
  if (!layout.edge_ids) out.edge_ids = nullptr;
  if (out.cells64) out.cells32 = nullptr;
  return out;
}

// The runs below drive either driver, fe3d_driver or fe2d_driver, through the same members: its
// context c and options opt, the passes classify() (returning the rows it skipped), count_rows(),
// prefix_sums() and generate_rows(), and report() for progress and cancellation.

/// Pass 3, the allocation, on @p d: @p layout (totals filled in) from @p sink into c.out.
template <class Driver>
void allocate_output(Driver& d, mesh_sink& sink, const mesh_layout& layout) {
  d.c.out = allocate_checked(sink, layout, d.opt->memory_limit);
}

/// Passes 1 to 3 for one contour value on @p d: returns its point and cell totals, and leaves
/// the per-row first ids in c.point_base and c.tri_base.
template <class Driver>
std::pair<std::int64_t, std::int64_t> count_value(Driver& d, double value, contour_stats& st) {
  using T = std::remove_cv_t<std::remove_pointer_t<decltype(d.c.s)>>;
  set_threshold<T>(d.c, value);
  auto t0 = clock::now();
  // Pass 1: classify the edges along x (the image's first axis).
  st.rows_skipped += d.classify();
  st.seconds_classify += seconds_since(t0);
  d.report(1);
  t0 = clock::now();
  // Pass 2: count the other edges' crossings and the cells per row.
  d.count_rows();
  // Pass 3: prefix sums (the allocation follows once every value is counted).
  const auto totals = d.prefix_sums();
  st.seconds_count += seconds_since(t0);
  d.report(1);
  return totals;
}

/// Pass 4 for the value counted last on @p d, at c.point_offset and c.tri_offset.
template <class Driver>
void generate_value(Driver& d, contour_stats& st) {
  const auto t0 = clock::now();
  // Pass 4: generate points and cells.
  d.generate_rows();
  st.seconds_generate += seconds_since(t0);
  d.report(2);
}

/// Passes 1 to 4 for every value of @p values on driver @p d (bound to its input and scratch):
/// counts every value first, so that @p sink allocates once, then generates the last value
/// counted first (its counts are still in the scratch) and recounts and generates the others,
/// each at the ids that the values before it take. Fills @p layout's and @p st's totals.
template <class Driver>
void count_allocate_generate(Driver& d, const std::vector<double>& values,
                             const std::function<bool(double)>& progress, mesh_sink& sink,
                             mesh_layout& layout, contour_stats& st) {
  const std::size_t nv = values.size();
  d.total = 2.0 * double(nv) + 2.0 * double(nv - 1) + 2.0 * double(nv);
  std::vector<std::int64_t> first_point(nv + 1, 0), first_cell(nv + 1, 0);
  for (std::size_t n = 0; n < nv; ++n) {
    const auto [p, t] = count_value(d, values[n], st);
    first_point[n + 1] = first_point[n] + p;
    first_cell[n + 1] = first_cell[n] + t;
  }
  st.points = layout.points = first_point[nv];
  st.cells = layout.cells = first_cell[nv];

  const auto t0 = clock::now();
  allocate_output(d, sink, layout);
  if (st.points == 0) {  // nothing to generate
    if (progress) progress(1.0);
    return;
  }
  st.seconds_allocate += seconds_since(t0);

  for (std::size_t step = 0; step < nv; ++step) {
    const std::size_t n = step == 0 ? nv - 1 : step - 1;
    if (step != 0) count_value(d, values[n], st);
    d.c.point_offset = first_point[n];
    d.c.tri_offset = first_cell[n];
    generate_value(d, st);
  }
}

}  // namespace
}  // namespace fleet::detail::FLEET_FE_ISA

FLEET_FE_TARGET_END
