// The index-to-world map of a volume view as the contouring core forms it (make_grid_geometry),
// and its inverse, for the pickers.
// Internal.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include "fleet/volume.h"
#include "flying_edges/fe3d_context.h"

namespace fleet::detail {

struct pick_geometry {
  grid_geometry geo{};  // exactly what pass 4 places points with
  double Ainv[9]{};     // world - origin -> structured index
};

/// The geometry of @p v. @throw fleet::error when the map cannot be inverted in double (a
/// spacing so small or so large that its inverse overflows).
inline pick_geometry make_pick_geometry(const volume_view& v) {
  pick_geometry p;
  p.geo = make_grid_geometry(v);  // the core's own, so points and normals are bitwise its
  const grid_geometry& g = p.geo;
  // A^-1 = diag(1 / spacing) D^-1, and D^-1 = cof(D)^T / det = G^T.
  bool finite = true;
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col) {
      p.Ainv[3 * r + col] = g.G[3 * col + r] * g.inv_h[r];
      finite = finite && std::isfinite(p.Ainv[3 * r + col]);
    }
  if (!finite)
    throw error("fleet: the volume's index-to-world map cannot be inverted in double precision");
  return p;
}

/// World point @p w in structured-index coordinates counted from the view's first sample.
inline std::array<double, 3> world_to_local_index(const pick_geometry& p,
                                                  const std::array<double, 3>& w) {
  const double d[3] = {w[0] - p.geo.offset[0], w[1] - p.geo.offset[1], w[2] - p.geo.offset[2]};
  std::array<double, 3> u{};
  for (int r = 0; r < 3; ++r)
    u[r] =
        p.Ainv[3 * r] * d[0] + p.Ainv[3 * r + 1] * d[1] + p.Ainv[3 * r + 2] * d[2] - p.geo.base[r];
  return u;
}

/// World direction @p d in index units (no translation).
inline std::array<double, 3> world_to_index_direction(const pick_geometry& p,
                                                      const std::array<double, 3>& d) {
  std::array<double, 3> u{};
  for (int r = 0; r < 3; ++r)
    u[r] = p.Ainv[3 * r] * d[0] + p.Ainv[3 * r + 1] * d[1] + p.Ainv[3 * r + 2] * d[2];
  return u;
}

/// A checked, unit-direction copy of a ray: @throw fleet::error naming the problem.
struct checked_ray {
  std::array<double, 3> origin, dir;  // dir of unit length
  double max_distance;
};

template <class Ray>
checked_ray check_ray(const Ray& ray) {
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(ray.origin[a])) throw error("fleet: pick ray origin is not finite");
    if (!std::isfinite(ray.direction[a])) throw error("fleet: pick ray direction is not finite");
  }
  if (!(ray.max_distance >= 0.0))
    throw error("fleet: pick ray max_distance must be >= 0 (got " +
                std::to_string(ray.max_distance) + ")");
  // Scaled first so that neither tiny nor huge directions over- or underflow the length.
  double m = std::max(
      {std::fabs(ray.direction[0]), std::fabs(ray.direction[1]), std::fabs(ray.direction[2])});
  if (m == 0.0) throw error("fleet: pick ray direction is zero");
  const double s[3] = {ray.direction[0] / m, ray.direction[1] / m, ray.direction[2] / m};
  const double len = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
  checked_ray c{ray.origin, {s[0] / len, s[1] / len, s[2] / len}, ray.max_distance};
  return c;
}

}  // namespace fleet::detail
