// Pass 4 of Flying Edges 2D: revisit each row, write the points of its crossed a-edges and, for
// the pixel row above it, of its crossed b-edges and its segments, at the ids pass 3 assigned
// (LDAV 2015, section 4.4, in the plane). Internal.
#pragma once

#include <bit>
#include <cstdint>

#include "flying_edges/bits.h"
#include "flying_edges/case_tables.h"
#include "flying_edges/crossing.h"
#include "flying_edges/fe3d_context.h"
#include "flying_edges/prefetch.h"

namespace fleet::detail::FLEET_FE_ISA {

/// Writes points of an image seen as a volume one sample deep (index (a, b, 0)). Diag: the
/// index-to-world matrix is diagonal, so each coordinate needs one product.
template <class T, bool Diag>
struct fe2d_point_writer {
  const fe3d_context<T>& c;

  void write(std::int64_t id, double qa, double qb) const {
    const grid_geometry& g = c.geo;
    float* x = c.out.points + 3 * id;
    const double q[3] = {g.base[0] + qa, g.base[1] + qb, g.base[2]};
    if constexpr (Diag) {
      x[0] = static_cast<float>(g.offset[0] + g.A[0] * q[0]);
      x[1] = static_cast<float>(g.offset[1] + g.A[4] * q[1]);
      x[2] = static_cast<float>(g.offset[2] + g.A[8] * q[2]);
    } else {
      for (int r = 0; r < 3; ++r)
        x[r] = static_cast<float>(g.offset[r] + g.A[3 * r] * q[0] + g.A[3 * r + 1] * q[1] +
                                  g.A[3 * r + 2] * q[2]);
    }
    if (c.out.scalars) static_cast<T*>(c.out.scalars)[id] = static_cast<T>(c.value);
  }
};

/// Writes segments' connectivity, 32- or 64-bit.
template <class Id>
inline void put_segment(Id* out, std::int64_t seg, std::int64_t p, std::int64_t q) {
  out[2 * seg] = static_cast<Id>(p);
  out[2 * seg + 1] = static_cast<Id>(q);
}

/// Asks for the cache lines of row @p r that this pass will read: where its a-edges are crossed
/// and where the b-edges to the rows above and below are. Contours touch a row so sparsely (a
/// line here and there) that the hardware prefetcher does not see them coming; issued a row
/// ahead, a row's misses overlap instead of waiting in turn.
template <class T>
void prefetch_row(const fe3d_context<T>& c, std::int64_t r) {
  if (r >= c.ny) return;
  const std::int64_t na = c.nx, words = (na + 63) / 64;
  const std::uint64_t* b = c.row_bits(r);
  const std::uint64_t* below = r > 0 ? c.row_bits(r - 1) : b;
  const std::uint64_t* above = r + 1 < c.ny ? c.row_bits(r + 1) : b;
  const row_meta& m = c.rows[r];
  const row_meta& mb = r > 0 ? c.rows[r - 1] : m;
  std::int64_t w0 = std::min<std::int64_t>(m.xl, std::min(m.cell_xl, mb.cell_xl)) >> 6;
  const T* p = c.s + r * c.inc[1];
  const char* last = nullptr;
  for (std::int64_t w = w0; w < words; ++w) {
    std::uint64_t x = (b[w] ^ next_sample(b, w)) | (b[w] ^ below[w]) | (b[w] ^ above[w]);
    while (x) {
      const char* line = reinterpret_cast<const char*>(
          reinterpret_cast<std::uintptr_t>(p + (w * 64 + std::countr_zero(x)) * c.inc[0]) &
          ~std::uintptr_t{63});
      if (line != last) prefetch_line(line);
      last = line;
      x &= x - 1;
    }
  }
}

template <class T, bool Diag, class Id>
void fe2d_generate_rows(const fe3d_context<T>& c, std::int64_t row_begin, std::int64_t row_end,
                        Id* cells) {
  const fe2d_point_writer<T, Diag> pw{c};
  const auto& cases = square_cases();
  const std::int64_t na = c.nx, nb = c.ny, edges = na - 1;
  const std::int64_t words = (na + 63) / 64;
  const std::int64_t inc_a = c.inc[0], inc_b = c.inc[1];
  prefetch_row(c, row_begin + 1);
  for (std::int64_t j = row_begin; j < row_end; ++j) {
    prefetch_row(c, j + 2);
    const row_meta& m0 = c.rows[j];
    const std::uint64_t* b0 = c.row_bits(j);
    const T* p = c.s + j * inc_b;
    const std::int64_t first_id = c.point_offset + c.point_base[j];

    // Points on the a-edges of row j (every row, the last one included).
    if (m0.xpts) {
      std::int64_t id = first_id;
      for (std::int64_t w = m0.xl >> 6; w < words; ++w) {
        std::uint64_t x = (b0[w] ^ next_sample(b0, w)) & positions_below(w, edges);
        while (x) {
          const std::int64_t i = w * 64 + std::countr_zero(x);
          const double t = crossing_t(c.value, static_cast<double>(p[i * inc_a]),
                                      static_cast<double>(p[(i + 1) * inc_a]));
          pw.write(id++, static_cast<double>(i) + t, static_cast<double>(j));
          x &= x - 1;
        }
        if (id == first_id + m0.xpts) break;
      }
    }
    if (j == nb - 1 || m0.cell_xl >= m0.cell_xr) continue;

    // Points on the b-edges between rows j and j + 1.
    const std::uint64_t* b1 = c.row_bits(j + 1);
    const std::int64_t w_begin = m0.cell_xl >> 6;
    const std::int64_t w_end = (std::int64_t{m0.cell_xr} >> 6) + 1 < words
                                   ? (std::int64_t{m0.cell_xr} >> 6) + 1
                                   : words;
    const std::int64_t first_b = first_id + m0.xpts;
    if (m0.ypts) {
      std::int64_t id = first_b;
      for (std::int64_t w = w_begin; w < w_end; ++w) {
        std::uint64_t y = b0[w] ^ b1[w];
        while (y) {
          const std::int64_t i = w * 64 + std::countr_zero(y);
          const T* q = p + i * inc_a;
          const double t =
              crossing_t(c.value, static_cast<double>(q[0]), static_cast<double>(q[inc_b]));
          pw.write(id++, static_cast<double>(i), static_cast<double>(j) + t);
          y &= y - 1;
        }
      }
    }

    // Segments of the pixels between rows j and j + 1. Pixels are visited in order and every
    // crossed edge belongs to a visited pixel, so running counters give each edge its point id:
    // ids[] holds the current pixel's bottom, top, left and right edge points.
    std::int64_t bottom = first_id, top = c.point_offset + c.point_base[j + 1], left = first_b;
    std::int64_t seg = c.tri_offset + c.tri_base[j];
    for (std::int64_t w = w_begin; w < w_end; ++w) {
      const std::uint64_t lo0 = b0[w], hi0 = next_sample(b0, w);
      const std::uint64_t lo1 = b1[w], hi1 = next_sample(b1, w);
      std::uint64_t active = ((lo0 ^ hi0) | (lo0 ^ lo1) | (lo0 ^ hi1)) & positions_below(w, edges);
      while (active) {
        const int k = std::countr_zero(active);
        const unsigned pixel = static_cast<unsigned>(((lo0 >> k) & 1) | (((hi0 >> k) & 1) << 1) |
                                                     (((lo1 >> k) & 1) << 2) |
                                                     (((hi1 >> k) & 1) << 3));
        const unsigned cross_bottom = (pixel ^ (pixel >> 1)) & 1;
        const unsigned cross_top = ((pixel >> 2) ^ (pixel >> 3)) & 1;
        const unsigned cross_left = (pixel ^ (pixel >> 2)) & 1;
        const std::int64_t ids[4] = {bottom, top, left, left + cross_left};
        const square_case& sc = cases[pixel];
        put_segment(cells, seg, ids[sc.edges[0]], ids[sc.edges[1]]);
        if (sc.segments == 2) put_segment(cells, seg + 1, ids[sc.edges[2]], ids[sc.edges[3]]);
        seg += sc.segments;
        bottom += cross_bottom;
        top += cross_top;
        left += cross_left;
        active &= active - 1;
      }
    }
  }
}

/// Pass 4 over rows [row_begin, row_end) for the current contour value.
template <class T>
void fe2d_pass4_generate(const fe3d_context<T>& c, std::int64_t row_begin,
                         std::int64_t row_end) {
  if (c.geo.diagonal) {
    if (c.out.cells64) fe2d_generate_rows<T, true>(c, row_begin, row_end, c.out.cells64);
    else fe2d_generate_rows<T, true>(c, row_begin, row_end, c.out.cells32);
  } else {
    if (c.out.cells64) fe2d_generate_rows<T, false>(c, row_begin, row_end, c.out.cells64);
    else fe2d_generate_rows<T, false>(c, row_begin, row_end, c.out.cells32);
  }
}

}  // namespace fleet::detail::FLEET_FE_ISA
