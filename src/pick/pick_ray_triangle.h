// The watertight ray-triangle test the pickers share (Woop, Benthin, Wald, "Watertight
// Ray/Triangle Intersection", JCGT 2013). Internal.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "pick/pick_geometry.h"

namespace fleet::detail {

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

/// What both pickers report of a triangle hit: the barycentric weights clamped into [0, 1] and
/// renormalized (rounding can leave one a hair below 0), the position they give on the
/// triangle's float points (in double), the triangle's unit face normal ((0, 0, 0) when
/// degenerate) and whether the ray (unit @p dir) meets its front.
struct triangle_hit_geometry {
  std::array<double, 3> barycentric{}, position{}, face_normal{};
  bool front_face = false;

  triangle_hit_geometry(const double w_raw[3], const std::array<std::array<float, 3>, 3>& v,
                        const std::array<double, 3>& dir) {
    double w[3], sum = 0.0;
    for (int q = 0; q < 3; ++q) sum += (w[q] = std::clamp(w_raw[q], 0.0, 1.0));
    for (int q = 0; q < 3; ++q) barycentric[q] = sum > 0.0 ? w[q] / sum : 1.0 / 3.0;
    for (int a = 0; a < 3; ++a)
      position[a] = double(v[0][a]) + barycentric[1] * (double(v[1][a]) - double(v[0][a])) +
                    barycentric[2] * (double(v[2][a]) - double(v[0][a]));
    const double e1[3] = {double(v[1][0]) - v[0][0], double(v[1][1]) - v[0][1],
                          double(v[1][2]) - v[0][2]};
    const double e2[3] = {double(v[2][0]) - v[0][0], double(v[2][1]) - v[0][1],
                          double(v[2][2]) - v[0][2]};
    const double fn[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                          e1[0] * e2[1] - e1[1] * e2[0]};
    const double fl = std::sqrt(fn[0] * fn[0] + fn[1] * fn[1] + fn[2] * fn[2]);
    if (fl > 0.0 && std::isfinite(fl))
      for (int a = 0; a < 3; ++a) face_normal[a] = fn[a] / fl;
    front_face = face_normal[0] * dir[0] + face_normal[1] * dir[1] + face_normal[2] * dir[2] < 0.0;
  }
};

}  // namespace fleet::detail
