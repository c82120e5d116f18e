// State shared by the passes of label_surfaces for one call. Internal.
#pragma once

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <vector>

#include "fleet/label_surfaces.h"
#include "fleet/mesh.h"
#include "labels/label_lookup.h"

namespace fleet::detail {

/// Per x-row, from pass 1: the x-edges [xl, xr) hold every label change of the row (xl = nx - 1,
/// xr = 0 for a row of one label).
struct label_row_trim {
  std::int32_t xl, xr;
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

/// World placement: world = offset + A (base + index); gradients to world by G.
struct label_geometry {
  double A[9], offset[3], base[3], G[9], inv_h[3], inv_h2[3];
};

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

  label_row_trim* trims = nullptr;   // ny * nz
  std::int64_t* row_first = nullptr;  // ny * nz + 1: entries of row r are [row_first[r], row_first[r+1])
  label_row_entry* entries = nullptr;
  mesh_buffers out;

  std::int64_t rows() const noexcept { return ny * nz; }
  const T* row(std::int64_t r) const noexcept { return s + (r % ny) * inc[1] + (r / ny) * inc[2]; }
  T at(const T* row, std::int64_t i) const noexcept { return row[i * inc[0]]; }
  bool cancelled() const noexcept { return cancel && cancel->load(std::memory_order_relaxed); }

  /// The x positions [lo, hi) outside which rows @p a and @p b (with trims ta, tb) hold the
  /// same values, so that the edges from one to the other between them can change label only
  /// there.
  void pair_range(const T* a, const T* b, label_row_trim ta, label_row_trim tb, std::int64_t& lo,
                  std::int64_t& hi) const noexcept {
    lo = at(a, 0) == at(b, 0) ? std::min(ta.xl, tb.xl) : 0;
    hi = at(a, nx - 1) == at(b, nx - 1) ? std::int64_t(std::max(ta.xr, tb.xr)) + 1 : nx;
    if (hi > nx) hi = nx;
  }

  /// The cells [cl, cr) of the row of cells between rows @p q (q0..q3) outside which every
  /// cell has one label on all eight corners.
  void cell_range(const T* const q[4], const label_row_trim t[4], std::int64_t& cl,
                  std::int64_t& cr) const noexcept {
    const T l0 = at(q[0], 0), r0 = at(q[0], nx - 1);
    bool left = true, right = true;
    std::int64_t xl = t[0].xl, xr = t[0].xr;
    for (int n = 1; n < 4; ++n) {
      left = left && at(q[n], 0) == l0;
      right = right && at(q[n], nx - 1) == r0;
      xl = std::min<std::int64_t>(xl, t[n].xl);
      xr = std::max<std::int64_t>(xr, t[n].xr);
    }
    left = left && l0 == l0;  // a NaN row start is never "the same label"
    right = right && r0 == r0;
    cl = left ? xl : 0;
    cr = right ? xr : nx - 1;
  }
};

/// The eight corner values of cell i between rows q (corner c = x + 2y + 4z).
template <class T>
inline void load_corners(const label_context<T>& c, const T* const q[4], std::int64_t i, T v[8]) {
  const std::int64_t a = i * c.inc[0], b = a + c.inc[0];
  v[0] = q[0][a]; v[1] = q[0][b]; v[2] = q[1][a]; v[3] = q[1][b];
  v[4] = q[2][a]; v[5] = q[2][b]; v[6] = q[3][a]; v[7] = q[3][b];
}

template <class T>
inline bool all_equal(const T v[8]) {
  return v[0] == v[1] && v[0] == v[2] && v[0] == v[3] && v[0] == v[4] && v[0] == v[5] &&
         v[0] == v[6] && v[0] == v[7];
}

/// Calls f(label index, case mask) for every requested label among the corners of a cell that
/// does not have one label on all eight.
template <class T, class F>
inline void for_each_cell_label(const label_context<T>& c, const T v[8], F&& f) {
  for (int n = 0; n < 8; ++n) {
    bool seen = false;
    for (int m = 0; m < n && !seen; ++m) seen = v[m] == v[n];
    if (seen) continue;
    const std::int32_t l = c.lookup(v[n]);
    if (l < 0) continue;
    unsigned mask = 0;
    for (int m = n; m < 8; ++m) mask |= unsigned(v[m] == v[n]) << m;
    f(l, mask);
  }
}

}  // namespace fleet::detail
