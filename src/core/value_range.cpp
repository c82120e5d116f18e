#include "core/value_range.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "core/scalar_dispatch.h"
#include "fleet/smp.h"

namespace fleet::detail {
namespace {

/// Smallest and largest finite value of one type; lo > hi when there is none.
template <class T>
struct minmax {
  T lo, hi;
  static minmax none() {
    if constexpr (std::is_floating_point_v<T>)
      return {std::numeric_limits<T>::infinity(), -std::numeric_limits<T>::infinity()};
    else
      return {std::numeric_limits<T>::max(), std::numeric_limits<T>::lowest()};
  }
  bool empty() const { return lo > hi; }
};

/// One row of @p n samples @p step values apart. In the sample's own type: an integer row needs
/// no finiteness test and no conversion, so the contiguous loop vectorizes.
template <class T>
void fold_row(const T* row, std::int64_t n, std::int64_t step, minmax<T>& m) {
  T lo = m.lo, hi = m.hi;
  if constexpr (std::is_floating_point_v<T>) {
    constexpr T inf = std::numeric_limits<T>::infinity();
    for (std::int64_t i = 0; i < n; ++i) {
      const T x = row[i * step];
      // NaN fails both comparisons; infinities are not finite.
      const bool finite = x > -inf && x < inf;
      lo = finite && x < lo ? x : lo;
      hi = finite && x > hi ? x : hi;
    }
  } else if (step == 1) {
    for (std::int64_t i = 0; i < n; ++i) {
      lo = std::min(lo, row[i]);
      hi = std::max(hi, row[i]);
    }
  } else {
    for (std::int64_t i = 0; i < n; ++i) {
      lo = std::min(lo, row[i * step]);
      hi = std::max(hi, row[i * step]);
    }
  }
  m.lo = lo;
  m.hi = hi;
}

}  // namespace

std::array<double, 2> value_range(const volume_view& v) {
  const auto inc = v.effective_increments();
  const std::int64_t rows = v.dims[1] * v.dims[2];
  // About 64 K samples a chunk: a task is worth its scheduling, and a small image runs inline.
  const std::int64_t grain = std::max<std::int64_t>(1, (std::int64_t(1) << 16) / v.dims[0]);
  return visit_scalar_type(v.type, [&](auto tag) -> std::array<double, 2> {
    using T = typename decltype(tag)::type;
    const T* base = static_cast<const T*>(v.data) + v.component;
    const minmax<T> m = smp::parallel_reduce(
        0, rows, grain, minmax<T>::none(),
        [&](std::int64_t b, std::int64_t e, minmax<T> acc) {
          for (std::int64_t r = b; r < e; ++r)
            fold_row(base + (r % v.dims[1]) * inc[1] + (r / v.dims[1]) * inc[2], v.dims[0],
                     inc[0], acc);
          return acc;
        },
        [](minmax<T> a, minmax<T> b) {
          return minmax<T>{std::min(a.lo, b.lo), std::max(a.hi, b.hi)};
        });
    if (m.empty()) return {std::nan(""), std::nan("")};
    return {static_cast<double>(m.lo), static_cast<double>(m.hi)};
  });
}

}  // namespace fleet::detail
