// The pickers' brute-force reference: Moller-Trumbore (Moller and Trumbore, "Fast, Minimum
// Storage Ray/Triangle Intersection", JGT 1997) in double over every triangle of an extracted
// mesh, the rays the pick tests shoot, and the vector arithmetic they share. Knows nothing of the
// pickers.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "fleet/mesh.h"
#include "fleet/volume.h"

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

/// Rays of every kind around a mesh with bounds [@p lo, @p hi] of volume @p v, for the pickers'
/// tests: random origins inside and outside the bounds aimed near the centre or anywhere
/// (@p random_count of them); through mesh vertices and edge midpoints from outside, and along
/// mesh edges; along grid lines and on cell faces, axis-aligned, both ways; from the centre in
/// every direction; and pointing away from the volume (misses). Deterministic in @p seed.
inline std::vector<std::pair<vec3, vec3>> pick_test_rays(const fleet::triangle_mesh& m,
                                                         const vec3& lo, const vec3& hi,
                                                         const fleet::volume_view& v,
                                                         int random_count, unsigned seed) {
  std::vector<std::pair<vec3, vec3>> rays;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  const vec3 c = {(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2};
  const double ext = std::sqrt(dot(sub(hi, lo), sub(hi, lo))) + 1.0;
  auto random_dir = [&] { return unit({g(rng), g(rng), g(rng)}); };
  // Random: origins inside and outside the bounds, aimed near the centre or anywhere.
  for (int n = 0; n < random_count; ++n) {
    vec3 o;
    for (int a = 0; a < 3; ++a) o[a] = c[a] + (u01(rng) - 0.5) * 1.6 * ext;
    vec3 d = (n % 2)
                 ? random_dir()
                 : sub({c[0] + (u01(rng) - 0.5) * ext * 0.5, c[1] + (u01(rng) - 0.5) * ext * 0.5,
                        c[2] + (u01(rng) - 0.5) * ext * 0.5},
                       o);
    if (dot(d, d) == 0) d = {1, 0, 0};
    rays.push_back({o, d});
  }
  const std::int64_t nt = m.cell_count();
  if (nt > 0) {
    // Through mesh vertices and along mesh edges (at their midpoints), from outside.
    for (int n = 0; n < random_count / 4; ++n) {
      const std::int64_t t = static_cast<std::int64_t>(u01(rng) * double(nt)) % nt;
      const vec3 p0 = mesh_point(m, m.cell_vertex(t, 0)), p1 = mesh_point(m, m.cell_vertex(t, 1));
      const vec3 target =
          (n % 2) ? p0 : vec3{(p0[0] + p1[0]) / 2, (p0[1] + p1[1]) / 2, (p0[2] + p1[2]) / 2};
      const vec3 d = random_dir();
      const vec3 o = {target[0] - d[0] * ext, target[1] - d[1] * ext, target[2] - d[2] * ext};
      rays.push_back({o, d});
      // The same point along the mesh edge's own direction (a ray along a triangle edge).
      const vec3 e = sub(p1, p0);
      if (dot(e, e) > 0)
        rays.push_back({{p0[0] - e[0] * 3, p0[1] - e[1] * 3, p0[2] - e[2] * 3}, e});
    }
  }
  // Along grid lines and cell faces: axis-aligned rays at sample positions (index space) and
  // on faces between samples, from outside the volume, both ways.
  const auto inc_world = [&](const vec3& q) {  // local index -> world, as the view places it
    vec3 w;
    for (int row = 0; row < 3; ++row) {
      w[row] = v.origin[row];
      for (int col = 0; col < 3; ++col)
        w[row] +=
            v.direction[3 * row + col] * v.spacing[col] * (double(v.extent_begin[col]) + q[col]);
    }
    return w;
  };
  for (int axis = 0; axis < 3; ++axis) {
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    for (int n = 0; n < random_count / 8; ++n) {
      vec3 q0{}, q1{};
      const double f1 = std::floor(u01(rng) * double(v.dims[a1] - 1));
      const double f2 = (n % 2) ? std::floor(u01(rng) * double(v.dims[a2] - 1))
                                : u01(rng) * double(v.dims[a2] - 1);  // on a face
      q0[a1] = q1[a1] = f1;
      q0[a2] = q1[a2] = f2;
      q0[axis] = (n % 4 < 2) ? -2.0 : double(v.dims[axis]) + 1.0;
      q1[axis] = (n % 4 < 2) ? double(v.dims[axis]) + 1.0 : -2.0;
      const vec3 w0 = inc_world(q0), w1 = inc_world(q1);
      rays.push_back({w0, sub(w1, w0)});
    }
  }
  // Starting inside, at the centre, all directions; and missing: pointing away from outside.
  for (int n = 0; n < random_count / 8; ++n) {
    rays.push_back({c, random_dir()});
    const vec3 d = random_dir();
    rays.push_back({{c[0] + d[0] * 2 * ext, c[1] + d[1] * 2 * ext, c[2] + d[2] * 2 * ext}, d});
  }
  return rays;
}

}  // namespace fleet::test
