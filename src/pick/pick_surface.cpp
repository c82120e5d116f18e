// pick_surface: the first triangle of the Flying Edges surface along a ray, found by walking the
// cells the ray crosses (Amanatides and Woo, "A Fast Voxel Traversal Algorithm for Ray Tracing",
// Eurographics 1987) and building each cut cell's triangles as pass 4 builds them
// (pass4_generate_impl.h: the same case table, the same crossing parameter, the same double
// expressions rounded to float), then meeting them with a watertight ray-triangle test (Woop,
// Benthin, Wald, "Watertight Ray/Triangle Intersection", JCGT 2013).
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
#include "flying_edges/crossing.h"
#include "flying_edges/fe3d_context.h"
#include "flying_edges/row_minmax_access.h"
#include "pick/pick_cells.h"
#include "pick/pick_geometry.h"

namespace fleet {
namespace detail {
namespace {

/// A ray sheared so that it runs along +z (Woop et al.): edge functions of a triangle then take
/// two products each, and the same two vertices give exactly opposite values in the two
/// triangles that share them, so no ray slips between neighbours.
struct sheared_ray {
  double org[3], dir[3];
  int kx, ky, kz;
  double sx, sy, sz;

  explicit sheared_ray(const checked_ray& r) {
    for (int a = 0; a < 3; ++a) {
      org[a] = r.origin[a];
      dir[a] = r.dir[a];
    }
    const double ad[3] = {std::fabs(r.dir[0]), std::fabs(r.dir[1]), std::fabs(r.dir[2])};
    kz = ad[0] >= ad[1] ? (ad[0] >= ad[2] ? 0 : 2) : (ad[1] >= ad[2] ? 1 : 2);
    kx = (kz + 1) % 3;
    ky = (kx + 1) % 3;
    if (r.dir[kz] < 0.0) std::swap(kx, ky);  // keeps the winding
    sx = r.dir[kx] / r.dir[kz];
    sy = r.dir[ky] / r.dir[kz];
    sz = 1.0 / r.dir[kz];
  }

  /// Distance and barycentric weights where the ray meets triangle (a, b, c), or false. Points on
  /// an edge or a vertex count as inside (both neighbours report them; the first wins).
  bool hit(const float* a, const float* b, const float* c, double& t, double w[3]) const {
    const double A[3] = {a[0] - org[0], a[1] - org[1], a[2] - org[2]};
    const double B[3] = {b[0] - org[0], b[1] - org[1], b[2] - org[2]};
    const double C[3] = {c[0] - org[0], c[1] - org[1], c[2] - org[2]};
    const double ax = A[kx] - sx * A[kz], ay = A[ky] - sy * A[kz];
    const double bx = B[kx] - sx * B[kz], by = B[ky] - sy * B[kz];
    const double cx = C[kx] - sx * C[kz], cy = C[ky] - sy * C[kz];
    const double u = cx * by - cy * bx, v = ax * cy - ay * cx, ww = bx * ay - by * ax;
    if ((u < 0.0 || v < 0.0 || ww < 0.0) && (u > 0.0 || v > 0.0 || ww > 0.0)) return false;
    const double det = u + v + ww;
    if (det == 0.0 || !std::isfinite(det)) return false;  // degenerate, or seen edge-on
    // A ray in the triangle's plane (within 1e-9 radians) only touches it along a line, where
    // its distance is undefined; the triangles beside it, or none (a grazing touch), count.
    const double e1[3] = {B[0] - A[0], B[1] - A[1], B[2] - A[2]};
    const double e2[3] = {C[0] - A[0], C[1] - A[1], C[2] - A[2]};
    const double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                         e1[0] * e2[1] - e1[1] * e2[0]};
    const double nd = n[0] * dir[0] + n[1] * dir[1] + n[2] * dir[2];
    if (nd * nd <= 1e-18 * (n[0] * n[0] + n[1] * n[1] + n[2] * n[2])) return false;
    const double tt = (u * (sz * A[kz]) + v * (sz * B[kz]) + ww * (sz * C[kz])) / det;
    if (!std::isfinite(tt)) return false;
    t = tt;
    w[0] = u / det;
    w[1] = v / det;
    w[2] = ww / det;
    return true;
  }
};

/// Interpolates one extra array at the edge's crossing exactly as flying_edges_3d's attribute
/// interpolation does (into float, or double for a float64 array), for components [0, n).
template <class A>
void edge_attribute(const void* data, int components, std::int64_t id0, std::int64_t id1, double t,
                    double* out) {
  using O = std::conditional_t<std::is_same_v<A, double>, double, float>;
  const A* a = static_cast<const A*>(data);
  for (int n = 0; n < components; ++n) {
    const double v0 = static_cast<double>(a[id0 + n]), v1 = static_cast<double>(a[id1 + n]);
    out[n] = static_cast<double>(static_cast<O>(v0 + t * (v1 - v0)));
  }
}
using edge_attribute_fn = void (*)(const void*, int, std::int64_t, std::int64_t, double, double*);

struct pick_attribute {
  const void* data;
  int components;
  std::int64_t inc[3];
  edge_attribute_fn fn;
};

/// A crossing point of a cell edge, as pass 4 writes it.
struct edge_point {
  float x[3];
  double t;
  std::int64_t i, j, k;  // lower sample (view index)
  int axis;
};

/// The best triangle so far.
struct best_triangle {
  double t = std::numeric_limits<double>::infinity();
  double w[3]{};
  std::int64_t cell[3]{};
  int cell_case = 0, triangle = 0;
  edge_point p[3];
  bool found = false;
};

template <class T>
struct surface_picker {
  // Gradients in float for floats and integers of 16 bits or less, in double otherwise: the
  // choice of pass 4's fe3d_point_writer, whose arithmetic the normals repeat.
  using G = std::conditional_t<std::is_same_v<T, float> ||
                                   (std::is_integral_v<T> && sizeof(T) <= 2),
                               float, double>;

  const T* s = nullptr;
  std::int64_t n[3]{};
  std::int64_t inc[3]{};
  double value = 0.0;
  T threshold{};
  bool none_inside = false;
  pick_geometry pg;
  const T* ranges = nullptr;
  std::int64_t range_stride = 0;
  std::vector<pick_attribute> attributes;

  const T& at(std::int64_t i, std::int64_t j, std::int64_t k) const noexcept {
    return s[i * inc[0] + j * inc[1] + k * inc[2]];
  }
  bool inside(T v) const noexcept { return !none_inside && v >= threshold; }

  /// The cell's case (bit c for corner c = x + 2y + 4z).
  unsigned cell_case(std::int64_t i, std::int64_t j, std::int64_t k) const noexcept {
    const T* p = &at(i, j, k);
    const std::int64_t dx = inc[0], dy = inc[1], dz = inc[2];
    return unsigned(inside(p[0])) | unsigned(inside(p[dx])) << 1 | unsigned(inside(p[dy])) << 2 |
           unsigned(inside(p[dx + dy])) << 3 | unsigned(inside(p[dz])) << 4 |
           unsigned(inside(p[dx + dz])) << 5 | unsigned(inside(p[dy + dz])) << 6 |
           unsigned(inside(p[dx + dy + dz])) << 7;
  }

  /// Whether the row ranges show the cell's eight samples on one side of the value.
  bool ranges_rule_out(std::int64_t i, std::int64_t j, std::int64_t k) const noexcept {
    const std::int64_t s0 = i >> 6, s1 = (i + 1) >> 6;
    bool all_out = true, all_in = true;
    for (int q = 0; q < 4; ++q) {
      const std::int64_t r = (k + (q >> 1)) * n[1] + (j + (q & 1));
      const T* rr = ranges + r * range_stride + 2;
      for (std::int64_t sg = s0; sg <= s1; ++sg) {
        const T lo = rr[2 * sg], hi = rr[2 * sg + 1];
        all_out = all_out && hi < threshold;
        all_in = all_in && lo >= threshold;
      }
    }
    return none_inside || all_out || all_in;
  }

  /// The point on the edge from sample (i, j, k) one step along @p axis (write_on's arithmetic).
  edge_point point_on(std::int64_t i, std::int64_t j, std::int64_t k, int axis) const noexcept {
    edge_point e;
    e.i = i;
    e.j = j;
    e.k = k;
    e.axis = axis;
    const T* p = &at(i, j, k);
    const double a = static_cast<double>(p[0]), b = static_cast<double>(p[inc[axis]]);
    const double t = crossing_t(value, a, b);
    e.t = t;
    const grid_geometry& g = pg.geo;
    const double q[3] = {(g.base[0] + static_cast<double>(i)) + (axis == 0 ? t : 0.0),
                         (g.base[1] + static_cast<double>(j)) + (axis == 1 ? t : 0.0),
                         (g.base[2] + static_cast<double>(k)) + (axis == 2 ? t : 0.0)};
    if (g.diagonal) {
      for (int r = 0; r < 3; ++r) e.x[r] = static_cast<float>(g.offset[r] + g.A[4 * r] * q[r]);
    } else {
      for (int r = 0; r < 3; ++r)
        e.x[r] = static_cast<float>(g.offset[r] + g.A[3 * r] * q[0] + g.A[3 * r + 1] * q[1] +
                                    g.A[3 * r + 2] * q[2]);
    }
    return e;
  }

  /// Index-space gradient at sample (i, j, k): sample_gradient's arithmetic (central inside,
  /// one-sided on the border).
  void sample_gradient(std::int64_t i, std::int64_t j, std::int64_t k, G g[3]) const noexcept {
    const std::int64_t idx[3] = {i, j, k};
    const T* p = &at(i, j, k);
    for (int a = 0; a < 3; ++a) {
      const std::int64_t st = inc[a];
      if (idx[a] <= 0) {
        g[a] = (static_cast<G>(p[st]) - static_cast<G>(p[0])) * static_cast<G>(pg.geo.inv_h[a]);
      } else if (idx[a] >= n[a] - 1) {
        g[a] = (static_cast<G>(p[0]) - static_cast<G>(p[-st])) * static_cast<G>(pg.geo.inv_h[a]);
      } else {
        g[a] = (static_cast<G>(p[st]) - static_cast<G>(p[-st])) * static_cast<G>(pg.geo.inv_h2[a]);
      }
    }
  }

  /// The normal flying_edges_3d writes at point @p e (write_on and write_normal).
  std::array<float, 3> normal_at(const edge_point& e) const noexcept {
    G g0[3], g1[3];
    sample_gradient(e.i, e.j, e.k, g0);
    std::int64_t ijk1[3] = {e.i, e.j, e.k};
    ++ijk1[e.axis];
    sample_gradient(ijk1[0], ijk1[1], ijk1[2], g1);
    const G tg = static_cast<G>(e.t);
    G gl[3];
    for (int r = 0; r < 3; ++r) gl[r] = g0[r] + tg * (g1[r] - g0[r]);
    G gw[3];
    const grid_geometry& g = pg.geo;
    if (g.diagonal) {
      for (int r = 0; r < 3; ++r) gw[r] = gl[r];
    } else {
      for (int r = 0; r < 3; ++r)
        gw[r] = static_cast<G>(g.G[3 * r]) * gl[0] + static_cast<G>(g.G[3 * r + 1]) * gl[1] +
                static_cast<G>(g.G[3 * r + 2]) * gl[2];
    }
    const G len = std::sqrt(gw[0] * gw[0] + gw[1] * gw[1] + gw[2] * gw[2]);
    std::array<float, 3> o{0.0f, 0.0f, 0.0f};
    if (len > G(0) && len < std::numeric_limits<G>::infinity()) {
      const G f = G(-1) / len;
      for (int r = 0; r < 3; ++r) o[r] = static_cast<float>(gw[r] * f);
    }
    return o;
  }

  /// Meets the ray with cell (i, j, k)'s triangles; keeps the nearest within [t_lo, t_hi].
  void test_cell(std::int64_t i, std::int64_t j, std::int64_t k, const sheared_ray& ray,
                 double t_lo, double t_hi, best_triangle& best) const {
    if (ranges && ranges_rule_out(i, j, k)) return;
    const unsigned cc = cell_case(i, j, k);
    if (cc == 0 || cc == 255) return;
    const cube_case& cs = cube_cases()[cc];
    edge_point pts[12];
    for (int e = 0; e < 12; ++e) {
      if (!((cs.edge_mask >> e) & 1)) continue;
      const int corner = kEdgeCorners[e][0];
      pts[e] = point_on(i + (corner & 1), j + ((corner >> 1) & 1), k + ((corner >> 2) & 1), e >> 2);
    }
    for (int tri = 0; tri < cs.triangles; ++tri) {
      const edge_point& a = pts[cs.edges[3 * tri]];
      const edge_point& b = pts[cs.edges[3 * tri + 1]];
      const edge_point& c = pts[cs.edges[3 * tri + 2]];
      double t, w[3];
      if (!ray.hit(a.x, b.x, c.x, t, w)) continue;
      if (t < t_lo || t > t_hi || !(t < best.t)) continue;
      best.t = t;
      for (int q = 0; q < 3; ++q) best.w[q] = w[q];
      best.cell[0] = i;
      best.cell[1] = j;
      best.cell[2] = k;
      best.cell_case = static_cast<int>(cc);
      best.triangle = tri;
      best.p[0] = a;
      best.p[1] = b;
      best.p[2] = c;
      best.found = true;
    }
  }

  /// The slack, in index units, by which a triangle's float points can stray out of their cell:
  /// a few float ulps of the largest world coordinate of the volume, mapped to index space.
  double index_slack() const noexcept {
    const grid_geometry& g = pg.geo;
    double wmax = 0.0;
    for (int c = 0; c < 8; ++c) {
      const double q[3] = {g.base[0] + double((c & 1) ? n[0] - 1 : 0),
                           g.base[1] + double((c & 2) ? n[1] - 1 : 0),
                           g.base[2] + double((c & 4) ? n[2] - 1 : 0)};
      for (int r = 0; r < 3; ++r)
        wmax = std::max(wmax, std::fabs(g.offset[r] + g.A[3 * r] * q[0] + g.A[3 * r + 1] * q[1] +
                                        g.A[3 * r + 2] * q[2]));
    }
    double ainv = 0.0;
    for (int r = 0; r < 3; ++r)
      ainv = std::max(ainv, std::fabs(pg.Ainv[3 * r]) + std::fabs(pg.Ainv[3 * r + 1]) +
                                std::fabs(pg.Ainv[3 * r + 2]));
    const double slack = 8.0 * std::ldexp(1.0, -24) * wmax * ainv + 1e-9;
    return std::min(slack, 0.25);
  }

  std::optional<surface_hit> pick(const checked_ray& r) const {
    if (none_inside) return std::nullopt;
    const sheared_ray sray(r);
    const std::array<double, 3> o = world_to_local_index(pg, r.origin);
    const std::array<double, 3> d = world_to_index_direction(pg, r.dir);
    const double eps = index_slack();

    // Clip the ray to the box of the samples, grown by the slack.
    double t_lo = 0.0, t_hi = r.max_distance;
    for (int a = 0; a < 3; ++a) {
      const double lo = -eps, hi = double(n[a] - 1) + eps;
      if (!std::isfinite(o[a]) || !std::isfinite(d[a])) return std::nullopt;
      if (d[a] == 0.0) {
        if (o[a] < lo || o[a] > hi) return std::nullopt;
        continue;
      }
      double ta = (lo - o[a]) / d[a], tb = (hi - o[a]) / d[a];
      if (ta > tb) std::swap(ta, tb);
      t_lo = std::max(t_lo, ta);
      t_hi = std::min(t_hi, tb);
    }
    if (!(t_lo <= t_hi)) return std::nullopt;

    // The cell the clipped ray starts in, and the DDA's state.
    std::int64_t c[3];
    double t_next[3], t_delta[3];
    int step[3];
    for (int a = 0; a < 3; ++a) {
      const double p = o[a] + d[a] * t_lo;
      c[a] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(p)), 0, n[a] - 2);
      if (d[a] > 0.0) {
        step[a] = 1;
        t_next[a] = (double(c[a] + 1) - o[a]) / d[a];
        t_delta[a] = 1.0 / d[a];
      } else if (d[a] < 0.0) {
        step[a] = -1;
        t_next[a] = (double(c[a]) - o[a]) / d[a];
        t_delta[a] = -1.0 / d[a];
      } else {
        step[a] = 0;
        t_next[a] = t_delta[a] = std::numeric_limits<double>::infinity();
      }
    }

    best_triangle best;
    // Cells tested lately (a ray along a face visits each neighbour from several cells).
    std::int64_t recent[8];
    int recent_n = 0, recent_at = 0;
    auto test_once = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
      const std::int64_t id = i + n[0] * (j + n[1] * k);
      for (int q = 0; q < recent_n; ++q)
        if (recent[q] == id) return;
      recent[recent_at] = id;
      recent_at = (recent_at + 1) & 7;
      recent_n = std::min(recent_n + 1, 8);
      test_cell(i, j, k, sray, 0.0, r.max_distance, best);
    };

    double t0 = t_lo;
    const std::int64_t max_steps = n[0] + n[1] + n[2] + 8;
    for (std::int64_t steps = 0; steps < max_steps; ++steps) {
      const double t1 = std::min({t_next[0], t_next[1], t_next[2]});
      const double ta = std::max(t0, t_lo), tb = std::min(t1, t_hi);
      // Where the ray runs within the slack of a face of this cell, the cell beyond the face
      // may hold a triangle the ray meets here: test it too.
      int lo_off[3], hi_off[3];
      for (int a = 0; a < 3; ++a) {
        const double pa = o[a] + d[a] * ta, pb = o[a] + d[a] * std::max(ta, tb);
        const double lo = std::min(pa, pb), hi = std::max(pa, pb);
        lo_off[a] = (c[a] > 0 && lo - double(c[a]) < eps) ? -1 : 0;
        hi_off[a] = (c[a] + 2 < n[a] && double(c[a] + 1) - hi < eps) ? 1 : 0;
      }
      if ((lo_off[0] | hi_off[0] | lo_off[1] | hi_off[1] | lo_off[2] | hi_off[2]) == 0) {
        test_cell(c[0], c[1], c[2], sray, 0.0, r.max_distance, best);
      } else {
        for (int dz = lo_off[2]; dz <= hi_off[2]; ++dz)
          for (int dy = lo_off[1]; dy <= hi_off[1]; ++dy)
            for (int dx = lo_off[0]; dx <= hi_off[0]; ++dx)
              test_once(c[0] + dx, c[1] + dy, c[2] + dz);
      }
      // Every triangle the ray meets before t1 has been tested: the first hit is final.
      if (best.found && best.t <= t1) break;
      if (t1 > t_hi) break;
      const int a = t_next[0] <= t_next[1] ? (t_next[0] <= t_next[2] ? 0 : 2)
                                           : (t_next[1] <= t_next[2] ? 1 : 2);
      t0 = t_next[a];
      if (c[a] + step[a] < 0 || c[a] + step[a] > n[a] - 2) {
        // Past the last cell along this axis: the clip keeps the rest of the ray within the
        // slack of that face (a ray along a boundary face, rounded just outside it), so it stays
        // in this layer of cells until t_hi.
        t_next[a] = std::numeric_limits<double>::infinity();
        continue;
      }
      c[a] += step[a];
      t_next[a] += t_delta[a];
    }
    if (!best.found) return std::nullopt;
    return finish(best, r);
  }

  surface_hit finish(const best_triangle& b, const checked_ray& r) const {
    surface_hit h;
    h.distance = b.t;
    for (int a = 0; a < 3; ++a) h.cell[a] = static_cast<std::int64_t>(pg.geo.base[a]) + b.cell[a];
    h.cell_case = static_cast<std::uint8_t>(b.cell_case);
    h.triangle = b.triangle;
    // Weights clamped into [0, 1] and renormalized: rounding can leave one a hair below 0.
    double w[3], sum = 0.0;
    for (int q = 0; q < 3; ++q) sum += (w[q] = std::clamp(b.w[q], 0.0, 1.0));
    for (int q = 0; q < 3; ++q) h.barycentric[q] = sum > 0.0 ? w[q] / sum : 1.0 / 3.0;
    for (int q = 0; q < 3; ++q)
      for (int a = 0; a < 3; ++a) h.vertices[q][a] = b.p[q].x[a];
    const auto& v = h.vertices;
    for (int a = 0; a < 3; ++a)
      h.position[a] = double(v[0][a]) + h.barycentric[1] * (double(v[1][a]) - double(v[0][a])) +
                      h.barycentric[2] * (double(v[2][a]) - double(v[0][a]));
    for (int q = 0; q < 3; ++q) h.vertex_normals[q] = normal_at(b.p[q]);
    double nn[3], len2 = 0.0;
    for (int a = 0; a < 3; ++a) {
      nn[a] = h.barycentric[0] * h.vertex_normals[0][a] + h.barycentric[1] * h.vertex_normals[1][a] +
              h.barycentric[2] * h.vertex_normals[2][a];
      len2 += nn[a] * nn[a];
    }
    const double len = std::sqrt(len2);
    if (len > 0.0 && std::isfinite(len))
      for (int a = 0; a < 3; ++a) h.normal[a] = nn[a] / len;
    const double e1[3] = {double(v[1][0]) - v[0][0], double(v[1][1]) - v[0][1],
                          double(v[1][2]) - v[0][2]};
    const double e2[3] = {double(v[2][0]) - v[0][0], double(v[2][1]) - v[0][1],
                          double(v[2][2]) - v[0][2]};
    const double fn[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                          e1[0] * e2[1] - e1[1] * e2[0]};
    const double fl = std::sqrt(fn[0] * fn[0] + fn[1] * fn[1] + fn[2] * fn[2]);
    if (fl > 0.0 && std::isfinite(fl))
      for (int a = 0; a < 3; ++a) h.face_normal[a] = fn[a] / fl;
    h.front_face = h.face_normal[0] * r.dir[0] + h.face_normal[1] * r.dir[1] +
                       h.face_normal[2] * r.dir[2] < 0.0;
    // Extra arrays: onto each point as flying_edges_3d interpolates them, then to the hit.
    std::size_t total = 0;
    for (const pick_attribute& at : attributes) total += static_cast<std::size_t>(at.components);
    h.attributes.assign(total, 0.0);
    std::size_t off = 0;
    std::vector<double> tmp;
    for (const pick_attribute& at : attributes) {
      tmp.assign(static_cast<std::size_t>(at.components), 0.0);
      for (int q = 0; q < 3; ++q) {
        const edge_point& e = b.p[q];
        const std::int64_t id0 = e.i * at.inc[0] + e.j * at.inc[1] + e.k * at.inc[2];
        at.fn(at.data, at.components, id0, id0 + at.inc[e.axis], e.t, tmp.data());
        for (int m = 0; m < at.components; ++m)
          h.attributes[off + static_cast<std::size_t>(m)] += h.barycentric[q] * tmp[m];
      }
      off += static_cast<std::size_t>(at.components);
    }
    return h;
  }
};

template <class T>
std::optional<surface_hit> pick_typed(const volume_view& v, double value, const checked_ray& r,
                                      const pick_options& opt) {
  surface_picker<T> p;
  p.s = static_cast<const T*>(v.data) + v.component;
  const auto inc = v.effective_increments();
  for (int a = 0; a < 3; ++a) {
    p.n[a] = v.dims[a];
    p.inc[a] = inc[a];
  }
  set_threshold<T>(p, value);
  p.pg = make_pick_geometry(v);
  if (opt.ranges) {
    p.ranges = static_cast<const T*>(opt.ranges->data());
    p.range_stride = row_minmax_access::stride(v.dims[0]);
  }
  for (const point_array_view& a : opt.interpolate) {
    pick_attribute b{};
    b.data = a.data;
    b.components = a.components;
    if (a.increments[0] == 0 && a.increments[1] == 0 && a.increments[2] == 0) {
      b.inc[0] = a.components;
      b.inc[1] = a.components * v.dims[0];
      b.inc[2] = a.components * v.dims[0] * v.dims[1];
    } else {
      for (int q = 0; q < 3; ++q) b.inc[q] = a.increments[q];
    }
    b.fn = visit_scalar_type(a.type, [](auto tag) -> edge_attribute_fn {
      return &edge_attribute<typename decltype(tag)::type>;
    });
    p.attributes.push_back(b);
  }
  return p.pick(r);
}

template <class T>
int cell_triangles_typed(const volume_view& v, double value, const std::int64_t cell[3],
                         std::array<std::array<float, 3>, 3>* out) {
  surface_picker<T> p;
  p.s = static_cast<const T*>(v.data) + v.component;
  const auto inc = v.effective_increments();
  for (int a = 0; a < 3; ++a) {
    p.n[a] = v.dims[a];
    p.inc[a] = inc[a];
  }
  set_threshold<T>(p, value);
  p.pg = make_pick_geometry(v);
  const unsigned cc = p.cell_case(cell[0], cell[1], cell[2]);
  const cube_case& cs = cube_cases()[cc];
  for (int tri = 0; tri < cs.triangles; ++tri)
    for (int q = 0; q < 3; ++q) {
      const int e = cs.edges[3 * tri + q];
      const int corner = kEdgeCorners[e][0];
      const edge_point pt = p.point_on(cell[0] + (corner & 1), cell[1] + ((corner >> 1) & 1),
                                       cell[2] + ((corner >> 2) & 1), e >> 2);
      for (int a = 0; a < 3; ++a) out[tri][q][a] = pt.x[a];
    }
  return cs.triangles;
}

}  // namespace

int cell_triangles(const volume_view& volume, double value, const std::int64_t cell[3],
                   std::array<std::array<float, 3>, 3> out[5]) {
  return visit_scalar_type(volume.type, [&](auto tag) {
    return cell_triangles_typed<typename decltype(tag)::type>(volume, value, cell, out);
  });
}

}  // namespace detail

std::optional<surface_hit> pick_surface(const volume_view& volume, double value,
                                        const pick_ray& ray, const pick_options& options) {
  volume.validate();
  for (int a = 0; a < 3; ++a)
    if (volume.dims[a] < 2)
      throw error("fleet: pick_surface needs at least 2 samples along every axis (axis " +
                  std::to_string(a) + " has " + std::to_string(volume.dims[a]) + ")");
  if (!std::isfinite(value)) throw error("fleet: the pick's contour value must be finite");
  if (options.ranges && !options.ranges->matches(volume))
    throw error("fleet: pick_options::ranges were computed for another volume view");
  for (const point_array_view& a : options.interpolate) {
    if (!a.data) throw error("fleet: attribute array '" + a.name + "' has no data");
    if (a.components < 1) throw error("fleet: attribute array '" + a.name + "' has no components");
  }
  const detail::checked_ray r = detail::check_ray(ray);
  return detail::visit_scalar_type(volume.type, [&](auto tag) {
    return detail::pick_typed<typename decltype(tag)::type>(volume, value, r, options);
  });
}

}  // namespace fleet
