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

/// Numbers @p entries[0, n) in place (point_base, tri_base) and returns the per-label prefix
/// sums of points and triangles in @p pts and @p tris (nlabels + 1 each). @p block_begin holds
/// the first entry of each block and n last (blocks + 1 values, increasing).
inline void label_number_entries(label_row_entry* entries,
                                 const std::vector<std::int64_t>& block_begin, std::size_t nlabels,
                                 std::vector<std::int64_t>& pts, std::vector<std::int64_t>& tris) {
  const std::size_t blocks = block_begin.size() - 1;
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
    for (std::int64_t e = block_begin[b]; e < block_begin[b + 1]; ++e) {
      const label_row_entry& en = entries[e];
      p[en.label] += std::int64_t(en.n[0]) + en.n[1] + en.n[2];
      t[en.label] += en.tris;
    }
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
    for (std::int64_t e = block_begin[b]; e < block_begin[b + 1]; ++e) {
      label_row_entry& en = entries[e];
      en.point_base = p[en.label];
      en.tri_base = t[en.label];
      p[en.label] += std::int64_t(en.n[0]) + en.n[1] + en.n[2];
      t[en.label] += en.tris;
    }
  });
}

}  // namespace fleet::detail
