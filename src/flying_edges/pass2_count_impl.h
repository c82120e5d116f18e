// Pass 2 of Flying Edges 3D: for each row of cells, combine the four x-rows around it, find the
// cells that the surface cuts, and count their y- and z-edge crossings and triangles
// (LDAV 2015, section 4.2). Internal; included by flying_edges_3d.cpp.
#pragma once

#include <immintrin.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>

#include "flying_edges/bits.h"
#include "flying_edges/fe3d_context.h"

namespace fleet::detail::FLEET_FE_ISA {

/// The cells of row (j, k) that can hold the surface: the union of the four x-rows' trims,
/// widened to the volume's end where the rows disagree on the state of their first (or last)
/// sample, since then every cell up to the first (from the last) crossing is cut by a y- or
/// z-edge.
inline void cell_trim(const row_meta* r[4], std::int64_t edges, std::int64_t& xl,
                      std::int64_t& xr) {
  xl = edges;
  xr = 0;
  for (int q = 0; q < 4; ++q) {
    xl = std::min<std::int64_t>(xl, r[q]->xl);
    xr = std::max<std::int64_t>(xr, r[q]->xr);
  }
  const int s0 = r[0]->first_inside;
  bool left_differs = false, right_differs = false;
  for (int q = 1; q < 4; ++q) {
    left_differs |= ((r[q]->first_inside ^ s0) & 1) != 0;
    right_differs |= ((r[q]->first_inside ^ s0) & 2) != 0;
  }
  if (left_differs) xl = 0;
  if (right_differs) xr = edges;
}

inline int bit(unsigned v, int b) noexcept { return static_cast<int>((v >> b) & 1u); }

/// The four x-rows around a row of cells, and the word-parallel view of them.
struct cell_row_words {
  const std::uint64_t* b[4];
};

/// One word (64 cells) of a row of cells: for each of the four x-rows, the inside flags of the
/// cells' left corners (here) and right corners (right).
struct cell_word {
  std::uint64_t here[4], right[4];

  cell_word(const cell_row_words& rw, std::int64_t w) noexcept {
    for (int q = 0; q < 4; ++q) {
      here[q] = rw.b[q][w];
      right[q] = next_sample(rw.b[q], w);
    }
  }

  /// Cells whose eight corners are not all on one side: the cells the surface cuts.
  std::uint64_t active() const noexcept {
    std::uint64_t all = ~std::uint64_t{0}, any = 0;
    for (int q = 0; q < 4; ++q) {
      all &= here[q] & right[q];
      any |= here[q] | right[q];
    }
    return any & ~all;
  }

  /// Case of cell o: corner bits in VTK's voxel order (x fastest, then y, then z).
  unsigned cell_case(int o) const noexcept {
    unsigned c = 0;
    if (o < 63) [[likely]] {
      // A row's two corners of cell o are its samples o and o + 1, adjacent bits of one word:
      // one shift and mask a row (half the operations of taking them from here and right).
      for (int q = 0; q < 4; ++q) c |= static_cast<unsigned>((here[q] >> o) & 3) << (2 * q);
      return c;
    }
    for (int q = 0; q < 4; ++q)
      c |= static_cast<unsigned>(((here[q] >> o) & 1) | (((right[q] >> o) & 1) << 1)) << (2 * q);
    return c;
  }
};

/// The cases of a word's cells, for words where many cells are cut: one byte per cell.
struct word_cases {
  alignas(32) std::uint8_t c[64];
  unsigned operator[](int o) const noexcept { return c[o]; }
};

#if FLEET_FE_AVX2
/// All 64 cases at once: the eight corner bit-planes transposed into bytes with AVX2 (per 32
/// cells: broadcast a plane, spread byte b to bytes 8b..8b+7, test bit o % 8 of each).
[[gnu::always_inline]] inline void all_cases(const cell_word& cw, word_cases& out) noexcept {
  const __m256i spread = _mm256_setr_epi8(0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1,
                                          2, 2, 2, 2, 2, 2, 2, 2, 3, 3, 3, 3, 3, 3, 3, 3);
  const __m256i select = _mm256_set1_epi64x(static_cast<long long>(0x8040201008040201ULL));
  for (int half = 0; half < 2; ++half) {
    __m256i acc = _mm256_setzero_si256();
    for (int q = 0; q < 4; ++q) {
      const std::uint64_t planes[2] = {cw.here[q], cw.right[q]};
      for (int side = 0; side < 2; ++side) {
        const auto bits = static_cast<int>(static_cast<std::uint32_t>(planes[side] >> (32 * half)));
        const __m256i b = _mm256_shuffle_epi8(_mm256_set1_epi32(bits), spread);
        const __m256i set = _mm256_cmpeq_epi8(_mm256_and_si256(b, select), select);
        acc = _mm256_or_si256(acc, _mm256_and_si256(set, _mm256_set1_epi8(static_cast<char>(1 << (2 * q + side)))));
      }
    }
    _mm256_store_si256(reinterpret_cast<__m256i*>(out.c + 32 * half), acc);
  }
}
#else
[[gnu::always_inline]] inline void all_cases(const cell_word& cw, word_cases& out) noexcept {
  for (int o = 0; o < 64; ++o) out.c[o] = static_cast<std::uint8_t>(cw.cell_case(o));
}
#endif

/// Below this many cut cells in a word, cases are taken one by one; from it, all at once.
inline constexpr int kDenseWord = FLEET_FE_AVX2 ? 6 : 65;

#if FLEET_FE_AVX512
/// A word's cut cells in 64 byte lanes, one lane per cell, without a loop over them: each
/// corner plane adds its bit to the lanes of the cells it is set in, the cut cells' cases are
/// compressed into the row's list in cell order, and their triangle counts are looked up in a
/// 256-entry table (two 128-entry halves, four registers) and summed. (A loop over the cut
/// cells would end at an unpredictable count once a word: a mispredicted branch per word.)
class cut_cell_lanes {
public:
  cut_cell_lanes() noexcept {
    const std::uint8_t* t = triangle_counts().data();
    for (int n = 0; n < 4; ++n) table_[n] = _mm512_load_si512(t + 64 * n);
  }

  /// Appends the cases of the cells in @p act (cut cells of @p cw) at @p listed, which must have
  /// 64 bytes of room (whatever @p act holds), and returns the end of what it appended.
  [[gnu::always_inline]] std::uint8_t* list(const cell_word& cw, std::uint64_t act,
                                            std::uint8_t* listed) noexcept {
    __m512i cs = _mm512_setzero_si512();
    for (int q = 0; q < 4; ++q) {
      // Corner bits are disjoint, so the masked adds are ors.
      const __m512i left = _mm512_set1_epi8(static_cast<char>(1 << (2 * q)));
      const __m512i right = _mm512_set1_epi8(static_cast<char>(2 << (2 * q)));
      cs = _mm512_mask_add_epi8(cs, cw.here[q], cs, left);
      cs = _mm512_mask_add_epi8(cs, cw.right[q], cs, right);
    }
    _mm512_storeu_si512(listed, _mm512_maskz_compress_epi8(act, cs));
    const __m512i low = _mm512_permutex2var_epi8(table_[0], cs, table_[1]);
    const __m512i high = _mm512_permutex2var_epi8(table_[2], cs, table_[3]);
    const __m512i either = _mm512_mask_blend_epi8(_mm512_movepi8_mask(cs), low, high);
    const __m512i tris = _mm512_maskz_mov_epi8(act, either);  // cut cells' counts alone
    sum_ = _mm512_add_epi64(sum_, _mm512_sad_epu8(tris, _mm512_setzero_si512()));
    return listed + std::popcount(act);
  }

  /// The triangles of the cells listed since the last call, and starts counting anew.
  std::int64_t take_triangles() noexcept {
    // Through memory: GCC 12's own headers warn (maybe-uninitialized) on the 512-bit extracts
    // that _mm512_reduce_add_epi64 and the register reductions use.
    alignas(64) std::int64_t lanes[8];
    _mm512_store_si512(lanes, sum_);
    std::int64_t n = 0;
    for (const std::int64_t v : lanes) n += v;
    sum_ = _mm512_setzero_si512();
    return n;
  }

private:
  static const std::array<std::uint8_t, 256>& triangle_counts() noexcept {
    alignas(64) static const std::array<std::uint8_t, 256> t = [] {
      std::array<std::uint8_t, 256> counts{};
      for (int n = 0; n < 256; ++n) counts[n] = cube_cases()[n].triangles;
      return counts;
    }();
    return t;
  }

  __m512i table_[4];
  __m512i sum_ = _mm512_setzero_si512();
};
#endif

/// Pass 2 on rows of cells [cell_row_begin, cell_row_end): writes each cut row's cell trim, its
/// y- and z-crossing counts, its triangle count (c.tri_base) and the list of its cut cells'
/// cases (into @p lists, whose commit() sets c.row_cases).
template <class T>
void pass2_count(fe3d_context<T>& c, std::int64_t cell_row_begin, std::int64_t cell_row_end,
                 case_writer& lists) {
  const std::int64_t edges = c.nx - 1;
#if !FLEET_FE_AVX512
  const auto& cases = cube_cases();
#endif
  const std::int64_t cell_rows_y = c.ny - 1;
  std::int64_t j = cell_row_begin % cell_rows_y, k = cell_row_begin / cell_rows_y;
#if FLEET_FE_AVX512
  cut_cell_lanes lanes;
#endif
  for (std::int64_t cr = cell_row_begin; cr < cell_row_end; ++cr, next_row(j, k, cell_rows_y)) {
    const std::int64_t r0 = c.row_index(j, k), r1 = c.row_index(j + 1, k),
                       r2 = c.row_index(j, k + 1), r3 = c.row_index(j + 1, k + 1);
    // Four rows wholly on the same side: the surface misses this row of cells. (Rows r0, r1 and
    // r2, r3 are neighbours in row_state.)
    std::uint16_t near, far;
    std::memcpy(&near, c.row_state + r0, 2);
    std::memcpy(&far, c.row_state + r2, 2);
    if (near == far && (near == kRowOutside * 0x0101 || near == kRowInside * 0x0101)) continue;
    const row_meta* m[4] = {&c.rows[r0], &c.rows[r1], &c.rows[r2], &c.rows[r3]};
    std::int64_t xl, xr;
    cell_trim(m, edges, xl, xr);
    row_meta& own = c.rows[r0];
    if (xl >= xr) continue;
    own.cell_xl = static_cast<std::int32_t>(xl);
    own.cell_xr = static_cast<std::int32_t>(xr);
    const cell_row_words rw{{c.row_bits(r0), c.row_bits(r1), c.row_bits(r2), c.row_bits(r3)}};
    // y- and z-edges cross where two rows disagree on a sample; outside [xl, xr] they agree.
    std::int64_t tris = 0, y0 = 0, z0 = 0, y2 = 0, z1 = 0;
    const std::int64_t w_end = (xr >> 6) + 1;  // sample xr is the last one that may differ
    const bool face = k == c.nz - 2 || j == c.ny - 2;  // y2 and z1 are wanted there alone
    std::uint8_t* const list = lists.begin_row();
    std::uint8_t* listed = list;
    for (std::int64_t w = xl >> 6; w < w_end; ++w) {
      const std::uint64_t samples = positions_below(w, c.nx);
      const std::uint64_t b0 = rw.b[0][w], b1 = rw.b[1][w], b2 = rw.b[2][w], b3 = rw.b[3][w];
      y0 += std::popcount((b0 ^ b1) & samples);
      z0 += std::popcount((b0 ^ b2) & samples);
      if (face) {
        y2 += std::popcount((b2 ^ b3) & samples);
        z1 += std::popcount((b1 ^ b3) & samples);
      }
      const cell_word cw(rw, w);
      const std::uint64_t act = cw.active() & positions_below(w, edges);
#if FLEET_FE_AVX512
      listed = lanes.list(cw, act, listed);
#else
      if (std::popcount(act) >= kDenseWord) {
        word_cases wc;
        all_cases(cw, wc);
        for (std::uint64_t a = act; a; a &= a - 1) {
          const unsigned cc = wc[std::countr_zero(a)];
          tris += cases[cc].triangles;
          *listed++ = static_cast<std::uint8_t>(cc);
        }
      } else {
        for (std::uint64_t a = act; a; a &= a - 1) {
          const unsigned cc = cw.cell_case(std::countr_zero(a));
          tris += cases[cc].triangles;
          *listed++ = static_cast<std::uint8_t>(cc);
        }
      }
#endif
    }
#if FLEET_FE_AVX512
    tris += lanes.take_triangles();
#endif
    lists.end_row(r0, static_cast<std::uint32_t>(listed - list));
    own.ypts = static_cast<std::int32_t>(y0);
    own.zpts = static_cast<std::int32_t>(z0);
    c.tri_base[r0] = tris;
    // The rows on the volume's +y and +z faces start no row of cells: their y- and z-edges are
    // counted (and later generated) by the row of cells below them, which alone touches them.
    if (k == c.nz - 2) c.rows[r2].ypts = static_cast<std::int32_t>(y2);
    if (j == c.ny - 2) c.rows[r1].zpts = static_cast<std::int32_t>(z1);
  }
}

}  // namespace fleet::detail::FLEET_FE_ISA
