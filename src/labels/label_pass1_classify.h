// Pass 1 of label_surfaces: classify the x-edges of a range of rows. Each row gets the list of
// its x-edges where the label changes (label_row_changes), appended to the range's own buffer;
// when @p present is not null, the values of the row's runs are gathered too (sorted and
// deduplicated per range), for the selections that need to know which labels the volume holds.
// Internal.
#pragma once

#include <algorithm>
#include <vector>

#include "labels/label_context.h"

namespace fleet::detail {

/// Rows [r0, r1): their changes into @p buffer (cleared first; the rows point into it, so it
/// must not change until pass 4 is done).
template <class T>
void label_classify_rows(const label_context<T>& c, std::int64_t r0, std::int64_t r1,
                         std::vector<std::int32_t>& buffer, std::vector<T>* present) {
  const std::int64_t nx = c.nx, step = c.inc[0];
  buffer.clear();
  for (std::int64_t r = r0; r < r1; ++r) {
    const T* p = c.row(r);
    const std::size_t first = buffer.size();
    T prev = p[0];
    if (present && prev == prev && (present->empty() || !(present->back() == prev)))
      present->push_back(prev);
    for (std::int64_t i = 1; i < nx; ++i) {
      const T v = p[i * step];
      if (!(v == prev)) {
        buffer.push_back(std::int32_t(i - 1));
        // A row's runs often alternate between two labels: keep the sort short.
        const std::size_t m = present ? present->size() : 0;
        if (present && v == v && !(m > 0 && (*present)[m - 1] == v) &&
            !(m > 1 && (*present)[m - 2] == v))
          present->push_back(v);
      }
      prev = v;
    }
    c.changes[r].n = std::int32_t(buffer.size() - first);
  }
  // The buffer has stopped growing: the rows may point into it now.
  const std::int32_t* at = buffer.data();
  for (std::int64_t r = r0; r < r1; ++r) {
    c.changes[r].at = at;
    at += c.changes[r].n;
  }
  if (present) {
    std::sort(present->begin(), present->end());
    present->erase(std::unique(present->begin(), present->end()), present->end());
  }
}

}  // namespace fleet::detail
