// row_minmax: the per-row value ranges that let pass 1 of Flying Edges 3D skip rows that cannot
// hold the surface when only the contour value changes.
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "core/scalar_dispatch.h"
#include "fleet/flying_edges.h"
#include "fleet/smp.h"

namespace fleet {
namespace {

template <class T>
void compute_ranges(const volume_view& v, T* out) {
  const T* s = static_cast<const T*>(v.data) + v.component;
  const auto inc = v.effective_increments();
  const std::int64_t nx = v.dims[0], ny = v.dims[1], rows = v.dims[1] * v.dims[2];
  const std::int64_t grain = std::max<std::int64_t>(1, 65536 / nx);
  smp::parallel_for(0, rows, grain, [&](std::int64_t b, std::int64_t e) {
    for (std::int64_t r = b; r < e; ++r) {
      const T* p = s + (r % ny) * inc[1] + (r / ny) * inc[2];
      T lo = std::numeric_limits<T>::max(), hi = std::numeric_limits<T>::lowest();
      if constexpr (std::is_floating_point_v<T>) {
        // NaN compares false both ways, so it leaves lo and hi alone; it is counted apart and
        // makes the minimum -infinity: a row holding a NaN is never "all inside", since a NaN
        // sample is never inside. Its maximum stays that of the other samples (NaN is outside
        // at every value, so "all outside" stays right).
        bool nan = false;
        hi = -std::numeric_limits<T>::infinity();
        lo = std::numeric_limits<T>::infinity();
        for (std::int64_t i = 0; i < nx; ++i) {
          const T x = p[i * inc[0]];
          lo = x < lo ? x : lo;
          hi = x > hi ? x : hi;
          nan |= x != x;
        }
        if (nan) lo = -std::numeric_limits<T>::infinity();
      } else {
        for (std::int64_t i = 0; i < nx; ++i) {
          const T x = p[i * inc[0]];
          lo = std::min(lo, x);
          hi = std::max(hi, x);
        }
      }
      out[2 * r] = lo;
      out[2 * r + 1] = hi;
    }
  });
}

}  // namespace

row_minmax::row_minmax(const volume_view& volume) : view_(volume) {
  volume.validate();
  rows_ = volume.dims[1] * volume.dims[2];
  const std::size_t bytes = static_cast<std::size_t>(rows_) * 2 * scalar_type_size(volume.type);
  ranges_.resize(bytes);
  detail::visit_scalar_type(volume.type, [&](auto tag) {
    using T = typename decltype(tag)::type;
    compute_ranges<T>(volume, reinterpret_cast<T*>(ranges_.data()));
  });
}

bool row_minmax::matches(const volume_view& v) const noexcept {
  return rows_ > 0 && v.data == view_.data && v.type == view_.type &&
         v.component == view_.component && v.components == view_.components &&
         v.dims == view_.dims && v.effective_increments() == view_.effective_increments();
}

}  // namespace fleet
