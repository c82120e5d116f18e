// Pass 1 of label_surfaces: classify the x-edges of a range of rows. Each row gets its trim (the
// x-edges where its label changes first and last); when @p present is not null, the values of
// the row's runs are gathered too (sorted and deduplicated per range), for the selections that
// need to know which labels the volume holds. Internal.
#pragma once

#include <algorithm>
#include <vector>

#include "labels/label_context.h"

namespace fleet::detail {

template <class T>
void label_classify_rows(const label_context<T>& c, std::int64_t r0, std::int64_t r1,
                         std::vector<T>* present) {
  const std::int64_t nx = c.nx, step = c.inc[0];
  for (std::int64_t r = r0; r < r1; ++r) {
    const T* p = c.row(r);
    std::int32_t xl = std::int32_t(nx - 1), xr = 0;
    T prev = p[0];
    if (present && prev == prev) present->push_back(prev);
    for (std::int64_t i = 1; i < nx; ++i) {
      const T v = p[i * step];
      if (!(v == prev)) {
        if (xl > i - 1) xl = std::int32_t(i - 1);
        xr = std::int32_t(i);
        if (present && v == v) present->push_back(v);
      }
      prev = v;
    }
    c.trims[r] = {xl, xr};
  }
  if (present) {
    std::sort(present->begin(), present->end());
    present->erase(std::unique(present->begin(), present->end()), present->end());
  }
}

}  // namespace fleet::detail
