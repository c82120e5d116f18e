// pick_labels: the first triangle of a label map's per-label surfaces along a ray, found by the
// pickers' cell walk (pick_walk.h) and building each mixed cell's triangles for every selected
// label among its corners as label_surfaces' pass 4 builds them (label_pass4_generate.h: the
// case of the corners equal to the label, the shared case table, points at edge midpoints by
// the same double expression rounded to float).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "core/scalar_dispatch.h"
#include "fleet/pick.h"
#include "flying_edges/case_tables.h"
#include "flying_edges/fe3d_context.h"
#include "labels/label_selection_check.h"
#include "pick/pick_geometry.h"
#include "pick/pick_ray_triangle.h"
#include "pick/pick_walk.h"

namespace fleet {
namespace detail {
namespace {

/// The best triangle so far.
struct best_label_triangle {
  double t = std::numeric_limits<double>::infinity();
  double w[3]{};
  std::int64_t cell[3]{};
  double label = 0.0;
  int cell_case = 0, triangle = 0;
  std::array<std::array<float, 3>, 3> p{};
  bool entering = false;
  bool found = false;
};

template <class T>
struct label_picker {
  const T* s = nullptr;
  std::int64_t n[3]{};
  std::int64_t inc[3]{};
  pick_geometry pg;
  label_selection select = label_selection::all;
  double background = 0.0, first = 0.0, last = 0.0;
  std::vector<double> sorted;  // label_selection::list, ascending
  bool mirrored = false;       // the index-to-world map reverses orientation
  double tie = 0.0;            // world distance within which two hits count as one place

  bool selected(T v) const noexcept {
    if constexpr (std::is_floating_point_v<T>)
      if (v != v) return false;  // NaN is no label
    const double d = static_cast<double>(v);
    switch (select) {
      case label_selection::all: return d != background;
      case label_selection::range: return first <= d && d <= last;
      default: return std::binary_search(sorted.begin(), sorted.end(), d);
    }
  }

  /// The midpoint of the edge from sample (i, j, k) one step along @p axis (label_emit_edge's
  /// arithmetic).
  void midpoint(std::int64_t i, std::int64_t j, std::int64_t k, int axis, float o[3]) const {
    const grid_geometry& g = pg.geo;
    double x[3] = {g.base[0] + double(i), g.base[1] + double(j), g.base[2] + double(k)};
    x[axis] += 0.5;
    for (int r = 0; r < 3; ++r)
      o[r] = static_cast<float>(g.offset[r] + g.A[3 * r] * x[0] + g.A[3 * r + 1] * x[1] +
                                g.A[3 * r + 2] * x[2]);
  }

  /// Whether a hit at @p t that enters (or leaves) its label beats the best so far: the nearer,
  /// but of two within the tie distance, the one that enters.
  bool better(double t, bool entering, const best_label_triangle& best) const noexcept {
    if (!best.found) return true;
    if (std::fabs(t - best.t) <= tie) return entering != best.entering ? entering : t < best.t;
    return t < best.t;
  }

  void test_cell(std::int64_t i, std::int64_t j, std::int64_t k, const sheared_ray& ray,
                 const checked_ray& r, best_label_triangle& best) const {
    const T* p = s + i * inc[0] + j * inc[1] + k * inc[2];
    T v[8];
    for (int c = 0; c < 8; ++c)
      v[c] = p[(c & 1) * inc[0] + ((c >> 1) & 1) * inc[1] + ((c >> 2) & 1) * inc[2]];
    bool one = true;
    for (int c = 1; c < 8; ++c) one = one && v[c] == v[0];
    if (one) return;
    const auto& cases = cube_cases();
    for (int c = 0; c < 8; ++c) {
      bool seen = false;
      for (int m = 0; m < c && !seen; ++m) seen = v[m] == v[c];
      if (seen || !selected(v[c])) continue;
      unsigned mask = 0;
      for (int m = c; m < 8; ++m) mask |= unsigned(v[m] == v[c]) << m;
      const cube_case& cs = cases[mask];
      float pts[12][3];
      for (int e = 0; e < 12; ++e) {
        if (!((cs.edge_mask >> e) & 1)) continue;
        const int corner = kEdgeCorners[e][0];
        midpoint(i + (corner & 1), j + ((corner >> 1) & 1), k + ((corner >> 2) & 1), e >> 2,
                 pts[e]);
      }
      for (int tri = 0; tri < cs.triangles; ++tri) {
        const float* a = pts[cs.edges[3 * tri]];
        const float* b = pts[cs.edges[3 * tri + 1]];
        const float* cc = pts[cs.edges[3 * tri + 2]];
        double t, w[3];
        if (!ray.hit(a, b, cc, t, w)) continue;
        if (t < 0.0 || t > r.max_distance) continue;
        // The label's triangles face out of its region (mirrored with the map): the ray enters
        // where it meets a front face.
        const double e1[3] = {double(b[0]) - a[0], double(b[1]) - a[1], double(b[2]) - a[2]};
        const double e2[3] = {double(cc[0]) - a[0], double(cc[1]) - a[1], double(cc[2]) - a[2]};
        const double fd = (e1[1] * e2[2] - e1[2] * e2[1]) * r.dir[0] +
                          (e1[2] * e2[0] - e1[0] * e2[2]) * r.dir[1] +
                          (e1[0] * e2[1] - e1[1] * e2[0]) * r.dir[2];
        const bool entering = (fd < 0.0) != mirrored;
        if (!better(t, entering, best)) continue;
        best.t = t;
        for (int q = 0; q < 3; ++q) best.w[q] = w[q];
        best.cell[0] = i;
        best.cell[1] = j;
        best.cell[2] = k;
        best.label = static_cast<double>(v[c]);
        best.cell_case = static_cast<int>(mask);
        best.triangle = tri;
        for (int a3 = 0; a3 < 3; ++a3) {
          best.p[0][a3] = a[a3];
          best.p[1][a3] = b[a3];
          best.p[2][a3] = cc[a3];
        }
        best.entering = entering;
        best.found = true;
      }
    }
  }

  std::optional<label_hit> pick(const checked_ray& r) const {
    const sheared_ray sray(r);
    best_label_triangle best;
    walk_cells(
        n, pg, r,
        [&](std::int64_t i, std::int64_t j, std::int64_t k) { test_cell(i, j, k, sray, r, best); },
        // A tie may lie in the next cell (a hit on a cell face): walk until past it.
        [&] { return best.found ? best.t + tie : std::numeric_limits<double>::infinity(); });
    if (!best.found) return std::nullopt;
    label_hit h;
    h.distance = best.t;
    h.label = best.label;
    h.entering = best.entering;
    for (int a = 0; a < 3; ++a)
      h.cell[a] = static_cast<std::int64_t>(pg.geo.base[a]) + best.cell[a];
    h.cell_case = static_cast<std::uint8_t>(best.cell_case);
    h.triangle = best.triangle;
    h.vertices = best.p;
    const triangle_hit_geometry geo(best.w, h.vertices, r.dir);
    h.barycentric = geo.barycentric;
    h.position = geo.position;
    h.face_normal = geo.face_normal;
    h.front_face = geo.front_face;
    return h;
  }
};

template <class T>
std::optional<label_hit> pick_labels_typed(const volume_view& v, const checked_ray& r,
                                           const label_options& opt) {
  label_picker<T> p;
  p.s = static_cast<const T*>(v.data) + v.component;
  const auto inc = v.effective_increments();
  for (int a = 0; a < 3; ++a) {
    p.n[a] = v.dims[a];
    p.inc[a] = inc[a];
  }
  p.pg = make_pick_geometry(v);
  p.select = opt.select;
  p.background = opt.background;
  p.first = opt.range_first;
  p.last = opt.range_last;
  if (opt.select == label_selection::list) {
    p.sorted = opt.labels;
    std::sort(p.sorted.begin(), p.sorted.end());
  }
  const double* A = p.pg.geo.A;
  const double det = A[0] * (A[4] * A[8] - A[5] * A[7]) - A[1] * (A[3] * A[8] - A[5] * A[6]) +
                     A[2] * (A[3] * A[7] - A[4] * A[6]);
  p.mirrored = det < 0.0;
  double cell = std::numeric_limits<double>::infinity();
  for (int col = 0; col < 3; ++col)
    cell = std::min(cell,
                    std::sqrt(A[col] * A[col] + A[3 + col] * A[3 + col] + A[6 + col] * A[6 + col]));
  p.tie = 1e-9 * cell;
  return p.pick(r);
}

}  // namespace
}  // namespace detail

std::optional<label_hit> pick_labels(const volume_view& labels, const pick_ray& ray,
                                     const label_options& options) {
  labels.validate();
  for (int a = 0; a < 3; ++a)
    if (labels.dims[a] < 2)
      throw error("fleet: pick_labels needs at least 2 samples along every axis (axis " +
                  std::to_string(a) + " has " + std::to_string(labels.dims[a]) + ")");
  if (options.shared_boundaries)
    throw error(
        "fleet: pick_labels picks the per-label surfaces; the shared-boundary form is not "
        "offered");
  detail::check_label_selection(options);
  const detail::checked_ray r = detail::check_ray(ray);
  return detail::visit_scalar_type(labels.type, [&](auto tag) {
    return detail::pick_labels_typed<typename decltype(tag)::type>(labels, r, options);
  });
}

}  // namespace fleet
