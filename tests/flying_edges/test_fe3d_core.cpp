// Flying Edges 3D core, checked against independent references: analytic surfaces, a
// brute-force enumeration of crossed grid edges, exact linear fields, and topology. Comparisons
// with VTK's filters live in tests/vtk.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "fleet/flying_edges.h"
#include "fleet/smp.h"
#include "fleet/version.h"
#include "flying_edges/isa.h"
#include "support/fleet_mesh.h"
#include "support/mesh_compare.h"

namespace {

using fleet::contour_options;
using fleet::scalar_type;
using fleet::triangle_mesh;
using fleet::volume_view;
using fleet::test::plain_mesh;

template <class T, class F>
std::vector<T> sample(std::array<std::int64_t, 3> d, F f) {
  std::vector<T> v(static_cast<std::size_t>(d[0] * d[1] * d[2]));
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i)
        v[static_cast<std::size_t>((k * d[1] + j) * d[0] + i)] = static_cast<T>(f(i, j, k));
  return v;
}

template <class T>
volume_view view_of(const std::vector<T>& v, std::array<std::int64_t, 3> d) {
  volume_view vv;
  vv.data = v.data();
  vv.type = fleet::scalar_type_of<T>();
  vv.dims = d;
  return vv;
}

/// Whether two output arrays hold the same bytes (an array not asked for is empty in both).
template <class A>
bool same_bytes(const A& x, const A& y) {
  return x.size() == y.size() &&
         (x.size() == 0 || std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0);
}

triangle_mesh contour(const volume_view& v, contour_options o) {
  triangle_mesh m;
  fleet::flying_edges_3d(v, o, m);
  return m;
}

contour_options values(std::vector<double> v) {
  contour_options o;
  o.values = std::move(v);
  return o;
}

fleet::test::grid_transform transform_of(const volume_view& v) {
  fleet::test::grid_transform g;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) g.A[3 * r + c] = v.direction[3 * r + c] * v.spacing[c];
  for (int r = 0; r < 3; ++r) {
    g.offset[r] = v.origin[r];
    for (int c = 0; c < 3; ++c) g.offset[r] += g.A[3 * r + c] * double(v.extent_begin[c]);
  }
  return g;
}

// --- Analytic surfaces ------------------------------------------------------------------------

TEST(FlyingEdges3D, SphereAreaAndVolumeConvergeToAnalytic) {
  double prev_area_err = 1e9, prev_vol_err = 1e9;
  for (std::int64_t n : {16, 32, 64, 128}) {
    const double h = 2.0 / double(n - 1), r = 0.7;  // grid spans [-1, 1]^3
    auto s = sample<float>({n, n, n}, [&](auto i, auto j, auto k) {
      const double x = -1 + h * i, y = -1 + h * j, z = -1 + h * k;
      return std::sqrt(x * x + y * y + z * z);
    });
    volume_view v = view_of(s, {n, n, n});
    v.spacing = {h, h, h};
    v.origin = {-1, -1, -1};
    const plain_mesh m = fleet::test::to_plain(contour(v, values({r})));
    const double a = fleet::test::area(m), vol = fleet::test::enclosed_volume(m);
    const double a_err = std::abs(a - 4 * std::numbers::pi * r * r) / (4 * std::numbers::pi * r * r);
    const double v_err = std::abs(std::abs(vol) - 4.0 / 3 * std::numbers::pi * r * r * r) /
                         (4.0 / 3 * std::numbers::pi * r * r * r);
    // Normals point to decreasing values (towards the centre): the triangles wind inwards.
    EXPECT_LT(vol, 0) << n;
    EXPECT_LT(a_err, prev_area_err) << n;
    EXPECT_LT(v_err, prev_vol_err) << n;
    prev_area_err = a_err;
    prev_vol_err = v_err;
  }
  EXPECT_LT(prev_area_err, 2e-3);
  EXPECT_LT(prev_vol_err, 2e-3);
}

TEST(FlyingEdges3D, ClosedSurfacesAreWatertightAndConsistentlyOriented) {
  const std::int64_t n = 40;
  // Two blobs and a torus-like gyroid shell inside the volume: closed surfaces of genus > 0.
  auto s = sample<double>({n, n, n}, [&](auto i, auto j, auto k) {
    const double x = (i - 19.5) / 15.0, y = (j - 19.3) / 15.0, z = (k - 19.7) / 15.0;
    const double g = std::sin(6 * x) * std::cos(6 * y) + std::sin(6 * y) * std::cos(6 * z) +
                     std::sin(6 * z) * std::cos(6 * x);
    const double ball = x * x + y * y + z * z;
    return ball > 0.8 ? -5.0 : g;  // outside the ball everything is below the contour
  });
  const volume_view v = view_of(s, {n, n, n});
  for (double iso : {-0.5, 0.0, 0.3, 0.9}) {
    const triangle_mesh tm = contour(v, values({iso}));
    ASSERT_GT(tm.cell_count(), 100);
    const plain_mesh m = fleet::test::to_plain(tm);
    EXPECT_EQ(fleet::test::bad_edges(m, transform_of(v)), 0) << iso;
  }
}

TEST(FlyingEdges3D, NormalsAgreeWithTriangleWinding) {
  const std::int64_t n = 24;
  auto s = sample<float>({n, n, n}, [&](auto i, auto j, auto k) {
    return std::sin(0.4 * i) + std::cos(0.3 * j) * std::sin(0.35 * k);
  });
  const plain_mesh m = fleet::test::to_plain(contour(view_of(s, {n, n, n}), values({0.2})));
  std::int64_t agree = 0, total = 0;
  for (const auto& t : m.triangles) {
    const auto &p = m.points[t[0]], &q = m.points[t[1]], &r = m.points[t[2]];
    const std::array<double, 3> u{q[0] - p[0], q[1] - p[1], q[2] - p[2]},
        w{r[0] - p[0], r[1] - p[1], r[2] - p[2]};
    const std::array<double, 3> fn{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                                   u[0] * w[1] - u[1] * w[0]};
    double d = 0;
    for (int c = 0; c < 3; ++c)
      d += fn[c] * (m.normals[t[0]][c] + m.normals[t[1]][c] + m.normals[t[2]][c]);
    if (std::abs(fn[0]) + std::abs(fn[1]) + std::abs(fn[2]) < 1e-12) continue;
    ++total;
    agree += d > 0;
  }
  ASSERT_GT(total, 500);
  EXPECT_GT(double(agree) / double(total), 0.995);
}

// --- Brute force: every crossed grid edge gives exactly one point where linear interpolation
// puts it --------------------------------------------------------------------------------------

// GCC 12.2's SLP vectorizer at -O2/-O3 drops the rounding of double(float(x)) when it is applied
// to the elements of a std::array in a loop; an out-of-line call keeps it.
[[gnu::noinline]] double as_float(double x) { return static_cast<double>(static_cast<float>(x)); }

TEST(FlyingEdges3D, PointsAreExactlyTheCrossedGridEdges) {
  const std::array<std::int64_t, 3> d{23, 17, 11};
  auto s = sample<float>(d, [](auto i, auto j, auto k) {
    return std::sin(0.5 * i + 0.2) * std::cos(0.7 * j) + 0.3 * std::sin(0.9 * k);
  });
  const volume_view v = view_of(s, d);
  const double iso = 0.1;
  const triangle_mesh tm = contour(v, values({iso}));
  std::multiset<std::array<double, 3>> expected;
  auto at = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    return double(s[static_cast<std::size_t>((k * d[1] + j) * d[0] + i)]);
  };
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i)
        for (int a = 0; a < 3; ++a) {
          std::int64_t q[3] = {i, j, k};
          if (++q[a] >= d[a]) continue;
          const double s0 = at(i, j, k), s1 = at(q[0], q[1], q[2]);
          if ((s0 >= iso) == (s1 >= iso)) continue;
          std::array<double, 3> p{double(i), double(j), double(k)};
          p[a] += (iso - s0) / (s1 - s0);
          for (double& c : p) c = as_float(c);
          expected.insert(p);
        }
  ASSERT_EQ(tm.point_count(), std::int64_t(expected.size()));
  std::multiset<std::array<double, 3>> got;
  for (std::int64_t n = 0; n < tm.point_count(); ++n)
    got.insert({tm.points[3 * n], tm.points[3 * n + 1], tm.points[3 * n + 2]});
  EXPECT_EQ(got, expected);
  // Every triangle has its three points on edges of one cell.
  for (std::int64_t t = 0; t < tm.cell_count(); ++t) {
    std::array<double, 3> lo{1e9, 1e9, 1e9}, hi{-1e9, -1e9, -1e9};
    for (int c = 0; c < 3; ++c)
      for (int a = 0; a < 3; ++a) {
        const double coord = tm.points[3 * tm.cell_vertex(t, c) + a];
        lo[a] = std::min(lo[a], coord);
        hi[a] = std::max(hi[a], coord);
      }
    for (int a = 0; a < 3; ++a) ASSERT_LE(std::floor(hi[a]) - std::floor(lo[a]) , 1.0);
  }
}

// --- Exact fields -----------------------------------------------------------------------------

TEST(FlyingEdges3D, LinearFieldGivesExactGradientsNormalsAndAttributes) {
  const std::array<std::int64_t, 3> d{9, 8, 7};
  const double a[3] = {0.5, -1.25, 2.0};
  // World coordinates depend on a rotated direction, anisotropic spacing, an origin and an
  // extent that starts below zero.
  volume_view v;
  v.spacing = {0.5, 2.0, 1.5};
  v.origin = {3, -2, 1};
  v.extent_begin = {-4, 2, -1};
  const double th = 0.6;
  v.direction = {std::cos(th), -std::sin(th), 0, std::sin(th), std::cos(th), 0, 0, 0, 1};
  fleet::test::grid_transform g = transform_of(v);
  auto world = [&](double i, double j, double k) {
    std::array<double, 3> x;
    for (int r = 0; r < 3; ++r)
      x[r] = g.offset[r] + g.A[3 * r] * i + g.A[3 * r + 1] * j + g.A[3 * r + 2] * k;
    return x;
  };
  auto field = [&](auto i, auto j, auto k) {
    const auto x = world(double(i), double(j), double(k));
    return a[0] * x[0] + a[1] * x[1] + a[2] * x[2];
  };
  auto s = sample<double>(d, field);
  auto attr = sample<float>(d, [&](auto i, [[maybe_unused]] auto j, auto k) {
    return 3.0 * double(i) - double(k);
  });
  v.data = s.data();
  v.type = scalar_type::float64;
  v.dims = d;
  contour_options o = values({field(4.2, 3.1, 2.9)});
  o.compute_gradients = true;
  fleet::point_array_view pa;
  pa.name = "attr";
  pa.data = attr.data();
  pa.type = scalar_type::float32;
  o.interpolate.push_back(pa);
  const triangle_mesh m = contour(v, o);
  ASSERT_GT(m.point_count(), 20);
  ASSERT_EQ(m.layout.attributes.size(), 1u);
  const double len = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  const float* at = reinterpret_cast<const float*>(m.attributes[0].data());
  for (std::int64_t n = 0; n < m.point_count(); ++n) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(m.gradients[3 * n + c], a[c], 1e-5);
      EXPECT_NEAR(m.normals[3 * n + c], -a[c] / len, 1e-6);
    }
    const std::array<double, 3> p{m.points[3 * n], m.points[3 * n + 1], m.points[3 * n + 2]};
    EXPECT_NEAR(a[0] * p[0] + a[1] * p[1] + a[2] * p[2], o.values[0], 1e-4);
    const auto q = g.to_index(p);
    EXPECT_NEAR(at[n], 3.0 * q[0] - q[2], 1e-4);
  }
}

TEST(FlyingEdges3D, QuadraticFieldGivesExactInterpolatedGradients) {
  // For s = x^2 + 2 y^2 - z^2 (+ a linear term), the central difference at a sample is the exact
  // derivative there, and its linear interpolation along an edge is the exact derivative at the
  // crossing: gradients must equal (2x + 0.5, 4y, -2z) wherever both ends of the edge are inside
  // the volume. Dims that are multiples of 16 and 64 exercise the row-word boundaries and any
  // power-of-two indexing of per-sample state.
  for (std::array<std::int64_t, 3> d : {std::array<std::int64_t, 3>{32, 32, 32},
                                        std::array<std::int64_t, 3>{64, 16, 48},
                                        std::array<std::int64_t, 3>{27, 19, 23}}) {
    auto f = [](double x, double y, double z) { return x * x + 2 * y * y - z * z + 0.5 * x; };
    const double cx = d[0] / 2.0 - 0.3, cy = d[1] / 2.0 + 0.2, cz = d[2] / 2.0 - 0.1;
    auto s = sample<double>(d, [&](auto i, auto j, auto k) { return f(i - cx, j - cy, k - cz); });
    contour_options o = values({20.0, 60.0});
    o.compute_gradients = true;
    const triangle_mesh m = contour(view_of(s, d), o);
    ASSERT_GT(m.point_count(), 100);
    std::int64_t checked = 0;
    for (std::int64_t n = 0; n < m.point_count(); ++n) {
      const double x = m.points[3 * n], y = m.points[3 * n + 1], z = m.points[3 * n + 2];
      // Both ends of the point's edge inside: every coordinate at least one sample from the
      // border (the edge's own axis rounds down and up).
      if (std::floor(x) < 1 || std::ceil(x) > double(d[0] - 2) || std::floor(y) < 1 ||
          std::ceil(y) > double(d[1] - 2) || std::floor(z) < 1 || std::ceil(z) > double(d[2] - 2))
        continue;
      ++checked;
      ASSERT_NEAR(m.gradients[3 * n], 2 * (x - cx) + 0.5, 1e-3) << n;
      ASSERT_NEAR(m.gradients[3 * n + 1], 4 * (y - cy), 1e-3) << n;
      ASSERT_NEAR(m.gradients[3 * n + 2], -2 * (z - cz), 1e-3) << n;
    }
    EXPECT_GT(checked, m.point_count() / 2);
  }
}

TEST(FlyingEdges3D, UnsignedDifferencesNeverWrapAround) {
  // vtkFlyingEdges3D 9.1 computes s1 - s0 in the input type: on uint32 data an edge from a large
  // value down to a small one wraps, and the point lands far off the edge.
  const std::array<std::int64_t, 3> d{4, 3, 3};
  for (scalar_type t : {scalar_type::uint32, scalar_type::uint64, scalar_type::uint16,
                        scalar_type::uint8}) {
    const double hi = t == scalar_type::uint8 ? 250 : t == scalar_type::uint16 ? 65000 : 4.0e9;
    std::vector<std::uint64_t> wide(36);
    for (std::int64_t n = 0; n < 36; ++n) wide[n] = (n % 4) < 2 ? std::uint64_t(hi) : 10;
    std::vector<std::byte> bytes(36 * fleet::scalar_type_size(t));
    for (std::int64_t n = 0; n < 36; ++n) {
      switch (t) {
        case scalar_type::uint8: reinterpret_cast<std::uint8_t*>(bytes.data())[n] = std::uint8_t(wide[n]); break;
        case scalar_type::uint16: reinterpret_cast<std::uint16_t*>(bytes.data())[n] = std::uint16_t(wide[n]); break;
        case scalar_type::uint32: reinterpret_cast<std::uint32_t*>(bytes.data())[n] = std::uint32_t(wide[n]); break;
        default: reinterpret_cast<std::uint64_t*>(bytes.data())[n] = wide[n]; break;
      }
    }
    volume_view v;
    v.data = bytes.data();
    v.type = t;
    v.dims = d;
    const double iso = 0.25 * hi;
    const triangle_mesh m = contour(v, values({iso}));
    ASSERT_EQ(m.point_count(), 9) << fleet::scalar_type_name(t);  // one per x-row
    const double expect_x = 1.0 + (iso - hi) / (10.0 - hi);
    for (std::int64_t n = 0; n < 9; ++n) EXPECT_NEAR(m.points[3 * n], expect_x, 1e-6);
  }
}

template <class T>
std::vector<float> points_for_type() {
  const std::array<std::int64_t, 3> d{12, 10, 9};
  auto s = sample<T>(d, [](auto i, [[maybe_unused]] auto j, auto k) {
    return std::llround(50 + 30 * std::sin(0.6 * i) * std::cos(0.5 * j) + 20 * std::sin(0.7 * k));
  });
  const triangle_mesh m = contour(view_of(s, d), values({41.5}));
  return std::vector<float>(m.points.begin(), m.points.end());
}

TEST(FlyingEdges3D, EveryScalarTypeGivesTheSameSurfaceOnTheSameValues) {
  const auto ref = points_for_type<double>();
  ASSERT_GT(ref.size(), 300u);
  EXPECT_EQ(points_for_type<std::int8_t>(), ref);
  EXPECT_EQ(points_for_type<std::uint8_t>(), ref);
  EXPECT_EQ(points_for_type<std::int16_t>(), ref);
  EXPECT_EQ(points_for_type<std::uint16_t>(), ref);
  EXPECT_EQ(points_for_type<std::int32_t>(), ref);
  EXPECT_EQ(points_for_type<std::uint32_t>(), ref);
  EXPECT_EQ(points_for_type<std::int64_t>(), ref);
  EXPECT_EQ(points_for_type<std::uint64_t>(), ref);
  EXPECT_EQ(points_for_type<float>(), ref);
}

TEST(FlyingEdges3D, IntegerThresholdsAreExactForFractionalValues) {
  // Samples 3 and 4: value 3.5 puts every crossing in the middle; 3.0 at the lower sample
  // (inside means >= value); 4.0000001 and above leave nothing inside.
  const std::array<std::int64_t, 3> d{2, 2, 2};
  std::vector<std::int16_t> s{3, 4, 3, 4, 3, 4, 3, 4};
  const volume_view v = view_of(s, d);
  EXPECT_EQ(contour(v, values({3.5})).point_count(), 4);
  EXPECT_NEAR(contour(v, values({3.5})).points[0], 0.5f, 1e-7);
  EXPECT_EQ(contour(v, values({3.0})).point_count(), 0);  // everything inside
  EXPECT_EQ(contour(v, values({4.0000001})).point_count(), 0);
  EXPECT_EQ(contour(v, values({4.0})).point_count(), 4);
  EXPECT_EQ(contour(v, values({1e30})).point_count(), 0);
  EXPECT_EQ(contour(v, values({-1e30})).point_count(), 0);
}

// --- Views: components, strides, extents -----------------------------------------------------

TEST(FlyingEdges3D, ComponentSelectionAndStridedViewsMatchAPlainCopy) {
  const std::array<std::int64_t, 3> d{14, 11, 9};
  auto f = [](auto i, auto j, auto k) { return std::sin(0.4 * i) * std::cos(0.45 * j) + 0.1 * k; };
  auto plain = sample<float>(d, f);
  const triangle_mesh ref = contour(view_of(plain, d), values({0.3}));
  ASSERT_GT(ref.cell_count(), 50);
  // Three interleaved components, the field in component 1.
  std::vector<float> three(plain.size() * 3, -7.0f);
  for (std::size_t n = 0; n < plain.size(); ++n) three[3 * n + 1] = plain[n];
  volume_view v3 = view_of(three, d);
  v3.components = 3;
  v3.component = 1;
  const triangle_mesh m3 = contour(v3, values({0.3}));
  EXPECT_TRUE(std::equal(ref.points.begin(), ref.points.end(), m3.points.begin(), m3.points.end()));
  EXPECT_TRUE(std::equal(ref.cells.begin(), ref.cells.end(), m3.cells.begin(), m3.cells.end()));
  // The same volume as a window into a larger one (explicit increments).
  const std::array<std::int64_t, 3> big{20, 15, 12};
  std::vector<float> host(static_cast<std::size_t>(big[0] * big[1] * big[2]), 99.0f);
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i)
        host[static_cast<std::size_t>(((k + 2) * big[1] + j + 3) * big[0] + i + 1)] =
            plain[static_cast<std::size_t>((k * d[1] + j) * d[0] + i)];
  volume_view w = view_of(host, d);
  w.data = host.data() + ((2 * big[1] + 3) * big[0] + 1);
  w.increments = {1, big[0], big[0] * big[1]};
  const triangle_mesh mw = contour(w, values({0.3}));
  EXPECT_TRUE(std::equal(ref.points.begin(), ref.points.end(), mw.points.begin(), mw.points.end()));
  EXPECT_TRUE(std::equal(ref.cells.begin(), ref.cells.end(), mw.cells.begin(), mw.cells.end()));
  // A non-unit x increment (every other sample of a row).
  std::vector<float> every_other(plain.size() * 2, 5.0f);
  for (std::size_t n = 0; n < plain.size(); ++n) every_other[2 * n] = plain[n];
  volume_view e = view_of(every_other, d);
  e.increments = {2, 2 * d[0], 2 * d[0] * d[1]};
  const triangle_mesh me = contour(e, values({0.3}));
  EXPECT_TRUE(std::equal(ref.points.begin(), ref.points.end(), me.points.begin(), me.points.end()));
}

TEST(FlyingEdges3D, OneVoxelThickVolumes) {
  for (std::array<std::int64_t, 3> d : {std::array<std::int64_t, 3>{2, 9, 8},
                                        std::array<std::int64_t, 3>{9, 2, 8},
                                        std::array<std::int64_t, 3>{9, 8, 2},
                                        std::array<std::int64_t, 3>{2, 2, 2}}) {
    auto s = sample<float>(d, [](auto i, auto j, auto k) { return double(i + 2 * j + 3 * k); });
    const triangle_mesh m = contour(view_of(s, d), values({3.5}));
    EXPECT_GT(m.cell_count(), 0) << d[0] << "x" << d[1] << "x" << d[2];
    // A plane through the slab: every point satisfies i + 2j + 3k = 3.5.
    for (std::int64_t n = 0; n < m.point_count(); ++n)
      EXPECT_NEAR(m.points[3 * n] + 2 * m.points[3 * n + 1] + 3 * m.points[3 * n + 2], 3.5, 1e-5);
  }
}

TEST(FlyingEdges3D, SeveralContourValuesConcatenateSingleValueOutputs) {
  const std::array<std::int64_t, 3> d{16, 13, 12};
  auto s = sample<float>(d, [](auto i, auto j, auto k) {
    return std::sqrt((i - 7.5) * (i - 7.5) + (j - 6.2) * (j - 6.2) + (k - 5.9) * (k - 5.9));
  });
  const volume_view v = view_of(s, d);
  const std::vector<double> vals{2.5, 4.0, 5.5};
  const triangle_mesh all = contour(v, values(vals));
  std::int64_t po = 0, to = 0;
  for (double x : vals) {
    const triangle_mesh one = contour(v, values({x}));
    ASSERT_LE(po + one.point_count(), all.point_count());
    EXPECT_TRUE(std::equal(one.points.begin(), one.points.end(), all.points.begin() + 3 * po));
    EXPECT_TRUE(std::equal(one.normals.begin(), one.normals.end(), all.normals.begin() + 3 * po));
    for (std::int64_t t = 0; t < one.cell_count(); ++t)
      for (int c = 0; c < 3; ++c) ASSERT_EQ(all.cell_vertex(to + t, c), one.cell_vertex(t, c) + po);
    po += one.point_count();
    to += one.cell_count();
  }
  EXPECT_EQ(po, all.point_count());
  EXPECT_EQ(to, all.cell_count());
}

// --- NaN policy -------------------------------------------------------------------------------

TEST(FlyingEdges3D, NaNAndInfiniteSamplesNeverGiveNaNCoordinates) {
  const std::array<std::int64_t, 3> d{12, 12, 12};
  auto s = sample<float>(d, [](auto i, auto j, auto k) {
    if ((i * 7 + j * 3 + k) % 11 == 0) return std::numeric_limits<double>::quiet_NaN();
    if ((i + j * 5 + k * 3) % 13 == 0) return std::numeric_limits<double>::infinity();
    if ((i * 2 + j + k * 7) % 17 == 0) return -std::numeric_limits<double>::infinity();
    return std::sin(0.5 * i) + std::cos(0.4 * j) - 0.1 * k;
  });
  contour_options o = values({0.2});
  o.compute_gradients = true;
  const triangle_mesh m = contour(view_of(s, d), o);
  ASSERT_GT(m.point_count(), 50);
  for (std::int64_t n = 0; n < 3 * m.point_count(); ++n) {
    ASSERT_TRUE(std::isfinite(m.points[n]));
    ASSERT_FALSE(std::isnan(m.normals[n]));
  }
  // Every point stays within the volume's bounds.
  for (std::int64_t n = 0; n < m.point_count(); ++n)
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(m.points[3 * n + a], 0.0f);
      EXPECT_LE(m.points[3 * n + a], float(d[a] - 1));
    }
}

// --- Errors -----------------------------------------------------------------------------------

TEST(FlyingEdges3D, InvalidInputIsAClearError) {
  std::vector<float> s(27, 0.0f);
  volume_view v = view_of(s, {3, 3, 3});
  triangle_mesh m;
  auto fails = [&](volume_view bad, contour_options o, const char* what) {
    try {
      fleet::flying_edges_3d(bad, o, m);
      ADD_FAILURE() << "no error for " << what;
    } catch (const fleet::error& e) {
      EXPECT_GT(std::strlen(e.what()), 10u) << what;
    }
  };
  fails(v, contour_options{}, "no values");
  fails(v, values({std::numeric_limits<double>::quiet_NaN()}), "NaN value");
  volume_view flat = v;
  flat.dims = {3, 3, 1};
  fails(flat, values({0}), "one sample thick");
  volume_view null = v;
  null.data = nullptr;
  fails(null, values({0}), "null data");
  volume_view comp = v;
  comp.component = 1;
  fails(comp, values({0}), "component out of range");
  volume_view spacing = v;
  spacing.spacing[1] = 0;
  fails(spacing, values({0}), "zero spacing");
  volume_view singular = v;
  singular.direction = {1, 0, 0, 1, 0, 0, 0, 0, 1};
  fails(singular, values({0}), "singular direction");
  volume_view huge = v;
  huge.dims = {std::int64_t(1) << 40, std::int64_t(1) << 40, 2};
  fails(huge, values({0}), "overflowing dims");
}

// --- Determinism ------------------------------------------------------------------------------

TEST(FlyingEdges3D, OutputIsBitwiseIdenticalOnEveryBackendAndThreadCount) {
  const std::array<std::int64_t, 3> d{61, 47, 53};
  auto s = sample<float>(d, [](auto i, auto j, auto k) {
    return std::sin(0.31 * i) * std::cos(0.27 * j) + std::sin(0.23 * k) * std::cos(0.19 * i);
  });
  auto attr = sample<double>(d, [](auto i, auto j, auto k) { return double(i * j - k); });
  contour_options o = values({0.1, -0.2});
  o.compute_gradients = true;
  fleet::point_array_view pa;
  pa.name = "a";
  pa.data = attr.data();
  pa.type = scalar_type::float64;
  o.interpolate.push_back(pa);
  triangle_mesh ref;
  {
    fleet::smp::scoped_backend seq(fleet::smp::backend::sequential, 1);
    fleet::flying_edges_3d(view_of(s, d), o, ref);
  }
  ASSERT_GT(ref.cell_count(), 1000);
  for (auto b : fleet::smp::available_backends())
    for (int threads : {1, 2, 3, 4}) {
      fleet::smp::scoped_backend scope(b, threads);
      triangle_mesh m;
      fleet::flying_edges_3d(view_of(s, d), o, m);
      const std::string where = std::string(fleet::smp::backend_name(b)) + " x" + std::to_string(threads);
      EXPECT_TRUE(same_bytes(m.points, ref.points)) << where;
      EXPECT_TRUE(same_bytes(m.normals, ref.normals)) << where;
      EXPECT_TRUE(same_bytes(m.gradients, ref.gradients)) << where;
      EXPECT_TRUE(same_bytes(m.scalars, ref.scalars)) << where;
      EXPECT_TRUE(same_bytes(m.attributes[0], ref.attributes[0])) << where;
      EXPECT_TRUE(same_bytes(m.cells, ref.cells)) << where;
    }
}

// The copies that flying_edges_3d() may run on this CPU, beside the baseline: the AVX2 copy
// (set_isa(avx2)) and the best one (AVX-512 where the CPU has it). Each must give the baseline's
// output bit for bit.
std::vector<fleet::detail::isa> vector_copies() {
  std::vector<fleet::detail::isa> copies;
  for (auto i : {fleet::detail::isa::avx2, fleet::detail::isa::best}) {
    fleet::detail::set_isa(i);
    const auto chosen = fleet::detail::selected_isa();
    if (chosen != fleet::detail::isa::generic &&
        std::find(copies.begin(), copies.end(), chosen) == copies.end())
      copies.push_back(i);
  }
  fleet::detail::set_isa(fleet::detail::isa::best);
  return copies;
}

/// Contours @p v at @p o with the baseline copy and with every vector copy, and expects each
/// copy's points, normals, gradients and connectivity to be the baseline's, byte for byte.
void expect_vector_copies_match(const volume_view& v, const contour_options& o,
                                const std::string& what) {
  triangle_mesh base;
  fleet::detail::set_isa(fleet::detail::isa::generic);
  ASSERT_EQ(fleet::detail::selected_isa(), fleet::detail::isa::generic);
  fleet::flying_edges_3d(v, o, base);
  fleet::detail::set_isa(fleet::detail::isa::best);
  ASSERT_GT(base.cell_count(), 1000) << what;
  for (auto copy : vector_copies()) {
    triangle_mesh m;
    fleet::detail::set_isa(copy);
    const std::string where = what + ", " + fleet::instruction_set_name();
    fleet::flying_edges_3d(v, o, m);
    fleet::detail::set_isa(fleet::detail::isa::best);
    EXPECT_TRUE(same_bytes(m.points, base.points)) << where;
    EXPECT_TRUE(same_bytes(m.normals, base.normals)) << where;
    EXPECT_TRUE(same_bytes(m.gradients, base.gradients)) << where;
    EXPECT_TRUE(same_bytes(m.cells, base.cells)) << where;
  }
}

TEST(FlyingEdges3D, TheCpuChoosesAmongTheCopiesAndSetIsaCapsIt) {
  const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("bmi2");
  const bool avx512 = avx2 && __builtin_cpu_supports("avx512f") &&
                      __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl") &&
                      __builtin_cpu_supports("avx512vbmi") && __builtin_cpu_supports("avx512vbmi2");
  fleet::detail::set_isa(fleet::detail::isa::generic);
  EXPECT_EQ(fleet::detail::selected_isa(), fleet::detail::isa::generic);
  fleet::detail::set_isa(fleet::detail::isa::best);
  if (avx2 && fleet::detail::selected_isa() == fleet::detail::isa::generic)
    GTEST_SKIP() << "this build has the baseline copy alone (not GCC)";
  fleet::detail::set_isa(fleet::detail::isa::avx2);
  EXPECT_EQ(fleet::detail::selected_isa(), avx2 ? fleet::detail::isa::avx2 : fleet::detail::isa::generic);
  fleet::detail::set_isa(fleet::detail::isa::best);
  EXPECT_EQ(fleet::detail::selected_isa(), avx512 ? fleet::detail::isa::avx512
                                           : avx2 ? fleet::detail::isa::avx2
                                                  : fleet::detail::isa::generic);
}

TEST(FlyingEdges3D, BaselineAndVectorCopiesGiveBitwiseIdenticalOutput) {
  const std::array<std::int64_t, 3> d{70, 33, 41};
  auto s = sample<double>(d, [](auto i, auto j, auto k) {
    return std::sin(0.29 * i) * std::cos(0.31 * j) + std::sin(0.27 * k + 0.1 * i);
  });
  contour_options o = values({0.15});
  o.compute_gradients = true;
  volume_view v = view_of(s, d);
  v.direction = {0.6, -0.8, 0, 0.8, 0.6, 0, 0, 0, 1};
  v.spacing = {0.7, 1.1, 1.3};
  expect_vector_copies_match(v, o, "rotated");
}

/// Whether two buffers hold the same bytes.
template <class B>
bool bitwise_equal(const B& x, const B& y) {
  return x.size() == y.size() &&
         (x.size() == 0 || std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0);
}

TEST(FlyingEdges3D, BaselineAndVectorCopiesAgreeOnPermutedDirections) {
  const std::array<std::int64_t, 3> d{70, 33, 41};
  auto s = sample<std::int16_t>(d, [](auto i, auto j, auto k) {
    return 3000.0 * (std::sin(0.29 * i) * std::cos(0.31 * j) + std::sin(0.27 * k + 0.1 * i));
  });
  contour_options o = values({450.5});
  o.compute_gradients = true;
  volume_view v = view_of(s, d);
  v.direction = {0, 0, -1, 0, 1, 0, 1, 0, 0};
  v.spacing = {0.7, 1.1, 1.3};
  v.origin = {2.0, -1.0, 0.5};
  expect_vector_copies_match(v, o, "permuted");
}

// Normals are finished sixteen points at a time in the AVX-512 copy: lanes whose gradient is
// zero or infinite must give the zero normal, as the scalar code does, beside lanes that do not.
TEST(FlyingEdges3D, ZeroAndInfiniteGradientsGiveZeroNormalsOnEveryCopy) {
  const std::array<std::int64_t, 3> d{70, 33, 41};
  for (const double big : {1.0, 3.0e38}) {
    // Samples alternating along x (every central difference zero, or infinite for 3e38) in
    // half of the rows, a smooth field in the others.
    auto s = sample<float>(d, [&](auto i, auto j, auto k) {
      if (j < 16) return (i % 2 ? big : -big);
      return std::sin(0.29 * i) * std::cos(0.31 * j) + std::sin(0.27 * k + 0.1 * i);
    });
    contour_options o = values({0.1});
    expect_vector_copies_match(view_of(s, d), o,
                               big == 1.0 ? "zero gradients" : "infinite gradients");
    const triangle_mesh m = contour(view_of(s, d), o);
    std::int64_t zero = 0;
    for (std::int64_t n = 0; n < m.point_count(); ++n) {
      const float* nl = &m.normals[3 * n];
      const float x = m.points[3 * n], y = m.points[3 * n + 1];
      if (y < 14.0f && x > 1.0f && x < float(d[0] - 2)) {  // off the one-sided borders
        // +0, bit for bit, as write_normal writes it.
        const float plus_zero[3] = {0.0f, 0.0f, 0.0f};
        EXPECT_EQ(std::memcmp(nl, plus_zero, sizeof plus_zero), 0) << n;
        ++zero;
      } else if (y > 17.0f) {
        EXPECT_NEAR(double(nl[0]) * nl[0] + double(nl[1]) * nl[1] + double(nl[2]) * nl[2], 1.0,
                    1e-5)
            << n;
      }
    }
    EXPECT_GT(zero, 1000);
  }
}

// A direction that permutes (and flips) the axes, the way a C-order numpy array or a medical
// image's affine places a volume, takes pass 4's one-product-a-coordinate path: its points,
// gradients and normals must be the identity placement's turned by the matrix (computed here in
// double), and its triangles the same.
TEST(FlyingEdges3D, PermutedDirectionsPlaceAsTheMatrixDoes) {
  const std::array<std::int64_t, 3> d{23, 19, 21};
  auto s = sample<float>(d, [](auto i, auto j, auto k) {
    return std::sin(0.37 * i) * std::cos(0.41 * j) + std::sin(0.33 * k + 0.13 * i);
  });
  volume_view base = view_of(s, d);
  base.spacing = {0.7, 1.1, 1.3};
  base.origin = {-3.0, 2.5, 0.25};
  base.extent_begin = {-5, 3, 0};
  contour_options o = values({0.3});
  o.compute_gradients = true;
  const triangle_mesh ref = contour(base, o);
  ASSERT_GT(ref.cell_count(), 500);
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  int tried = 0;
  for (const auto& pm : perms) {
    for (int signs = 0; signs < 8; ++signs) {
      // Row r of D has its one entry in column pm[r]; the 0.5 keeps every D off the identity
      // (whose own path is tested above) and off the rotations.
      std::array<double, 9> D{};
      for (int r = 0; r < 3; ++r)
        D[3 * r + pm[r]] = ((signs >> r) & 1 ? -1.0 : 1.0) * (r == 1 ? 0.5 : 1.0);
      ++tried;
      volume_view v = base;
      v.direction = D;
      const triangle_mesh m = contour(v, o);
      const std::string what = "perm " + std::to_string(pm[0]) + std::to_string(pm[1]) +
                               std::to_string(pm[2]) + " signs " + std::to_string(signs);
      ASSERT_EQ(m.point_count(), ref.point_count()) << what;
      ASSERT_TRUE(bitwise_equal(m.cells, ref.cells)) << what;
      for (std::int64_t n = 0; n < m.point_count(); ++n) {
        double g[3], nl[3], len = 0;
        for (int r = 0; r < 3; ++r) {
          // ref's point minus the origin is diag(spacing) (extent + q): D turns it. Gradients
          // turn by D^-T (D's rows scaled by 1/|entry|^2 here), normals likewise, unit again.
          double x = base.origin[r];
          g[r] = 0;
          for (int c = 0; c < 3; ++c) {
            x += D[3 * r + c] * (ref.points[3 * n + c] - base.origin[c]);
            if (D[3 * r + c] != 0) g[r] += ref.gradients[3 * n + c] / D[3 * r + c];
          }
          ASSERT_NEAR(m.points[3 * n + r], x, 1e-5) << what << " point " << n;
          ASSERT_NEAR(m.gradients[3 * n + r], g[r], 1e-4 * (1 + std::abs(g[r])))
              << what << " point " << n;
          nl[r] = -g[r];
          len += g[r] * g[r];
        }
        for (int r = 0; r < 3; ++r)
          ASSERT_NEAR(m.normals[3 * n + r], nl[r] / std::sqrt(len), 1e-5) << what << " point " << n;
      }
    }
  }
  EXPECT_EQ(tried, 48);
}

// reverse_winding writes the same triangles with their last two vertices swapped, on every
// instruction-set copy, with 32- and 64-bit ids, and on the changed-rows path's copies too.
TEST(FlyingEdges3D, ReverseWindingSwapsEachTrianglesLastTwoVertices) {
  const std::array<std::int64_t, 3> d{77, 29, 23};
  auto s = sample<float>(d, [](auto i, auto j, auto k) {
    return std::sin(0.37 * i) * std::cos(0.41 * j) + std::sin(0.33 * k + 0.13 * i);
  });
  const volume_view v = view_of(s, d);
  contour_options o = values({0.2});
  const triangle_mesh fwd = contour(v, o);
  ASSERT_GT(fwd.cell_count(), 1000);
  o.reverse_winding = true;
  std::vector<fleet::detail::isa> copies = vector_copies();
  copies.push_back(fleet::detail::isa::generic);
  for (auto copy : copies) {
    fleet::detail::set_isa(copy);
    const std::string where = fleet::instruction_set_name();
    triangle_mesh rev;
    fleet::flying_edges_3d(v, o, rev);
    fleet::detail::set_isa(fleet::detail::isa::best);
    ASSERT_EQ(rev.cells.size(), fwd.cells.size()) << where;
    EXPECT_TRUE(bitwise_equal(rev.points, fwd.points)) << where;
    EXPECT_TRUE(bitwise_equal(rev.normals, fwd.normals)) << where;
    bool swapped = true;
    for (std::size_t t = 0; t < fwd.cells.size(); t += 3)
      swapped = swapped && rev.cells[t] == fwd.cells[t] && rev.cells[t + 1] == fwd.cells[t + 2] &&
                rev.cells[t + 2] == fwd.cells[t + 1];
    EXPECT_TRUE(swapped) << where;
  }
  // 64-bit ids.
  triangle_mesh rev64;
  rev64.use_64bit_ids = true;  // kept by allocate: the ids go to cells64
  fleet::flying_edges_3d(v, o, rev64);
  ASSERT_TRUE(rev64.use_64bit_ids);
  ASSERT_EQ(rev64.cells64.size(), fwd.cells.size());
  bool swapped = true;
  for (std::size_t t = 0; t < fwd.cells.size(); t += 3)
    swapped = swapped && rev64.cells64[t] == fwd.cells[t] &&
              rev64.cells64[t + 1] == fwd.cells[t + 2] && rev64.cells64[t + 2] == fwd.cells[t + 1];
  EXPECT_TRUE(swapped);
}

// The vector and baseline copies must also agree bit for bit on axis-aligned volumes (the test
// above is rotated) of every type, with normals alone, gradients alone and both, two contour
// values, an x size that is not a multiple of 8 or 64, spacing, an origin and an extent that
// does not start at 0.
template <class T>
void expect_axis_aligned_copies_match(double scale, double shift) {
  const std::array<std::int64_t, 3> d{77, 29, 23};
  auto s = sample<T>(d, [&](auto i, auto j, auto k) {
    return shift + scale * (std::sin(0.37 * i) * std::cos(0.41 * j) + std::sin(0.33 * k + 0.13 * i));
  });
  volume_view v = view_of(s, d);
  v.spacing = {0.7, 1.1, 1.3};
  v.origin = {-3.0, 2.5, 0.25};
  v.extent_begin = {-5, 3, 0};
  for (int arrays = 1; arrays <= 3; ++arrays) {
    contour_options o = values({shift + 0.1 * scale, shift + 0.5 * scale});
    o.compute_normals = arrays & 1;
    o.compute_gradients = arrays & 2;
    expect_vector_copies_match(v, o, std::string(fleet::scalar_type_name(fleet::scalar_type_of<T>())) +
                                         ", arrays " + std::to_string(arrays));
  }
}

TEST(FlyingEdges3D, BaselineAndVectorCopiesAgreeOnAxisAlignedVolumesOfEveryType) {
  expect_axis_aligned_copies_match<float>(1.0, 0.0);
  expect_axis_aligned_copies_match<std::int16_t>(9000.0, -100.0);
  expect_axis_aligned_copies_match<std::uint16_t>(30000.0, 32768.0);
  expect_axis_aligned_copies_match<std::int8_t>(60.0, 0.0);
  expect_axis_aligned_copies_match<std::uint8_t>(60.0, 128.0);
  expect_axis_aligned_copies_match<double>(1.0, 0.0);
  expect_axis_aligned_copies_match<std::int32_t>(1.0e6, -5.0e5);
  expect_axis_aligned_copies_match<std::uint32_t>(1.0e6, 3.0e9);
  expect_axis_aligned_copies_match<std::int64_t>(1.0e9, -7.0e8);
  expect_axis_aligned_copies_match<std::uint64_t>(1.0e9, 1.0e10);
}

// The AVX-512 copy writes float points sixteen at a time (gathers from the sample row): through
// a view with a stride along x (the second component of two), with the scalars, edge ids and
// an attribute written beside them, and with NaN and infinite samples (midpoint and clamped
// crossings), every array must be the baseline copy's, bit for bit, for every point (but for
// the NaN gradients beside infinite samples, which need only be NaN in both).
TEST(FlyingEdges3D, BaselineAndVectorCopiesAgreeOnStridedFloatsWithEveryArray) {
  const std::array<std::int64_t, 3> d{83, 31, 27};
  std::vector<float> s(std::size_t(2 * d[0] * d[1] * d[2]));
  std::vector<float> attr(std::size_t(d[0] * d[1] * d[2]));
  for (std::int64_t k = 0, n = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i, ++n) {
        float f = float(std::sin(0.37 * i) * std::cos(0.41 * j) + std::sin(0.33 * k + 0.13 * i));
        if (n % 97 == 5) f = std::numeric_limits<float>::quiet_NaN();
        if (n % 89 == 7) f = std::numeric_limits<float>::infinity();
        if (n % 83 == 3) f = -std::numeric_limits<float>::infinity();
        s[std::size_t(2 * n)] = -7.0f;  // component 0: not contoured
        s[std::size_t(2 * n + 1)] = f;
        attr[std::size_t(n)] = float(0.5 * double(i) - 0.25 * double(j) + double(k) * double(k));
      }
  volume_view v;
  v.data = s.data();
  v.type = scalar_type::float32;
  v.components = 2;
  v.component = 1;
  v.dims = d;
  v.spacing = {0.7, -1.1, 1.3};
  v.origin = {-3.0, 2.5, 0.25};
  v.extent_begin = {-5, 3, 0};
  fleet::point_array_view pa;
  pa.name = "attr";
  pa.data = attr.data();
  pa.type = scalar_type::float32;
  for (int normals = 0; normals <= 1; ++normals) {
    contour_options o = values({0.1, 0.55});
    o.compute_normals = normals;
    o.compute_gradients = !normals;
    o.compute_scalars = true;
    o.compute_edge_ids = true;
    o.interpolate = {pa};
    fleet::detail::set_isa(fleet::detail::isa::generic);
    const triangle_mesh base = contour(v, o);
    fleet::detail::set_isa(fleet::detail::isa::best);
    ASSERT_GT(base.cell_count(), 1000);
    ASSERT_EQ(base.attributes.size(), 1u);
    for (auto copy : vector_copies()) {
      fleet::detail::set_isa(copy);
      const triangle_mesh m = contour(v, o);
      const std::string where = std::string(fleet::instruction_set_name()) + (normals ? ", normals" : ", gradients");
      fleet::detail::set_isa(fleet::detail::isa::best);
      EXPECT_TRUE(same_bytes(m.points, base.points)) << where;
      EXPECT_TRUE(same_bytes(m.normals, base.normals)) << where;
      // A gradient beside an infinite sample is NaN (inf - inf), whose sign and payload depend on
      // the order the compiler gave the operands: NaN matches NaN, everything else bit for bit.
      ASSERT_EQ(m.gradients.size(), base.gradients.size()) << where;
      for (std::size_t n = 0; n < m.gradients.size(); ++n) {
        if (std::isnan(m.gradients[n]) && std::isnan(base.gradients[n])) continue;
        ASSERT_EQ(std::memcmp(&m.gradients[n], &base.gradients[n], sizeof(float)), 0) << where << ", " << n;
      }
      EXPECT_TRUE(same_bytes(m.scalars, base.scalars)) << where;
      EXPECT_TRUE(same_bytes(m.edge_ids, base.edge_ids)) << where;
      ASSERT_EQ(m.attributes.size(), 1u) << where;
      EXPECT_TRUE(same_bytes(m.attributes[0], base.attributes[0])) << where;
      EXPECT_TRUE(same_bytes(m.cells, base.cells)) << where;
    }
  }
}

TEST(FlyingEdges3D, ProgressRisesToOneAndCanCancel) {
  const std::array<std::int64_t, 3> d{30, 30, 30};
  auto s = sample<float>(d, [](auto i, auto j, auto k) { return std::sin(0.3 * i) + 0.1 * j - 0.05 * k; });
  contour_options o = values({0.2, 0.5, 0.8});
  std::vector<double> seen;
  o.progress = [&](double f) {
    seen.push_back(f);
    return true;
  };
  const triangle_mesh m = contour(view_of(s, d), o);
  ASSERT_GT(m.cell_count(), 0);
  ASSERT_GE(seen.size(), 6u);
  for (std::size_t n = 1; n < seen.size(); ++n) EXPECT_GE(seen[n], seen[n - 1]);
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);
  // Cancelling at the third report stops the call with fleet::cancelled, on every backend.
  for (auto b : fleet::smp::available_backends()) {
    fleet::smp::scoped_backend scope(b, 2);
    int calls = 0;
    o.progress = [&](double) { return ++calls < 3; };
    triangle_mesh out;
    EXPECT_THROW(fleet::flying_edges_3d(view_of(s, d), o, out), fleet::cancelled);
    EXPECT_EQ(calls, 3);
  }
}

TEST(FlyingEdges3D, ReusedWorkspaceAndMeshGiveTheSameResult) {
  const std::array<std::int64_t, 3> d{30, 31, 32};
  auto s = sample<float>(d, [](auto i, auto j, auto k) { return std::sin(0.3 * i + 0.2 * j) + 0.05 * k; });
  fleet::contour_workspace ws;
  triangle_mesh reused;
  for (double iso : {0.5, -0.3, 0.9, 0.5}) {
    fleet::flying_edges_3d(view_of(s, d), values({iso}), reused, &ws);
    const triangle_mesh fresh = contour(view_of(s, d), values({iso}));
    ASSERT_EQ(reused.point_count(), fresh.point_count());
    EXPECT_TRUE(std::equal(fresh.points.begin(), fresh.points.end(), reused.points.begin()));
    EXPECT_TRUE(std::equal(fresh.cells.begin(), fresh.cells.end(), reused.cells.begin()));
  }
  EXPECT_GT(ws.bytes(), 0u);
}

// Pass 2 lists each row's cut-cell cases in a buffer the workspace keeps, several threads
// appending their slices' lists in whatever order the backend runs them: a scrub back and forth
// over a dense surface must give what fresh workspaces give, and hold no more scratch the second
// time over the same values (exactly: the lists' bytes must not depend on the backend's split
// of the rows, which varies from run to run).
TEST(FlyingEdges3D, AScrubOverADenseSurfaceReusesTheWorkspaceCaseLists) {
  const std::array<std::int64_t, 3> d{96, 80, 72};
  auto s = sample<float>(d, [](auto i, auto j, auto k) {
    return std::sin(0.45 * i) * std::cos(0.5 * j) + std::sin(0.5 * j) * std::cos(0.4 * k) +
           std::sin(0.4 * k) * std::cos(0.45 * i);
  });
  for (auto b : fleet::smp::available_backends()) {
    fleet::smp::scoped_backend scope(b, 4);
    fleet::contour_workspace ws;
    triangle_mesh reused;
    std::size_t held = 0;
    int call = 0;
    for (double iso : {0.1, -0.4, 0.1, -0.4}) {
      fleet::flying_edges_3d(view_of(s, d), values({iso}), reused, &ws);
      triangle_mesh fresh;
      {
        fleet::contour_workspace own;
        fleet::flying_edges_3d(view_of(s, d), values({iso}), fresh, &own);
      }
      ASSERT_GT(fresh.cell_count(), 50000) << "a dense surface";
      ASSERT_EQ(reused.cells.size(), fresh.cells.size());
      EXPECT_EQ(0, std::memcmp(reused.cells.data(), fresh.cells.data(), fresh.cells.size() * sizeof(fresh.cells[0])));
      EXPECT_EQ(0, std::memcmp(reused.points.data(), fresh.points.data(), fresh.points.size() * sizeof(float)));
      if (++call == 2) held = ws.bytes();
      if (call == 4) {
        EXPECT_EQ(held, ws.bytes()) << fleet::smp::backend_name(b);
      }
    }
    ws.release();  // the case lists too
    EXPECT_EQ(0u, ws.bytes()) << fleet::smp::backend_name(b);
  }
}

TEST(FlyingEdges3D, ASurfaceThatGrowsAtEachCallRarelyReallocatesItsMesh) {
  // An iso-value slider dragged toward a larger sphere: the triangle count grows at every step.
  const std::int64_t n = 64;
  const std::array<std::int64_t, 3> d{n, n, n};
  auto s = sample<float>(d, [&](auto i, auto j, auto k) {
    const double x = i - 31.5, y = j - 31.5, z = k - 31.5;
    return std::sqrt(x * x + y * y + z * z);
  });
  fleet::contour_workspace ws;
  triangle_mesh reused;
  int regrown = 0;
  std::int64_t last_cells = 0;
  for (int step = 0; step < 20; ++step) {
    const double r = 10.0 + 0.5 * step;
    const std::size_t cap = reused.cells.capacity(), pcap = reused.points.capacity();
    fleet::flying_edges_3d(view_of(s, d), values({r}), reused, &ws);
    ASSERT_GT(reused.cell_count(), last_cells);
    last_cells = reused.cell_count();
    if (step > 0 && (reused.cells.capacity() != cap || reused.points.capacity() != pcap)) ++regrown;
    const triangle_mesh fresh = contour(view_of(s, d), values({r}));
    ASSERT_EQ(reused.cell_count(), fresh.cell_count());
    EXPECT_TRUE(std::equal(fresh.points.begin(), fresh.points.end(), reused.points.begin()));
    EXPECT_TRUE(std::equal(fresh.cells.begin(), fresh.cells.end(), reused.cells.begin()));
  }
  // 19 growing calls, the surface 3.6 times larger in the end: a quarter more room at each
  // reallocation allows at most about six (each buffer: log 3.6 / log 1.25), not 19.
  EXPECT_LE(regrown, 12);
}

}  // namespace

// --- Memory: the limit, and sizes past 2^31 ------------------------------------------------------

namespace {
/// A sink that records whether it was asked for memory.
struct recording_sink final : fleet::mesh_sink {
  bool asked = false;
  triangle_mesh inner;
  fleet::mesh_buffers allocate(const fleet::mesh_layout& l) override {
    asked = true;
    return inner.allocate(l);
  }
};
}  // namespace

TEST(FlyingEdges3D, OutputBeyondTheMemoryLimitIsRefusedBeforeAllocating) {
  const std::array<std::int64_t, 3> d{40, 40, 40};
  auto s = sample<float>(d, [](auto i, auto j, auto k) { return std::sin(0.4 * i) + std::cos(0.3 * j) + 0.1 * k; });
  contour_options o = values({0.5});
  recording_sink unlimited;
  fleet::flying_edges_3d(view_of(s, d), o, unlimited);
  ASSERT_GT(unlimited.inner.cell_count(), 1000);
  // Exactly the output's size passes; one byte less is refused, and the sink is never asked.
  const std::uint64_t bytes =
      std::uint64_t(unlimited.inner.point_count()) * 4 * (3 + 3 + 1) +  // points, normals, scalars
      std::uint64_t(unlimited.inner.cell_count()) * 3 * 4;
  o.memory_limit = bytes + 1000000;  // the scratch fits as well
  recording_sink fits;
  fleet::flying_edges_3d(view_of(s, d), o, fits);
  EXPECT_EQ(fits.inner.cell_count(), unlimited.inner.cell_count());
  o.memory_limit = bytes - 1;
  recording_sink refused;
  try {
    fleet::flying_edges_3d(view_of(s, d), o, refused);
    ADD_FAILURE() << "no error";
  } catch (const fleet::error& e) {
    EXPECT_NE(std::string(e.what()).find("memory limit"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("output"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(refused.asked);
}

// Long rows, few of them, cut at almost every cell: the per-row scratch is a few KiB and the cut
// cells' case lists (a byte a cut cell, about 16 KiB here) pass a 12 KiB limit while pass 2 runs,
// before the output is counted or asked for. The call must refuse them with the limit's error,
// on every backend, and leave the sink untouched.
TEST(FlyingEdges3D, CaseListsBeyondTheMemoryLimitAreRefusedBeforeTheOutput) {
  const std::array<std::int64_t, 3> d{4096, 3, 3};
  auto s = sample<float>(d, [](auto i, auto j, auto k) { return std::sin(1.3 * i + 0.7 * j + 0.5 * k); });
  contour_options o = values({0.1});
  const triangle_mesh all = contour(view_of(s, d), o);
  ASSERT_GT(all.cell_count(), 16000) << "cut at almost every cell";
  o.memory_limit = 12 << 10;
  for (auto b : fleet::smp::available_backends()) {
    fleet::smp::scoped_backend scope(b, 2);
    recording_sink refused;
    try {
      fleet::flying_edges_3d(view_of(s, d), o, refused);
      ADD_FAILURE() << "no error on " << fleet::smp::backend_name(b);
    } catch (const fleet::error& e) {
      EXPECT_NE(std::string(e.what()).find("cut cells' cases"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("memory_limit"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(refused.asked) << fleet::smp::backend_name(b);
  }
}

TEST(FlyingEdges3D, ScratchBeyondWhatTheMachineHasIsAClearError) {
  // 2^50 samples: 128 TiB of inside bits. The view is never read: the check comes first.
  float one = 0.0f;
  volume_view v;
  v.data = &one;
  v.dims = {std::int64_t(1) << 20, std::int64_t(1) << 20, std::int64_t(1) << 10};
  v.increments = {1, 0, 0};  // explicit: rows alias each other
  recording_sink sink;
  try {
    fleet::flying_edges_3d(v, values({0.5}), sink);
    ADD_FAILURE() << "no error";
  } catch (const fleet::error& e) {
    EXPECT_NE(std::string(e.what()).find("scratch"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("available"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(sink.asked);
}

TEST(FlyingEdges3D, MoreThanTwoToThe31SamplesThroughAnAliasingView) {
  // 2048 x 2048 x 513 samples (2^31 + 2^22: past every 32-bit index) whose z-slices all alias
  // one 2048^2 slab (16 MiB): a circle extruded along z. Each of the 512 layers of cells then
  // holds two triangles per segment of the slab's contour and no z-crossings, so the surface
  // is known from the 2D contour of the slab, an independent computation (brute-force checked
  // in test_fe2d_core).
  const std::int64_t n = 2048, nz = 513;
  std::vector<float> slab(static_cast<std::size_t>(n * n));
  for (std::int64_t j = 0; j < n; ++j)
    for (std::int64_t i = 0; i < n; ++i)
      slab[static_cast<std::size_t>(j * n + i)] = float(std::hypot(i - 1000.3, j - 1010.7));
  volume_view v;
  v.data = slab.data();
  v.dims = {n, n, nz};
  v.increments = {1, n, 0};
  ASSERT_GT(v.sample_count(), std::int64_t(1) << 31);
  contour_options o = values({700.5});
  o.compute_normals = false;
  triangle_mesh m;
  fleet::flying_edges_3d(v, o, m);
  // The slab's crossings: brute force over its edges.
  std::int64_t crossings = 0;
  for (std::int64_t j = 0; j < n; ++j)
    for (std::int64_t i = 0; i < n; ++i) {
      const bool in = slab[j * n + i] >= 700.5f;
      if (i + 1 < n && in != (slab[j * n + i + 1] >= 700.5f)) ++crossings;
      if (j + 1 < n && in != (slab[(j + 1) * n + i] >= 700.5f)) ++crossings;
    }
  ASSERT_GT(crossings, 4000);
  EXPECT_EQ(m.point_count(), crossings * nz);
  // A closed curve has as many segments as points: two triangles per segment per layer.
  EXPECT_EQ(m.cell_count(), 2 * crossings * (nz - 1));
  for (std::int64_t p = 0; p < m.point_count(); p += 9973) {
    const double r = std::hypot(m.points[3 * p] - 1000.3, m.points[3 * p + 1] - 1010.7);
    EXPECT_NEAR(r, 700.5, 0.5);
    EXPECT_GE(m.points[3 * p + 2], 0.0f);
    EXPECT_LE(m.points[3 * p + 2], float(nz - 1));
  }
  EXPECT_EQ(m.points[3 * (m.point_count() - 1) + 2], float(nz - 1));  // the last layer
}
