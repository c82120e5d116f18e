// Flying Edges 3D: the public entry point. Checks the input, then runs the driver
// (fe3d_driver_impl.h) in the instruction-set copy that isa.cpp picks for this CPU (baseline
// x86-64, AVX2 or AVX-512). Every copy uses the same arithmetic (no FMA contraction), so the
// output does not depend on which one runs.
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "fleet/changed_rows.h"
#include "fleet/flying_edges.h"
#include "flying_edges/fe_pass_bench.h"
#include "flying_edges/isa.h"
#include "flying_edges/workspace_impl.h"

namespace fleet {

contour_workspace::contour_workspace() : impl_(std::make_unique<impl>()) {}
contour_workspace::~contour_workspace() = default;
contour_workspace::contour_workspace(contour_workspace&&) noexcept = default;
contour_workspace& contour_workspace::operator=(contour_workspace&&) noexcept = default;
void contour_workspace::release() noexcept {
  impl_->inside_bits.release();
  impl_->rows.release();
  impl_->point_base.release();
  impl_->tri_base.release();
  impl_->row_state.release();
  impl_->row_cases.release();
  impl_->cases.release();
  impl_->previous_point_base.release();
  impl_->previous_tri_base.release();
  impl_->dirty.release();
  impl_->previous.valid = false;
}
std::size_t contour_workspace::bytes() const noexcept {
  return impl_->inside_bits.capacity() * sizeof(std::uint64_t) + impl_->rows.capacity() * sizeof(detail::row_meta) +
         (impl_->point_base.capacity() + impl_->tri_base.capacity()) * sizeof(std::int64_t) +
         impl_->row_state.capacity() + impl_->row_cases.capacity() * sizeof(std::uint64_t) +
         impl_->cases.bytes() +
         (impl_->previous_point_base.capacity() + impl_->previous_tri_base.capacity()) * sizeof(std::int64_t) +
         impl_->dirty.capacity();
}

namespace detail {
namespace {

void check_options(const volume_view& v, const contour_options& opt) {
  v.validate();
  for (int a = 0; a < 3; ++a)
    if (v.dims[a] < 2)
      throw error("fleet: flying_edges_3d needs at least 2 samples along every axis (axis " +
                  std::to_string(a) + " has " + std::to_string(v.dims[a]) +
                  "); a volume one sample thick is a 2D image");
  if ((v.dims[0] - 1) > std::numeric_limits<std::int32_t>::max() / 8)
    throw error("fleet: x dimension too large for 32-bit per-row counts");
  if (opt.values.empty()) throw error("fleet: no contour values given");
  for (double x : opt.values)
    if (!std::isfinite(x)) throw error("fleet: contour values must be finite");
  if (opt.ranges && !opt.ranges->matches(v))
    throw error("fleet: contour_options::ranges were computed for another volume view");
  check_point_arrays(opt.interpolate);
}

/// What flying_edges_3d_changed_rows() refuses beyond check_options().
void check_changed_rows(const volume_view& v, const contour_options& opt, const std::uint8_t* changed,
                        const triangle_mesh& previous, const mesh_sink& sink,
                        const previous_extraction& last) {
  if (opt.values.size() != 1)
    throw error("fleet: flying_edges_3d_changed_rows takes exactly one contour value");
  if (!opt.interpolate.empty())
    throw error("fleet: flying_edges_3d_changed_rows does not interpolate attributes");
  for (int a = 0; a < 3; ++a)
    if (opt.halo_below[a] || opt.halo_above[a])
      throw error("fleet: flying_edges_3d_changed_rows does not take halo faces");
  if (opt.build_ranges)
    throw error("fleet: flying_edges_3d_changed_rows does not build row ranges (it reads only the changed rows)");
  if (!changed) throw error("fleet: flying_edges_3d_changed_rows needs the changed rows");
  if (static_cast<const void*>(&sink) == static_cast<const void*>(&previous))
    throw error("fleet: flying_edges_3d_changed_rows cannot write into the previous output");
  const grid_geometry geo = make_grid_geometry(v);
  const bool same = last.valid && last.type == v.type && last.components == v.components &&
                    last.component == v.component && last.dims == v.dims &&
                    std::memcmp(&last.geometry, &geo, sizeof geo) == 0 &&
                    last.value == opt.values[0] && last.normals == opt.compute_normals &&
                    last.gradients == opt.compute_gradients && last.scalars == opt.compute_scalars &&
                    last.edge_ids == opt.compute_edge_ids &&
                    last.reverse_winding == opt.reverse_winding;
  if (!same)
    throw error("fleet: the workspace holds no extraction of this volume's type, dims and geometry at "
                "this value with these arrays and winding (its last call was another, or failed): run "
                "flying_edges_3d first");
  const mesh_layout& l = previous.layout;
  const std::size_t n = static_cast<std::size_t>(l.points), ids = static_cast<std::size_t>(3 * l.cells);
  const bool sized = l.points == last.points && l.cells == last.cells && l.vertices_per_cell == 3 &&
                     previous.points.size() >= 3 * n &&
                     (!last.normals || (l.normals && previous.normals.size() >= 3 * n)) &&
                     (!last.gradients || (l.gradients && previous.gradients.size() >= 3 * n)) &&
                     (!last.scalars || (l.scalars && l.scalars_type == v.type &&
                                        previous.scalars.size() >= n * scalar_type_size(v.type))) &&
                     (!last.edge_ids || (l.edge_ids && previous.edge_ids.size() >= n)) &&
                     (previous.use_64bit_ids ? previous.cells64.size() : previous.cells.size()) >= ids;
  if (!sized)
    throw error("fleet: the previous output is not the one the workspace's last call wrote (" +
                std::to_string(l.points) + " points and " + std::to_string(l.cells) +
                " triangles, against " + std::to_string(last.points) + " and " +
                std::to_string(last.cells) + ")");
}

}  // namespace

// Beside flying_edges_3d() so that the passes alone get the same checks and the same copy.
std::unique_ptr<fe_passes> make_fe3d_passes(const volume_view& volume,
                                            const contour_options& options, mesh_sink& sink) {
  check_options(volume, options);
  if (options.values.size() != 1)
    throw error("fleet: the passes run alone take exactly one contour value");
#if FLEET_HAVE_AVX2_PATH
  switch (selected_isa()) {
    case isa::avx512: return avx512::make_fe3d_passes(volume, options, sink);
    case isa::avx2: return avx2::make_fe3d_passes(volume, options, sink);
    default: break;
  }
#endif
  return generic::make_fe3d_passes(volume, options, sink);
}

void compute_row_ranges(const volume_view& volume, void* out) {
#if FLEET_HAVE_AVX2_PATH
  switch (selected_isa()) {
    case isa::avx512: return avx512::compute_ranges(volume, out);
    case isa::avx2: return avx2::compute_ranges(volume, out);
    default: break;
  }
#endif
  generic::compute_ranges(volume, out);
}

}  // namespace detail

contour_stats flying_edges_3d(const volume_view& volume, const contour_options& options,
                              mesh_sink& sink, contour_workspace* workspace) {
  detail::check_options(volume, options);
  contour_workspace temporary;
  contour_workspace::impl& ws = workspace ? workspace->get() : temporary.get();
#if FLEET_HAVE_AVX2_PATH
  switch (detail::selected_isa()) {
    case detail::isa::avx512: return detail::avx512::run_3d(volume, options, sink, ws);
    case detail::isa::avx2: return detail::avx2::run_3d(volume, options, sink, ws);
    default: break;
  }
#endif
  return detail::generic::run_3d(volume, options, sink, ws);
}

contour_stats flying_edges_3d_changed_rows(const volume_view& volume, const contour_options& options,
                                           const std::uint8_t* changed,
                                           const triangle_mesh& previous, mesh_sink& sink,
                                           contour_workspace& workspace) {
  contour_workspace::impl& ws = workspace.get();
  try {
    detail::check_options(volume, options);
    detail::check_changed_rows(volume, options, changed, previous, sink, ws.previous);
  } catch (...) {
    ws.previous.valid = false;
    throw;
  }
#if FLEET_HAVE_AVX2_PATH
  switch (detail::selected_isa()) {
    case detail::isa::avx512:
      return detail::avx512::run_3d_changed(volume, options, changed, previous, sink, ws);
    case detail::isa::avx2:
      return detail::avx2::run_3d_changed(volume, options, changed, previous, sink, ws);
    default: break;
  }
#endif
  return detail::generic::run_3d_changed(volume, options, changed, previous, sink, ws);
}

}  // namespace fleet
