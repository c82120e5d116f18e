#include "core/value_range.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/scalar_dispatch.h"

namespace fleet::detail {

std::array<double, 2> value_range(const volume_view& v) {
  const auto inc = v.effective_increments();
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  visit_scalar_type(v.type, [&](auto tag) {
    using T = typename decltype(tag)::type;
    const T* base = static_cast<const T*>(v.data) + v.component;
    for (std::int64_t k = 0; k < v.dims[2]; ++k)
      for (std::int64_t j = 0; j < v.dims[1]; ++j) {
        const T* row = base + j * inc[1] + k * inc[2];
        for (std::int64_t i = 0; i < v.dims[0]; ++i) {
          const double x = static_cast<double>(row[i * inc[0]]);
          if (!std::isfinite(x)) continue;
          lo = std::min(lo, x);
          hi = std::max(hi, x);
        }
      }
  });
  if (lo > hi) return {std::nan(""), std::nan("")};
  return {lo, hi};
}

}  // namespace fleet::detail
