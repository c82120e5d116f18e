// The cell walk the pickers share: a 3D DDA (Amanatides and Woo, "A Fast Voxel Traversal
// Algorithm for Ray Tracing", Eurographics 1987) over the cells a ray crosses, with the
// neighbours it runs within rounding of. Internal.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "pick/pick_geometry.h"

namespace fleet::detail {

/// The slack, in index units, by which a triangle's float points can stray out of their cell:
/// a few float ulps of the largest world coordinate of the volume, mapped to index space.
inline double index_slack(const std::int64_t n[3], const pick_geometry& pg) noexcept {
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

/// Walks the cells of a volume of @p n samples a side that @p r crosses, nearest first, calling
/// test(i, j, k) (view indices of the cell's lower corner) for each, and for each neighbour
/// across a face the ray runs within rounding of; stops once best_t() (the nearest hit so far,
/// infinity for none) lies before the ray leaves the current cell: no later cell can hold a
/// nearer hit. Each cell's triangles may stray out of it by index_slack(), so the ray is clipped
/// to the box grown by that much.
template <class Test, class BestT>
void walk_cells(const std::int64_t n[3], const pick_geometry& pg, const checked_ray& r, Test&& test,
                BestT&& best_t) {
  const std::array<double, 3> o = world_to_local_index(pg, r.origin);
  const std::array<double, 3> d = world_to_index_direction(pg, r.dir);
  const double eps = index_slack(n, pg);

  // Clip the ray to the box of the samples, grown by the slack.
  double t_lo = 0.0, t_hi = r.max_distance;
  for (int a = 0; a < 3; ++a) {
    const double lo = -eps, hi = double(n[a] - 1) + eps;
    if (!std::isfinite(o[a]) || !std::isfinite(d[a])) return;
    if (d[a] == 0.0) {
      if (o[a] < lo || o[a] > hi) return;
      continue;
    }
    double ta = (lo - o[a]) / d[a], tb = (hi - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t_lo = std::max(t_lo, ta);
    t_hi = std::min(t_hi, tb);
  }
  if (!(t_lo <= t_hi)) return;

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
    test(i, j, k);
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
      test(c[0], c[1], c[2]);
    } else {
      for (int dz = lo_off[2]; dz <= hi_off[2]; ++dz)
        for (int dy = lo_off[1]; dy <= hi_off[1]; ++dy)
          for (int dx = lo_off[0]; dx <= hi_off[0]; ++dx)
            test_once(c[0] + dx, c[1] + dy, c[2] + dz);
    }
    // Every triangle the ray meets before t1 has been tested: the first hit is final.
    const double bt = best_t();
    if (bt < std::numeric_limits<double>::infinity() && bt <= t1) break;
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
}

}  // namespace fleet::detail
