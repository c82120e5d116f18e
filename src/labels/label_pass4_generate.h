// Pass 4 of label_surfaces: for each row of a range, the points of its x-, y- and z-edges (each
// label's at the ids pass 3 gave the row) and the triangles of the row of cells it starts, from
// the cells' labels and cases that pass 2 kept (label_cell_item). A triangle's vertex on an edge
// gets the id of that edge's point: the edge row's first id for the label and axis plus the
// number of the label's crossings before it on that edge row, counted as the cells are walked
// in x. Internal.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <type_traits>

#include "flying_edges/case_tables.h"
#include "labels/label_context.h"

namespace fleet::detail {

/// The gradient of the label values at sample (i, j, k) of row pointer @p p along the index axes,
/// in world units: central differences inside, one-sided ones on the volume's faces.
template <class T>
[[gnu::always_inline]] inline void label_index_gradient(const label_context<T>& c, const T* p,
                                                        std::int64_t i, std::int64_t j,
                                                        std::int64_t k, double gl[3]) {
  const T* s = p + i * c.inc[0];
  if (i > 0 && j > 0 && k > 0 && i + 1 < c.nx && j + 1 < c.ny && k + 1 < c.nz) {
    for (int a = 0; a < 3; ++a) {
      if constexpr (std::is_integral_v<T> && sizeof(T) <= 4)
        // Exact in 64 bits, and so the same double as the difference of the two doubles.
        gl[a] = double(std::int64_t(s[c.inc[a]]) - std::int64_t(s[-c.inc[a]])) * c.geo.inv_h2[a];
      else
        gl[a] = (double(s[c.inc[a]]) - double(s[-c.inc[a]])) * c.geo.inv_h2[a];
    }
    return;
  }
  const std::int64_t idx[3] = {i, j, k}, dims[3] = {c.nx, c.ny, c.nz};
  for (int a = 0; a < 3; ++a) {
    const std::int64_t st = c.inc[a];
    if (idx[a] == 0)
      gl[a] = (double(s[st]) - double(s[0])) * c.geo.inv_h[a];
    else if (idx[a] == dims[a] - 1)
      gl[a] = (double(s[0]) - double(s[-st])) * c.geo.inv_h[a];
    else
      gl[a] = (double(s[st]) - double(s[-st])) * c.geo.inv_h2[a];
  }
}

/// @p gl (along the index axes) turned to world axes by G.
[[gnu::always_inline]] inline void label_world_gradient(const label_geometry& geo,
                                                        const double gl[3], double g[3]) {
  if (geo.diagonal) {
    for (int r = 0; r < 3; ++r) g[r] = geo.G[4 * r] * gl[r];
    return;
  }
  for (int r = 0; r < 3; ++r)
    g[r] = geo.G[3 * r] * gl[0] + geo.G[3 * r + 1] * gl[1] + geo.G[3 * r + 2] * gl[2];
}

/// The gradient of the label values at sample (i, j, k) of row pointer @p p, in world units.
template <class T>
[[gnu::always_inline]] inline void label_gradient(const label_context<T>& c, const T* p,
                                                  std::int64_t i, std::int64_t j, std::int64_t k,
                                                  double g[3]) {
  double gl[3];
  label_index_gradient(c, p, i, j, k, gl);
  label_world_gradient(c.geo, gl, g);
}

/// How many points (or triangles) ahead of its writes pass 4 asks for a label's output lines.
constexpr std::int64_t kWriteAhead = 48;

/// Writes the point of the edge from sample (i, j, k) (on row pointer @p p) one step along
/// @p axis, at its midpoint: as point @p ia of label value @p va (the edge's first end) and as
/// point @p ib of label value @p vb (its second end); an id < 0 is not written (one at least is
/// >= 0). Both points have the same position, normal, gradient and interpolated arrays, computed
/// once.
template <class T>
void label_emit_edge(const label_context<T>& c, std::int64_t ia, T va, std::int64_t ib, T vb,
                     const T* p, std::int64_t i, std::int64_t j, std::int64_t k, int axis) {
  // Scalars, not an array indexed by axis: a store to one element then a read of all three
  // stalls on store forwarding.
  const double x0 = c.geo.base[0] + double(i) + (axis == 0 ? 0.5 : 0.0);
  const double x1 = c.geo.base[1] + double(j) + (axis == 1 ? 0.5 : 0.0);
  const double x2 = c.geo.base[2] + double(k) + (axis == 2 ? 0.5 : 0.0);
  const double* A = c.geo.A;
  float o[3];
  if (c.geo.diagonal) {
    o[0] = static_cast<float>(c.geo.offset[0] + A[0] * x0);
    o[1] = static_cast<float>(c.geo.offset[1] + A[4] * x1);
    o[2] = static_cast<float>(c.geo.offset[2] + A[8] * x2);
  } else {
    for (int r = 0; r < 3; ++r)
      o[r] = static_cast<float>(c.geo.offset[r] + A[3 * r] * x0 + A[3 * r + 1] * x1 +
                                A[3 * r + 2] * x2);
  }
  const std::int64_t ids[2] = {ia, ib};
  for (int s = 0; s < 2; ++s)
    if (ids[s] >= 0) {
      // Each label's points are a stream of their own, too many streams for the hardware
      // prefetcher: ask for the lines a few points ahead of the write.
      __builtin_prefetch(c.out.points + 3 * (ids[s] + kWriteAhead), 1);
      if (c.normals) __builtin_prefetch(c.out.normals + 3 * (ids[s] + kWriteAhead), 1);
      for (int r = 0; r < 3; ++r) c.out.points[3 * ids[s] + r] = o[r];
    }
  if (c.scalars) {
    if (ia >= 0) static_cast<T*>(c.out.scalars)[ia] = va;
    if (ib >= 0) static_cast<T*>(c.out.scalars)[ib] = vb;
  }
  for (std::size_t n = 0; n < c.attributes.size(); ++n) {
    // Interpolated once, into the first point written; the other label's point gets a copy.
    const attribute_binding& ab = c.attributes[n];
    const std::int64_t t0 = i * ab.inc[0] + j * ab.inc[1] + k * ab.inc[2];
    const std::int64_t first = ia >= 0 ? ia : ib;
    ab.interpolate(ab.data, ab.components, t0, t0 + ab.inc[axis], 0.5, c.out.attributes[n], first);
    if (ia >= 0 && ib >= 0) {
      auto* out = static_cast<std::byte*>(c.out.attributes[n]);
      std::memcpy(out + std::size_t(ib) * ab.out_tuple_bytes,
                  out + std::size_t(ia) * ab.out_tuple_bytes, ab.out_tuple_bytes);
    }
  }
  if (c.normals || c.gradients) {
    double g0[3], g1[3], g[3];
    label_gradient(c, p, i, j, k, g0);
    label_gradient(c, axis == 0 ? p : p + c.inc[axis], i + (axis == 0), j + (axis == 1),
                   k + (axis == 2), g1);
    for (int r = 0; r < 3; ++r) g[r] = 0.5 * (g0[r] + g1[r]);
    if (c.gradients)
      for (int s = 0; s < 2; ++s)
        if (ids[s] >= 0)
          for (int r = 0; r < 3; ++r) c.out.gradients[3 * ids[s] + r] = static_cast<float>(g[r]);
    if (c.normals) {
      const double len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
      float nn[3] = {0.0f, 0.0f, 0.0f};
      if (len > 0 && std::isfinite(len))
        for (int r = 0; r < 3; ++r) nn[r] = static_cast<float>(-g[r] / len);
      for (int s = 0; s < 2; ++s)
        if (ids[s] >= 0)
          for (int r = 0; r < 3; ++r) c.out.normals[3 * ids[s] + r] = nn[r];
    }
  }
}

/// A task's per-label counters (kSlots a label), uninitialized: a slot is set from a row's
/// entry before it is read.
struct label_slots {
  explicit label_slots(std::size_t labels)
      : next(new std::int64_t[(labels ? labels : 1) * kSlots]) {}
  std::int64_t* at(std::int32_t l) noexcept { return next.get() + std::size_t(l) * kSlots; }
  std::unique_ptr<std::int64_t[]> next;
};

template <class T>
void label_generate_pair_points(const label_context<T>& c, std::int64_t ra, std::int64_t rb,
                                int axis, std::int64_t j, std::int64_t k, label_slots& sl) {
  const T* a = c.row(ra);
  const T* b = c.row(rb);
  c.for_each_pair_difference(ra, rb, [&](std::int64_t i) {
    const T va = c.at(a, i), vb = c.at(b, i);
    if (va == vb) return;
    const std::int32_t la = c.lookup(va), lb = c.lookup(vb);
    if (la < 0 && lb < 0) return;
    const std::int64_t ia = la >= 0 ? sl.at(la)[kGenX + axis]++ : -1;
    const std::int64_t ib = lb >= 0 ? sl.at(lb)[kGenX + axis]++ : -1;
    label_emit_edge(c, ia, va, ib, vb, a, i, j, k, axis);
  });
}

/// Writes the triangles of a row of cells' items into @p cells, at and advancing the labels'
/// counters in @p sl.
template <class Id>
void label_write_triangles(const label_row_items& items, label_slots& sl, Id* cells) {
  const auto& cases = cube_cases();
  for (std::int64_t it = 0; it < items.n; ++it) {
    const label_cell_item& item = items.at[it];
    const cube_case& cs = cases[item.mask];
    std::int64_t* n = sl.at(item.label);
    const unsigned u = cs.edge_mask;
    auto cut = [u](int e) -> std::int64_t { return (u >> e) & 1u; };
    const std::int64_t id[12] = {n[kQ0x], n[kQ1x], n[kQ2x], n[kQ3x],
                                 n[kQ0y], n[kQ0y] + cut(4), n[kQ2y], n[kQ2y] + cut(6),
                                 n[kQ0z], n[kQ0z] + cut(8), n[kQ1z], n[kQ1z] + cut(10)};
    Id* out = cells + 3 * n[kTri];
    __builtin_prefetch(out + 3 * kWriteAhead, 1);  // as label_emit_edge's points
    const int vertices = 3 * cs.triangles;
    for (int v = 0; v < vertices; ++v) out[v] = static_cast<Id>(id[cs.edges[v]]);
    n[kTri] += cs.triangles;
    n[kQ0x] += cut(0); n[kQ1x] += cut(1); n[kQ2x] += cut(2); n[kQ3x] += cut(3);
    n[kQ0y] += cut(4); n[kQ2y] += cut(6); n[kQ0z] += cut(8); n[kQ1z] += cut(10);
  }
}

template <class T>
void label_generate_rows(const label_context<T>& c, std::int64_t r0, std::int64_t r1,
                         label_slots& sl) {
  const bool ids64 = c.out.cells64 != nullptr;
  const bool gradients = c.normals || c.gradients;
  for (std::int64_t r = r0; r < r1; ++r) {
    if (c.cancelled()) return;
    const std::int64_t j = r % c.ny, k = r / c.ny;
    // A z-edge's far end reads the row two slices on, untouched since pass 2 and read only at
    // the row's changes (too sparse for the hardware prefetcher): ask for it a few rows ahead.
    if (gradients && r + 4 + 2 * c.ny < c.rows()) prefetch_row(c, r + 4 + 2 * c.ny);
    // The row's points.
    for (std::int64_t e = 0; e < c.row_entries[r].n; ++e) {
      const label_row_entry& en = c.row_entries[r].at[e];
      std::int64_t* n = sl.at(en.label);
      n[kGenX] = en.point_base;
      n[kGenY] = en.point_base + en.n[0];
      n[kGenZ] = en.point_base + en.n[0] + en.n[1];
    }
    const T* p = c.row(r);
    c.for_each_x_change(r, [&](std::int64_t i) {
      const T va = c.at(p, i), vb = c.at(p, i + 1);
      const std::int32_t la = c.lookup(va), lb = c.lookup(vb);
      if (la < 0 && lb < 0) return;
      const std::int64_t ia = la >= 0 ? sl.at(la)[kGenX]++ : -1;
      const std::int64_t ib = lb >= 0 ? sl.at(lb)[kGenX]++ : -1;
      label_emit_edge(c, ia, va, ib, vb, p, i, j, k, 0);
    });
    if (j + 1 < c.ny) label_generate_pair_points(c, r, r + 1, 1, j, k, sl);
    if (k + 1 < c.nz) label_generate_pair_points(c, r, r + c.ny, 2, j, k, sl);

    // The triangles of the row of cells (j, k).
    if (j + 1 >= c.ny || k + 1 >= c.nz) continue;
    const std::int64_t rr[4] = {r, r + 1, r + c.ny, r + c.ny + 1};
    for (int m = 0; m < 4; ++m) {
      const label_row_span es = c.row_entries[rr[m]];
      for (std::int64_t e = 0; e < es.n; ++e) {
        const label_row_entry& en = es.at[e];
        std::int64_t* n = sl.at(en.label);
        const std::int64_t x = en.point_base, y = x + en.n[0], z = y + en.n[1];
        switch (m) {
          case 0: n[kQ0x] = x; n[kQ0y] = y; n[kQ0z] = z; n[kTri] = en.tri_base; break;
          case 1: n[kQ1x] = x; n[kQ1z] = z; break;
          case 2: n[kQ2x] = x; n[kQ2y] = y; break;
          default: n[kQ3x] = x; break;
        }
      }
    }
    const label_row_items items = c.cell_items[r];
    if (ids64)
      label_write_triangles(items, sl, c.out.cells64);
    else
      label_write_triangles(items, sl, c.out.cells32);
  }
}

}  // namespace fleet::detail
