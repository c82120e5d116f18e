// Pass 1 of Flying Edges 3D: classify every sample of a range of x-rows against the contour value
// and trim each row to the span of its crossing x-edges (LDAV 2015, section 4.1).
//
// Where the paper stores a two-bit case per x-edge, Fleet stores one inside bit per sample: the
// x-edge case is bits i and i+1, a crossing is a set bit of  row ^ (row >> 1),  and pass 2 and 4
// can find the cells that hold the surface 64 at a time. The scratch is 1/8 of a byte per sample.
// Internal; included by flying_edges_3d.cpp.
#pragma once

#include <algorithm>
#include <bit>

#include "fleet/smp.h"
#include "flying_edges/bits.h"
#include "flying_edges/classify_word_impl.h"
#include "flying_edges/fe3d_context.h"
#include "flying_edges/prefetch.h"
#include "flying_edges/row_minmax_access.h"

namespace fleet::detail::FLEET_FE_ISA {

/// Crossings of a classified row: count, first and one-past-last crossing x-edge.
inline void trim_row(const std::uint64_t* row, std::int64_t words, std::int64_t edges,
                     row_meta& m) {
  std::int64_t count = 0, first = -1, last = -1;
  for (std::int64_t w = 0; w < words; ++w) {
    const std::uint64_t x = (row[w] ^ next_sample(row, w)) & positions_below(w, edges);
    if (!x) continue;
    count += std::popcount(x);
    if (first < 0) first = w * 64 + std::countr_zero(x);
    last = w * 64 + 63 - std::countl_zero(x);
  }
  m.xl = static_cast<std::int32_t>(count ? first : edges);
  m.xr = static_cast<std::int32_t>(count ? last + 1 : 0);
  m.xpts = static_cast<std::int32_t>(count);
  const std::int64_t lastsample = edges;  // nx - 1
  m.first_inside = static_cast<std::int32_t>((row[0] & 1) |
                                             (((row[lastsample >> 6] >> (lastsample & 63)) & 1) << 1));
}

/// Asks for the samples of row @p r that pass 1 will read: those of the 64-sample segments its
/// ranges do not decide. Skipped segments break the stream that the hardware prefetcher
/// follows, so without these requests each segment read after a gap waits for memory.
/// @pre c.ranges is set, samples are contiguous along x, and r = c.row_index(j, k) is a row of
/// the volume.
template <class T>
void prefetch_undecided(const fe3d_context<T>& c, std::int64_t r, std::int64_t j, std::int64_t k,
                        std::int64_t words) {
  const T* rr = c.ranges + r * c.range_stride;
  if (c.none_inside || rr[1] < c.threshold || rr[0] >= c.threshold) return;  // not read at all
  const char* p = reinterpret_cast<const char*>(&c.at(0, j, k));
  constexpr std::int64_t segment = 64 * static_cast<std::int64_t>(sizeof(T));  // bytes
  const std::int64_t row_bytes = c.nx * static_cast<std::int64_t>(sizeof(T));
  for (std::int64_t w = 0; w < words; ++w) {
    const T* wr = rr + 2 + 2 * w;
    if (wr[1] < c.threshold || wr[0] >= c.threshold) continue;
    const std::int64_t end = std::min(row_bytes, segment * (w + 1));
    for (std::int64_t b = segment * w; b < end; b += 64) prefetch_line(p + b);
    prefetch_line(p + end - 1);  // a row need not start on a line
  }
}

/// Row ranges (row_minmax's layout, at @p ro) of the @p nx samples from @p p, @p sx apart: each
/// 64-sample segment's, then the row's.
template <class T>
void row_ranges(const T* p, std::int64_t sx, std::int64_t nx, T* ro) {
  const std::int64_t words = (nx + 63) / 64;
  for (std::int64_t w = 0; w < words; ++w) {
    alignas(64) T block[64];
    segment_range<T>(contiguous_segment(p, sx, nx, w, block),
                     std::min<std::int64_t>(64, nx - 64 * w), ro[2 + 2 * w], ro[3 + 2 * w]);
  }
  row_range_from_segments(ro, words);
}

/// Classifies rows [row_begin, row_end); returns how many of them were classified from the
/// row ranges alone (c.ranges), without reading their samples.
template <class T>
std::int64_t pass1_classify(fe3d_context<T>& c, std::int64_t row_begin, std::int64_t row_end) {
  const std::int64_t nx = c.nx, edges = nx - 1;
  const std::int64_t words = (nx + 63) / 64;
  std::int64_t skipped = 0;
  // Rows ahead that prefetch_undecided asks for (this task's own rows only): a 256-sample row
  // takes about 30 ns to classify, a miss to memory several times that.
  constexpr std::int64_t kAhead = 4;
  const bool prefetch = c.ranges && c.inc[0] == 1;
  // (j, k) of row r, and (ja, ka) of row r + kAhead, step with r (a division per row showed in
  // the passes' profiles).
  std::int64_t j = row_begin % c.ny, k = row_begin / c.ny;
  std::int64_t ja = j, ka = k;
  if (prefetch)
    for (std::int64_t r = row_begin; r < std::min(row_begin + kAhead, row_end); ++r) {
      prefetch_undecided(c, r, ja, ka, words);
      next_row(ja, ka, c.ny);
    }
  for (std::int64_t r = row_begin; r < row_end; ++r, next_row(j, k, c.ny)) {
    if (prefetch && r + kAhead < row_end) {
      prefetch_undecided(c, r + kAhead, ja, ka, words);
      next_row(ja, ka, c.ny);
    }
    std::uint64_t* row = c.inside_bits + r * c.row_words;
    row_meta& m = c.rows[r];
    m.ypts = m.zpts = 0;
    m.cell_xl = m.cell_xr = 0;
    c.tri_base[r] = 0;
    // A row whose largest sample is below the threshold is all outside, one whose smallest
    // sample reaches it all inside (row_minmax makes a NaN-holding row's minimum -infinity, so
    // such a row never takes the second branch; NaN is never inside). The same holds for each
    // 64-sample segment of a row that the surface crosses: segments far from it are not read.
    const T* rr = c.ranges ? c.ranges + r * c.range_stride : nullptr;
    const bool all_out = c.none_inside || (rr && rr[1] < c.threshold);
    const bool all_in = !all_out && rr && rr[0] >= c.threshold;
    const T* p = &c.at(0, j, k);
    const std::int64_t sx = c.inc[0];
    // Building the row ranges (c.ranges_out; c.ranges is then null): every segment is read.
    T* const ro = c.ranges_out ? c.ranges_out + r * c.range_stride : nullptr;
    if (all_out || all_in) {
      if (all_out) {
        std::fill(row, row + c.row_words, std::uint64_t{0});
        skipped += rr != nullptr;
        // No value of T reaches the threshold: the row is read for its ranges alone.
        if (ro) row_ranges(p, sx, nx, ro);
      } else {
        for (std::int64_t w = 0; w < words; ++w) row[w] = low_bits(nx - 64 * w);
        row[words] = 0;
        ++skipped;
      }
      // What trim_row would find in a row wholly on one side.
      m.xl = static_cast<std::int32_t>(edges);
      m.xr = m.xpts = 0;
      m.first_inside = all_in ? 3 : 0;
      c.row_state[r] = all_in ? kRowInside : kRowOutside;
      continue;
    } else {
      for (std::int64_t w = 0; w < words; ++w) {
        const std::int64_t n = std::min<std::int64_t>(64, nx - 64 * w);
        if (rr) {
          const T* wr = rr + 2 + 2 * w;
          if (wr[1] < c.threshold) {
            row[w] = 0;
            continue;
          }
          if (wr[0] >= c.threshold) {
            row[w] = low_bits(n);
            continue;
          }
        }
        alignas(64) T block[64];
        const T* q = contiguous_segment(p, sx, nx, w, block);  // tail masked off by inside_word
        row[w] = inside_word<T>(q, n, c.threshold);
        if (ro) segment_range<T>(q, n, ro[2 + 2 * w], ro[3 + 2 * w]);
      }
      if (ro) row_range_from_segments(ro, words);
    }
    row[words] = 0;
    trim_row(row, words, edges, m);
    c.row_state[r] = m.xpts ? kRowMixed : static_cast<std::uint8_t>(row[0] & 1);
  }
  return skipped;
}

/// row_minmax's ranges of @p v into @p out (its layout), on the SMP layer: the same segment
/// loops as pass 1's fused build, for a volume read for its ranges alone.
template <class T>
void compute_row_ranges(const volume_view& v, T* out) {
  const T* s = static_cast<const T*>(v.data) + v.component;
  const auto inc = v.effective_increments();
  const std::int64_t nx = v.dims[0], ny = v.dims[1], rows = v.dims[1] * v.dims[2];
  const std::int64_t stride = row_minmax_access::stride(nx);
  const std::int64_t grain = std::max<std::int64_t>(1, 65536 / nx);
  smp::parallel_for(0, rows, grain, [&](std::int64_t b, std::int64_t e) {
    for (std::int64_t r = b; r < e; ++r) {
      row_ranges(s + (r % ny) * inc[1] + (r / ny) * inc[2], inc[0], nx, out + r * stride);
    }
  });
}

}  // namespace fleet::detail::FLEET_FE_ISA
