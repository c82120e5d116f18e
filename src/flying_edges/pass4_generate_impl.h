// Pass 4 of Flying Edges 3D: revisit each row of cells that holds the surface, and write its
// points (with normals, gradients, scalars and attributes) and triangles at the ids that pass 3
// assigned (LDAV 2015, section 4.4). Internal; included by flying_edges_3d.cpp.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <type_traits>

#include "flying_edges/crossing.h"
#include "flying_edges/prefetch.h"
#include "flying_edges/fe3d_context.h"
#include "flying_edges/pass2_count_impl.h"

namespace fleet::detail::FLEET_FE_ISA {

#if FLEET_FE_AVX2 && !FLEET_FE_AVX512
/// Lane tables for finish_8_normals: eight xyz points in three vectors to one vector per
/// component and back: per output, a permute of each input and two blends.
struct normal_lanes8 {
  alignas(32) std::int32_t split[3][3][8];       // [component][input vector][lane]
  alignas(32) std::int32_t split_mask[3][2][8];  // [component][b, c]: all ones where taken
  alignas(32) std::int32_t join[3][3][8];        // [output vector][component][lane]
  alignas(32) std::int32_t join_mask[3][2][8];   // [output vector][y, z]
};

inline const normal_lanes8& normal_lane_table8() noexcept {
  static const normal_lanes8 t = [] {
    normal_lanes8 l{};
    for (int comp = 0; comp < 3; ++comp)
      for (int n = 0; n < 8; ++n) {
        const int p = 3 * n + comp, v = p / 8;
        l.split[comp][v][n] = p % 8;
        if (v > 0) l.split_mask[comp][v - 1][n] = -1;
      }
    for (int v = 0; v < 3; ++v)
      for (int lane = 0; lane < 8; ++lane) {
        const int p = 8 * v + lane, comp = p % 3;
        l.join[v][comp][lane] = p / 3;
        if (comp > 0) l.join_mask[v][comp - 1][lane] = -1;
      }
    return l;
  }();
  return t;
}

// (Functions, not lambdas: GCC 12 does not give a lambda the target of the code around it.)
inline __m256i lanes8(const std::int32_t* p) noexcept {
  return _mm256_load_si256(reinterpret_cast<const __m256i*>(p));
}
inline __m256 mask8(const std::int32_t* p) noexcept { return _mm256_castsi256_ps(lanes8(p)); }

/// write_normal on the eight points (24 floats) at @p o, in place; the normal of index components
/// (a, b, c) goes to world axes at[0], at[1], at[2].
inline void finish_8_normals(float* o, const std::int64_t at[3]) noexcept {
  const normal_lanes8& t = normal_lane_table8();
  const __m256 in[3] = {_mm256_loadu_ps(o), _mm256_loadu_ps(o + 8), _mm256_loadu_ps(o + 16)};
  __m256 g[3];
  for (int comp = 0; comp < 3; ++comp) {
    const __m256 a = _mm256_permutevar8x32_ps(in[0], lanes8(t.split[comp][0]));
    const __m256 b = _mm256_permutevar8x32_ps(in[1], lanes8(t.split[comp][1]));
    const __m256 c = _mm256_permutevar8x32_ps(in[2], lanes8(t.split[comp][2]));
    g[comp] = _mm256_blendv_ps(_mm256_blendv_ps(a, b, mask8(t.split_mask[comp][0])), c,
                               mask8(t.split_mask[comp][1]));
  }
  const __m256 len = _mm256_sqrt_ps(
      _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(g[0], g[0]), _mm256_mul_ps(g[1], g[1])),
                    _mm256_mul_ps(g[2], g[2])));
  const __m256 ok = _mm256_and_ps(
      _mm256_cmp_ps(len, _mm256_setzero_ps(), _CMP_GT_OQ),
      _mm256_cmp_ps(len, _mm256_set1_ps(std::numeric_limits<float>::infinity()), _CMP_LT_OQ));
  const __m256 f = _mm256_div_ps(_mm256_set1_ps(-1.0f), len);
  __m256 w[3];
  for (int comp = 0; comp < 3; ++comp) w[at[comp]] = _mm256_and_ps(_mm256_mul_ps(g[comp], f), ok);
  for (int v = 0; v < 3; ++v) {
    const __m256 x = _mm256_permutevar8x32_ps(w[0], lanes8(t.join[v][0]));
    const __m256 y = _mm256_permutevar8x32_ps(w[1], lanes8(t.join[v][1]));
    const __m256 z = _mm256_permutevar8x32_ps(w[2], lanes8(t.join[v][2]));
    _mm256_storeu_ps(o + 8 * v, _mm256_blendv_ps(_mm256_blendv_ps(x, y, mask8(t.join_mask[v][0])),
                                                 z, mask8(t.join_mask[v][1])));
  }
}
#endif

#if FLEET_FE_AVX512
/// Lane tables for finish_16_normals: sixteen xyz points in three vectors (a, b, c) to one
/// vector per component and back, each in two two-source permutes.
struct normal_lanes {
  alignas(64) std::int32_t split1[3][16], split2[3][16];  // per component, from (a, b) then c
  alignas(64) std::int32_t join1[3][16], join2[3][16];    // per vector, from (x, y) then z
};

inline const normal_lanes& normal_lane_table() noexcept {
  static const normal_lanes t = [] {
    normal_lanes l{};
    for (int comp = 0; comp < 3; ++comp)
      for (int n = 0; n < 16; ++n) {
        const int p = 3 * n + comp, v = p / 16, lane = p % 16;
        l.split1[comp][n] = v == 0 ? lane : v == 1 ? 16 + lane : 0;
        l.split2[comp][n] = v == 2 ? 16 + lane : n;
      }
    for (int v = 0; v < 3; ++v)
      for (int lane = 0; lane < 16; ++lane) {
        const int p = 16 * v + lane, n = p / 3, comp = p % 3;
        l.join1[v][lane] = comp == 0 ? n : comp == 1 ? 16 + n : 0;
        l.join2[v][lane] = comp == 2 ? 16 + n : lane;
      }
    return l;
  }();
  return t;
}

/// write_normal on the sixteen points (48 floats) at @p o, in place; the normal of index
/// components (a, b, c) goes to world axes at[0], at[1], at[2].
inline void finish_16_normals(float* o, const std::int64_t at[3]) noexcept {
  const normal_lanes& t = normal_lane_table();
  const __m512 a = _mm512_loadu_ps(o), b = _mm512_loadu_ps(o + 16), c = _mm512_loadu_ps(o + 32);
  __m512 g[3];
  for (int comp = 0; comp < 3; ++comp)
    g[comp] =
        _mm512_permutex2var_ps(_mm512_permutex2var_ps(a, _mm512_load_si512(t.split1[comp]), b),
                               _mm512_load_si512(t.split2[comp]), c);
  // maskz with every lane: _mm512_sqrt_ps's undefined source makes GCC 12 warn.
  const __m512 len = _mm512_maskz_sqrt_ps(
      __mmask16(0xFFFF),
      _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(g[0], g[0]), _mm512_mul_ps(g[1], g[1])),
                    _mm512_mul_ps(g[2], g[2])));
  const __mmask16 ok =
      _mm512_cmp_ps_mask(len, _mm512_setzero_ps(), _CMP_GT_OQ) &
      _mm512_cmp_ps_mask(len, _mm512_set1_ps(std::numeric_limits<float>::infinity()), _CMP_LT_OQ);
  const __m512 f = _mm512_div_ps(_mm512_set1_ps(-1.0f), len);
  __m512 w[3];
  for (int comp = 0; comp < 3; ++comp) w[at[comp]] = _mm512_maskz_mul_ps(ok, g[comp], f);
  for (int v = 0; v < 3; ++v)
    _mm512_storeu_ps(
        o + 16 * v,
        _mm512_permutex2var_ps(_mm512_permutex2var_ps(w[0], _mm512_load_si512(t.join1[v]), w[1]),
                               _mm512_load_si512(t.join2[v]), w[2]));
}
#endif

/// How pass 4 turns index coordinates and gradients into the world's (grid_geometry):
/// `diagonal` one product a coordinate and none for gradients; `permutation` one product each,
/// index axis c giving world axis inv[c] (grid_geometry::perm inverted), a normal's length
/// summed in index order (so that a volume read through a permutation gets the normals of the
/// same samples axis-aligned, bit for bit); `general` the whole matrices. The first two leave
/// out the general sums' zero products, which change a result only in the sign of a zero (or
/// make NaN of an infinite gradient component). The pickers (src/pick) repeat the arithmetic.
enum class placement { diagonal, permutation, general };

/// Writes one point and its arrays. Grad (normals or gradients wanted) and Geo are template
/// parameters so that the common configurations run without per-point tests for them.
template <class T, bool Grad, placement Geo>
struct fe3d_point_writer {
  static constexpr bool Diag = Geo == placement::diagonal;
  static constexpr bool Perm = Geo == placement::permutation;
  // Samples of 16 bits or less, and floats, take their differences in float: exact for the
  // integers, and within an ulp or two of double for floats, far below the 1e-5 that normals are
  // compared at. Wider types need double.
  using G = std::conditional_t<std::is_same_v<T, float> ||
                                   (std::is_integral_v<T> && sizeof(T) <= 2),
                               float, double>;
  // With G float, write_on can leave the world gradient, exact, in the normals, and
  // finish_normals turn it into the unit normal afterwards.
  static constexpr bool kLaterNormals = Grad && std::is_same_v<G, float>;

  const fe3d_context<T>& c;
  // Copies of what every point reads, made once: the loops in write_row_points work on a local
  // copy of the writer, whose members the compiler can then keep in registers (members read
  // through the context might alias the float stores of the output, and would be reloaded and
  // converted, double to float, for every point).
  std::int64_t inc[3];
  G ih2[3];                  // 1 / (2 spacing), in G
  float *points, *normals, *gradients;
  bool extras;               // scalars, edge ids or attributes to write as well
  // Permutation, by index axis c: its world axis inv[c], origin po[c], and its entries of A
  // (pa[c]) and of G (pg[c], in G).
  std::int64_t inv[3];
  double po[3], pa[3];
  G pg[3];

  explicit fe3d_point_writer(const fe3d_context<T>& context)
      : c(context),
        inc{context.inc[0], context.inc[1], context.inc[2]},
        ih2{static_cast<G>(context.geo.inv_h2[0]), static_cast<G>(context.geo.inv_h2[1]),
            static_cast<G>(context.geo.inv_h2[2])},
        points(context.out.points),
        normals(context.out.normals),
        gradients(context.out.gradients),
        extras(context.out.scalars || context.out.edge_ids || !context.attributes.empty()) {
    for (int r = 0; r < 3; ++r) {
      const int col = context.geo.perm[r];
      inv[col] = r;
      po[col] = context.geo.offset[r];
      pa[col] = context.geo.A[3 * r + col];
      pg[col] = static_cast<G>(context.geo.G[3 * r + col]);
    }
  }

  /// The gradient at sample (i, j, k) into @p g.
  void vertex_gradient(std::int64_t i, std::int64_t j, std::int64_t k, G g[3]) const {
    if (i > c.grad_lo[0] && j > c.grad_lo[1] && k > c.grad_lo[2] && i < c.grad_hi[0] &&
        j < c.grad_hi[1] && k < c.grad_hi[2]) {
      // Inside the volume: central differences only, without the border tests (the same
      // arithmetic as sample_gradient, so the result does not depend on the path).
      central_gradient(&c.at(i, j, k), g);
    } else {
      sample_gradient<G>(i, j, k, g);
    }
  }

  /// Central differences at sample @p p, which must lie strictly inside the central range on
  /// every axis (the arithmetic of vertex_gradient's inner case).
  void central_gradient(const T* p, G g[3]) const {
    for (int r = 0; r < 3; ++r)
      g[r] = (static_cast<G>(p[inc[r]]) - static_cast<G>(p[-inc[r]])) * ih2[r];
  }

  /// Whether both ends of every edge along @p Axis in sample row (j, k) have j and k strictly
  /// inside the central range: then only i needs testing per point (interior_at).
  template <int Axis>
  bool row_interior(std::int64_t j, std::int64_t k) const {
    return j > c.grad_lo[1] && k > c.grad_lo[2] && j + (Axis == 1) < c.grad_hi[1] &&
           k + (Axis == 2) < c.grad_hi[2];
  }

  /// With row_interior<Axis>(j, k): whether both ends of the edge from sample i are interior.
  template <int Axis>
  bool interior_at(std::int64_t i) const {
    return i > c.grad_lo[0] && i + (Axis == 0) < c.grad_hi[0];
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

  /// For a permutation: the world coordinate (of axis inv[@p a]) that index coordinate @p q of
  /// axis @p a gives.
  float permuted_coordinate(int a, double q) const {
    return static_cast<float>(po[a] + pa[a] * q);
  }

  /// The world coordinates that a row of edges along @p Axis in sample row (j, k) shares
  /// (diagonal or permutation), by the index axis they come from: [1] from j unless Axis is 1,
  /// [2] from k unless Axis is 2; computed as write_on would, once per row instead of once per
  /// point.
  template <int Axis>
  std::array<float, 3> row_coordinates(std::int64_t j, std::int64_t k) const {
    const grid_geometry& g = c.geo;
    std::array<float, 3> f{0.0f, 0.0f, 0.0f};
    const double q1 = (g.base[1] + static_cast<double>(j)) + 0.0;  // write_on's q, term by term
    const double q2 = (g.base[2] + static_cast<double>(k)) + 0.0;
    if constexpr (Perm) {
      if constexpr (Axis != 1) f[1] = permuted_coordinate(1, q1);
      if constexpr (Axis != 2) f[2] = permuted_coordinate(2, q2);
    } else {
      if constexpr (Axis != 1) f[1] = static_cast<float>(g.offset[1] + g.A[4] * q1);
      if constexpr (Axis != 2) f[2] = static_cast<float>(g.offset[2] + g.A[8] * q2);
    }
    return f;
  }

  /// Writes point @p id on the edge from sample (i, j, k) one step along @p Axis, with its
  /// normal, gradient and extras. @p row_in: row_interior<Axis>(j, k); @p fixed:
  /// row_coordinates<Axis>(j, k) (used unless Geo is general).
  template <int Axis>
  void write_on(std::int64_t id, std::int64_t i, std::int64_t j, std::int64_t k, bool row_in,
                const std::array<float, 3>& fixed) const {
    constexpr int axis = Axis;
    const std::int64_t step = inc[axis];
    const T* p = c.s + (i * inc[0] + j * inc[1] + k * inc[2]);
    const double a = static_cast<double>(p[0]), b = static_cast<double>(p[step]);
    const double t = crossing_t(c.value, a, b);
    const grid_geometry& g = c.geo;
    const double q[3] = {(g.base[0] + static_cast<double>(i)) + (axis == 0 ? t : 0.0),
                         (g.base[1] + static_cast<double>(j)) + (axis == 1 ? t : 0.0),
                         (g.base[2] + static_cast<double>(k)) + (axis == 2 ? t : 0.0)};
    float* x = points + 3 * id;
    if constexpr (Diag) {
      x[0] = static_cast<float>(g.offset[0] + g.A[0] * q[0]);
      x[1] = axis == 1 ? static_cast<float>(g.offset[1] + g.A[4] * q[1]) : fixed[1];
      x[2] = axis == 2 ? static_cast<float>(g.offset[2] + g.A[8] * q[2]) : fixed[2];
    } else if constexpr (Perm) {
      x[inv[0]] = permuted_coordinate(0, q[0]);
      x[inv[1]] = axis == 1 ? permuted_coordinate(1, q[1]) : fixed[1];
      x[inv[2]] = axis == 2 ? permuted_coordinate(2, q[2]) : fixed[2];
    } else {
      for (int r = 0; r < 3; ++r)
        x[r] = static_cast<float>(g.offset[r] + g.A[3 * r] * q[0] + g.A[3 * r + 1] * q[1] +
                                  g.A[3 * r + 2] * q[2]);
    }
    if constexpr (Grad) {
      G g0[3], g1[3];
      if (row_in && interior_at<Axis>(i)) {
        central_gradient(p, g0);
        central_gradient(p + step, g1);
      } else {
        vertex_gradient(i, j, k, g0);
        std::int64_t ijk1[3] = {i, j, k};
        ++ijk1[axis];
        vertex_gradient(ijk1[0], ijk1[1], ijk1[2], g1);
      }
      const G tg = static_cast<G>(t);
      G gl[3];
      for (int r = 0; r < 3; ++r) gl[r] = g0[r] + tg * (g1[r] - g0[r]);
      if constexpr (Perm) {
        // Each index axis's product: the gradient at its world axis, the normal's summed in
        // index order (write_normal).
        const G s0 = pg[0] * gl[0], s1 = pg[1] * gl[1], s2 = pg[2] * gl[2];
        if (gradients) {
          float* o = gradients + 3 * id;
          o[inv[0]] = static_cast<float>(s0);
          o[inv[1]] = static_cast<float>(s1);
          o[inv[2]] = static_cast<float>(s2);
        }
        if (normals) {
          float* o = normals + 3 * id;
          if constexpr (kLaterNormals) {
            o[0] = s0;  // in index order until finish_normals
            o[1] = s1;
            o[2] = s2;
          } else {
            write_normal(o, s0, s1, s2, inv);
          }
        }
        if (extras) write_extras(id, axis, i, j, k, t);
        return;
      }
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
      if (gradients) {
        float* o = gradients + 3 * id;
        for (int r = 0; r < 3; ++r) o[r] = static_cast<float>(gw[r]);
      }
      if (normals) {
        if constexpr (kLaterNormals) {
          float* o = normals + 3 * id;
          for (int r = 0; r < 3; ++r) o[r] = static_cast<float>(gw[r]);
        } else {
          write_normal(normals + 3 * id, gw[0], gw[1], gw[2]);
        }
      }
    }
    if (extras) write_extras(id, axis, i, j, k, t);
  }

  /// The unit normal, against the gradient (gx, gy, gz), into @p o; 0 where the gradient is
  /// zero or not finite. Its components go to o[at[0]], o[at[1]], o[at[2]]: a permutation's
  /// gradient comes in index order, so that its normal is bitwise the axis-aligned volume's.
  static void write_normal(float* o, G gx, G gy, G gz, const std::int64_t at[3] = kInOrder) {
    const G len = std::sqrt(gx * gx + gy * gy + gz * gz);
    // A square root is never negative, so len < infinity is isfinite(len) with one compare (NaN
    // fails both tests).
    if (len > G(0) && len < std::numeric_limits<G>::infinity()) {
      const G f = G(-1) / len;
      o[at[0]] = static_cast<float>(gx * f);
      o[at[1]] = static_cast<float>(gy * f);
      o[at[2]] = static_cast<float>(gz * f);
    } else {
      o[0] = o[1] = o[2] = 0.0f;
    }
  }

  /// With kLaterNormals: turns the gradients that write_on left in the normals of points
  /// [@p begin, @p end) (in world order, in index order for a permutation) into their unit
  /// normals at their world axes (write_normal's arithmetic), sixteen at a time
  /// in the AVX-512 copy and eight in the AVX2 one: a point's square root and division cost
  /// most of its normal.
  void finish_normals(std::int64_t begin, std::int64_t end) const {
    float* o = normals + 3 * begin;
    float* const e = normals + 3 * end;
    // A permutation's gradients wait in index order (write_on).
    const std::int64_t* const at = Perm ? inv : kInOrder;
#if FLEET_FE_AVX512
    // Sixteen (eight) points at a time, the same operations in each lane (IEEE rounds them
    // alike).
    for (; e - o >= 48; o += 48) finish_16_normals(o, at);
#elif FLEET_FE_AVX2
    for (; e - o >= 24; o += 24) finish_8_normals(o, at);
#endif
    for (; o != e; o += 3) write_normal(o, o[0], o[1], o[2], at);
  }
  static constexpr std::int64_t kInOrder[3] = {0, 1, 2};

  /// Scalars, edge ids and attributes of point @p id (t: its crossing parameter).
  void write_extras(std::int64_t id, int axis, std::int64_t i, std::int64_t j, std::int64_t k,
                    double t) const {
    if (c.out.scalars) static_cast<T*>(c.out.scalars)[id] = static_cast<T>(c.value);
    if (c.out.edge_ids) c.out.edge_ids[id] = 3 * (i + c.nx * (j + c.ny * k)) + axis;
    for (std::size_t n = 0; n < c.attributes.size(); ++n) {
      const attribute_binding& ab = c.attributes[n];
      const std::int64_t t0 = i * ab.inc[0] + j * ab.inc[1] + k * ab.inc[2];
      ab.interpolate(ab.data, ab.components, t0, t0 + ab.inc[axis], t, c.out.attributes[n], id);
    }
  }
};

/// Asks for sample row (j, k) over samples [xl, xr], where it exists.
template <class T>
void prefetch_row(const fe3d_context<T>& c, std::int64_t j, std::int64_t k, std::int64_t xl,
                  std::int64_t xr) {
  if (j < 0 || k < 0 || j >= c.ny || k >= c.nz) return;
  constexpr std::int64_t step = 64 / sizeof(T);
  const T* a = &c.at(0, j, k);
  for (std::int64_t x = xl; x <= xr; x += step) prefetch_line(a + x);
}

/// Asks for the sample rows that the next row of cells (j+1, k) will read and this one did not:
/// the surface touches them too sparsely for the hardware prefetcher, and a row's worth of
/// misses issued at once overlap instead of waiting in turn. One row of cells ahead is enough,
/// and the whole trim is asked for: picking out the lines around the cut cells does not pay.
template <class T>
void prefetch_next_rows(const fe3d_context<T>& c, std::int64_t j, std::int64_t k, std::int64_t xl,
                        std::int64_t xr) {
  if (c.inc[0] != 1) return;
  if (!c.out.normals && !c.out.gradients) {
    prefetch_row(c, j + 2, k, xl, xr);
    prefetch_row(c, j + 2, k + 1, xl, xr);
    return;
  }
  // Gradients also read one more row along y, and the rows before and after along z. Rows
  // (j + 2, k) and (j + 2, k + 1) were asked for one row of cells ago, as this one's (j + 3).
  prefetch_row(c, j + 3, k, xl, xr);
  prefetch_row(c, j + 3, k + 1, xl, xr);
  prefetch_row(c, j + 2, k - 1, xl, xr);
  prefetch_row(c, j + 2, k + 2, xl, xr);
}

/// Volumes of at most this many bytes of samples are not prefetched by prefetch_next_rows: pass 1
/// has just read them, they are still in the caches, and the requests would only cost time.
inline constexpr std::int64_t kPrefetchVolumeBytes = std::int64_t{8} << 20;

/// Asks for the records of the rows of cells a few ahead (their inside bits, trims and first
/// ids), which pass 4 reads row after row: with the sample rows, the outputs and these, too many
/// streams run at once for the hardware prefetcher to follow them all.
template <class T>
void prefetch_row_records(const fe3d_context<T>& c, std::int64_t r0, std::int64_t r2) {
  const std::int64_t last = c.ny * c.nz - 1;
  for (const std::int64_t r : {r0, r2}) {
    const std::int64_t a = std::min(r + 4, last), b = std::min(r + 8, last);
    prefetch_line(c.row_bits(a));
    prefetch_line(&c.rows[a]);
    prefetch_line(&c.point_base[b]);
  }
  prefetch_line(&c.tri_base[std::min(r0 + 8, last)]);
}

/// The tiles pass 4 walks the rows of cells in: `height` rows of cells along y by `depth` along
/// z, y fastest within each slice. With gradients, a row of cells reads sample rows from four
/// slices (k - 1 .. k + 2); walked a whole slice at a time, each sample row would come back for
/// the next slice after a slice's worth of other rows (1 MiB at 256^2 floats: the size of L2),
/// and be read from L3 each time. Within a tile it comes back after `height` rows. Without
/// gradients a row of cells reads two slices, which a whole slice's walk keeps in L2, and tiles
/// would only shorten the hardware prefetcher's runs: tiles are then whole slices.
/// Point and triangle ids come from pass 3, so the order changes nothing in the output.
struct cell_tiles {
  std::int64_t rows_y = 0, rows_z = 0;  // rows of cells of the volume along y and z
  std::int64_t height = 1, depth = 1;   // of a tile
  std::int64_t across = 1;              // tiles along y
  std::int64_t count = 0;

  /// Tiles for rows of @p nx samples of @p sample_bytes each, over (ny - 1) x (nz - 1) rows of
  /// cells (none when ny or nz is below 2); @p gradients: whether pass 4 takes gradients.
  cell_tiles(std::int64_t nx, std::int64_t ny, std::int64_t nz, std::int64_t sample_bytes,
             bool gradients)
      : rows_y(ny - 1), rows_z(nz - 1) {
    if (rows_y < 1 || rows_z < 1) return;
    if (gradients) {
      // About 64 KiB of samples per slice of a tile: the four slices of its rows in 256 KiB.
      const std::int64_t row_bytes = std::max<std::int64_t>(1, nx * sample_bytes);
      height = std::clamp<std::int64_t>((std::int64_t{64} << 10) / row_bytes, 1, rows_y);
      // About half a million cells a tile (a millisecond or two at one thread, the slice of
      // work a cancellation waits for), but 48 tiles or more where the volume allows, for
      // balance: a surface crowded into a few slices (a head in a scan) leaves the last
      // thread's tile alone otherwise.
      const std::int64_t cells = std::max<std::int64_t>(1, (std::int64_t{1} << 19) / nx);
      const std::int64_t balanced = std::max<std::int64_t>(1, rows_y * rows_z / 48);
      depth = std::clamp<std::int64_t>(std::min(cells, balanced) / height, 1, rows_z);
    } else {
      height = rows_y;
      depth = 1;
    }
    across = (rows_y + height - 1) / height;
    count = across * ((rows_z + depth - 1) / depth);
  }

  /// Rows of cells [j0, j1) x [k0, k1) of tile @p t (in [0, count)).
  void bounds(std::int64_t t, std::int64_t& j0, std::int64_t& j1, std::int64_t& k0,
              std::int64_t& k1) const {
    j0 = (t % across) * height;
    j1 = std::min(rows_y, j0 + height);
    k0 = (t / across) * depth;
    k1 = std::min(rows_z, k0 + depth);
  }
};


/// Within a tile of rows [j0, j1) (cell_tiles, with gradients), asks for the sample rows that
/// the row of cells (j, k + 1) will read and no row of cells of slice k did: row (j + 1, k + 3),
/// and at the tile's first row also (j0, k + 3) and the y-neighbours beyond the tile's two sides.
template <class T>
void prefetch_next_slice(const fe3d_context<T>& c, std::int64_t j, std::int64_t k,
                         std::int64_t j0, std::int64_t j1, std::int64_t xl, std::int64_t xr) {
  if (c.inc[0] != 1) return;
  prefetch_row(c, j + 1, k + 3, xl, xr);
  if (j == j0) {
    prefetch_row(c, j0, k + 3, xl, xr);
    prefetch_row(c, j0 - 1, k + 2, xl, xr);
    prefetch_row(c, j1 + 1, k + 2, xl, xr);
  }
}

#if FLEET_FE_AVX2
/// Per case, in bytes for the triangle writer below: which of the twelve edge ids each of the
/// first twelve triangle ids is (zero past the case's triangles), what the case adds to the
/// running ids to get its own edges' ids (edges 5, 7, 9 and 11 lie one crossing further along
/// the rows of edges 4, 6, 8 and 10), and how far it advances them.
struct triangle_lanes {
  alignas(16) std::uint8_t source[16];
  alignas(16) std::uint8_t plus[16];
  alignas(16) std::uint8_t advance[16];
};

/// The lanes of @p cases (cube_cases() or cube_cases_reversed()).
inline std::array<triangle_lanes, 256> make_triangle_lanes(
    const std::array<cube_case, 256>& cases) {
  std::array<triangle_lanes, 256> t{};
  for (int k = 0; k < 256; ++k) {
    const cube_case& cs = cases[k];
    for (int n = 0; n < 12; ++n) t[k].source[n] = n < 3 * cs.triangles ? cs.edges[n] : 0;
    // Lanes hold the ids of edges 0..11; running ids: x0 x1 x2 x3 y0 y0 y2 y2 z0 z0 z1 z1.
    static constexpr int kRunner[12] = {0, 1, 2, 3, 4, 4, 6, 6, 8, 8, 10, 10};
    for (int e = 0; e < 12; ++e) {
      const int r = kRunner[e];
      t[k].plus[e] = r != e ? static_cast<std::uint8_t>((cs.edge_mask >> r) & 1) : 0;
      t[k].advance[e] = static_cast<std::uint8_t>((cs.edge_mask >> r) & 1);
    }
  }
  return t;
}

/// The lanes of cube_cases(), or with @p reversed of cube_cases_reversed().
inline const std::array<triangle_lanes, 256>& triangle_lane_table(bool reversed) noexcept {
  static const std::array<triangle_lanes, 256> forward = make_triangle_lanes(cube_cases());
  static const std::array<triangle_lanes, 256> backward =
      make_triangle_lanes(cube_cases_reversed());
  return reversed ? backward : forward;
}

/// The twelve edge ids of a row's current cell, as 32-bit lanes (edges 0..7, then 8..11), and
/// the four triangles' worth of 32-bit ids written from them with two permutes a half.
struct triangle_ids32 {
  __m256i lo;  // edges 0..7
  __m256i hi;  // edges 8..11 in lanes 0..3

  triangle_ids32(std::int64_t x0, std::int64_t x1, std::int64_t x2, std::int64_t x3,
                 std::int64_t y0, std::int64_t y2, std::int64_t z0, std::int64_t z1) noexcept
      : lo(_mm256_setr_epi32(int(x0), int(x1), int(x2), int(x3), int(y0), int(y0), int(y2), int(y2))),
        hi(_mm256_setr_epi32(int(z0), int(z0), int(z1), int(z1), 0, 0, 0, 0)) {}

  [[gnu::always_inline]] static __m256i bytes(const std::uint8_t* p) noexcept {
    return _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)));
  }

  /// Writes twelve ids at @p out: the case's triangles, then padding ids.
  [[gnu::always_inline]] void write(const triangle_lanes& t, std::int32_t* out) const noexcept {
    const __m256i plo = _mm256_add_epi32(lo, bytes(t.plus)), phi = _mm256_add_epi32(hi, bytes(t.plus + 8));
    const __m256i eight = _mm256_set1_epi32(8), seven = _mm256_set1_epi32(7);
    const __m256i s0 = bytes(t.source), s1 = bytes(t.source + 8);
    const __m256i a = _mm256_blendv_epi8(_mm256_permutevar8x32_epi32(plo, s0),
                                         _mm256_permutevar8x32_epi32(phi, _mm256_sub_epi32(s0, eight)),
                                         _mm256_cmpgt_epi32(s0, seven));
    const __m256i b = _mm256_blendv_epi8(_mm256_permutevar8x32_epi32(plo, s1),
                                         _mm256_permutevar8x32_epi32(phi, _mm256_sub_epi32(s1, eight)),
                                         _mm256_cmpgt_epi32(s1, seven));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out), a);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + 8), _mm256_castsi256_si128(b));
  }

  /// Writes exactly the case's ids (near a row's end, where padding would reach the next row's).
  void write_exact(const triangle_lanes& t, const cube_case& cs, std::int32_t* out) const noexcept {
    alignas(32) std::int32_t e[16];
    _mm256_store_si256(reinterpret_cast<__m256i*>(e), _mm256_add_epi32(lo, bytes(t.plus)));
    _mm256_store_si256(reinterpret_cast<__m256i*>(e + 8), _mm256_add_epi32(hi, bytes(t.plus + 8)));
    for (int n = 0; n < 3 * cs.triangles; ++n) out[n] = e[cs.edges[n]];
  }

  [[gnu::always_inline]] void advance(const triangle_lanes& t) noexcept {
    lo = _mm256_add_epi32(lo, bytes(t.advance));
    hi = _mm256_add_epi32(hi, bytes(t.advance + 8));
  }
};
#endif

/// Writes the points on the crossed edges along @p Axis of sample row (j, k), in sample order,
/// with ids from @p id, for words [w_begin, w_end) of the rows' inside bits: x-edges where
/// sample row @p a changes from one sample to the next, y- and z-edges where @p a and its
/// partner row @p b differ; only at positions below @p limit. One tight loop per axis and row,
/// rather than a cell's few points at a time: a cell's number of owned crossings (0 to 3) and
/// their axes would be a branch mispredicted about once a cell on dense surfaces. (The rows come
/// as plain arguments: a functor of three words would go through the stack, and each row's first
/// load of it wait on a failed store-to-load forwarding.)
template <int Axis, class Writer>
void write_row_points(const Writer& writer, std::int64_t id, std::int64_t w_begin,
                      std::int64_t w_end, std::int64_t j, std::int64_t k, const std::uint64_t* a,
                      const std::uint64_t* b, std::int64_t limit) {
  const Writer local = writer;
  const bool row_in = local.template row_interior<Axis>(j, k);
  const std::array<float, 3> fixed = local.template row_coordinates<Axis>(j, k);
  for (std::int64_t w = w_begin; w < w_end; ++w) {
    std::uint64_t other;
    if constexpr (Axis == 0) other = next_sample(a, w);
    else other = b[w];
    for (std::uint64_t bits = (a[w] ^ other) & positions_below(w, limit); bits; bits &= bits - 1)
      local.template write_on<Axis>(id++, 64 * w + std::countr_zero(bits), j, k, row_in, fixed);
  }
}

/// Calls @p f(case) for each case of the list at @p list (case_writer::end_row), in order. @p f is
/// taken by value: a mutable lambda's state (running ids, the next triangle) is then a local of
/// this loop that the compiler keeps in registers. Captured by reference, it would live in the
/// caller's frame, where every store of triangle ids might alias it. (Defined here, in each
/// instruction set's own copy: the AVX2 writer's lambda holds vector registers.)
template <class F>
void for_each_listed_case(const std::uint8_t* list, F f) {
  std::uint32_t n;
  std::memcpy(&n, list, 4);
  for (const std::uint8_t *p = list + 4, *e = list + 4 + n; p != e; ++p) f(*p);
}

template <class T, bool Grad, placement Geo>
void pass4_generate_tile(const fe3d_context<T>& c, std::int64_t j0, std::int64_t j1,
                         std::int64_t k0, std::int64_t k1) {
  const std::int64_t edges = c.nx - 1;
  const auto& cases = c.reverse_winding ? cube_cases_reversed() : cube_cases();
  const fe3d_point_writer<T, Grad, Geo> writer(c);
  const std::uint8_t* const case_data = c.case_pool->data();
  const bool prefetch_samples =
      c.nx * c.ny * c.nz * static_cast<std::int64_t>(sizeof(T)) > kPrefetchVolumeBytes;
  // Within the tile, y fastest (see cell_tiles).
  for (std::int64_t k = k0; k < k1; ++k) {
    for (std::int64_t j = j0; j < j1; ++j) {
      const std::int64_t r0 = c.row_index(j, k);
      // A row of cells without triangles writes no points either: every crossed edge it owns
      // belongs to one of its cut cells, and a cut cell has a triangle. The first ids (8 bytes a
      // row) tell such rows apart without reading their records (32 bytes a row).
      if (c.tri_base[r0] == c.tri_base[r0 + 1]) continue;
      const std::int64_t r1 = c.row_index(j + 1, k), r2 = c.row_index(j, k + 1),
                         r3 = c.row_index(j + 1, k + 1);
      const row_meta& own = c.rows[r0];
      const std::int64_t xl = own.cell_xl, xr = own.cell_xr;
      if (xl >= xr) continue;
      const cell_row_words rw{{c.row_bits(r0), c.row_bits(r1), c.row_bits(r2), c.row_bits(r3)}};
      prefetch_row_records(c, r0, r2);
      if (prefetch_samples) {
        // A tile's first slice comes in as whole slices do, row after row along y; each later
        // slice needs one new sample row a row of cells, asked for a slice ahead.
        if (k == k0) prefetch_next_rows(c, j, k, xl, xr);
        if (k + 1 < k1) prefetch_next_slice(c, j, k, j0, j1, xl, xr);
      }
      // First ids: x-edges of the four rows; y-edges of rows (j, k) and (j, k+1); z-edges of rows
      // (j, k) and (j+1, k).
      const std::int64_t po = c.point_offset;
      const std::int64_t bx[4] = {po + c.point_base[r0], po + c.point_base[r1],
                                  po + c.point_base[r2], po + c.point_base[r3]};
      const std::int64_t by0 = bx[0] + c.rows[r0].xpts, by2 = bx[2] + c.rows[r2].xpts;
      const std::int64_t bz0 = by0 + c.rows[r0].ypts, bz1 = bx[1] + c.rows[r1].xpts + c.rows[r1].ypts;

      // Points. This row of cells writes the edges of sample row (j, k), and those on the
      // volume's +y and +z faces that no other row of cells reaches. y- and z-edges can cross
      // only at samples [xl, xr] (pass 2), x-edges only within each row's own trim.
      const bool jend = j == c.ny - 2, kend = k == c.nz - 2;
      const std::int64_t yz_begin = xl >> 6, yz_end = (xr >> 6) + 1;
      auto x_edges = [&](int q, std::int64_t jj, std::int64_t kk) {
        const row_meta& m = c.rows[c.row_index(jj, kk)];
        if (m.xl >= m.xr) return;
        write_row_points<0>(writer, bx[q], m.xl >> 6, ((m.xr - 1) >> 6) + 1, jj, kk, rw.b[q],
                            nullptr, edges);
      };
      const std::int64_t nx = c.nx;
      x_edges(0, j, k);
      write_row_points<1>(writer, by0, yz_begin, yz_end, j, k, rw.b[0], rw.b[1], nx);
      write_row_points<2>(writer, bz0, yz_begin, yz_end, j, k, rw.b[0], rw.b[2], nx);
      if (jend) {
        x_edges(1, j + 1, k);
        write_row_points<2>(writer, bz1, yz_begin, yz_end, j + 1, k, rw.b[1], rw.b[3], nx);
      }
      if (kend) {
        x_edges(2, j, k + 1);
        write_row_points<1>(writer, by2, yz_begin, yz_end, j, k + 1, rw.b[2], rw.b[3], nx);
      }
      if (jend && kend) x_edges(3, j + 1, k + 1);
      if constexpr (fe3d_point_writer<T, Grad, Geo>::kLaterNormals) {
        if (c.out.normals) {
          // Each sample row's points are contiguous: its x-, then y-, then z-edges'.
          auto finish = [&](int q, std::int64_t rr) {
            const row_meta& m = c.rows[rr];
            writer.finish_normals(bx[q], bx[q] + m.xpts + m.ypts + m.zpts);
          };
          finish(0, r0);
          if (jend) finish(1, r1);
          if (kend) finish(2, r2);
          if (jend && kend) finish(3, r3);
        }
      }

      // Triangles, in cell order. This row's triangles end where the next row's begin (pass 3
      // scanned every row, and rows without cells count none); while four more fit before that
      // end, a cell writes four triangles' worth of ids whatever its count, the ones past its own
      // overwritten by the cells after it: a fixed-length copy instead of a loop whose length
      // (1 to 4) would be mispredicted about once a cell.
      const std::int64_t tri_begin = c.tri_offset + c.tri_base[r0];
      const std::int64_t tri_room_end = c.tri_offset + c.tri_base[r0 + 1] - 4;
      const cube_case* const case_table = cases.data();
#if FLEET_FE_AVX2
      if (c.out.cells32) {
        const triangle_lanes* const lanes = triangle_lane_table(c.reverse_winding).data();
        std::int32_t* const out = c.out.cells32;
        auto write_cell = [lanes, case_table, out, tri_room_end, tri = tri_begin,
                           ids = triangle_ids32(bx[0], bx[1], bx[2], bx[3], by0, by2, bz0, bz1)](
                              unsigned cc) mutable {
          const triangle_lanes& tl = lanes[cc];
          const cube_case& cs = case_table[cc];
          if (tri <= tri_room_end && cs.triangles <= 4) ids.write(tl, out + 3 * tri);
          else ids.write_exact(tl, cs, out + 3 * tri);
          tri += cs.triangles;
          ids.advance(tl);
        };
        for_each_listed_case(case_data + c.row_cases[r0], write_cell);
        continue;
      }
#endif
      // Running ids of the twelve edges of each cut cell.
      for_each_listed_case(case_data + c.row_cases[r0],
                           [cells32 = c.out.cells32, cells64 = c.out.cells64, case_table,
                            tri_room_end, tri = tri_begin, x0 = bx[0], x1 = bx[1], x2 = bx[2],
                            x3 = bx[3], y0 = by0, y2 = by2, z0 = bz0,
                            z1 = bz1](unsigned cc) mutable {
        const cube_case& cs = case_table[cc];
        const unsigned mask = cs.edge_mask;
        const std::int64_t ids[12] = {x0, x1, x2, x3,
                                      y0, y0 + bit(mask, 4), y2, y2 + bit(mask, 6),
                                      z0, z0 + bit(mask, 8), z1, z1 + bit(mask, 10)};
        const bool room = tri <= tri_room_end && cs.triangles <= 4;
        auto put = [&](auto* t) {
          using Id = std::remove_pointer_t<decltype(t)>;
          if (room) {
            for (int n = 0; n < 12; ++n) t[n] = static_cast<Id>(ids[cs.edges[n]]);
          } else {
            for (int n = 0; n < 3 * cs.triangles; ++n) t[n] = static_cast<Id>(ids[cs.edges[n]]);
          }
        };
        if (cells32) put(cells32 + 3 * tri);
        else put(cells64 + 3 * tri);
        tri += cs.triangles;
        x0 += bit(mask, 0);
        x1 += bit(mask, 1);
        x2 += bit(mask, 2);
        x3 += bit(mask, 3);
        y0 += bit(mask, 4);
        y2 += bit(mask, 6);
        z0 += bit(mask, 8);
        z1 += bit(mask, 10);
      });
    }
  }
}

/// Pass 4 on the rows of cells [j0, j1) x [k0, k1), y fastest.
template <class T>
void pass4_generate_box(const fe3d_context<T>& c, std::int64_t j0, std::int64_t j1,
                        std::int64_t k0, std::int64_t k1) {
  const bool grad = c.out.normals || c.out.gradients;
  const auto run = [&]<placement Geo>() {
    if (grad) pass4_generate_tile<T, true, Geo>(c, j0, j1, k0, k1);
    else pass4_generate_tile<T, false, Geo>(c, j0, j1, k0, k1);
  };
  if (c.geo.diagonal) run.template operator()<placement::diagonal>();
  else if (c.geo.permutation) run.template operator()<placement::permutation>();
  else run.template operator()<placement::general>();
}

/// Pass 4 on tiles [tile_begin, tile_end) of @p tiles (made for c's dimensions).
template <class T>
void pass4_generate(const fe3d_context<T>& c, const cell_tiles& tiles, std::int64_t tile_begin,
                    std::int64_t tile_end) {
  for (std::int64_t t = tile_begin; t < tile_end; ++t) {
    std::int64_t j0, j1, k0, k1;
    tiles.bounds(t, j0, j1, k0, k1);
    pass4_generate_box(c, j0, j1, k0, k1);
  }
}

}  // namespace fleet::detail::FLEET_FE_ISA
