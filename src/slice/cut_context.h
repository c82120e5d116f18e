// State shared by the passes of the plane cut (fleet/plane_cut.h), and the small exact
// functions they all use: a row's classification, the crossed edges between two rows, a cell's
// case. Internal.
//
// Rows are stored compactly: x-row slice k keeps only the rows j in [j0, j1) of its band (the
// rows that bound a row of cells the plane can reach), at compact index first + j - j0; rows of
// cells the same way, per slice of cells.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <vector>

#include "fleet/flying_edges.h"  // fleet::cancelled
#include "fleet/mesh.h"
#include "fleet/plane_cut.h"
#include "fleet/smp.h"
#include "flying_edges/case_tables.h"

namespace fleet::detail::slice {

/// The plane in the view's index space (index 0 = the view's first sample):
/// d(x) = N . (x - C), evaluated term by term as vtkPlane::Evaluate does.
struct index_plane {
  double N[3];
  double C[3];
  double eval(double x, double y, double z) const noexcept {
    return N[0] * (x - C[0]) + N[1] * (y - C[1]) + N[2] * (z - C[2]);
  }
};

/// Rows [j0, j1) of one slice, the first of them at compact index `first`.
struct band {
  std::int64_t j0 = 0, j1 = 0, first = 0;
  bool holds(std::int64_t j) const noexcept { return j >= j0 && j < j1; }
};

/// One x-row's classification: samples [0, m] are on side `cl` (1 = above, d >= 0), samples
/// (m, nx) on the other; m = nx - 1 when the whole row is on one side. The row's x-edge (m, m+1)
/// is crossed exactly when m < nx - 1. `zoff` (pass 2) is the row's point count before its
/// z-edge points (its x-point and y-edge points).
struct row_class {
  std::int32_t m;
  std::uint8_t cl;
  std::int32_t zoff;
};

inline int side(const row_class& r, std::int64_t i) noexcept { return i <= r.m ? r.cl : r.cl ^ 1; }

/// The samples i where two rows' sides differ (the crossed y- or z-edges between them), as at
/// most two intervals [a0, a1) and [b0, b1), a1 <= b0, and the rank of one of them.
struct edge_set {
  std::int64_t a0, a1, b0, b1;
  std::int64_t count() const noexcept { return (a1 - a0) + (b1 - b0); }
  std::int64_t rank(std::int64_t i) const noexcept { return i < a1 ? i - a0 : (a1 - a0) + i - b0; }
};

/// Each row is a step function with one step (after m): on [0, min m] the sides are the two
/// first sides, between the steps one row has switched, past both both have.
inline edge_set crossed(const row_class& a, const row_class& b, std::int64_t nx) noexcept {
  const std::int64_t lo = std::min(a.m, b.m), hi = std::max(a.m, b.m);
  if (a.cl != b.cl) return {0, lo + 1, hi + 1, nx};
  return {lo + 1, hi + 1, hi + 1, hi + 1};
}

/// The cells [xl, xr) of a row of cells between rows q[0..3] ((j,k), (j+1,k), (j,k+1),
/// (j+1,k+1)) that can be cut. Left of every step the rows have their first sides, right of
/// every step the crossed rows have switched (the others never do): only the span between the
/// steps can be cut, and a side beyond them only if the rows' sides there differ (the plane then
/// runs between the rows, nearly along x, and cuts every cell of that side).
inline void cell_trim(const row_class* const q[4], std::int64_t nx, std::int64_t& xl,
                      std::int64_t& xr) noexcept {
  std::int64_t lo = nx - 1, hi = -1;
  int left[4], right[4];
  for (int n = 0; n < 4; ++n) {
    const bool crosses = q[n]->m < nx - 1;
    left[n] = q[n]->cl;
    right[n] = crosses ? q[n]->cl ^ 1 : q[n]->cl;
    if (crosses) {
      lo = std::min<std::int64_t>(lo, q[n]->m);
      hi = std::max<std::int64_t>(hi, q[n]->m);
    }
  }
  const bool left_same = left[0] == left[1] && left[1] == left[2] && left[2] == left[3];
  const bool right_same = right[0] == right[1] && right[1] == right[2] && right[2] == right[3];
  xl = left_same ? lo : 0;
  xr = right_same ? std::min(hi + 1, nx - 1) : nx - 1;
  if (xr < xl) xr = xl;
}

/// The marching-cubes case of cell i (case_tables.h numbering: corner c at (c & 1, (c >> 1) & 1,
/// (c >> 2) & 1), bit set when above).
inline unsigned cell_case(const row_class* const q[4], std::int64_t i) noexcept {
  unsigned c = 0;
  for (int n = 0; n < 4; ++n)
    c |= unsigned(side(*q[n], i) | side(*q[n], i + 1) << 1) << (2 * n);
  return c;
}

/// Everything the passes share.
struct cut_context {
  std::int64_t nx = 0, ny = 0, nz = 0;
  index_plane plane{};
  const plane_cut_options* opt = nullptr;
  /// The marching-cubes cases in the cut's axis order, VTK's triangles of the view's corners
  /// (cut_cases.h), reversed when the options ask.
  const std::array<cube_case, 256>* cases = nullptr;
  /// Per x-row slice k (nz of them) and per slice of cells k (nz - 1).
  band* xbands = nullptr;
  band* cbands = nullptr;
  std::int64_t x_rows = 0, cell_rows = 0;
  row_class* rows = nullptr;         // x_rows
  std::int64_t* point_base = nullptr;  // x_rows: point count, then first id
  std::int64_t* tri_base = nullptr;    // cell_rows: triangle count, then first id
  /// About how many cells of a row of cells the plane can cut (and how many edges of an x-row
  /// it crosses): 2 + (|N_y| + |N_z|) / |N_x| in index space, at most nx - 1 (a plane parallel
  /// to x). The passes size their tasks by it (row_span()).
  std::int64_t span = 1;

  /// Compact index of x-row (j, k), or -1 when it is outside its slice's band.
  std::int64_t row_at(std::int64_t j, std::int64_t k) const noexcept {
    const band& b = xbands[k];
    return b.holds(j) ? b.first + (j - b.j0) : -1;
  }
};

/// The work estimate of cut_context::span for plane @p P over rows of @p nx samples.
inline std::int64_t row_span(const index_plane& P, std::int64_t nx) noexcept {
  const std::int64_t whole = std::max<std::int64_t>(nx - 1, 1);
  const double ax = std::abs(P.N[0]);
  if (ax == 0.0) return whole;
  const double s = 2.0 + (std::abs(P.N[1]) + std::abs(P.N[2])) / ax;
  return s < double(whole) ? static_cast<std::int64_t>(s) : whole;
}

/// Rows per task for a pass doing about @p work units (cells or points) per task, at most
/// @p cap rows: an axis-aligned plane puts a whole row of cells in each of a few rows, and a
/// fixed row count would leave it all to one task.
inline std::int64_t rows_per_task(const cut_context& c, std::int64_t work, std::int64_t cap) noexcept {
  return std::clamp<std::int64_t>(work / std::max<std::int64_t>(c.span, 1), 1, cap);
}

/// Walks the (j, k) of compact rows [begin, end) of @p bands (n slices): f(r, j, k).
template <class F>
void for_rows(const band* bands, std::int64_t n, std::int64_t begin, std::int64_t end, F&& f) {
  if (begin >= end) return;
  // The slice holding `begin`: the last one whose first row is <= begin and that has rows.
  std::int64_t k = std::upper_bound(bands, bands + n, begin,
                                    [](std::int64_t r, const band& b) { return r < b.first; }) -
                   bands - 1;
  while (bands[k].j1 - bands[k].j0 <= begin - bands[k].first) ++k;  // skip empty slices
  std::int64_t j = bands[k].j0 + (begin - bands[k].first);
  for (std::int64_t r = begin; r < end; ++r) {
    f(r, j, k);
    if (++j == bands[k].j1 && r + 1 < end) {
      do ++k; while (bands[k].j1 == bands[k].j0);
      j = bands[k].j0;
    }
  }
}

/// parallel_for over [0, n) in slices of @p grain, reading the cancellation flag before each.
template <class Body>
void sliced_for(const std::atomic<bool>* cancel, std::int64_t n, std::int64_t grain, Body&& body) {
  smp::parallel_for(0, n, grain, [&](std::int64_t b, std::int64_t e) {
    for (std::int64_t s = b; s < e; s += grain) {
      if (cancel && cancel->load(std::memory_order_relaxed)) throw cancelled();
      body(s, std::min(e, s + grain));
    }
  });
}

}  // namespace fleet::detail::slice
