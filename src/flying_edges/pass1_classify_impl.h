// Pass 1 of Flying Edges 3D: classify every x-edge of a range of rows and trim each row to the
// span of its crossings (LDAV 2015, section 4.1). Internal; included by flying_edges_3d.cpp.
#pragma once

#include <algorithm>

#include "flying_edges/fe3d_context.h"

namespace fleet::detail {

/// Writes ec[i] = inside(s[i]) | inside(s[i+1]) << 1 for i in [0, n-1) over a contiguous row.
/// Kept free of branches so that the compiler vectorizes it; target_clones adds an AVX2 copy
/// chosen at load time (no -march=native in the build).
template <class T>
__attribute__((target_clones("avx2", "default"))) void classify_contiguous(
    const T* __restrict s, std::int64_t n, T threshold, std::uint8_t* __restrict ec) {
  for (std::int64_t i = 0; i + 1 < n; ++i) {
    const std::uint8_t a = s[i] >= threshold;
    const std::uint8_t b = s[i + 1] >= threshold;
    ec[i] = static_cast<std::uint8_t>(a | (b << 1));
  }
}

/// The first and one-past-last crossing x-edge of a classified row, and their count.
inline void trim_row(const std::uint8_t* ec, std::int64_t edges, row_meta& m) {
  std::int64_t first = edges, last = -1, count = 0;
  // Most rows of a typical volume hold no crossing: find the first quickly, then count.
  std::int64_t i = 0;
  while (i < edges && (ec[i] == 0 || ec[i] == 3)) ++i;
  if (i < edges) {
    first = i;
    for (; i < edges; ++i) {
      const bool crossing = ec[i] == 1 || ec[i] == 2;
      count += crossing;
      last = crossing ? i : last;
    }
  }
  m.xl = static_cast<std::int32_t>(count ? first : edges);
  m.xr = static_cast<std::int32_t>(count ? last + 1 : 0);
  m.xpts = static_cast<std::int32_t>(count);
  m.first_inside = (ec[0] & 1) | (ec[edges - 1] & 2);
}

template <class T>
void pass1_classify(fe3d_context<T>& c, std::int64_t row_begin, std::int64_t row_end) {
  const std::int64_t edges = c.nx - 1;
  for (std::int64_t r = row_begin; r < row_end; ++r) {
    const std::int64_t j = r % c.ny, k = r / c.ny;
    std::uint8_t* ec = c.xcases + r * edges;
    row_meta& m = c.rows[r];
    m.ypts = m.zpts = 0;
    m.cell_xl = m.cell_xr = 0;
    c.tri_base[r] = 0;
    if (c.none_inside) {
      std::fill(ec, ec + edges, std::uint8_t{0});
    } else if (c.inc[0] == 1) {
      classify_contiguous<T>(&c.at(0, j, k), c.nx, c.threshold, ec);
    } else {
      const T* p = &c.at(0, j, k);
      std::uint8_t prev = p[0] >= c.threshold;
      for (std::int64_t i = 0; i < edges; ++i) {
        const std::uint8_t next = p[(i + 1) * c.inc[0]] >= c.threshold;
        ec[i] = static_cast<std::uint8_t>(prev | (next << 1));
        prev = next;
      }
    }
    trim_row(ec, edges, m);
  }
}

}  // namespace fleet::detail
