// The shared-boundary form of label_surfaces (label_options::shared_boundaries): every boundary
// between two different values once, tagged with the pair of values on its two sides, and its
// points shared. Passes 2 and 4 of that form; pass 1 and the label selection are the per-label
// form's. Internal.
//
// A cell with two values takes the marching-cubes triangles of the larger value's corners (VTK's
// table, which cuts off each inside corner of an ambiguous face: so on every face with two
// values both cells meeting there draw the same line, the one that cuts off the larger value's
// corners). A cell with three or more values is split into cones from its centre over the parts
// of its six faces that each corner's value holds: on a face with two values the line above, on
// a face with three or four a segment from each crossed edge's midpoint to the face's centre;
// each such segment and the cell centre make a triangle between the segment's two values. Both
// cells of a face draw the same lines on it, so every label's faces close up.
#pragma once

#include <cmath>
#include <cstdint>
#include <type_traits>

#include "flying_edges/case_tables.h"
#include "labels/label_context.h"
#include "labels/label_pass4_generate.h"

namespace fleet::detail {

/// Whether two samples lie in the same region: equal, or both NaN (a float map's NaN samples
/// make one region, which is no label).
template <class T>
inline bool same_region(T a, T b) noexcept {
  if constexpr (std::is_floating_point_v<T>)
    return a == b || (a != a && b != b);
  else
    return a == b;
}

/// Whether @p a comes first in a boundary's pair: the larger value, NaN below every label.
template <class T>
inline bool pair_first(T a, T b) noexcept {
  if constexpr (std::is_floating_point_v<T>) {
    if (a != a) return false;
    if (b != b) return true;
  }
  return a > b;
}

/// Per row, from pass 2 of the shared form: its points and the triangles of the row of cells it
/// starts. The row's points are, in this order, those of its crossed x-, y- and z-edges with a
/// selected end, the centres of its x-, y- and z-faces (faces normal to that axis, at the row's
/// samples) with three or more values one of which is selected, and the centres of its cells
/// with three or more values one of which is selected; each group in increasing x.
struct shared_row {
  std::int32_t n[3];
  std::int32_t f[3];
  std::int32_t centres;
  std::int32_t tris;
  std::int64_t point_base;
  std::int64_t tri_base;
  std::int64_t points() const noexcept {
    return std::int64_t(n[0]) + n[1] + n[2] + f[0] + f[1] + f[2] + centres;
  }
};

/// A triangle of a cell: three references (0-11 a cell edge's midpoint, 12 + f the centre of
/// face f, 18 the cell's centre) and the corners whose values are its pair (first, second).
struct shared_tri {
  std::uint8_t ref[3];
  std::uint8_t first, second;
};

/// The cell's faces, each as its corners in cyclic order (corner c = x + 2y + 4z): x = 0,
/// x = 1, y = 0, y = 1, z = 0, z = 1.
inline constexpr std::uint8_t kFaceCorners[6][4] = {
    {0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}};

/// The cell edge joining corners @p a and @p b.
inline constexpr int edge_between(int a, int b) {
  for (int e = 0; e < 12; ++e)
    if ((kEdgeCorners[e][0] == a && kEdgeCorners[e][1] == b) ||
        (kEdgeCorners[e][0] == b && kEdgeCorners[e][1] == a))
      return e;
  return -1;
}

/// Twice the cell-local position of reference @p r (integers: exact orientation tests).
inline void shared_ref_position(int r, int p[3]) {
  auto corner = [](int c, int q[3]) {
    q[0] = 2 * (c & 1);
    q[1] = 2 * ((c >> 1) & 1);
    q[2] = 2 * ((c >> 2) & 1);
  };
  if (r < 12) {
    int a[3], b[3];
    corner(kEdgeCorners[r][0], a);
    corner(kEdgeCorners[r][1], b);
    for (int q = 0; q < 3; ++q) p[q] = (a[q] + b[q]) / 2;
  } else if (r < 18) {
    int s[3] = {0, 0, 0};
    for (int m = 0; m < 4; ++m) {
      int a[3];
      corner(kFaceCorners[r - 12][m], a);
      for (int q = 0; q < 3; ++q) s[q] += a[q];
    }
    for (int q = 0; q < 3; ++q) p[q] = s[q] / 4;
  } else {
    p[0] = p[1] = p[2] = 1;
  }
}

/// Whether a face with values (a, b, c, d) gets a centre point: three or more regions on it, one
/// of them a selected label.
template <class T, class Sel>
inline bool face_has_centre(const T f[4], const Sel& selected) {
  int distinct = 0;
  bool any = false;
  for (int m = 0; m < 4; ++m) {
    bool seen = false;
    for (int q = 0; q < m && !seen; ++q) seen = same_region(f[q], f[m]);
    if (!seen) ++distinct;
    any = any || selected(f[m]);
  }
  return distinct >= 3 && any;
}

/// The shared form's triangles in a cell with corner values @p v (sel[c]: corner c's value is a
/// selected label), into @p out (at most 24); returns their number. Every triangle uses the
/// cell centre (reference 18) when the cell has three or more regions, none otherwise.
template <class T>
int shared_cell_triangles(const T v[8], const bool sel[8], shared_tri out[24]) {
  int cls[8], rep[8], nd = 0;
  for (int c = 0; c < 8; ++c) {
    int k = -1;
    for (int m = 0; m < c && k < 0; ++m)
      if (same_region(v[m], v[c])) k = cls[m];
    if (k < 0) {
      k = nd;
      rep[nd++] = c;
    }
    cls[c] = k;
  }
  if (nd < 2) return 0;
  bool any = false;
  for (int c = 0; c < 8; ++c) any = any || sel[c];
  if (!any) return 0;
  if (nd == 2) {
    const int h = pair_first(v[rep[0]], v[rep[1]]) ? 0 : 1;
    unsigned mask = 0;
    for (int c = 0; c < 8; ++c) mask |= unsigned(cls[c] == h) << c;
    const cube_case& cs = cube_cases()[mask];
    for (int t = 0; t < cs.triangles; ++t)
      out[t] = {{cs.edges[3 * t], cs.edges[3 * t + 1], cs.edges[3 * t + 2]},
                std::uint8_t(rep[h]), std::uint8_t(rep[1 - h])};
    return cs.triangles;
  }
  int n = 0;
  auto add = [&](int p, int q) {
    // The pair is the values at the ends of p's edge; the plane through the centre, p and q
    // separates those ends, so the first one's side fixes the orientation.
    const int a = kEdgeCorners[p][0], b = kEdgeCorners[p][1];
    if (!sel[a] && !sel[b]) return;
    const int first = pair_first(v[a], v[b]) ? a : b, second = first == a ? b : a;
    int P[3], Q[3], S[3];
    shared_ref_position(p, P);
    shared_ref_position(q, Q);
    S[0] = 2 * (first & 1);
    S[1] = 2 * ((first >> 1) & 1);
    S[2] = 2 * ((first >> 2) & 1);
    for (int r = 0; r < 3; ++r) {
      P[r] -= 1;
      Q[r] -= 1;
      S[r] -= 1;
    }
    const int N[3] = {P[1] * Q[2] - P[2] * Q[1], P[2] * Q[0] - P[0] * Q[2],
                      P[0] * Q[1] - P[1] * Q[0]};
    const bool flip = N[0] * S[0] + N[1] * S[1] + N[2] * S[2] > 0;  // normal out of `first`
    out[n++] = {{18, std::uint8_t(flip ? q : p), std::uint8_t(flip ? p : q)},
                std::uint8_t(first), std::uint8_t(second)};
  };
  for (int f = 0; f < 6; ++f) {
    const std::uint8_t* fc = kFaceCorners[f];
    int e[4], crossed = 0, fd = 1;
    for (int m = 0; m < 4; ++m) {
      e[m] = edge_between(fc[m], fc[(m + 1) & 3]);
      crossed += cls[fc[m]] != cls[fc[(m + 1) & 3]];
    }
    for (int m = 1; m < 4; ++m) {
      bool seen = false;
      for (int q = 0; q < m && !seen; ++q) seen = cls[fc[q]] == cls[fc[m]];
      fd += !seen;
    }
    if (fd == 1) continue;
    if (fd == 2 && crossed == 2) {
      int q0 = -1, q1 = -1;
      for (int m = 0; m < 4; ++m)
        if (cls[fc[m]] != cls[fc[(m + 1) & 3]]) (q0 < 0 ? q0 : q1) = m;
      add(e[q0], e[q1]);
    } else if (fd == 2) {
      // Ambiguous: cut off the larger value's two corners, as the two-value cells do.
      if (pair_first(v[fc[0]], v[fc[1]])) {
        add(e[3], e[0]);
        add(e[1], e[2]);
      } else {
        add(e[0], e[1]);
        add(e[2], e[3]);
      }
    } else {
      for (int m = 0; m < 4; ++m)
        if (cls[fc[m]] != cls[fc[(m + 1) & 3]]) add(e[m], 12 + f);
    }
  }
  return n;
}

/// The corner values of the six faces of a cell (kFaceCorners order).
template <class T>
inline void face_values(const T v[8], int f, T out[4]) {
  for (int m = 0; m < 4; ++m) out[m] = v[kFaceCorners[f][m]];
}

/// Writes point @p id at the centre of the face or cell spanning the axes in @p axes (bit a)
/// from sample (i, j, k); its gradient is the mean of its corners' gradients (label_gradient).
template <class T>
void shared_emit_centre(const label_context<T>& c, std::int64_t id, std::int64_t i, std::int64_t j,
                        std::int64_t k, unsigned axes) {
  const std::int64_t idx[3] = {i, j, k};
  double x[3];
  for (int a = 0; a < 3; ++a)
    x[a] = c.geo.base[a] + double(idx[a]) + (((axes >> a) & 1u) ? 0.5 : 0.0);
  for (int r = 0; r < 3; ++r)
    c.out.points[3 * id + r] =
        static_cast<float>(c.geo.offset[r] + c.geo.A[3 * r] * x[0] + c.geo.A[3 * r + 1] * x[1] +
                           c.geo.A[3 * r + 2] * x[2]);
  if (!c.normals && !c.gradients) return;
  double g[3] = {0, 0, 0};
  int corners = 0;
  for (unsigned m = 0; m < 8; ++m) {
    if (m & ~axes) continue;
    const std::int64_t ii = i + (m & 1), jj = j + ((m >> 1) & 1), kk = k + ((m >> 2) & 1);
    double gc[3];
    label_gradient(c, c.s + jj * c.inc[1] + kk * c.inc[2], ii, jj, kk, gc);
    for (int r = 0; r < 3; ++r) g[r] += gc[r];
    ++corners;
  }
  for (int r = 0; r < 3; ++r) g[r] /= corners;
  if (c.gradients)
    for (int r = 0; r < 3; ++r) c.out.gradients[3 * id + r] = static_cast<float>(g[r]);
  if (c.normals) {
    const double len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    for (int r = 0; r < 3; ++r)
      c.out.normals[3 * id + r] =
          len > 0 && std::isfinite(len) ? static_cast<float>(-g[r] / len) : 0.0f;
  }
}

/// Calls f(x) for every face at x (samples x, x + 1 of rows @p ra and @p rb, the face's corners
/// a(x), a(x + 1), b(x + 1), b(x)) that gets a centre, in increasing x. Such a face has the two
/// rows differ at x or x + 1, which for_each_pair_difference visits.
template <class T, class Sel, class F>
void for_each_centre_face(const label_context<T>& c, std::int64_t ra, std::int64_t rb,
                          const Sel& selected, F&& f) {
  const T* a = c.row(ra);
  const T* b = c.row(rb);
  std::int64_t last = -1;
  c.for_each_pair_difference(ra, rb, [&](std::int64_t x) {
    for (std::int64_t q = x - 1; q <= x; ++q) {
      if (q < 0 || q > c.nx - 2 || q <= last) continue;
      last = q;
      const T fv[4] = {c.at(a, q), c.at(a, q + 1), c.at(b, q + 1), c.at(b, q)};
      if (face_has_centre(fv, selected)) f(q);
    }
  });
}

/// Calls f(x) for every edge from rows @p ra to @p rb at x whose ends are different regions,
/// one of them a selected label, in increasing x.
template <class T, class Sel, class F>
void for_each_shared_pair_edge(const label_context<T>& c, std::int64_t ra, std::int64_t rb,
                               const Sel& selected, F&& f) {
  const T* a = c.row(ra);
  const T* b = c.row(rb);
  c.for_each_pair_difference(ra, rb, [&](std::int64_t x) {
    const T va = c.at(a, x), vb = c.at(b, x);
    if (!same_region(va, vb) && (selected(va) || selected(vb))) f(x, va, vb);
  });
}

/// Pass 2 of the shared form over rows [r0, r1): their counts into @p rows.
template <class T>
void shared_count_rows(const label_context<T>& c, std::int64_t r0, std::int64_t r1,
                       shared_row* rows) {
  const auto selected = [&c](T v) { return c.lookup(v) >= 0; };
  for (std::int64_t r = r0; r < r1; ++r) {
    if (c.cancelled()) return;
    shared_row& s = rows[r];
    s = shared_row{{0, 0, 0}, {0, 0, 0}, 0, 0, 0, 0};
    const std::int64_t j = r % c.ny, k = r / c.ny;
    const T* p = c.row(r);
    c.for_each_x_change(r, [&](std::int64_t i) {
      const T va = c.at(p, i), vb = c.at(p, i + 1);
      if (!same_region(va, vb) && (selected(va) || selected(vb))) ++s.n[0];
    });
    if (j + 1 < c.ny) {
      for_each_shared_pair_edge(c, r, r + 1, selected, [&](std::int64_t, T, T) { ++s.n[1]; });
      for_each_centre_face(c, r, r + 1, selected, [&](std::int64_t) { ++s.f[2]; });
    }
    if (k + 1 < c.nz) {
      for_each_shared_pair_edge(c, r, r + c.ny, selected, [&](std::int64_t, T, T) { ++s.n[2]; });
      for_each_centre_face(c, r, r + c.ny, selected, [&](std::int64_t) { ++s.f[1]; });
    }
    if (j + 1 < c.ny && k + 1 < c.nz) {
      const std::int64_t rr[4] = {r, r + 1, r + c.ny, r + c.ny + 1};
      const T* q[4];
      for (int m = 0; m < 4; ++m) q[m] = c.row(rr[m]);
      T v[8], fv[4];
      bool sel[8];
      shared_tri tris[24];
      c.for_each_mixed_cell(rr, q, [&](std::int64_t i) {
        load_corners(c, q, i, v);
        if (i == 0) {
          face_values(v, 0, fv);
          s.f[0] += face_has_centre(fv, selected);
        }
        face_values(v, 1, fv);
        s.f[0] += face_has_centre(fv, selected);
        for (int m = 0; m < 8; ++m) sel[m] = selected(v[m]);
        const int nt = shared_cell_triangles(v, sel, tris);
        s.tris += nt;
        s.centres += nt > 0 && tris[0].ref[0] == 18;
      });
    }
  }
}

/// Pass 4 of the shared form over rows [r0, r1): points, triangles and pairs at the ids of
/// @p rows.
template <class T>
void shared_generate_rows(const label_context<T>& c, std::int64_t r0, std::int64_t r1,
                          const shared_row* rows) {
  const auto selected = [&c](T v) { return c.lookup(v) >= 0; };
  const bool ids64 = c.out.cells64 != nullptr;
  T* pairs = static_cast<T*>(c.out.cell_labels);
  // Bases of a row's point groups: x-, y-, z-edges, x-, y-, z-faces, cell centres.
  auto bases = [&](std::int64_t r, std::int64_t b[7]) {
    const shared_row& s = rows[r];
    b[0] = s.point_base;
    b[1] = b[0] + s.n[0];
    b[2] = b[1] + s.n[1];
    b[3] = b[2] + s.n[2];
    b[4] = b[3] + s.f[0];
    b[5] = b[4] + s.f[1];
    b[6] = b[5] + s.f[2];
  };
  for (std::int64_t r = r0; r < r1; ++r) {
    if (c.cancelled()) return;
    const std::int64_t j = r % c.ny, k = r / c.ny;
    std::int64_t b[7];
    bases(r, b);
    const T* p = c.row(r);
    std::int64_t id = b[0];
    c.for_each_x_change(r, [&](std::int64_t i) {
      const T va = c.at(p, i), vb = c.at(p, i + 1);
      if (!same_region(va, vb) && (selected(va) || selected(vb)))
        label_emit_edge(c, id++, va, std::int64_t(-1), vb, p, i, j, k, 0);
    });
    if (j + 1 < c.ny) {
      std::int64_t e = b[1], f = b[5];
      for_each_shared_pair_edge(c, r, r + 1, selected, [&](std::int64_t i, T va, T vb) {
        label_emit_edge(c, e++, va, std::int64_t(-1), vb, p, i, j, k, 1);
      });
      for_each_centre_face(c, r, r + 1, selected,
                           [&](std::int64_t i) { shared_emit_centre(c, f++, i, j, k, 3u); });
    }
    if (k + 1 < c.nz) {
      std::int64_t e = b[2], f = b[4];
      for_each_shared_pair_edge(c, r, r + c.ny, selected, [&](std::int64_t i, T va, T vb) {
        label_emit_edge(c, e++, va, std::int64_t(-1), vb, p, i, j, k, 2);
      });
      for_each_centre_face(c, r, r + c.ny, selected,
                           [&](std::int64_t i) { shared_emit_centre(c, f++, i, j, k, 5u); });
    }
    if (j + 1 >= c.ny || k + 1 >= c.nz) continue;

    // The row of cells (j, k): running ids of each edge row's, face row's and the centres' next
    // point, as in the per-label form.
    const std::int64_t rr[4] = {r, r + 1, r + c.ny, r + c.ny + 1};
    const T* q[4];
    std::int64_t b1[7], b2[7], b3[7];
    bases(rr[1], b1);
    bases(rr[2], b2);
    bases(rr[3], b3);
    for (int m = 0; m < 4; ++m) q[m] = c.row(rr[m]);
    std::int64_t q0x = b[0], q0y = b[1], q0z = b[2], q1x = b1[0], q1z = b1[2], q2x = b2[0],
                 q2y = b2[1], q3x = b3[0];
    std::int64_t fx = b[3], fy0 = b[4], fy1 = b1[4], fz0 = b[5], fz2 = b2[5], cc = b[6];
    std::int64_t tid = rows[r].tri_base;
    T v[8], fv[4];
    bool sel[8];
    shared_tri tris[24];
    c.for_each_mixed_cell(rr, q, [&](std::int64_t i) {
      load_corners(c, q, i, v);
      for (int m = 0; m < 8; ++m) sel[m] = selected(v[m]);
      std::int64_t cut[12];
      for (int e = 0; e < 12; ++e) {
        const int a = kEdgeCorners[e][0], bb = kEdgeCorners[e][1];
        cut[e] = !same_region(v[a], v[bb]) && (sel[a] || sel[bb]);
      }
      bool h[6];
      for (int f = 0; f < 6; ++f) {
        face_values(v, f, fv);
        h[f] = face_has_centre(fv, selected);
      }
      std::int64_t ref[19] = {q0x, q1x, q2x, q3x, q0y, q0y + cut[4], q2y, q2y + cut[6],
                              q0z, q0z + cut[8], q1z, q1z + cut[10],
                              fx, fx + h[0], fy0, fy1, fz0, fz2, cc};
      if (i == 0 && h[0]) shared_emit_centre(c, ref[12], i, j, k, 6u);
      if (h[1]) shared_emit_centre(c, ref[13], i + 1, j, k, 6u);
      const int nt = shared_cell_triangles(v, sel, tris);
      if (nt > 0 && tris[0].ref[0] == 18) shared_emit_centre(c, cc++, i, j, k, 7u);
      for (int t = 0; t < nt; ++t, ++tid) {
        for (int m = 0; m < 3; ++m) {
          const std::int64_t vid = ref[tris[t].ref[m]];
          if (ids64)
            c.out.cells64[3 * tid + m] = vid;
          else
            c.out.cells32[3 * tid + m] = static_cast<std::int32_t>(vid);
        }
        pairs[2 * tid] = v[tris[t].first];
        pairs[2 * tid + 1] = v[tris[t].second];
      }
      q0x += cut[0]; q1x += cut[1]; q2x += cut[2]; q3x += cut[3];
      q0y += cut[4]; q2y += cut[6]; q0z += cut[8]; q1z += cut[10];
      fx += h[0]; fy0 += h[2]; fy1 += h[3]; fz0 += h[4]; fz2 += h[5];
    });
  }
}

}  // namespace fleet::detail
