// The pickers' brute-force reference: Moller-Trumbore (Moller and Trumbore, "Fast, Minimum
// Storage Ray/Triangle Intersection", JGT 1997) in double over every triangle of an extracted
// mesh, and the vector arithmetic the pick tests share. Knows nothing of the pickers.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "fleet/mesh.h"

namespace fleet::test {

using vec3 = std::array<double, 3>;

inline vec3 sub(const vec3& a, const vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline vec3 cross(const vec3& a, const vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double dot(const vec3& a, const vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline vec3 unit(const vec3& a) {
  const double l = std::sqrt(dot(a, a));
  return {a[0] / l, a[1] / l, a[2] / l};
}
/// The three coordinates at full precision, for failure messages.
inline std::string text(const vec3& a) {
  char b[128];
  std::snprintf(b, sizeof b, "%.17g %.17g %.17g", a[0], a[1], a[2]);
  return b;
}
/// Point @p id of @p m in double.
inline vec3 mesh_point(const fleet::triangle_mesh& m, std::int64_t id) {
  return {m.points[3 * id], m.points[3 * id + 1], m.points[3 * id + 2]};
}

/// Calls hit(t, triangle, faces_ray) for every triangle of @p m that the ray from @p o along
/// the unit @p d meets at t in [-1e-9, tmax] with barycentric weights all >= -slack (slack > 0
/// takes grazing hits, slack < 0 only clear ones); faces_ray: its right-hand normal points back
/// at the ray. Triangles seen edge-on (|det| <= 1e-14 of their edges' product) are skipped.
template <class Hit>
void for_each_ray_hit(const fleet::triangle_mesh& m, const vec3& o, const vec3& d, double tmax,
                      double slack, Hit&& hit) {
  for (std::int64_t t = 0; t < m.cell_count(); ++t) {
    const vec3 a = mesh_point(m, m.cell_vertex(t, 0)), b = mesh_point(m, m.cell_vertex(t, 1)),
               c = mesh_point(m, m.cell_vertex(t, 2));
    const vec3 e1 = sub(b, a), e2 = sub(c, a);
    const vec3 p = cross(d, e2);
    const double det = dot(e1, p);
    const double scale = std::sqrt(dot(e1, e1) * dot(e2, e2));
    if (std::fabs(det) <= 1e-14 * scale) continue;
    const double inv = 1.0 / det;
    const vec3 s = sub(o, a);
    const double u = dot(s, p) * inv;
    if (u < -slack || u > 1.0 + slack) continue;
    const vec3 q = cross(s, e1);
    const double v = dot(d, q) * inv;
    if (v < -slack || u + v > 1.0 + slack) continue;
    const double tt = dot(e2, q) * inv;
    if (tt < -1e-9 || tt > tmax) continue;
    hit(tt, t, dot(cross(e1, e2), d) < 0);
  }
}

}  // namespace fleet::test
