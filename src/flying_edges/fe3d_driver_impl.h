// The Flying Edges 3D driver: runs the four passes on the SMP layer for one scalar type. This
// file is compiled once per instruction set (fe_isa_*.cpp), each time inside its own namespace
// fleet::detail::FLEET_FE_ISA, and flying_edges_3d.cpp picks one at run time. Internal.
#ifndef FLEET_FE_ISA
#error "define FLEET_FE_ISA (the instruction set's namespace) before including this file"
#endif

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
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

// Everything defined from here on is this instruction set's own copy, in its own namespace:
// code from the headers above stays baseline, so the linker can never pick an AVX2 copy of a
// shared inline function for the baseline path.
#ifdef FLEET_FE_TARGET
#pragma GCC push_options
FLEET_FE_TARGET
#endif

#include "flying_edges/pass1_classify_impl.h"
#include "flying_edges/pass2_count_impl.h"
#include "flying_edges/pass4_generate_impl.h"

namespace fleet::detail::FLEET_FE_ISA {
namespace {

using clock = std::chrono::steady_clock;
double seconds_since(clock::time_point t0) {
  return std::chrono::duration<double>(clock::now() - t0).count();
}

/// Integer attributes are interpolated into float (as vtkFlyingEdges3D's attribute lists
/// promote them); float and double keep their type.
template <class A>
using interpolated_t = std::conditional_t<std::is_same_v<A, double>, double, float>;

template <class A>
void interpolate_attribute(const void* in, int components, std::int64_t id0, std::int64_t id1,
                           double t, void* out, std::int64_t out_id) {
  using O = interpolated_t<A>;
  const A* a = static_cast<const A*>(in);
  O* o = static_cast<O*>(out) + out_id * components;
  for (int n = 0; n < components; ++n) {
    const double v0 = static_cast<double>(a[id0 + n]), v1 = static_cast<double>(a[id1 + n]);
    o[n] = static_cast<O>(v0 + t * (v1 - v0));
  }
}

grid_geometry make_geometry(const volume_view& v) {
  grid_geometry g{};
  const auto& D = v.direction;
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col) g.A[3 * r + col] = D[3 * r + col] * v.spacing[col];
  for (int r = 0; r < 3; ++r) {
    g.offset[r] = v.origin[r];
    g.base[r] = static_cast<double>(v.extent_begin[r]);
  }
  // Gradients transform with the inverse transpose of the direction matrix (the spacing is
  // already in the differences); for a rotation that is the matrix itself.
  const double det = D[0] * (D[4] * D[8] - D[5] * D[7]) - D[1] * (D[3] * D[8] - D[5] * D[6]) +
                     D[2] * (D[3] * D[7] - D[4] * D[6]);
  const double cof[9] = {D[4] * D[8] - D[5] * D[7], -(D[3] * D[8] - D[5] * D[6]),
                         D[3] * D[7] - D[4] * D[6], -(D[1] * D[8] - D[2] * D[7]),
                         D[0] * D[8] - D[2] * D[6], -(D[0] * D[7] - D[1] * D[6]),
                         D[1] * D[5] - D[2] * D[4], -(D[0] * D[5] - D[2] * D[3]),
                         D[0] * D[4] - D[1] * D[3]};
  for (int n = 0; n < 9; ++n) g.G[n] = cof[n] / det;  // (D^-1)^T = cof(D) / det
  for (int a = 0; a < 3; ++a) {
    g.inv_h[a] = 1.0 / v.spacing[a];
    g.inv_h2[a] = 0.5 / v.spacing[a];
  }
  g.diagonal = v.axis_aligned();
  return g;
}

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

template <class T>
struct fe3d_driver {
  fe3d_context<T> c;
  std::int64_t rows = 0, cell_rows = 0;
  const contour_options* opt = nullptr;
  const volume_view* view = nullptr;
  /// Work units done and in all: two counting passes per value, then, per value generated, a
  /// recount (all but the first) and the generation, which weighs as much as both counts.
  double done = 0, total = 1;

  /// Runs body(b, e) over [begin, end) in parallel, in slices of at most @p grain items, reading
  /// the cancellation flag before each slice: a cancelled call stops after one slice per thread,
  /// however large the sub-ranges the backend hands out.
  template <class Body>
  void sliced_for(std::int64_t begin, std::int64_t end, std::int64_t grain, Body&& body) {
    sliced_for_with(begin, end, grain, [] { return 0; },
                    [&](int, std::int64_t b, std::int64_t e) { body(b, e); }, [](int) {});
  }

  /// sliced_for, where each sub-range the backend hands out makes its own state (make_state()),
  /// passes it to body(state, b, e) for each of its slices, and then to finish(state) (not
  /// after a cancellation).
  template <class MakeState, class Body, class Finish>
  void sliced_for_with(std::int64_t begin, std::int64_t end, std::int64_t grain,
                       MakeState&& make_state, Body&& body, Finish&& finish) {
    const std::atomic<bool>* cancel = opt->cancel;
    smp::parallel_for(begin, end, grain, [&](std::int64_t b, std::int64_t e) {
      auto state = make_state();
      for (std::int64_t s = b; s < e; s += grain) {
        if (cancel && cancel->load(std::memory_order_relaxed)) throw cancelled();
        body(state, s, std::min(e, s + grain));
      }
      finish(state);
    });
  }

  void check_cancel() const {
    if (opt->cancel && opt->cancel->load(std::memory_order_relaxed)) throw cancelled();
  }

  void report(double units) {
    check_cancel();
    done += units;
    if (opt->progress && !opt->progress(std::min(1.0, done / total))) throw cancelled();
  }

  /// Points the context at @p v (first sample of the chosen component, dims, increments,
  /// geometry, row ranges, interpolated arrays) and returns the output's layout, less its
  /// point and cell totals, which the counting passes give.
  mesh_layout bind_input(const volume_view& v, const contour_options& options) {
    opt = &options;
    c.s = static_cast<const T*>(v.data) + v.component;
    c.nx = v.dims[0];
    c.ny = v.dims[1];
    c.nz = v.dims[2];
    const auto inc = v.effective_increments();
    for (int a = 0; a < 3; ++a) c.inc[a] = inc[a];
    c.geo = make_geometry(v);
    for (int a = 0; a < 3; ++a) {
      c.grad_lo[a] = options.halo_below[a] ? -1 : 0;
      c.grad_hi[a] = options.halo_above[a] ? v.dims[a] : v.dims[a] - 1;
    }
    view = &v;
    c.range_stride = row_minmax_access::stride(c.nx);
    if (options.ranges) c.ranges = static_cast<const T*>(options.ranges->data());
    rows = c.ny * c.nz;
    cell_rows = (c.ny - 1) * (c.nz - 1);

    mesh_layout layout;
    layout.vertices_per_cell = 3;
    layout.normals = options.compute_normals;
    layout.gradients = options.compute_gradients;
    layout.scalars = options.compute_scalars;
    layout.scalars_type = v.type;
    layout.edge_ids = options.compute_edge_ids;
    for (const point_array_view& a : options.interpolate) {
      layout.attributes.push_back({a.name,
                                   a.type == scalar_type::float64 ? scalar_type::float64
                                                                  : scalar_type::float32,
                                   a.components});
      attribute_binding b{};
      b.data = a.data;
      b.components = a.components;
      if (a.increments[0] == 0 && a.increments[1] == 0 && a.increments[2] == 0)
        b.inc = {a.components, a.components * c.nx, a.components * c.nx * c.ny};
      else
        b.inc = a.increments;
      b.interpolate = visit_scalar_type(a.type, [](auto tag) -> attribute_fn {
        return &interpolate_attribute<typename decltype(tag)::type>;
      });
      c.attributes.push_back(b);
    }
    return layout;
  }

  /// Sizes @p ws for this volume (within opt->memory_limit) and points the context's scratch
  /// at it. After bind_input().
  void bind_scratch(contour_workspace::impl& ws) {
    c.row_words = (c.nx + 63) / 64 + 1;
    check_scratch(ws, rows, c.row_words, opt->memory_limit);
    ws.inside_bits.resize(static_cast<std::size_t>(c.row_words * rows));
    ws.rows.resize(static_cast<std::size_t>(rows));
    ws.point_base.resize(static_cast<std::size_t>(rows));
    ws.tri_base.resize(static_cast<std::size_t>(rows));
    ws.row_state.resize(static_cast<std::size_t>(rows));
    ws.row_cases.resize(static_cast<std::size_t>(rows));
    c.inside_bits = ws.inside_bits.data();
    c.rows = ws.rows.data();
    c.point_base = ws.point_base.data();
    c.tri_base = ws.tri_base.data();
    c.row_state = ws.row_state.data();
    c.row_cases = ws.row_cases.data();
    c.case_pool = &ws.cases;
  }

  // The passes, each alone (count() and generate() run them in order, with the timing and the
  // progress reports; bench/bench_flying_edges.cpp runs them one at a time through
  // fe_pass_bench.h). Each reads only what the passes before it wrote.

  /// Pass 1 on every row, against the threshold set_threshold() left in the context: inside
  /// bits, per-row trims and crossing counts. Returns the rows classified from c.ranges alone.
  std::int64_t classify() {
    std::atomic<std::int64_t> skipped{0};
    sliced_for(0, rows, row_grain(c.nx), [this, &skipped](std::int64_t b, std::int64_t e) {
      if (const std::int64_t n = pass1_classify(c, b, e))
        skipped.fetch_add(n, std::memory_order_relaxed);
    });
    return skipped.load();
  }

  /// Pass 2 on every row of cells: cell trims, y- and z-crossings, triangles and the list of cut
  /// cells' cases per row.
  void count_cells() {
    // The lists may take what the limit leaves beside the per-row scratch.
    std::uint64_t lists_limit = 0;
    if (opt->memory_limit != 0) {
      const std::uint64_t fixed = row_scratch_bytes(rows, c.row_words);
      lists_limit = opt->memory_limit > fixed ? opt->memory_limit - fixed : 1;
    }
    c.case_pool->reset(lists_limit, case_lists::estimate(cell_rows, cell_rows * (c.nx - 1)));
    const std::int64_t grain = row_grain(c.nx);
    sliced_for_with(0, cell_rows, grain, [this, grain] { return case_writer(*c.case_pool, grain, c.nx); },
                    [this](case_writer& cases, std::int64_t b, std::int64_t e) {
                      pass2_count(c, b, e, cases);
                      cases.end_slice(c.row_cases);
                    },
                    [this](case_writer& cases) { cases.commit(c.row_cases); });
  }

  /// Pass 3, its scans: per-row point and triangle counts into first ids (c.tri_base is
  /// scanned in place). Returns the point and triangle totals.
  std::pair<std::int64_t, std::int64_t> prefix_sums() {
    smp::parallel_for(0, rows, 4096, [this](std::int64_t b, std::int64_t e) {
      for (std::int64_t r = b; r < e; ++r)
        c.point_base[r] = std::int64_t{c.rows[r].xpts} + c.rows[r].ypts + c.rows[r].zpts;
    });
    const std::int64_t points = smp::exclusive_scan(c.point_base, rows);
    const std::int64_t tris = smp::exclusive_scan(c.tri_base, rows);
    return {points, tris};
  }

  /// Pass 3, the allocation: checks the memory limit, asks @p sink for @p layout (totals
  /// filled in) once, and checks and trims what it gave into c.out.
  void allocate_output(mesh_sink& sink, const mesh_layout& layout) {
    check_memory(output_bytes(layout), opt->memory_limit,
                 "the output (" + std::to_string(layout.points) + " points, " +
                     std::to_string(layout.cells) + " cells)");
    c.out = sink.allocate(layout);
    if (layout.points > 0 &&
        (!c.out.points || (layout.normals && !c.out.normals) ||
         (layout.gradients && !c.out.gradients) || (layout.scalars && !c.out.scalars) ||
         (layout.edge_ids && !c.out.edge_ids) ||
         c.out.attributes.size() < layout.attributes.size() || (!c.out.cells32 && !c.out.cells64)))
      throw error("fleet: mesh sink returned incomplete buffers");
    if (!c.out.cells64 && layout.points > std::numeric_limits<std::int32_t>::max())
      throw error("fleet: " + std::to_string(layout.points) +
                  " points need 64-bit connectivity, but the sink gave 32-bit ids");
    if (!layout.normals) c.out.normals = nullptr;
    if (!layout.gradients) c.out.gradients = nullptr;
    if (!layout.scalars) c.out.scalars = nullptr;
    if (!layout.edge_ids) c.out.edge_ids = nullptr;
    if (c.out.cells64) c.out.cells32 = nullptr;
  }

  /// Pass 4 on every row of cells: points and triangles into c.out, at c.point_offset and
  /// c.tri_offset plus the first ids of pass 3. Writes nothing but the output.
  void generate_cells() {
    const cell_tiles tiles(c.nx, c.ny, c.nz, sizeof(T), c.out.normals || c.out.gradients);
    sliced_for(0, tiles.count, 1,
               [this, &tiles](std::int64_t b, std::int64_t e) { pass4_generate(c, tiles, b, e); });
  }

  /// Passes 1 to 3 for one contour value: returns its point and triangle totals, and leaves the
  /// per-row first ids in c.point_base and c.tri_base.
  std::pair<std::int64_t, std::int64_t> count(double value, contour_stats& st) {
    set_threshold<T>(c, value);
    auto t0 = clock::now();
    // Pass 1: classify x-edges.
    st.rows_skipped += classify();
    if (c.ranges_out) {
      // The ranges it built (contour_options::build_ranges) are complete: the later values skip
      // rows with them.
      row_minmax_access::publish(*opt->build_ranges, *view);
      c.ranges = c.ranges_out;
      c.ranges_out = nullptr;
    }
    st.seconds_classify += seconds_since(t0);
    report(1);
    t0 = clock::now();
    // Pass 2: count y- and z-crossings and triangles per row of cells.
    count_cells();
    // Pass 3: prefix sums (the allocation follows once every value is counted).
    const auto totals = prefix_sums();
    st.seconds_count += seconds_since(t0);
    report(1);
    return totals;
  }

  void generate(contour_stats& st) {
    const auto t0 = clock::now();
    // Pass 4: generate points and triangles.
    generate_cells();
    st.seconds_generate += seconds_since(t0);
    report(2);
  }
};

template <class T>
contour_stats run_typed(const volume_view& v, const contour_options& opt, mesh_sink& sink,
                  contour_workspace::impl& ws) {
  const auto t_start = clock::now();
  contour_stats st;
  fe3d_driver<T> d;
  mesh_layout layout = d.bind_input(v, opt);

  auto t0 = clock::now();
  d.bind_scratch(ws);
  if (opt.build_ranges && !opt.ranges)
    d.c.ranges_out = static_cast<T*>(row_minmax_access::prepare(
        *opt.build_ranges, v, opt.memory_limit, "contour_options::memory_limit"));
  st.seconds_allocate += seconds_since(t0);

  // Count every value first, so that the sink allocates once.
  const std::size_t nv = opt.values.size();
  d.total = 2.0 * double(nv) + 2.0 * double(nv - 1) + 2.0 * double(nv);
  std::vector<std::int64_t> value_points(nv), value_tris(nv);
  for (std::size_t n = 0; n < nv; ++n) {
    auto [p, t] = d.count(opt.values[n], st);
    value_points[n] = p;
    value_tris[n] = t;
    st.points += p;
    st.cells += t;
  }
  layout.points = st.points;
  layout.cells = st.cells;

  t0 = clock::now();
  d.allocate_output(sink, layout);
  if (st.points == 0) {  // nothing to generate
    if (opt.progress) opt.progress(1.0);
    st.seconds_total = seconds_since(t_start);
    return st;
  }
  st.seconds_allocate += seconds_since(t0);

  // Every value's ids start at a known offset, so the values can be generated in any order: the
  // last one first, while the scratch still holds its counts; the others are counted again.
  fe3d_context<T>& c = d.c;
  std::vector<std::int64_t> first_point(nv, 0), first_tri(nv, 0);
  for (std::size_t n = 1; n < nv; ++n) {
    first_point[n] = first_point[n - 1] + value_points[n - 1];
    first_tri[n] = first_tri[n - 1] + value_tris[n - 1];
  }
  for (std::size_t step = 0; step < nv; ++step) {
    const std::size_t n = step == 0 ? nv - 1 : step - 1;
    if (step != 0) d.count(opt.values[n], st);
    c.point_offset = first_point[n];
    c.tri_offset = first_tri[n];
    d.generate(st);
  }
  st.seconds_total = seconds_since(t_start);
  return st;
}

}  // namespace

void compute_ranges(const volume_view& volume, void* out) {
  visit_scalar_type(volume.type, [&](auto tag) {
    using T = typename decltype(tag)::type;
    compute_row_ranges<T>(volume, static_cast<T*>(out));
  });
}

contour_stats run_3d(const volume_view& volume, const contour_options& options, mesh_sink& sink,
                     contour_workspace::impl& ws) {
  return visit_scalar_type(volume.type, [&](auto tag) {
    return run_typed<typename decltype(tag)::type>(volume, options, sink, ws);
  });
}

}  // namespace fleet::detail::FLEET_FE_ISA

#ifdef FLEET_FE_TARGET
#pragma GCC pop_options
#endif
