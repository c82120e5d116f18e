// Pass 4 of Flying Edges 3D: revisit each row of cells that holds the surface, and write its
// points (with normals, gradients, scalars and attributes) and triangles at the ids that pass 3
// assigned (LDAV 2015, section 4.4). Internal; included by flying_edges_3d.cpp.
#pragma once

#include <bit>
#include <cmath>
#include <type_traits>

#include "flying_edges/crossing.h"
#include "flying_edges/prefetch.h"
#include "flying_edges/fe3d_context.h"
#include "flying_edges/pass2_count_impl.h"

namespace fleet::detail::FLEET_FE_ISA {

/// Writes one point and its arrays. Grad (normals or gradients wanted) and Diag (axis-aligned
/// volume) are template parameters so that the common configurations run without per-point
/// tests for them.
template <class T, bool Grad, bool Diag>
struct fe3d_point_writer {
  // Samples of 16 bits or less, and floats, take their differences in float: exact for the
  // integers, and within an ulp or two of double for floats, far below the 1e-5 that normals are
  // compared at. Wider types need double.
  using G = std::conditional_t<std::is_same_v<T, float> ||
                                   (std::is_integral_v<T> && sizeof(T) <= 2),
                               float, double>;

  const fe3d_context<T>& c;

  explicit fe3d_point_writer(const fe3d_context<T>& context) : c(context) {}

  /// The gradient at sample (i, j, k) into @p g. (Remembering the last few samples' gradients,
  /// which neighbouring edges share, was measured to cost more than it saves.)
  void vertex_gradient(std::int64_t i, std::int64_t j, std::int64_t k, G g[3]) const {
    if (i > c.grad_lo[0] && j > c.grad_lo[1] && k > c.grad_lo[2] && i < c.grad_hi[0] &&
        j < c.grad_hi[1] && k < c.grad_hi[2]) {
      // Inside the volume: central differences only, without the border tests (the same
      // arithmetic as sample_gradient, so the result does not depend on the path).
      const T* p = &c.at(i, j, k);
      for (int r = 0; r < 3; ++r) {
        const std::int64_t st = c.inc[r];
        g[r] = (static_cast<G>(p[st]) - static_cast<G>(p[-st])) * static_cast<G>(c.geo.inv_h2[r]);
      }
    } else {
      sample_gradient<G>(i, j, k, g);
    }
  }

  /// Index-space gradient (in world units along each index axis) at sample (i, j, k): central
  /// differences inside, one-sided on the border (but not on a face with a halo); computed in G
  /// (float or double).
  template <class G>
  void sample_gradient(std::int64_t i, std::int64_t j, std::int64_t k, G g[3]) const {
    const std::int64_t idx[3] = {i, j, k};
    const T* p = &c.at(i, j, k);
    for (int a = 0; a < 3; ++a) {
      const std::int64_t st = c.inc[a];
      if (idx[a] <= c.grad_lo[a]) {
        g[a] = (static_cast<G>(p[st]) - static_cast<G>(p[0])) * static_cast<G>(c.geo.inv_h[a]);
      } else if (idx[a] >= c.grad_hi[a]) {
        g[a] = (static_cast<G>(p[0]) - static_cast<G>(p[-st])) * static_cast<G>(c.geo.inv_h[a]);
      } else {
        g[a] = (static_cast<G>(p[st]) - static_cast<G>(p[-st])) * static_cast<G>(c.geo.inv_h2[a]);
      }
    }
  }

  /// Writes point @p id on the edge from sample (i, j, k) one step along @p axis.
  void write(std::int64_t id, int axis, std::int64_t i, std::int64_t j, std::int64_t k) const {
    // One copy per axis: with the axis a run-time index, q[axis] += t went through memory and
    // stalled the vector load of q after it (a failed store-to-load forward, 18% of this pass).
    switch (axis) {
      case 0: write_on<0>(id, i, j, k); break;
      case 1: write_on<1>(id, i, j, k); break;
      default: write_on<2>(id, i, j, k); break;
    }
  }

  template <int Axis>
  void write_on(std::int64_t id, std::int64_t i, std::int64_t j, std::int64_t k) const {
    constexpr int axis = Axis;
    const std::int64_t step = c.inc[axis];
    const T* p = &c.at(i, j, k);
    const double a = static_cast<double>(p[0]), b = static_cast<double>(p[step]);
    const double t = crossing_t(c.value, a, b);
    const grid_geometry& g = c.geo;
    const double q[3] = {(g.base[0] + static_cast<double>(i)) + (axis == 0 ? t : 0.0),
                         (g.base[1] + static_cast<double>(j)) + (axis == 1 ? t : 0.0),
                         (g.base[2] + static_cast<double>(k)) + (axis == 2 ? t : 0.0)};
    float* x = c.out.points + 3 * id;
    if constexpr (Diag) {
      x[0] = static_cast<float>(g.offset[0] + g.A[0] * q[0]);
      x[1] = static_cast<float>(g.offset[1] + g.A[4] * q[1]);
      x[2] = static_cast<float>(g.offset[2] + g.A[8] * q[2]);
    } else {
      for (int r = 0; r < 3; ++r)
        x[r] = static_cast<float>(g.offset[r] + g.A[3 * r] * q[0] + g.A[3 * r + 1] * q[1] +
                                  g.A[3 * r + 2] * q[2]);
    }
    if constexpr (Grad) {
      // Samples of 16 bits or less, and floats, take their differences in float: exact for the
      // integers, and within an ulp or two of double for floats, far below the 1e-5 that normals
      // are compared at. Wider types need double.
      G g0[3], g1[3];
      vertex_gradient(i, j, k, g0);
      std::int64_t ijk1[3] = {i, j, k};
      ++ijk1[axis];
      vertex_gradient(ijk1[0], ijk1[1], ijk1[2], g1);
      const G tg = static_cast<G>(t);
      G gl[3];
      for (int r = 0; r < 3; ++r) gl[r] = g0[r] + tg * (g1[r] - g0[r]);
      G gw[3];
      if constexpr (Diag) {
        gw[0] = gl[0];
        gw[1] = gl[1];
        gw[2] = gl[2];
      } else {
        for (int r = 0; r < 3; ++r)
          gw[r] = static_cast<G>(g.G[3 * r]) * gl[0] + static_cast<G>(g.G[3 * r + 1]) * gl[1] +
                  static_cast<G>(g.G[3 * r + 2]) * gl[2];
      }
      if (c.out.gradients) {
        float* o = c.out.gradients + 3 * id;
        for (int r = 0; r < 3; ++r) o[r] = static_cast<float>(gw[r]);
      }
      if (c.out.normals) {
        float* o = c.out.normals + 3 * id;
        const G len = std::sqrt(gw[0] * gw[0] + gw[1] * gw[1] + gw[2] * gw[2]);
        if (len > G(0) && std::isfinite(len)) {
          const G f = G(-1) / len;
          for (int r = 0; r < 3; ++r) o[r] = static_cast<float>(gw[r] * f);
        } else {
          o[0] = o[1] = o[2] = 0.0f;
        }
      }
    }
    if (c.out.scalars) static_cast<T*>(c.out.scalars)[id] = static_cast<T>(c.value);
    if (c.out.edge_ids) c.out.edge_ids[id] = 3 * (i + c.nx * (j + c.ny * k)) + axis;
    for (std::size_t n = 0; n < c.attributes.size(); ++n) {
      const attribute_binding& ab = c.attributes[n];
      const std::int64_t t0 = i * ab.inc[0] + j * ab.inc[1] + k * ab.inc[2];
      ab.interpolate(ab.data, ab.components, t0, t0 + ab.inc[axis], t, c.out.attributes[n], id);
    }
  }
};

/// Asks for the sample rows that the next row of cells (j+1, k) will read and this one did not:
/// the surface touches them too sparsely for the hardware prefetcher, and a row's worth of
/// misses issued at once overlap instead of waiting in turn. One row of cells ahead is enough
/// (measured: 2 to 8 ahead is no better); on wavelet 256^3 this halves pass 4.
template <class T>
void prefetch_next_rows(const fe3d_context<T>& c, std::int64_t j, std::int64_t k, std::int64_t xl,
                        std::int64_t xr) {
  if (c.inc[0] != 1 || j + 2 >= c.ny) return;
  constexpr std::int64_t step = 64 / sizeof(T);
  const T* a = &c.at(0, j + 2, k);
  const T* b = &c.at(0, j + 2, k + 1);
  for (std::int64_t x = xl; x <= xr; x += step) {
    prefetch_line(a + x);
    prefetch_line(b + x);
  }
  if ((c.out.normals || c.out.gradients)) {
    // Gradients also read one more row along y, and the rows before and after along z.
    const T* ya = j + 3 < c.ny ? &c.at(0, j + 3, k) : nullptr;
    const T* yb = j + 3 < c.ny ? &c.at(0, j + 3, k + 1) : nullptr;
    const T* zm = k > 0 ? &c.at(0, j + 2, k - 1) : nullptr;
    const T* zp = k + 2 < c.nz ? &c.at(0, j + 2, k + 2) : nullptr;
    for (std::int64_t x = xl; x <= xr; x += step) {
      if (ya) prefetch_line(ya + x);
      if (yb) prefetch_line(yb + x);
      if (zm) prefetch_line(zm + x);
      if (zp) prefetch_line(zp + x);
    }
  }
}

template <class T, bool Grad, bool Diag>
void pass4_generate_rows(const fe3d_context<T>& c, std::int64_t cell_row_begin,
                         std::int64_t cell_row_end) {
  const std::int64_t edges = c.nx - 1;
  const auto& cases = cube_cases();
  const std::int64_t cell_rows_y = c.ny - 1;
  const fe3d_point_writer<T, Grad, Diag> writer(c);
  for (std::int64_t cr = cell_row_begin; cr < cell_row_end; ++cr) {
    const std::int64_t j = cr % cell_rows_y, k = cr / cell_rows_y;
    const std::int64_t r0 = c.row_index(j, k), r1 = c.row_index(j + 1, k),
                       r2 = c.row_index(j, k + 1), r3 = c.row_index(j + 1, k + 1);
    const row_meta& own = c.rows[r0];
    const std::int64_t xl = own.cell_xl, xr = own.cell_xr;
    if (xl >= xr) continue;
    const cell_row_words rw{{c.row_bits(r0), c.row_bits(r1), c.row_bits(r2), c.row_bits(r3)}};
    prefetch_next_rows(c, j, k, xl, xr);
    // Running ids: x-edges of the four rows; y-edges of rows (j, k) and (j, k+1); z-edges of
    // rows (j, k) and (j+1, k). No row has a crossing left of xl, so each starts at its base,
    // and only cells the surface cuts hold crossings, so only those need visiting.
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
    unsigned owned_last = owned | (1u << 5) | (1u << 9);
    if (kend) owned_last |= (1u << 7);
    if (jend) owned_last |= (1u << 11);
    for (std::int64_t w = xl >> 6, w_end = ((xr - 1) >> 6) + 1; w < w_end; ++w) {
      const cell_word cw(rw, w);
      const std::uint64_t act = cw.active() & positions_below(w, edges);
      const bool dense = std::popcount(act) >= kDenseWord;
      word_cases wc;
      if (dense) all_cases(cw, wc);
      for (std::uint64_t a = act; a; a &= a - 1) {
        const int o = std::countr_zero(a);
        const std::int64_t i = 64 * w + o;
        const cube_case& cs = cases[dense ? wc[o] : cw.cell_case(o)];
        const unsigned mask = cs.edge_mask;
        const std::int64_t ids[12] = {x0, x1, x2, x3,
                                      y0, y0 + bit(mask, 4), y2, y2 + bit(mask, 6),
                                      z0, z0 + bit(mask, 8), z1, z1 + bit(mask, 10)};
        const unsigned own_here = i == edges - 1 ? owned_last : owned;
        for (unsigned todo = mask & own_here; todo; todo &= todo - 1) {
          const int e = std::countr_zero(todo);
          const auto corner = kEdgeCorners[e][0];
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
}

template <class T>
void pass4_generate(const fe3d_context<T>& c, std::int64_t cell_row_begin,
                    std::int64_t cell_row_end) {
  const bool grad = c.out.normals || c.out.gradients;
  if (c.geo.diagonal) {
    if (grad) pass4_generate_rows<T, true, true>(c, cell_row_begin, cell_row_end);
    else pass4_generate_rows<T, false, true>(c, cell_row_begin, cell_row_end);
  } else {
    if (grad) pass4_generate_rows<T, true, false>(c, cell_row_begin, cell_row_end);
    else pass4_generate_rows<T, false, false>(c, cell_row_begin, cell_row_end);
  }
}

}  // namespace fleet::detail::FLEET_FE_ISA
