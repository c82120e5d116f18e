// Pass 3 of label_surfaces: the first point and triangle id of every (row, label) entry. A
// label's output is its own stretch of the arrays, in row order, so each entry's ids are the
// label's total over the entries before it. Done in a few blocks of rows at once: each block
// sums its entries per label, a serial scan over (label, block) gives each block its start, and
// each block then numbers its own entries. Internal.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "fleet/smp.h"
#include "labels/label_context.h"

namespace fleet::detail {

/// Numbers the entries of every row (@p rows, pass 2's) in place (point_base, tri_base) and
/// returns the per-label prefix sums of points and triangles in @p pts and @p tris (nlabels + 1
/// each). Block b is rows [block_begin[b], block_begin[b + 1]) (blocks + 1 values, increasing,
/// from 0 to the row count).
inline void label_number_entries(const label_row_span* rows,
                                 const std::vector<std::int64_t>& block_begin, std::size_t nlabels,
                                 std::vector<std::int64_t>& pts, std::vector<std::int64_t>& tris) {
  const std::size_t blocks = block_begin.size() - 1;
  // f(entry) over block b's entries, in row order.
  auto for_block = [&](std::size_t b, auto&& f) {
    for (std::int64_t r = block_begin[b]; r < block_begin[b + 1]; ++r)
      for (std::int64_t e = 0; e < rows[r].n; ++e) f(rows[r].at[e]);
  };
  // Per block and label: points and triangles, then the block's first ids.
  std::vector<std::int64_t> bp(blocks * nlabels, 0), bt(blocks * nlabels, 0);
  auto each_block = [&](auto&& f) {
    smp::parallel_for(0, std::int64_t(blocks), 1, [&](std::int64_t b0, std::int64_t b1) {
      for (std::int64_t b = b0; b < b1; ++b) f(std::size_t(b));
    });
  };
  each_block([&](std::size_t b) {
    std::int64_t* p = bp.data() + b * nlabels;
    std::int64_t* t = bt.data() + b * nlabels;
    for_block(b, [&](const label_row_entry& en) {
      p[en.label] += std::int64_t(en.n[0]) + en.n[1] + en.n[2];
      t[en.label] += en.tris;
    });
  });
  pts.assign(nlabels + 1, 0);
  tris.assign(nlabels + 1, 0);
  for (std::size_t l = 0; l < nlabels; ++l) {
    std::int64_t p = pts[l], t = tris[l];  // the label's next ids
    for (std::size_t b = 0; b < blocks; ++b) {
      const std::int64_t np = bp[b * nlabels + l], nt = bt[b * nlabels + l];
      bp[b * nlabels + l] = p;
      bt[b * nlabels + l] = t;
      p += np;
      t += nt;
    }
    pts[l + 1] = p;
    tris[l + 1] = t;
  }
  each_block([&](std::size_t b) {
    std::int64_t* p = bp.data() + b * nlabels;
    std::int64_t* t = bt.data() + b * nlabels;
    for_block(b, [&](label_row_entry& en) {
      en.point_base = p[en.label];
      en.tri_base = t[en.label];
      p[en.label] += std::int64_t(en.n[0]) + en.n[1] + en.n[2];
      t[en.label] += en.tris;
    });
  });
}

}  // namespace fleet::detail
