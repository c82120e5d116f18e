// The Flying Edges 3D driver: runs the four passes on the SMP layer for one scalar type. This
// file is compiled once per instruction set (fe_isa_*.cpp), each time inside its own namespace
// fleet::detail::FLEET_FE_ISA, and flying_edges_3d.cpp picks one at run time. Internal.
#pragma once

#include "flying_edges/fe_driver_common_impl.h"

// Everything defined from here on is this instruction set's own copy, in its own namespace.
FLEET_FE_TARGET_BEGIN

#include "flying_edges/pass2_count_impl.h"
#include "flying_edges/pass4_generate_impl.h"

namespace fleet::detail::FLEET_FE_ISA {
namespace {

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
    c.reverse_winding = options.reverse_winding;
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
    bind_point_arrays(options.interpolate, c.nx, c.ny, layout.attributes, c.attributes);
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

  // The passes, each alone (count_value() and generate_value() run them in order, with the
  // timing and the progress reports; bench/bench_flying_edges.cpp runs them one at a time
  // through fe_pass_bench.h). Each reads only what the passes before it wrote.

  /// Pass 1 on every row, against the threshold set_threshold() left in the context: inside
  /// bits, per-row trims and crossing counts. Returns the rows classified from c.ranges alone.
  /// Where it also built the row ranges (contour_options::build_ranges), they are complete
  /// now: the later values skip rows with them.
  std::int64_t classify() {
    std::atomic<std::int64_t> skipped{0};
    sliced_for(0, rows, row_grain(c.nx), [this, &skipped](std::int64_t b, std::int64_t e) {
      if (const std::int64_t n = pass1_classify(c, b, e))
        skipped.fetch_add(n, std::memory_order_relaxed);
    });
    if (c.ranges_out) {
      row_minmax_access::publish(*opt->build_ranges, *view);
      c.ranges = c.ranges_out;
      c.ranges_out = nullptr;
    }
    return skipped.load();
  }

  /// Pass 2 on every row of cells: cell trims, y- and z-crossings, triangles and the list of cut
  /// cells' cases per row.
  void count_rows() {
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

  /// Pass 4 on every row of cells: points and triangles into c.out, at c.point_offset and
  /// c.tri_offset plus the first ids of pass 3. Writes nothing but the output.
  void generate_rows() {
    const cell_tiles tiles(c.nx, c.ny, c.nz, sizeof(T), c.out.normals || c.out.gradients);
    sliced_for(0, tiles.count, 1,
               [this, &tiles](std::int64_t b, std::int64_t e) { pass4_generate(c, tiles, b, e); });
  }
};

/// Records in @p p what the scratch of @p d now holds: a whole extraction of one value, which
/// the changed-rows path (changed_rows_impl.h) may update.
template <class T>
void remember_extraction(const fe3d_driver<T>& d, const mesh_layout& layout,
                         previous_extraction& p) {
  p.type = d.view->type;
  p.components = d.view->components;
  p.component = d.view->component;
  p.dims = d.view->dims;
  p.geometry = d.c.geo;
  p.value = d.c.value;
  p.normals = layout.normals;
  p.gradients = layout.gradients;
  p.scalars = layout.scalars;
  p.edge_ids = layout.edge_ids;
  p.reverse_winding = d.c.reverse_winding;
  p.points = layout.points;
  p.cells = layout.cells;
  bool halo = false;
  for (int a = 0; a < 3; ++a) halo |= d.c.grad_lo[a] != 0 || d.c.grad_hi[a] != p.dims[a] - 1;
  p.valid = layout.attributes.empty() && !halo;
}

template <class T>
contour_stats run_typed(const volume_view& v, const contour_options& opt, mesh_sink& sink,
                  contour_workspace::impl& ws) {
  const auto t_start = clock::now();
  contour_stats st;
  ws.previous.valid = false;  // until this call has finished
  fe3d_driver<T> d;
  mesh_layout layout = d.bind_input(v, opt);

  auto t0 = clock::now();
  d.bind_scratch(ws);
  if (opt.build_ranges && !opt.ranges)
    d.c.ranges_out = static_cast<T*>(row_minmax_access::prepare(
        *opt.build_ranges, v, opt.memory_limit, "contour_options::memory_limit"));
  st.seconds_allocate += seconds_since(t0);

  count_allocate_generate(d, opt.values, opt.progress, sink, layout, st);
  if (opt.values.size() == 1) remember_extraction(d, layout, ws.previous);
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

#include "flying_edges/changed_rows_impl.h"

FLEET_FE_TARGET_END
