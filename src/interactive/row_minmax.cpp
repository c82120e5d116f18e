// row_minmax: the per-row value ranges that let pass 1 of Flying Edges 3D skip rows that cannot
// hold the surface when only the contour value changes.
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "core/memory_limit.h"
#include "core/scalar_dispatch.h"
#include "fleet/flying_edges.h"
#include "fleet/smp.h"
#include "interactive/row_minmax_access.h"

namespace fleet {
namespace {

/// {min, max} of n samples p[0], p[sx], ...: a NaN makes the minimum -infinity (a segment or
/// row holding one is never "all inside", since a NaN sample is never inside) and leaves the
/// maximum that of the other samples (NaN is outside at every value, so "all outside" stays
/// right; an all-NaN segment has maximum -infinity).
template <class T>
void range_of(const T* p, std::int64_t n, std::int64_t sx, T& lo, T& hi) {
  if constexpr (std::is_floating_point_v<T>) {
    bool nan = false;
    lo = std::numeric_limits<T>::infinity();
    hi = -std::numeric_limits<T>::infinity();
    for (std::int64_t i = 0; i < n; ++i) {
      const T x = p[i * sx];
      lo = x < lo ? x : lo;  // NaN compares false: leaves lo and hi alone
      hi = x > hi ? x : hi;
      nan |= x != x;
    }
    if (nan) lo = -std::numeric_limits<T>::infinity();
  } else {
    lo = std::numeric_limits<T>::max();
    hi = std::numeric_limits<T>::lowest();
    for (std::int64_t i = 0; i < n; ++i) {
      const T x = p[i * sx];
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  }
}

template <class T>
void compute_ranges(const volume_view& v, T* out) {
  const T* s = static_cast<const T*>(v.data) + v.component;
  const auto inc = v.effective_increments();
  const std::int64_t nx = v.dims[0], ny = v.dims[1], rows = v.dims[1] * v.dims[2];
  const std::int64_t words = (nx + 63) / 64, stride = 2 + 2 * words;
  const std::int64_t grain = std::max<std::int64_t>(1, 65536 / nx);
  smp::parallel_for(0, rows, grain, [&](std::int64_t b, std::int64_t e) {
    for (std::int64_t r = b; r < e; ++r) {
      const T* p = s + (r % ny) * inc[1] + (r / ny) * inc[2];
      T* o = out + r * stride;
      T lo = std::numeric_limits<T>::max(), hi = std::numeric_limits<T>::lowest();
      if constexpr (std::is_floating_point_v<T>) {
        lo = std::numeric_limits<T>::infinity();
        hi = -std::numeric_limits<T>::infinity();
      }
      for (std::int64_t w = 0; w < words; ++w) {
        T wl, wh;
        range_of(p + 64 * w * inc[0], std::min<std::int64_t>(64, nx - 64 * w), inc[0], wl, wh);
        o[2 + 2 * w] = wl;
        o[3 + 2 * w] = wh;
        lo = wl < lo ? wl : lo;  // -infinity (NaN segment) carries over to the row
        hi = wh > hi ? wh : hi;
      }
      o[0] = lo;
      o[1] = hi;
    }
  });
}

}  // namespace

void* detail::row_minmax_access::prepare(row_minmax& r, const volume_view& volume,
                                         std::uint64_t memory_limit, const char* setting) {
  r.rows_ = 0;
  r.view_ = {};
  const std::int64_t rows = volume.dims[1] * volume.dims[2];
  const std::int64_t stride = 2 + 2 * ((volume.dims[0] + 63) / 64);
  // Saturating: a view validate() accepts can still ask for more than 2^64 bytes here.
  const std::uint64_t bytes = detail::saturating_mul(
      detail::saturating_mul(std::uint64_t(rows), std::uint64_t(stride)), scalar_type_size(volume.type));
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
  void* out = detail::row_minmax_access::prepare(*this, volume, memory_limit, "the row_minmax memory limit");
  detail::visit_scalar_type(volume.type, [&](auto tag) {
    using T = typename decltype(tag)::type;
    compute_ranges<T>(volume, static_cast<T*>(out));
  });
  detail::row_minmax_access::publish(*this, volume);
}

bool row_minmax::matches(const volume_view& v) const noexcept {
  return rows_ > 0 && v.data == view_.data && v.type == view_.type &&
         v.component == view_.component && v.components == view_.components &&
         v.dims == view_.dims && v.effective_increments() == view_.effective_increments();
}

}  // namespace fleet
