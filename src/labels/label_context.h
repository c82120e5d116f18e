// State shared by the passes of label_surfaces for one call. Internal.
#pragma once

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "flying_edges/fe3d_context.h"
#include "fleet/label_surfaces.h"
#include "fleet/mesh.h"
#include "labels/label_lookup.h"

namespace fleet::detail {

/// Per x-row, from pass 1: the x-edges where its label changes (edge i joins samples i and i + 1;
/// a NaN sample changes on both its edges), increasing. Between two changes of a row its samples
/// hold one label, which is what lets passes 2 and 4 skip the runs of cells with one label on all
/// eight corners without reading them.
struct label_row_changes {
  const std::int32_t* at;
  std::int32_t n;
};

/// One (row, label) pair with a surface, from pass 2: the label's crossings on the row's x-, y-
/// and z-edges and its triangles in the row of cells the row starts; pass 3 adds the first ids.
/// The label's points of the row are its x-edge points, then its y-edge ones, then its z-edge
/// ones, each in increasing x.
struct label_row_entry {
  std::int32_t label;
  std::int32_t n[3];
  std::int32_t tris;
  std::int32_t unused;
  std::int64_t point_base;
  std::int64_t tri_base;
};

/// A requested label in a cell with more than one label on its corners, from pass 2 (its case
/// is the mask of the corners holding it): pass 4 writes the label's triangles in that cell from
/// this, without reading the corners again.
struct label_cell_item {
  std::int32_t x;
  std::int32_t label;
  std::uint32_t mask;
};

/// One row's list from pass 2, in its task's block_lists (label_lists.h): its entries, in order
/// of the labels' first crossing (pass 3 numbers them in place), or the items of the row of
/// cells it starts, in increasing x and, in a cell, in the order of the labels' first corners.
template <class T>
struct label_row_list {
  T* at;
  std::int64_t n;
};
using label_row_span = label_row_list<label_row_entry>;
using label_row_items = label_row_list<const label_cell_item>;

/// Points rows [r0, r1) of @p rows, whose counts are set, one after another from @p at (their
/// task's list just finished).
template <class T>
void point_rows_at(label_row_list<T>* rows, std::int64_t r0, std::int64_t r1, T* at) noexcept {
  for (std::int64_t r = r0; r < r1; ++r) {
    rows[r].at = at;
    at += rows[r].n;
  }
}

/// World placement: world = offset + A (base + index); gradients to world by G.
/// The index-to-world map, the contouring core's own (make_grid_geometry).
using label_geometry = grid_geometry;

/// Slots of pass 4's per-label counters (label_context::kSlots of them per label): the next id
/// of the label's points on row r's x-, y- and z-edges as row r's points are written; then, for
/// the row of cells (j, k), the next id on each edge row a cell reads (q0 = (j, k), q1 =
/// (j + 1, k), q2 = (j, k + 1), q3 = (j + 1, k + 1)), and the next triangle id.
enum label_slot : int {
  kGenX = 0, kGenY, kGenZ, kQ0x, kQ0y, kQ0z, kQ1x, kQ1z, kQ2x, kQ2y, kQ3x, kTri, kSlots = 12
};

template <class T>
struct label_context {
  const T* s = nullptr;
  std::int64_t nx = 0, ny = 0, nz = 0;
  std::int64_t inc[3]{};
  label_geometry geo{};
  label_lookup<T> lookup;
  bool normals = false, gradients = false, scalars = false;
  const std::atomic<bool>* cancel = nullptr;

  label_row_changes* changes = nullptr;  // ny * nz
  label_row_span* row_entries = nullptr;  // ny * nz
  label_row_items* cell_items = nullptr;  // ny * nz: the row of cells each row starts
  std::vector<attribute_binding> attributes;  // label_options::interpolate
  mesh_buffers out;

  std::int64_t rows() const noexcept { return ny * nz; }
  const T* row(std::int64_t r) const noexcept { return s + (r % ny) * inc[1] + (r / ny) * inc[2]; }
  T at(const T* row, std::int64_t i) const noexcept { return row[i * inc[0]]; }
  bool cancelled() const noexcept { return cancel && cancel->load(std::memory_order_relaxed); }

  /// Calls f(x) for every x-edge of row @p r whose two samples differ, in increasing x.
  template <class F>
  void for_each_x_change(std::int64_t r, F&& f) const {
    const label_row_changes ch = changes[r];
    for (std::int32_t n = 0; n < ch.n; ++n) f(std::int64_t(ch.at[n]));
  }

  /// Calls f(x) for every x at which rows @p ra and @p rb may differ, in increasing x: the
  /// samples of the runs (stretches with no change in either row) whose first samples differ.
  /// Skips only samples that are equal in both rows.
  template <class F>
  void for_each_pair_difference(std::int64_t ra, std::int64_t rb, F&& f) const {
    const T* a = row(ra);
    const T* b = row(rb);
    const std::int32_t *pa = changes[ra].at, *ea = pa + changes[ra].n;
    const std::int32_t *pb = changes[rb].at, *eb = pb + changes[rb].n;
    for (std::int64_t i = 0;;) {
      // The run [i, last]: both rows keep one value over it.
      std::int64_t last = nx - 1;
      if (pa != ea && *pa < last) last = *pa;
      if (pb != eb && *pb < last) last = *pb;
      if (!(at(a, i) == at(b, i)))
        for (std::int64_t x = i; x <= last; ++x) f(x);
      if (last == nx - 1) return;
      if (pa != ea && *pa == last) ++pa;
      if (pb != eb && *pb == last) ++pb;
      i = last + 1;
    }
  }

  /// Calls f(i) for every cell i of the row of cells between rows @p rr (q0..q3, as
  /// load_corners) that may have more than one label on its corners, in increasing i: the cells
  /// on an x-edge change of any of the four rows, and the runs between those whose four rows
  /// hold different labels. Skips only cells with one label on all eight corners.
  template <class F>
  void for_each_mixed_cell(const std::int64_t rr[4], const T* const q[4], F&& f) const {
    const std::int32_t* p[4];
    const std::int32_t* e[4];
    for (int n = 0; n < 4; ++n) {
      p[n] = changes[rr[n]].at;
      e[n] = p[n] + changes[rr[n]].n;
    }
    const std::int64_t cells = nx - 1;
    for (std::int64_t i = 0;;) {
      std::int64_t next = cells;  // the next cell on a change
      for (int n = 0; n < 4; ++n)
        if (p[n] != e[n] && *p[n] < next) next = *p[n];
      if (i < next) {
        // Cells [i, next): each row holds one value over samples [i, next].
        const T v0 = at(q[0], i);
        if (!(v0 == at(q[1], i) && v0 == at(q[2], i) && v0 == at(q[3], i)))
          for (std::int64_t x = i; x < next; ++x) f(x);
      }
      if (next == cells) return;
      f(next);
      for (int n = 0; n < 4; ++n)
        if (p[n] != e[n] && *p[n] == next) ++p[n];
      i = next + 1;
    }
  }
};

/// Asks for every cache line of row @p r's samples (a hint: no fault, no effect on results).
template <class T>
inline void prefetch_row(const label_context<T>& c, std::int64_t r) {
  const char* p = reinterpret_cast<const char*>(c.row(r));
  const std::int64_t bytes = c.nx * c.inc[0] * std::int64_t(sizeof(T));
  for (std::int64_t b = 0; b < bytes; b += 64) __builtin_prefetch(p + b);
}

/// The eight corner values of cell i between rows q (corner c = x + 2y + 4z). On rows of
/// contiguous samples each row's pair is one load and @p v is written in whole words, so that
/// corners_equal's vector load of it is forwarded from the stores.
template <class T>
inline void load_corners(const label_context<T>& c, const T* const q[4], std::int64_t i, T v[8]) {
  // The words are assembled for little-endian memory.
  if constexpr (std::is_integral_v<T> && sizeof(T) <= 4 &&
                std::endian::native == std::endian::little) {
    if (c.inc[0] == 1) {
      using pair_t = std::conditional_t<sizeof(T) == 1, std::uint16_t,
                                        std::conditional_t<sizeof(T) == 2, std::uint32_t,
                                                           std::uint64_t>>;
      pair_t p[4];
      for (int n = 0; n < 4; ++n) std::memcpy(&p[n], q[n] + i, sizeof(pair_t));
      if constexpr (sizeof(T) == 1) {
        const std::uint64_t w = std::uint64_t(p[0]) | std::uint64_t(p[1]) << 16 |
                                std::uint64_t(p[2]) << 32 | std::uint64_t(p[3]) << 48;
        std::memcpy(v, &w, 8);
      } else if constexpr (sizeof(T) == 2) {
#if defined(__SSE2__)
        const __m128i w = _mm_set_epi64x(
            static_cast<long long>(std::uint64_t(p[2]) | std::uint64_t(p[3]) << 32),
            static_cast<long long>(std::uint64_t(p[0]) | std::uint64_t(p[1]) << 32));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(v), w);
#else
        std::memcpy(v, p, 16);
#endif
      } else {
#if defined(__SSE2__)
        _mm_storeu_si128(reinterpret_cast<__m128i*>(v),
                         _mm_set_epi64x(static_cast<long long>(p[1]), static_cast<long long>(p[0])));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(v + 4),
                         _mm_set_epi64x(static_cast<long long>(p[3]), static_cast<long long>(p[2])));
#else
        std::memcpy(v, p, 32);
#endif
      }
      return;
    }
  }
  const std::int64_t a = i * c.inc[0], b = a + c.inc[0];
  v[0] = q[0][a]; v[1] = q[0][b]; v[2] = q[1][a]; v[3] = q[1][b];
  v[4] = q[2][a]; v[5] = q[2][b]; v[6] = q[3][a]; v[7] = q[3][b];
}

/// Bit m set where corner m of @p v holds @p x (eight compares at once where SSE2 has them).
template <class T>
inline unsigned corners_equal(const T v[8], T x) noexcept {
#if defined(__SSE2__)
  if constexpr (std::is_integral_v<T> && sizeof(T) == 1) {
    const __m128i a = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(v));
    const __m128i e = _mm_cmpeq_epi8(a, _mm_set1_epi8(static_cast<char>(x)));
    return unsigned(_mm_movemask_epi8(e)) & 0xffu;
  } else if constexpr (std::is_integral_v<T> && sizeof(T) == 2) {
    const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(v));
    const __m128i e = _mm_cmpeq_epi16(a, _mm_set1_epi16(static_cast<short>(x)));
    return unsigned(_mm_movemask_epi8(_mm_packs_epi16(e, _mm_setzero_si128())));
  } else if constexpr (std::is_integral_v<T> && sizeof(T) == 4) {
    const __m128i b = _mm_set1_epi32(static_cast<int>(x));
    const __m128i lo = _mm_cmpeq_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(v)), b);
    const __m128i hi =
        _mm_cmpeq_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(v + 4)), b);
    return unsigned(_mm_movemask_ps(_mm_castsi128_ps(lo))) |
           unsigned(_mm_movemask_ps(_mm_castsi128_ps(hi))) << 4;
  } else if constexpr (std::is_same_v<T, float>) {
    const __m128 b = _mm_set1_ps(x);
    return unsigned(_mm_movemask_ps(_mm_cmpeq_ps(_mm_loadu_ps(v), b))) |
           unsigned(_mm_movemask_ps(_mm_cmpeq_ps(_mm_loadu_ps(v + 4), b))) << 4;
  }
#endif
  unsigned m = 0;
  for (int n = 0; n < 8; ++n) m |= unsigned(v[n] == x) << n;
  return m;
}

/// Calls f(label index, case mask) for every requested label among the corners of a cell, in
/// the order of their first corners; nothing for a cell with one label on all eight.
template <class T, class F>
inline void for_each_cell_label(const label_context<T>& c, const T v[8], F&& f) {
  unsigned mask = corners_equal(v, v[0]) | 1u;  // | 1: a NaN equals nothing, itself included
  if (mask == 0xffu) return;
  unsigned left = 0xffu;
  for (int n = 0;;) {
    left &= ~mask;
    const std::int32_t l = c.lookup(v[n]);
    if (l >= 0) f(l, mask);
    if (left == 0) return;
    n = std::countr_zero(left);
    mask = corners_equal(v, v[n]) | (1u << n);
  }
}

}  // namespace fleet::detail
