// The plane cut (fleet/plane_cut.h): checks the input, maps the plane into the view's index
// space, and runs the passes (cut_passes.h) like Flying Edges' four, on the bands of rows the
// plane can reach only.
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>

#include "core/memory_limit.h"
#include "core/permuted_view.h"
#include "core/point_arrays.h"
#include "core/scalar_dispatch.h"
#include "fleet/plane_cut.h"
#include "fleet/smp.h"
#include "slice/cut_cases.h"
#include "slice/cut_context.h"
#include "slice/cut_passes.h"
#include "slice/cut_pass4_points_impl.h"

namespace fleet {

struct plane_cut_workspace::impl {
  buffer<detail::slice::band> bands;  // nz x-row bands, then nz - 1 cell-row bands
  buffer<detail::slice::row_class> rows;
  buffer<std::int64_t> point_base;
  buffer<std::int64_t> tri_base;
};

plane_cut_workspace::plane_cut_workspace() : impl_(std::make_unique<impl>()) {}
plane_cut_workspace::~plane_cut_workspace() = default;
plane_cut_workspace::plane_cut_workspace(plane_cut_workspace&&) noexcept = default;
plane_cut_workspace& plane_cut_workspace::operator=(plane_cut_workspace&&) noexcept = default;
void plane_cut_workspace::release() noexcept {
  impl_->bands.release();
  impl_->rows.release();
  impl_->point_base.release();
  impl_->tri_base.release();
}
std::size_t plane_cut_workspace::bytes() const noexcept {
  return impl_->bands.capacity() * sizeof(detail::slice::band) +
         impl_->rows.capacity() * sizeof(detail::slice::row_class) +
         (impl_->point_base.capacity() + impl_->tri_base.capacity()) * sizeof(std::int64_t);
}

namespace detail::slice {
namespace {

using clock = std::chrono::steady_clock;
double seconds_since(clock::time_point t0) {
  return std::chrono::duration<double>(clock::now() - t0).count();
}

constexpr const char* kLimit = "plane_cut_options::memory_limit";

void check_input(const volume_view& v, const plane_cut_options& opt) {
  v.validate();
  for (int a = 0; a < 3; ++a)
    if (v.dims[a] < 2)
      throw error("fleet: cut_plane needs at least 2 samples along every axis (axis " +
                  std::to_string(a) + " has " + std::to_string(v.dims[a]) + ")");
  if (v.dims[0] >= std::numeric_limits<std::int32_t>::max() - 1)  // row offsets and counts
    throw error("fleet: cut_plane: x dimension too large for 32-bit row offsets");
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(opt.origin[a])) throw error("fleet: cut_plane: the plane origin must be finite");
    if (!std::isfinite(opt.normal[a])) throw error("fleet: cut_plane: the plane normal must be finite");
  }
  if (opt.normal[0] == 0.0 && opt.normal[1] == 0.0 && opt.normal[2] == 0.0)
    throw error("fleet: cut_plane: the plane normal is zero");
  check_point_arrays(opt.interpolate);
}

/// The plane in index space: N = A^T n (A = direction * diag(spacing)) and C = A^-1 (p - origin)
/// - extent_begin, the point of the plane in continuous index coordinates of the view.
index_plane to_index_space(const volume_view& v, const plane_cut_options& opt) {
  const auto& D = v.direction;
  const auto& s = v.spacing;
  index_plane P{};
  for (int c = 0; c < 3; ++c) {
    double dot = 0;
    for (int r = 0; r < 3; ++r) dot += D[3 * r + c] * opt.normal[r];
    P.N[c] = dot * s[c];
  }
  const double det = D[0] * (D[4] * D[8] - D[5] * D[7]) - D[1] * (D[3] * D[8] - D[5] * D[6]) +
                     D[2] * (D[3] * D[7] - D[4] * D[6]);
  // D^-1 = adj(D) / det; adj(D)[r][c] = cofactor(c, r).
  const double adj[9] = {D[4] * D[8] - D[5] * D[7], D[2] * D[7] - D[1] * D[8], D[1] * D[5] - D[2] * D[4],
                         D[5] * D[6] - D[3] * D[8], D[0] * D[8] - D[2] * D[6], D[2] * D[3] - D[0] * D[5],
                         D[3] * D[7] - D[4] * D[6], D[1] * D[6] - D[0] * D[7], D[0] * D[4] - D[1] * D[3]};
  const double w[3] = {opt.origin[0] - v.origin[0], opt.origin[1] - v.origin[1],
                       opt.origin[2] - v.origin[2]};
  for (int r = 0; r < 3; ++r) {
    const double u = v.axis_aligned() ? w[r]
                                      : (adj[3 * r] * w[0] + adj[3 * r + 1] * w[1] + adj[3 * r + 2] * w[2]) / det;
    P.C[r] = u / s[r] - static_cast<double>(v.extent_begin[r]);
  }
  double scale = 0;
  bool any = false;
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(P.N[a]) || !std::isfinite(P.C[a]))
      throw error("fleet: cut_plane: the plane does not map to the volume's index space (values too large)");
    any = any || P.N[a] != 0.0;
    scale += std::abs(P.N[a]) * (double(v.dims[a]) + std::abs(P.C[a]));
  }
  if (!any) throw error("fleet: cut_plane: the plane normal vanishes in the volume's index space");
  if (!std::isfinite(scale))
    throw error("fleet: cut_plane: the plane does not map to the volume's index space (values too large)");
  return P;
}

/// The rows' axis. x (VTK's rows, and its output order) unless the plane faces x more than
/// any other axis: an x-row then holds one or two cut cells, so passes 2 and 4 pay their
/// per-row work for every few cells (a plane facing x: a quarter million rows of one cell at
/// 512^3). Then y or z: rows along them step 2 KiB or 1 MiB from sample to sample (a cache line
/// or a page per cell), so a longer row costs more per cell, and the axis with the larger |N|
/// of the two (the shorter runs) is the faster unless the other is much smaller. Measured on
/// 512^3 at 2 threads (docs/slices.md): the plane facing x 3.4 times faster, oblique ones with
/// |N_x| largest 1.2 to 1.8 times; the others keep x rows.
int row_axis(const index_plane& P, const volume_view& v) {
  const double a[3] = {std::abs(P.N[0]), std::abs(P.N[1]), std::abs(P.N[2])};
  if (!(a[0] > 1.05 * std::max(a[1], a[2]))) return 0;
  const int lo = a[2] < a[1] ? 2 : 1, hi = 3 - lo;  // y on a tie: the smaller step
  const int rows = a[lo] < 0.4 * a[hi] || a[lo] == a[hi] ? lo : hi;
  return v.dims[rows] < std::numeric_limits<std::int32_t>::max() - 1 ? rows : 0;  // 32-bit rows
}

/// @p P in the axis order of permuted_view(v, @p p): component c is @p P's component p[c].
index_plane permuted(const index_plane& P, const std::array<int, 3>& p) {
  index_plane Q{};
  for (int c = 0; c < 3; ++c) {
    Q.N[c] = P.N[p[c]];
    Q.C[c] = P.C[p[c]];
  }
  return Q;
}

mesh_buffers allocate_checked(mesh_sink& sink, const mesh_layout& layout, std::uint64_t limit) {
  check_memory(output_bytes(layout), limit,
               "the output (" + std::to_string(layout.points) + " points, " +
                   std::to_string(layout.cells) + " cells)",
               kLimit);
  mesh_buffers out = sink.allocate(layout);
  if (layout.points > 0 &&
      (!out.points || (layout.normals && !out.normals) || (layout.scalars && !out.scalars) ||
       out.attributes.size() < layout.attributes.size() || (!out.cells32 && !out.cells64)))
    throw error("fleet: mesh sink returned incomplete buffers");
  if (!out.cells64 && layout.points > std::numeric_limits<std::int32_t>::max())
    throw error("fleet: " + std::to_string(layout.points) +
                " points need 64-bit connectivity, but the sink gave 32-bit ids");
  if (!layout.normals) out.normals = nullptr;
  if (!layout.scalars) out.scalars = nullptr;
  out.gradients = nullptr;
  out.edge_ids = nullptr;
  if (out.cells64) out.cells32 = nullptr;
  return out;
}

template <class T>
point_source<T> make_source(const volume_view& v, const plane_cut_options& opt,
                            std::vector<attribute_binding> attributes) {
  point_source<T> src;
  src.attributes = std::move(attributes);
  src.s = static_cast<const T*>(v.data) + v.component;
  const auto inc = v.effective_increments();
  for (int a = 0; a < 3; ++a) src.inc[a] = inc[a];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) src.A[3 * r + c] = v.direction[3 * r + c] * v.spacing[c];
    src.offset[r] = v.origin[r];
    src.base[r] = static_cast<double>(v.extent_begin[r]);
  }
  const double len = std::sqrt(opt.normal[0] * opt.normal[0] + opt.normal[1] * opt.normal[1] +
                               opt.normal[2] * opt.normal[2]);
  for (int a = 0; a < 3; ++a) src.normal[a] = static_cast<float>(-opt.normal[a] / len);
  return src;
}

}  // namespace
}  // namespace detail::slice

plane_cut_stats cut_plane(const volume_view& volume, const plane_cut_options& options,
                          mesh_sink& sink, plane_cut_workspace* workspace) {
  using namespace detail::slice;
  const auto t_start = clock::now();
  check_input(volume, options);
  plane_cut_workspace temporary;
  plane_cut_workspace::impl& ws = workspace ? workspace->get() : temporary.get();

  // The plane in the view's index space (its numbers as the view gives them), then both in
  // the order of the rows' axis.
  const index_plane in_view = to_index_space(volume, options);
  const int rows_along = row_axis(in_view, volume);
  const std::array<int, 3> axes = cut_axes(rows_along);
  const volume_view v = detail::permuted_view(volume, axes);
  cut_context c;
  c.nx = v.dims[0];
  c.ny = v.dims[1];
  c.nz = v.dims[2];
  c.opt = &options;
  c.plane = permuted(in_view, axes);
  c.span = row_span(c.plane, c.nx);
  c.cases = &cut_cases(rows_along, options.reverse_winding);
  auto report = [&](double fraction) {
    if (options.cancel && options.cancel->load(std::memory_order_relaxed)) throw cancelled();
    if (options.progress && !options.progress(fraction)) throw cancelled();
  };

  plane_cut_stats st;
  st.row_axis = rows_along;
  auto t0 = clock::now();
  // Pass 0: the bands of rows the plane can reach (per-slice scratch only).
  const std::uint64_t band_bytes =
      detail::saturating_mul(static_cast<std::uint64_t>(2 * c.nz), sizeof(band));
  if (band_bytes > ws.bands.capacity() * sizeof(band))
    detail::check_memory(band_bytes, options.memory_limit, "the scratch memory", kLimit);
  ws.bands.resize(static_cast<std::size_t>(2 * c.nz));
  c.xbands = ws.bands.data();
  c.cbands = ws.bands.data() + c.nz;
  find_bands(c);
  {
    const std::uint64_t need =
        band_bytes + detail::saturating_mul(static_cast<std::uint64_t>(c.x_rows),
                                            sizeof(row_class) + sizeof(std::int64_t)) +
        detail::saturating_mul(static_cast<std::uint64_t>(c.cell_rows), sizeof(std::int64_t));
    const std::uint64_t held = ws.bands.capacity() * sizeof(band) +
                               ws.rows.capacity() * sizeof(row_class) +
                               (ws.point_base.capacity() + ws.tri_base.capacity()) * sizeof(std::int64_t);
    if (need > held) detail::check_memory(need - held, options.memory_limit, "the scratch memory", kLimit);
  }
  ws.rows.resize(static_cast<std::size_t>(c.x_rows));
  ws.point_base.resize(static_cast<std::size_t>(c.x_rows));
  ws.tri_base.resize(static_cast<std::size_t>(c.cell_rows));
  c.rows = ws.rows.data();
  c.point_base = ws.point_base.data();
  c.tri_base = ws.tri_base.data();
  st.rows_visited = c.x_rows;
  st.cell_rows_visited = c.cell_rows;
  st.seconds_allocate += seconds_since(t0);

  t0 = clock::now();
  // Pass 1: classify the x-rows of the bands from their end values.
  classify_rows(c);
  st.seconds_classify = seconds_since(t0);
  report(0.2);

  t0 = clock::now();
  // Pass 2: count points per x-row and triangles per row of cells.
  st.cut_cells = count_rows(c);
  // Pass 3: prefix sums into first ids, then one allocation.
  const std::int64_t points = smp::exclusive_scan(c.point_base, c.x_rows);
  const std::int64_t tris = smp::exclusive_scan(c.tri_base, c.cell_rows);
  st.seconds_count = seconds_since(t0);
  report(0.4);

  mesh_layout layout;
  layout.points = points;
  layout.cells = tris;
  layout.vertices_per_cell = 3;
  layout.normals = options.compute_normals;
  layout.scalars = options.compute_scalars;
  layout.scalars_type = volume.type;
  std::vector<detail::attribute_binding> attributes;
  detail::bind_point_arrays(options.interpolate, volume.dims[0], volume.dims[1],
                            layout.attributes, attributes);
  for (detail::attribute_binding& b : attributes) {
    const auto inc = b.inc;
    for (int a = 0; a < 3; ++a) b.inc[a] = inc[axes[a]];
  }
  t0 = clock::now();
  const mesh_buffers out = allocate_checked(sink, layout, options.memory_limit);
  st.seconds_allocate += seconds_since(t0);
  st.points = points;
  st.cells = tris;
  if (points > 0) {
    t0 = clock::now();
    // Pass 4: points (typed: the samples are read here only), then triangles.
    detail::visit_scalar_type(volume.type, [&](auto tag) {
      using T = typename decltype(tag)::type;
      generate_points<T>(c, make_source<T>(v, options, std::move(attributes)), out);
    });
    generate_triangles(c, out);
    st.seconds_generate = seconds_since(t0);
  }
  if (options.progress && !options.progress(1.0)) throw cancelled();
  st.seconds_total = seconds_since(t_start);
  return st;
}

}  // namespace fleet
