// row_minmax: the per-row value ranges that let pass 1 of Flying Edges 3D skip rows that cannot
// hold the surface when only the contour value changes.
#include "core/memory_limit.h"
#include "fleet/flying_edges.h"
#include "flying_edges/isa.h"
#include "flying_edges/row_minmax_access.h"

namespace fleet {

void* detail::row_minmax_access::prepare(row_minmax& r, const volume_view& volume,
                                         std::uint64_t memory_limit, const char* setting) {
  r.rows_ = 0;
  r.view_ = {};
  const std::int64_t rows = volume.dims[1] * volume.dims[2];
  const std::int64_t stride = row_minmax_access::stride(volume.dims[0]);
  // Saturating: a view validate() accepts can still ask for more than 2^64 bytes here.
  const std::uint64_t bytes = detail::saturating_mul(
      detail::saturating_mul(std::uint64_t(rows), std::uint64_t(stride)),
      scalar_type_size(volume.type));
  detail::check_memory(bytes, memory_limit, "the row min/max metadata", setting);
  r.ranges_.resize(static_cast<std::size_t>(bytes));
  return r.ranges_.data();
}

void detail::row_minmax_access::publish(row_minmax& r, const volume_view& volume) noexcept {
  r.view_ = volume;
  r.rows_ = volume.dims[1] * volume.dims[2];
}

row_minmax::row_minmax(const volume_view& volume, std::uint64_t memory_limit) {
  volume.validate();
  void* out = detail::row_minmax_access::prepare(*this, volume, memory_limit,
                                                 "the row_minmax memory limit");
  detail::compute_row_ranges(volume, out);  // in the core's copy for this CPU (AVX2 or baseline)
  detail::row_minmax_access::publish(*this, volume);
}

bool row_minmax::matches(const volume_view& v) const noexcept {
  return rows_ > 0 && v.data == view_.data && v.type == view_.type &&
         v.component == view_.component && v.components == view_.components &&
         v.dims == view_.dims && v.effective_increments() == view_.effective_increments();
}

}  // namespace fleet
