// Passes 2 and 4 of label_contours_2d: the per-label passes of label_surfaces on an image seen
// as a volume one sample deep (image_as_plane), with rows of pixels instead of rows of cells and
// the marching-squares table: each label's crossings on the row's a- and b-edges, then its
// segments in the row of pixels the row starts. Pass 1 and pass 3 are label_surfaces' own.
// Internal.
#pragma once

#include <cstdint>
#include <vector>

#include "flying_edges/case_tables.h"
#include "labels/label_context.h"
#include "labels/label_pass2_count.h"
#include "labels/label_pass4_generate.h"

namespace fleet::detail {

/// The four corner values of pixel i between rows @p a and @p b (corner c = x + 2y).
template <class T>
inline void load_pixel(const label_context<T>& c, const T* a, const T* b, std::int64_t i, T v[4]) {
  v[0] = c.at(a, i);
  v[1] = c.at(a, i + 1);
  v[2] = c.at(b, i);
  v[3] = c.at(b, i + 1);
}

/// Calls f(label index, case mask) for every requested label among a pixel's corners, unless
/// all four hold one label.
template <class T, class F>
inline void for_each_pixel_label(const label_context<T>& c, const T v[4], F&& f) {
  if (v[0] == v[1] && v[0] == v[2] && v[0] == v[3]) return;
  for (int n = 0; n < 4; ++n) {
    bool seen = false;
    for (int m = 0; m < n && !seen; ++m) seen = v[m] == v[n];
    if (seen) continue;
    const std::int32_t l = c.lookup(v[n]);
    if (l < 0) continue;
    unsigned mask = 0;
    for (int m = n; m < 4; ++m) mask |= unsigned(v[m] == v[n]) << m;
    f(l, mask);
  }
}

/// Pass 2 over rows [r0, r1) of an image: their entries as one list of @p out and
/// c.row_entries, as label_count_rows.
template <class T>
void label_count_rows_2d(const label_context<T>& c, std::int64_t r0, std::int64_t r1,
                         label_counter& acc, block_lists<label_row_entry>& out) {
  const auto& cases = square_cases();
  for (std::int64_t r = r0; r < r1; ++r) {
    if (c.cancelled()) return;
    const T* p = c.row(r);
    c.for_each_x_change(r, [&](std::int64_t i) {
      const std::int32_t la = c.lookup(c.at(p, i)), lb = c.lookup(c.at(p, i + 1));
      if (la >= 0) ++acc.at(la).n[0];
      if (lb >= 0) ++acc.at(lb).n[0];
    });
    if (r + 1 < c.ny) {
      label_count_pair(c, r, r + 1, 1, acc);
      const std::int64_t rr[4] = {r, r + 1, r, r + 1};
      const T* q[4] = {p, c.row(r + 1), p, c.row(r + 1)};
      T v[4];
      c.for_each_mixed_cell(rr, q, [&](std::int64_t i) {
        load_pixel(c, q[0], q[1], i, v);
        for_each_pixel_label(c, v, [&](std::int32_t l, unsigned mask) {
          acc.at(l).tris += cases[mask].segments;
        });
      });
    }
    c.row_entries[r].n = std::int64_t(acc.list.size());
    acc.flush(out);
  }
  point_rows_at(c.row_entries, r0, r1, out.finish());
}

/// Pass 4 over rows [r0, r1) of an image: each label's points of the row (a-edges, then
/// b-edges) and its segments in the row of pixels, at the ids pass 3 gave.
template <class T>
void label_generate_rows_2d(const label_context<T>& c, std::int64_t r0, std::int64_t r1,
                            label_slots& sl) {
  const auto& cases = square_cases();
  const bool ids64 = c.out.cells64 != nullptr;
  for (std::int64_t r = r0; r < r1; ++r) {
    if (c.cancelled()) return;
    for (std::int64_t e = 0; e < c.row_entries[r].n; ++e) {
      const label_row_entry& en = c.row_entries[r].at[e];
      std::int64_t* n = sl.at(en.label);
      n[kGenX] = en.point_base;
      n[kGenY] = en.point_base + en.n[0];
    }
    const T* p = c.row(r);
    c.for_each_x_change(r, [&](std::int64_t i) {
      const T va = c.at(p, i), vb = c.at(p, i + 1);
      const std::int32_t la = c.lookup(va), lb = c.lookup(vb);
      if (la < 0 && lb < 0) return;
      const std::int64_t ia = la >= 0 ? sl.at(la)[kGenX]++ : -1;
      const std::int64_t ib = lb >= 0 ? sl.at(lb)[kGenX]++ : -1;
      label_emit_edge(c, ia, va, ib, vb, p, i, r, 0, 0);
    });
    if (r + 1 >= c.ny) continue;
    label_generate_pair_points(c, r, r + 1, 1, r, 0, sl);

    // The segments of the row of pixels: bottom (row r's a-edges), top (row r + 1's), left and
    // right (row r's b-edges), each label's next id on each, as the pixels are walked in a.
    for (int m = 0; m < 2; ++m)
      for (std::int64_t e = 0; e < c.row_entries[r + m].n; ++e) {
        const label_row_entry& en = c.row_entries[r + m].at[e];
        std::int64_t* n = sl.at(en.label);
        if (m == 0) {
          n[kQ0x] = en.point_base;
          n[kQ0y] = en.point_base + en.n[0];
          n[kTri] = en.tri_base;
        } else {
          n[kQ1x] = en.point_base;
        }
      }
    const std::int64_t rr[4] = {r, r + 1, r, r + 1};
    const T* q[4] = {p, c.row(r + 1), p, c.row(r + 1)};
    T v[4];
    c.for_each_mixed_cell(rr, q, [&](std::int64_t i) {
      load_pixel(c, q[0], q[1], i, v);
      for_each_pixel_label(c, v, [&](std::int32_t l, unsigned mask) {
        std::int64_t* n = sl.at(l);
        const std::int64_t bottom = (mask ^ (mask >> 1)) & 1u, top = ((mask >> 2) ^ (mask >> 3)) & 1u,
                           left = (mask ^ (mask >> 2)) & 1u;
        const std::int64_t ids[4] = {n[kQ0x], n[kQ1x], n[kQ0y], n[kQ0y] + left};
        const square_case& sc = cases[mask];
        for (int s = 0; s < sc.segments; ++s) {
          const std::int64_t sid = n[kTri]++;
          for (int m = 0; m < 2; ++m) {
            const std::int64_t vid = ids[sc.edges[2 * s + m]];
            if (ids64)
              c.out.cells64[2 * sid + m] = vid;
            else
              c.out.cells32[2 * sid + m] = static_cast<std::int32_t>(vid);
          }
        }
        n[kQ0x] += bottom;
        n[kQ1x] += top;
        n[kQ0y] += left;
      });
    });
  }
}

}  // namespace fleet::detail
