// Pass 4 of the plane cut, the points: for each x-row of the bands, its x-edge crossing, then
// its crossed y-edges, then its crossed z-edges (in increasing x), each placed where the plane
// function, evaluated at the edge's two ends as VTK evaluates it, is 0, with the samples (and
// the attributes) interpolated there. A template on the scalar type; plane_cut.cpp instantiates
// it for every type. Internal.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include "core/point_arrays.h"
#include "fleet/mesh.h"
#include "flying_edges/prefetch.h"
#include "slice/cut_passes.h"

namespace fleet::detail::slice {

/// Where the samples are and where the points go.
template <class T>
struct point_source {
  const T* s = nullptr;  // the chosen component of the first sample
  std::int64_t inc[3]{};
  double A[9];       // world = offset + A * (base + index)
  double offset[3];
  double base[3];
  float normal[3];   // the output normal (-unit plane normal)
  std::vector<attribute_binding> attributes;
};

/// A double as T: floating types rounded, integers truncated toward zero (as VTK's cutter
/// assigns its interpolated doubles) and clamped to T's range.
template <class T>
T to_scalar(double v) noexcept {
  if constexpr (std::is_floating_point_v<T>) {
    return static_cast<T>(v);
  } else {
    if (!(v == v)) return T{0};
    if (v <= static_cast<double>(std::numeric_limits<T>::min())) return std::numeric_limits<T>::min();
    if (v >= std::ldexp(1.0, std::numeric_limits<T>::digits)) return std::numeric_limits<T>::max();
    return static_cast<T>(v);
  }
}

template <class T>
void generate_points(const cut_context& c, const point_source<T>& src, const mesh_buffers& out) {
  const index_plane P = c.plane;
  const std::int64_t nx = c.nx, ny = c.ny, nz = c.nz;
  T* scalars = static_cast<T*>(out.scalars);
  // One point on the edge from sample (i, j, k) one step along `axis`. Inlined into its three
  // callers: as a call it reloaded the placement from the lambda's captures for every point.
  auto emit = [&](std::int64_t id, std::int64_t i, std::int64_t j, std::int64_t k,
                  int axis) __attribute__((always_inline)) {
    // Scalars, not arrays indexed by axis: a store to one element then a wider read of the
    // array stalls on store forwarding, once per point.
    const double xi = double(i), xj = double(j), xk = double(k);
    const double f0 = P.eval(xi, xj, xk);
    const double f1 = P.eval(xi + (axis == 0 ? 1.0 : 0.0), xj + (axis == 1 ? 1.0 : 0.0),
                             xk + (axis == 2 ? 1.0 : 0.0));
    double t = -f0 / (f1 - f0);
    // The classification comes from the rows' end values and t from the edge's own: where the
    // two round differently t leaves [0, 1] by an ulp; keep the point on its edge.
    if (!(t >= 0.0)) t = t < 0.0 ? 0.0 : 0.5;
    if (t > 1.0) t = 1.0;
    // base + index + t along the axis, summed in that order as before (the same doubles).
    const double b0 = src.base[0] + xi, b1 = src.base[1] + xj, b2 = src.base[2] + xk;
    const double i0 = axis == 0 ? b0 + t : b0;
    const double i1 = axis == 1 ? b1 + t : b1;
    const double i2 = axis == 2 ? b2 + t : b2;
    float* p = out.points + 3 * id;
    for (int r = 0; r < 3; ++r)
      p[r] = static_cast<float>(src.offset[r] + src.A[3 * r] * i0 + src.A[3 * r + 1] * i1 +
                                src.A[3 * r + 2] * i2);
    const std::int64_t s0 = i * src.inc[0] + j * src.inc[1] + k * src.inc[2];
    if (scalars) {
      const double v0 = static_cast<double>(src.s[s0]);
      const double v1 = static_cast<double>(src.s[s0 + src.inc[axis]]);
      scalars[id] = to_scalar<T>(v0 + t * (v1 - v0));
    }
    if (out.normals) {
      float* n = out.normals + 3 * id;
      n[0] = src.normal[0];
      n[1] = src.normal[1];
      n[2] = src.normal[2];
    }
    for (std::size_t a = 0; a < src.attributes.size(); ++a) {
      const attribute_binding& at = src.attributes[a];
      const std::int64_t a0 = i * at.inc[0] + j * at.inc[1] + k * at.inc[2];
      at.interpolate(at.data, at.components, a0, a0 + at.inc[axis], t, out.attributes[a], id);
    }
  };
  // Rows along y or z (plane_cut_stats::row_axis) step a cache line or more from sample to
  // sample, which the hardware prefetcher does not follow: a run of points along such a row asks
  // for the samples a few points ahead.
  constexpr std::int64_t kRunAhead = 8;
  const bool strided = scalars && std::abs(src.inc[0]) * std::int64_t(sizeof(T)) >= 64;
  auto emit_run = [&](std::int64_t& id, std::int64_t i0, std::int64_t i1, std::int64_t j,
                      std::int64_t k, int axis) {
    if (!strided) {
      for (std::int64_t i = i0; i < i1; ++i) emit(id++, i, j, k, axis);
      return;
    }
    const T* row = src.s + j * src.inc[1] + k * src.inc[2];
    for (std::int64_t i = i0; i < i1; ++i) {
      if (i + kRunAhead < i1) {
        const T* p = row + (i + kRunAhead) * src.inc[0];
        prefetch_line(p);
        prefetch_line(p + src.inc[axis]);
      }
      emit(id++, i, j, k, axis);
    }
  };
  auto emit_set = [&](std::int64_t& id, const edge_set& es, std::int64_t j, std::int64_t k, int axis) {
    emit_run(id, es.a0, es.a1, j, k, axis);
    emit_run(id, es.b0, es.b1, j, k, axis);
  };
  // The samples a row's points read lie near its step in three rows of the volume, a cache
  // miss each (the rows are far apart): ask for those of a row some way ahead, so that the
  // misses overlap instead of coming one after the other.
  constexpr std::int64_t kAhead = 16;
  auto prefetch_row = [&](std::int64_t r, std::int64_t j, std::int64_t k) {
    if (!scalars) return;
    const std::int64_t m = std::min<std::int64_t>(c.rows[r].m, nx - 2);
    const T* p = src.s + m * src.inc[0] + j * src.inc[1] + k * src.inc[2];
    prefetch_line(p);
    if (j + 1 < ny) prefetch_line(p + src.inc[1]);
    if (k + 1 < nz) prefetch_line(p + src.inc[2]);
  };
  sliced_for(c.opt->cancel, c.x_rows, rows_per_task(c, 2048, 1024), [&](std::int64_t b, std::int64_t e) {
    // Rows b .. b + kAhead first; then each row asks for the one kAhead after it.
    const std::int64_t pend = std::min(e, b + kAhead);
    for_rows(c.xbands, nz, b, pend, [&](std::int64_t r, std::int64_t j, std::int64_t k) { prefetch_row(r, j, k); });
    for_rows(c.xbands, nz, b, e, [&](std::int64_t r, std::int64_t j, std::int64_t k) {
      if (r + kAhead < e) {
        // The row kAhead further: in this slice, or (rarely) a later one.
        const band& bk = c.xbands[k];
        const std::int64_t ahead = r + kAhead;
        if (ahead < bk.first + (bk.j1 - bk.j0)) prefetch_row(ahead, bk.j0 + (ahead - bk.first), k);
        else for_rows(c.xbands, nz, ahead, ahead + 1, prefetch_row);
      }
      const row_class& row = c.rows[r];
      std::int64_t id = c.point_base[r];
      if (row.m < nx - 1) emit(id++, row.m, j, k, 0);
      if (j + 1 < ny)
        if (const std::int64_t o = c.row_at(j + 1, k); o >= 0)
          emit_set(id, crossed(row, c.rows[o], nx), j, k, 1);
      if (k + 1 < nz)
        if (const std::int64_t o = c.row_at(j, k + 1); o >= 0)
          emit_set(id, crossed(row, c.rows[o], nx), j, k, 2);
    });
  });
}

}  // namespace fleet::detail::slice
