// The Flying Edges 2D driver: runs the four passes on the SMP layer for one scalar type. Like
// the 3D driver it is compiled once per instruction set (fe_isa_*.cpp), and shares its helpers
// and pass 1 through fe_driver_common_impl.h. Internal.
//
// The image is handled as a volume one sample deep: a view whose axes are relabelled (a, b, n),
// with n the collapsed axis, so the 3D core's context, geometry and pass 1 serve unchanged.
#pragma once

#include "fleet/flying_edges_2d.h"
#include "flying_edges/fe_driver_common_impl.h"
#include "flying_edges/image_plane.h"

FLEET_FE_TARGET_BEGIN

#include "flying_edges/fe2d_pass2_count_impl.h"
#include "flying_edges/fe2d_pass4_generate_impl.h"

namespace fleet::detail::FLEET_FE_ISA {
namespace {

template <class T>
struct fe2d_driver {
  fe3d_context<T> c;
  const contour_2d_options* opt = nullptr;
  double done = 0, total = 1;

  void report(double units) {
    done += units;
    if (opt->progress && !opt->progress(std::min(1.0, done / total))) throw cancelled();
  }

  /// Points the context at @p v, an image already relabelled by image_as_plane() (its axis 2 the
  /// collapsed one), and returns the output's layout less its totals.
  mesh_layout bind_input(const volume_view& v, const contour_2d_options& options) {
    opt = &options;
    c.s = static_cast<const T*>(v.data) + v.component;
    c.nx = v.dims[0];
    c.ny = v.dims[1];
    c.nz = 1;
    for (int a = 0; a < 3; ++a) c.inc[a] = v.increments[a];
    c.geo = make_geometry(v);
    mesh_layout layout;
    layout.vertices_per_cell = 2;
    layout.scalars = options.compute_scalars;
    layout.scalars_type = v.type;
    return layout;
  }

  /// Sizes @p ws for this image (within opt->memory_limit) and points the context's scratch at
  /// it. After bind_input().
  void bind_scratch(contour_workspace::impl& ws) {
    c.row_words = (c.nx + 63) / 64 + 1;
    check_scratch(ws, c.ny, c.row_words, opt->memory_limit);
    ws.inside_bits.resize(static_cast<std::size_t>(c.row_words * c.ny));
    ws.rows.resize(static_cast<std::size_t>(c.ny));
    ws.point_base.resize(static_cast<std::size_t>(c.ny));
    ws.tri_base.resize(static_cast<std::size_t>(c.ny));
    ws.row_state.resize(static_cast<std::size_t>(c.ny));  // pass 1 writes it; only 3D reads it
    c.inside_bits = ws.inside_bits.data();
    c.rows = ws.rows.data();
    c.point_base = ws.point_base.data();
    c.tri_base = ws.tri_base.data();
    c.row_state = ws.row_state.data();
  }

  // The passes, each alone (count_value() and generate_value() run them in order;
  // fe_pass_bench.h runs them one at a time for bench/bench_flying_edges.cpp).

  /// Pass 1 (the 3D core's) on every row, against the threshold set_threshold() left. Returns
  /// the rows classified from row ranges alone: none (an image has no row_minmax).
  std::int64_t classify() {
    smp::parallel_for(0, c.ny, row_grain(c.nx),
                      [this](std::int64_t b, std::int64_t e) { pass1_classify(c, b, e); });
    return 0;
  }

  /// Pass 2 on every row of pixels: trims, b-crossings and segments per row.
  void count_rows() {
    // The last row starts no pixel row: pass 1 left its b-crossings and segments at zero.
    smp::parallel_for(0, c.ny - 1, row_grain(c.nx),
                      [this](std::int64_t b, std::int64_t e) { fe2d_pass2_count(c, b, e); });
  }

  /// Pass 3, its scans: per-row counts into first ids (c.tri_base scanned in place). Returns the
  /// point and segment totals.
  std::pair<std::int64_t, std::int64_t> prefix_sums() {
    const std::int64_t rows = c.ny;
    for (std::int64_t j = 0; j < rows; ++j)
      c.point_base[j] = std::int64_t{c.rows[j].xpts} + c.rows[j].ypts;
    const std::int64_t points = smp::exclusive_scan(c.point_base, rows);
    const std::int64_t segs = smp::exclusive_scan(c.tri_base, rows);
    return {points, segs};
  }

  /// Pass 4 on every row: points and segments into c.out. Writes nothing but the output.
  void generate_rows() {
    smp::parallel_for(0, c.ny, row_grain(c.nx),
                      [this](std::int64_t b, std::int64_t e) { fe2d_pass4_generate(c, b, e); });
  }
};

template <class T>
contour_stats run_typed_2d(const volume_view& image, int normal_axis,
                           const contour_2d_options& opt, mesh_sink& sink,
                           contour_workspace::impl& ws) {
  const auto t_start = clock::now();
  contour_stats st;
  fe2d_driver<T> d;
  mesh_layout layout = d.bind_input(image_as_plane(image, normal_axis), opt);

  auto t0 = clock::now();
  d.bind_scratch(ws);
  st.seconds_allocate += seconds_since(t0);

  count_allocate_generate(d, opt.values, opt.progress, sink, layout, st);
  st.seconds_total = seconds_since(t_start);
  return st;
}

}  // namespace

contour_stats run_2d(const volume_view& image, int normal_axis, const contour_2d_options& options,
                     mesh_sink& sink, contour_workspace::impl& ws) {
  return visit_scalar_type(image.type, [&](auto tag) {
    return run_typed_2d<typename decltype(tag)::type>(image, normal_axis, options, sink, ws);
  });
}

}  // namespace fleet::detail::FLEET_FE_ISA

FLEET_FE_TARGET_END
