// Pass 4 of Flying Edges 3D: revisit each row of cells that holds the surface, and write its
// points (with normals, gradients, scalars and attributes) and triangles at the ids that pass 3
// assigned (LDAV 2015, section 4.4). Internal; included by flying_edges_3d.cpp.
#pragma once

#include <cmath>

#include "flying_edges/fe3d_context.h"
#include "flying_edges/pass2_count_impl.h"

namespace fleet::detail {

/// Interpolation parameter of the crossing between samples a (t = 0) and b (t = 1), computed in
/// double so that integer differences never wrap; clamped, and the midpoint when undefined (NaN
/// or infinite samples).
inline double crossing_t(double value, double a, double b) noexcept {
  const double t = (value - a) / (b - a);
  if (!(t >= 0.0)) return t < 0.0 ? 0.0 : 0.5;  // NaN -> midpoint
  return t > 1.0 ? 1.0 : t;
}

template <class T>
struct fe3d_point_writer {
  const fe3d_context<T>& c;

  /// Index-space gradient (in world units along each index axis) at sample (i, j, k): central
  /// differences inside, one-sided on the border.
  void sample_gradient(std::int64_t i, std::int64_t j, std::int64_t k, double g[3]) const {
    const std::int64_t idx[3] = {i, j, k};
    const std::int64_t n[3] = {c.nx, c.ny, c.nz};
    const T* p = &c.at(i, j, k);
    for (int a = 0; a < 3; ++a) {
      const std::int64_t st = c.inc[a];
      if (idx[a] == 0) {
        g[a] = (static_cast<double>(p[st]) - static_cast<double>(p[0])) * c.geo.inv_h[a];
      } else if (idx[a] == n[a] - 1) {
        g[a] = (static_cast<double>(p[0]) - static_cast<double>(p[-st])) * c.geo.inv_h[a];
      } else {
        g[a] = (static_cast<double>(p[st]) - static_cast<double>(p[-st])) * c.geo.inv_h2[a];
      }
    }
  }

  /// Writes point @p id on the edge from sample (i, j, k) one step along @p axis.
  void write(std::int64_t id, int axis, std::int64_t i, std::int64_t j, std::int64_t k) const {
    const std::int64_t step = c.inc[axis];
    const T* p = &c.at(i, j, k);
    const double a = static_cast<double>(p[0]), b = static_cast<double>(p[step]);
    const double t = crossing_t(c.value, a, b);
    double q[3] = {static_cast<double>(i), static_cast<double>(j), static_cast<double>(k)};
    q[axis] += t;
    const grid_geometry& g = c.geo;
    float* x = c.out.points + 3 * id;
    if (g.diagonal) {
      x[0] = static_cast<float>(g.offset[0] + g.A[0] * q[0]);
      x[1] = static_cast<float>(g.offset[1] + g.A[4] * q[1]);
      x[2] = static_cast<float>(g.offset[2] + g.A[8] * q[2]);
    } else {
      for (int r = 0; r < 3; ++r)
        x[r] = static_cast<float>(g.offset[r] + g.A[3 * r] * q[0] + g.A[3 * r + 1] * q[1] +
                                  g.A[3 * r + 2] * q[2]);
    }
    if (c.out.normals || c.out.gradients) {
      double g0[3], g1[3];
      sample_gradient(i, j, k, g0);
      std::int64_t ijk1[3] = {i, j, k};
      ++ijk1[axis];
      sample_gradient(ijk1[0], ijk1[1], ijk1[2], g1);
      double gl[3];
      for (int r = 0; r < 3; ++r) gl[r] = g0[r] + t * (g1[r] - g0[r]);
      double gw[3];
      if (g.diagonal) {
        gw[0] = gl[0];
        gw[1] = gl[1];
        gw[2] = gl[2];
      } else {
        for (int r = 0; r < 3; ++r)
          gw[r] = g.G[3 * r] * gl[0] + g.G[3 * r + 1] * gl[1] + g.G[3 * r + 2] * gl[2];
      }
      if (c.out.gradients) {
        float* o = c.out.gradients + 3 * id;
        for (int r = 0; r < 3; ++r) o[r] = static_cast<float>(gw[r]);
      }
      if (c.out.normals) {
        float* o = c.out.normals + 3 * id;
        const double len = std::sqrt(gw[0] * gw[0] + gw[1] * gw[1] + gw[2] * gw[2]);
        if (len > 0.0 && std::isfinite(len)) {
          const double f = -1.0 / len;
          for (int r = 0; r < 3; ++r) o[r] = static_cast<float>(gw[r] * f);
        } else {
          o[0] = o[1] = o[2] = 0.0f;
        }
      }
    }
    if (c.out.scalars) static_cast<T*>(c.out.scalars)[id] = static_cast<T>(c.value);
    for (std::size_t n = 0; n < c.attributes.size(); ++n) {
      const attribute_binding& ab = c.attributes[n];
      const std::int64_t t0 = i * ab.inc[0] + j * ab.inc[1] + k * ab.inc[2];
      ab.interpolate(ab.data, ab.components, t0, t0 + ab.inc[axis], t, c.out.attributes[n], id);
    }
  }
};

template <class T>
void pass4_generate(const fe3d_context<T>& c, std::int64_t cell_row_begin,
                    std::int64_t cell_row_end) {
  const std::int64_t edges = c.nx - 1;
  const auto& cases = cube_cases();
  const std::int64_t cell_rows_y = c.ny - 1;
  const fe3d_point_writer<T> writer{c};
  for (std::int64_t cr = cell_row_begin; cr < cell_row_end; ++cr) {
    const std::int64_t j = cr % cell_rows_y, k = cr / cell_rows_y;
    const std::int64_t r0 = c.row_index(j, k), r1 = c.row_index(j + 1, k),
                       r2 = c.row_index(j, k + 1), r3 = c.row_index(j + 1, k + 1);
    const row_meta& own = c.rows[r0];
    const std::int64_t xl = own.cell_xl, xr = own.cell_xr;
    if (xl >= xr) continue;
    const std::uint8_t* e0 = c.xcases + r0 * edges;
    const std::uint8_t* e1 = c.xcases + r1 * edges;
    const std::uint8_t* e2 = c.xcases + r2 * edges;
    const std::uint8_t* e3 = c.xcases + r3 * edges;
    // Running ids: x-edges of the four rows; y-edges of rows (j, k) and (j, k+1); z-edges of
    // rows (j, k) and (j+1, k). No row has a crossing left of xl, so each starts at its base.
    const std::int64_t po = c.point_offset;
    std::int64_t x0 = po + c.point_base[r0], x1 = po + c.point_base[r1],
                 x2 = po + c.point_base[r2], x3 = po + c.point_base[r3];
    std::int64_t y0 = x0 + c.rows[r0].xpts, y2 = x2 + c.rows[r2].xpts;
    std::int64_t z0 = y0 + c.rows[r0].ypts, z1 = x1 + c.rows[r1].xpts + c.rows[r1].ypts;
    std::int64_t tri = c.tri_offset + c.tri_base[r0];
    // Edges this row of cells writes: its own x-, y- and z-edges, and those on the volume's
    // +y and +z faces that no other row of cells reaches.
    const bool jend = j == c.ny - 2, kend = k == c.nz - 2;
    unsigned owned = (1u << 0) | (1u << 4) | (1u << 8);
    if (jend) owned |= (1u << 1) | (1u << 10);
    if (kend) owned |= (1u << 2) | (1u << 6);
    if (jend && kend) owned |= (1u << 3);
    for (std::int64_t i = xl; i < xr; ++i) {
      const unsigned cc = e0[i] | (e1[i] << 2) | (e2[i] << 4) | (e3[i] << 6);
      if (cc == 0 || cc == 255) continue;
      const cube_case& cs = cases[cc];
      const unsigned mask = cs.edge_mask;
      const std::int64_t ids[12] = {x0, x1, x2, x3,
                                    y0, y0 + bit(mask, 4), y2, y2 + bit(mask, 6),
                                    z0, z0 + bit(mask, 8), z1, z1 + bit(mask, 10)};
      unsigned own_here = owned;
      if (i == edges - 1) {
        own_here |= (1u << 5) | (1u << 9);
        if (kend) own_here |= (1u << 7);
        if (jend) own_here |= (1u << 11);
      }
      for (unsigned todo = mask & own_here; todo; todo &= todo - 1) {
        const int e = __builtin_ctz(todo);
        const auto& corner = kEdgeCorners[e][0];
        writer.write(ids[e], e >> 2, i + (corner & 1), j + ((corner >> 1) & 1),
                     k + ((corner >> 2) & 1));
      }
      if (c.out.cells32) {
        std::int32_t* t = c.out.cells32 + 3 * tri;
        for (int n = 0; n < 3 * cs.triangles; ++n)
          t[n] = static_cast<std::int32_t>(ids[cs.edges[n]]);
      } else {
        std::int64_t* t = c.out.cells64 + 3 * tri;
        for (int n = 0; n < 3 * cs.triangles; ++n) t[n] = ids[cs.edges[n]];
      }
      tri += cs.triangles;
      x0 += bit(mask, 0);
      x1 += bit(mask, 1);
      x2 += bit(mask, 2);
      x3 += bit(mask, 3);
      y0 += bit(mask, 4);
      y2 += bit(mask, 6);
      z0 += bit(mask, 8);
      z1 += bit(mask, 10);
    }
  }
}

}  // namespace fleet::detail
