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
#include "pick/pick_ray_triangle.h"
#include "pick/pick_walk.h"

namespace fleet {
namespace detail {
namespace {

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
  using G =
      std::conditional_t<std::is_same_v<T, float> || (std::is_integral_v<T> && sizeof(T) <= 2),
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
    } else if (g.permutation) {
      for (int r = 0; r < 3; ++r) {
        const int col = g.perm[r];
        e.x[r] = static_cast<float>(g.offset[r] + g.A[3 * r + col] * q[col]);
      }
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
    int at[3] = {0, 1, 2};  // where gw[c] goes in the world
    const grid_geometry& g = pg.geo;
    if (g.diagonal) {
      for (int r = 0; r < 3; ++r) gw[r] = gl[r];
    } else if (g.permutation) {
      // In index order (the length summed so), each at its world axis.
      for (int r = 0; r < 3; ++r) {
        const int col = g.perm[r];
        gw[col] = static_cast<G>(g.G[3 * r + col]) * gl[col];
        at[col] = r;
      }
    } else {
      for (int r = 0; r < 3; ++r)
        gw[r] = static_cast<G>(g.G[3 * r]) * gl[0] + static_cast<G>(g.G[3 * r + 1]) * gl[1] +
                static_cast<G>(g.G[3 * r + 2]) * gl[2];
    }
    const G len = std::sqrt(gw[0] * gw[0] + gw[1] * gw[1] + gw[2] * gw[2]);
    std::array<float, 3> o{0.0f, 0.0f, 0.0f};
    if (len > G(0) && len < std::numeric_limits<G>::infinity()) {
      const G f = G(-1) / len;
      for (int c = 0; c < 3; ++c) o[at[c]] = static_cast<float>(gw[c] * f);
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

  std::optional<surface_hit> pick(const checked_ray& r) const {
    if (none_inside) return std::nullopt;
    const sheared_ray sray(r);
    best_triangle best;
    walk_cells(
        n, pg, r,
        [&](std::int64_t i, std::int64_t j, std::int64_t k) {
          test_cell(i, j, k, sray, 0.0, r.max_distance, best);
        },
        [&] { return best.found ? best.t : std::numeric_limits<double>::infinity(); });
    if (!best.found) return std::nullopt;
    return finish(best, r);
  }

  surface_hit finish(const best_triangle& b, const checked_ray& r) const {
    surface_hit h;
    h.distance = b.t;
    for (int a = 0; a < 3; ++a) h.cell[a] = static_cast<std::int64_t>(pg.geo.base[a]) + b.cell[a];
    h.cell_case = static_cast<std::uint8_t>(b.cell_case);
    h.triangle = b.triangle;
    for (int q = 0; q < 3; ++q)
      for (int a = 0; a < 3; ++a) h.vertices[q][a] = b.p[q].x[a];
    const triangle_hit_geometry geo(b.w, h.vertices, r.dir);
    h.barycentric = geo.barycentric;
    h.position = geo.position;
    h.face_normal = geo.face_normal;
    h.front_face = geo.front_face;
    for (int q = 0; q < 3; ++q) h.vertex_normals[q] = normal_at(b.p[q]);
    double nn[3], len2 = 0.0;
    for (int a = 0; a < 3; ++a) {
      nn[a] = h.barycentric[0] * h.vertex_normals[0][a] +
              h.barycentric[1] * h.vertex_normals[1][a] + h.barycentric[2] * h.vertex_normals[2][a];
      len2 += nn[a] * nn[a];
    }
    const double len = std::sqrt(len2);
    if (len > 0.0 && std::isfinite(len))
      for (int a = 0; a < 3; ++a) h.normal[a] = nn[a] / len;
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
