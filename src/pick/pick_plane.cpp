// pick_plane: where a ray meets a slicing plane, and the volume's value there (trilinear).
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "core/scalar_dispatch.h"
#include "fleet/pick.h"
#include "pick/pick_geometry.h"

namespace fleet {
namespace detail {
namespace {

/// Trilinear interpolation of the contoured component at local index @p u (clamped into the
/// samples; an axis with one sample takes that sample).
template <class T>
double trilinear(const volume_view& v, const std::array<double, 3>& u) {
  const T* s = static_cast<const T*>(v.data) + v.component;
  const auto inc = v.effective_increments();
  std::int64_t i0[3];
  double f[3];
  std::int64_t step[3];
  for (int a = 0; a < 3; ++a) {
    const double x = std::clamp(u[a], 0.0, double(v.dims[a] - 1));
    i0[a] = std::min<std::int64_t>(static_cast<std::int64_t>(std::floor(x)),
                                   std::max<std::int64_t>(0, v.dims[a] - 2));
    f[a] = x - double(i0[a]);
    step[a] = v.dims[a] > 1 ? inc[a] : 0;
  }
  const T* p = s + i0[0] * inc[0] + i0[1] * inc[1] + i0[2] * inc[2];
  auto at = [&](int dx, int dy, int dz) {
    return static_cast<double>(p[dx * step[0] + dy * step[1] + dz * step[2]]);
  };
  // Corners with weight 0 are still read (and a NaN there gives NaN, as documented).
  double r = 0.0;
  for (int c = 0; c < 8; ++c) {
    const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
    const double w = (dx ? f[0] : 1.0 - f[0]) * (dy ? f[1] : 1.0 - f[1]) * (dz ? f[2] : 1.0 - f[2]);
    r += w * at(dx, dy, dz);
  }
  return r;
}

}  // namespace
}  // namespace detail

std::optional<plane_hit> pick_plane(const volume_view& volume, const std::array<double, 3>& point,
                                    const std::array<double, 3>& normal, const pick_ray& ray) {
  volume.validate();
  const detail::checked_ray r = detail::check_ray(ray);
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(point[a])) throw error("fleet: pick_plane's point is not finite");
    if (!std::isfinite(normal[a])) throw error("fleet: pick_plane's normal is not finite");
  }
  if (normal[0] == 0.0 && normal[1] == 0.0 && normal[2] == 0.0)
    throw error("fleet: pick_plane's normal is zero");
  const detail::pick_geometry pg = detail::make_pick_geometry(volume);

  const double m = std::max({std::fabs(normal[0]), std::fabs(normal[1]), std::fabs(normal[2])});
  const double nn[3] = {normal[0] / m, normal[1] / m, normal[2] / m};
  const double denom = nn[0] * r.dir[0] + nn[1] * r.dir[1] + nn[2] * r.dir[2];
  // Parallel, or within about 1e-12 radians of it (numerically the same: any hit would be
  // arbitrarily far along the ray, or the whole ray).
  const double nlen = std::sqrt(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]);
  if (std::fabs(denom) <= 1e-12 * nlen) return std::nullopt;
  const double num = nn[0] * (point[0] - r.origin[0]) + nn[1] * (point[1] - r.origin[1]) +
                     nn[2] * (point[2] - r.origin[2]);
  const double t = num / denom;
  if (!std::isfinite(t) || t < 0.0 || t > r.max_distance) return std::nullopt;
  plane_hit h;
  h.distance = t;
  for (int a = 0; a < 3; ++a) h.position[a] = r.origin[a] + t * r.dir[a];
  const std::array<double, 3> u = detail::world_to_local_index(pg, h.position);
  // Inside the box of the samples, with a little slack for rounding on its faces.
  for (int a = 0; a < 3; ++a) {
    const double slack = 1e-9 * std::max(1.0, double(volume.dims[a]));
    if (!std::isfinite(u[a]) || u[a] < -slack || u[a] > double(volume.dims[a] - 1) + slack)
      return std::nullopt;
    h.index[a] = std::clamp(u[a], 0.0, double(volume.dims[a] - 1)) + pg.geo.base[a];
  }
  const std::array<double, 3> uc = {h.index[0] - pg.geo.base[0], h.index[1] - pg.geo.base[1],
                                    h.index[2] - pg.geo.base[2]};
  h.value = detail::visit_scalar_type(volume.type, [&](auto tag) {
    return detail::trilinear<typename decltype(tag)::type>(volume, uc);
  });
  return h;
}

}  // namespace fleet
