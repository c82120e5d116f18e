// fleet::cut_plane on its own, against analytic references: a linear field is interpolated
// exactly, every point lies on the plane and on a grid edge, a plane that crosses every z-edge
// has area X Y |n| / |n_z|; strided, multi-component and sub-volume views give what a copy
// gives; the output is bitwise the same on every backend and thread count; the work follows the
// cut, not the volume; bad input, cancellation and the memory limit give fleet::error.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>
#include <vector>

#include "fleet/data_gen.h"
#include "fleet/plane_cut.h"
#include "fleet/smp.h"
#include "support/fleet_mesh.h"
#include "support/mesh_compare.h"

namespace {

using V3 = std::array<double, 3>;

/// value = 1 + 2 i + 3 j - 5 k at index (i, j, k): linear, so interpolation is exact.
std::vector<double> linear_field(const std::array<std::int64_t, 3>& d) {
  std::vector<double> v(std::size_t(d[0] * d[1] * d[2]));
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i) v[std::size_t(i + d[0] * (j + d[1] * k))] = 1 + 2.0 * i + 3.0 * j - 5.0 * k;
  return v;
}

fleet::volume_view view_of(const std::vector<double>& v, const std::array<std::int64_t, 3>& d) {
  fleet::volume_view view;
  view.data = v.data();
  view.type = fleet::scalar_type::float64;
  view.dims = d;
  return view;
}

double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/// The index coordinates of world point @p p of @p v (identity or any direction).
V3 to_index(const fleet::volume_view& v, const float* p) {
  fleet::test::grid_transform g;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) g.A[3 * r + c] = v.direction[3 * r + c] * v.spacing[c];
    g.offset[r] = v.origin[r];
    for (int c = 0; c < 3; ++c) g.offset[r] += g.A[3 * r + c] * double(v.extent_begin[c]);
  }
  return g.to_index({p[0], p[1], p[2]});
}

TEST(PlaneCut, AxisPlaneBetweenSamples) {
  const std::array<std::int64_t, 3> d{9, 7, 5};
  const auto f = linear_field(d);
  fleet::plane_cut_options opt;
  opt.origin = {0, 0, 2.25};
  fleet::triangle_mesh m;
  const auto st = fleet::cut_plane(view_of(f, d), opt, m);
  EXPECT_EQ(m.point_count(), 9 * 7);
  EXPECT_EQ(m.cell_count(), 2 * 8 * 6);
  EXPECT_EQ(st.cut_cells, 8 * 6);
  for (std::int64_t p = 0; p < m.point_count(); ++p) {
    EXPECT_FLOAT_EQ(m.points[3 * p + 2], 2.25f);
    const double expect = 1 + 2.0 * m.points[3 * p] + 3.0 * m.points[3 * p + 1] - 5.0 * 2.25;
    EXPECT_NEAR(fleet::test::scalar_at(m, p), expect, 1e-9);
  }
  // The triangles face -normal (VTK's orientation).
  const fleet::test::plain_mesh pm = fleet::test::to_plain(m);
  for (const auto& t : pm.triangles) {
    const auto& a = pm.points[t[0]];
    const auto& b = pm.points[t[1]];
    const auto& c = pm.points[t[2]];
    const double nz = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    EXPECT_LT(nz, 0.0);
  }
}

TEST(PlaneCut, ObliquePlanesOnPlacedRotatedVolumes) {
  const std::array<std::int64_t, 3> d{21, 17, 13};
  const auto f = linear_field(d);
  fleet::volume_view v = view_of(f, d);
  v.spacing = {0.5, -1.5, 2.0};
  v.origin = {3, -1, 2};
  v.extent_begin = {-4, 3, 1};
  const double c = std::cos(0.7), s = std::sin(0.7);
  v.direction = {c, 0, s, 0, 1, 0, -s, 0, c};
  for (const V3& n : {V3{0.2, 0.3, 1.0}, V3{1, -1, 0.5}, V3{-0.1, 1, 0.01}}) {
    fleet::plane_cut_options opt;
    // Through the volume's centre.
    const double mid[3] = {double(v.extent_begin[0]) + 10, double(v.extent_begin[1]) + 8, double(v.extent_begin[2]) + 6};
    for (int r = 0; r < 3; ++r) {
      opt.origin[r] = v.origin[r];
      for (int q = 0; q < 3; ++q) opt.origin[r] += v.direction[3 * r + q] * v.spacing[q] * mid[q];
    }
    opt.normal = n;
    opt.compute_normals = true;
    fleet::triangle_mesh m;
    fleet::cut_plane(v, opt, m);
    ASSERT_GT(m.cell_count(), 0);
    const double len = std::sqrt(dot(n, n));
    for (std::int64_t p = 0; p < m.point_count(); ++p) {
      const float* x = m.points.data() + 3 * p;
      const V3 w{x[0] - opt.origin[0], x[1] - opt.origin[1], x[2] - opt.origin[2]};
      EXPECT_NEAR(dot(w, n) / len, 0.0, 1e-4);
      const V3 idx = to_index(v, x);
      int on_grid = 0;
      for (int a = 0; a < 3; ++a) on_grid += std::abs(idx[a] - std::round(idx[a])) < 1e-3;
      EXPECT_GE(on_grid, 2) << "point " << p << " is not on a grid edge";
      const double i = idx[0], j = idx[1], k = idx[2];  // counted from the first sample
      EXPECT_NEAR(fleet::test::scalar_at(m, p), 1 + 2 * i + 3 * j - 5 * k, 1e-3);
      for (int a = 0; a < 3; ++a) EXPECT_NEAR(m.normals[3 * p + a], -n[a] / len, 1e-6);
    }
  }
}

TEST(PlaneCut, ReverseWindingTurnsEveryTriangleToFaceThePlanesNormal) {
  const std::array<std::int64_t, 3> d{19, 15, 12};
  const auto f = linear_field(d);
  const fleet::volume_view v = view_of(f, d);  // unplaced: index space is the world
  // Rows along x, y (an odd permutation of the axes) and z (an even one).
  for (const V3& n : {V3{0.2, 0.3, 1.0}, V3{1, -1, 0.5}, V3{0, 0, 1}, V3{1, 0, 0},
                      V3{-1, 0.5, 0.3}, V3{1, 0.3, -0.1}}) {
    SCOPED_TRACE(::testing::Message() << "normal " << n[0] << "," << n[1] << "," << n[2]);
    fleet::plane_cut_options opt;
    opt.origin = {9.3, 7.1, 5.6};
    opt.normal = n;
    fleet::triangle_mesh a, b;
    fleet::cut_plane(v, opt, a);
    opt.reverse_winding = true;
    fleet::cut_plane(v, opt, b);
    ASSERT_GT(a.cell_count(), 0);
    ASSERT_EQ(a.cell_count(), b.cell_count());
    ASSERT_EQ(a.point_count(), b.point_count());
    ASSERT_EQ(std::memcmp(a.points.data(), b.points.data(), std::size_t(3 * a.point_count()) * sizeof(float)), 0);
    for (std::int64_t t = 0; t < a.cell_count(); ++t) {
      const std::int32_t* ta = a.cells.data() + 3 * t;
      const std::int32_t* tb = b.cells.data() + 3 * t;
      EXPECT_EQ(tb[0], ta[0]);
      EXPECT_EQ(tb[1], ta[2]);
      EXPECT_EQ(tb[2], ta[1]);
      // The drawn faces: -normal without the option, +normal with it.
      for (const auto* m : {&a, &b}) {
        const std::int32_t* tri = m->cells.data() + 3 * t;
        const float* p0 = m->points.data() + 3 * tri[0];
        const float* p1 = m->points.data() + 3 * tri[1];
        const float* p2 = m->points.data() + 3 * tri[2];
        const V3 e1{double(p1[0]) - p0[0], double(p1[1]) - p0[1], double(p1[2]) - p0[2]};
        const V3 e2{double(p2[0]) - p0[0], double(p2[1]) - p0[1], double(p2[2]) - p0[2]};
        const V3 face{e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                      e1[0] * e2[1] - e1[1] * e2[0]};
        if (dot(face, face) < 1e-12) continue;  // a sliver: no direction to check
        if (m == &a) EXPECT_LT(dot(face, n), 0.0) << "triangle " << t;
        else EXPECT_GT(dot(face, n), 0.0) << "triangle " << t;
      }
    }
  }
}

TEST(PlaneCut, AreaOfAPlaneThatCrossesEveryZEdge) {
  const std::array<std::int64_t, 3> d{40, 30, 50};
  const auto f = linear_field(d);
  fleet::volume_view v = view_of(f, d);
  v.spacing = {0.5, 0.75, 0.4};
  fleet::plane_cut_options opt;
  opt.normal = {0.2, -0.3, 1.0};
  opt.origin = {0.5 * 39 / 2, 0.75 * 29 / 2, 0.4 * 49 / 2};
  fleet::triangle_mesh m;
  fleet::cut_plane(v, opt, m);
  const double X = 0.5 * 39, Y = 0.75 * 29;
  const double expect = X * Y * std::sqrt(dot(opt.normal, opt.normal)) / std::abs(opt.normal[2]);
  EXPECT_NEAR(fleet::test::area(fleet::test::to_plain(m)), expect, 1e-4 * expect);
}

TEST(PlaneCut, MissingPlaneIsEmptyAndTheSinkIsAsked) {
  const std::array<std::int64_t, 3> d{8, 8, 8};
  const auto f = linear_field(d);
  fleet::plane_cut_options opt;
  opt.origin = {100, 0, 0};
  opt.normal = {1, 0.1, 0.2};
  fleet::triangle_mesh m;
  m.layout.points = 99;  // overwritten by the call
  const auto st = fleet::cut_plane(view_of(f, d), opt, m);
  EXPECT_EQ(m.point_count(), 0);
  EXPECT_EQ(m.cell_count(), 0);
  EXPECT_EQ(st.rows_visited, 0);
}

TEST(PlaneCut, WorkFollowsTheCut) {
  fleet::data_gen::field_params p;
  p.kind = fleet::data_gen::field_kind::wavelet;
  p.dims = {96, 96, 96};
  const auto vol = fleet::data_gen::make_field(p);
  const fleet::volume_view v = vol.view();
  const auto b = v.extent_begin;
  fleet::triangle_mesh m;
  fleet::plane_cut_options opt;
  opt.origin = {double(b[0]), double(b[1]), double(b[2])};  // a corner
  opt.normal = {-1, -1, -1};
  auto st = fleet::cut_plane(v, opt, m);
  EXPECT_LE(st.rows_visited, 8);
  EXPECT_LE(st.cell_rows_visited, 4);
  opt.origin = {0, 0, 0.5};
  opt.normal = {0, 0, 1};
  st = fleet::cut_plane(v, opt, m);
  EXPECT_LE(st.rows_visited, 4 * 96);
  EXPECT_EQ(st.cut_cells, 95 * 95);
  opt.normal = {0.3, 0.5, 0.81};
  st = fleet::cut_plane(v, opt, m);
  // The plane crosses about 95^2 * |n|_1 / |n|_inf cells; the rows visited are about those it
  // crosses (one crossing each), fewer than the cut cells and well under all the rows.
  EXPECT_GT(st.cut_cells, 95 * 95);
  EXPECT_LT(st.rows_visited, st.cut_cells);
  EXPECT_LT(st.rows_visited, 96 * 96 / 2);
  EXPECT_EQ(st.row_axis, 0);
  // A plane facing x crosses every x-row once; its rows run along y instead, a few long ones.
  opt.origin = {0.5, 0, 0};
  opt.normal = {1, 0, 0};
  st = fleet::cut_plane(v, opt, m);
  EXPECT_EQ(st.row_axis, 1);
  EXPECT_EQ(st.cut_cells, 95 * 95);
  EXPECT_LE(st.rows_visited, 4 * 96);
  // Facing x obliquely: along the one of y and z with the larger |n| unless the other is far
  // smaller (fleet/plane_cut.h).
  opt.normal = {0.81, 0.5, 0.3};
  EXPECT_EQ(fleet::cut_plane(v, opt, m).row_axis, 1);
  opt.normal = {-0.81, 0.3, 0.5};
  EXPECT_EQ(fleet::cut_plane(v, opt, m).row_axis, 2);
  opt.normal = {0.9, -0.42, 0.1};
  EXPECT_EQ(fleet::cut_plane(v, opt, m).row_axis, 2);
  opt.normal = {0.58, 0.58, 0.58};
  EXPECT_EQ(fleet::cut_plane(v, opt, m).row_axis, 0);
}

/// The same float32 cut, bitwise: points, scalars and triangles.
void expect_same_cut(const fleet::triangle_mesh& a, const fleet::triangle_mesh& b) {
  ASSERT_EQ(a.point_count(), b.point_count());
  ASSERT_EQ(a.cell_count(), b.cell_count());
  ASSERT_GT(a.point_count(), 0);
  EXPECT_EQ(0, std::memcmp(a.points.data(), b.points.data(), 12 * a.point_count()));
  EXPECT_EQ(0, std::memcmp(a.scalars.data(), b.scalars.data(), 4 * a.point_count()));
  EXPECT_EQ(0, std::memcmp(a.cells.data(), b.cells.data(), 12 * a.cell_count()));
}

TEST(PlaneCut, StridedMultiComponentAndSubVolumeViews) {
  fleet::data_gen::field_params p;
  p.kind = fleet::data_gen::field_kind::gyroid;
  p.dims = {24, 20, 18};
  p.periods = 2;
  const auto vol = fleet::data_gen::make_field(p);
  const float* src = vol.data_as<float>();
  const std::int64_t n = vol.sample_count();
  // Interleaved with another component, cut on component 1.
  std::vector<float> two(std::size_t(2 * n));
  for (std::int64_t i = 0; i < n; ++i) {
    two[std::size_t(2 * i)] = -7.0f;
    two[std::size_t(2 * i + 1)] = src[i];
  }
  fleet::volume_view v2 = vol.view();
  v2.data = two.data();
  v2.components = 2;
  v2.component = 1;
  // Rows along x, and (planes facing x) along y and along z: the permuted views keep the
  // component and the increments.
  const std::pair<V3, int> cases[] = {{{0.4, -0.7, 0.6}, 0}, {{0.9, -0.3, 0.2}, 1}, {{-0.9, 0.2, 0.3}, 2}};
  for (const auto& [normal, rows] : cases) {
    SCOPED_TRACE(::testing::Message() << "normal " << normal[0] << "," << normal[1] << "," << normal[2]);
    fleet::plane_cut_options opt;
    opt.origin = {11.3, 9.2, 8.7};
    opt.normal = normal;
    fleet::triangle_mesh a, b;
    EXPECT_EQ(fleet::cut_plane(vol.view(), opt, a).row_axis, rows);
    fleet::cut_plane(v2, opt, b);
    expect_same_cut(a, b);

    // A sub-volume through increments equals a copy of it placed at the same extent.
    const std::array<std::int64_t, 3> lo{3, 2, 4}, sd{15, 13, 9};
    std::vector<float> copy(std::size_t(sd[0] * sd[1] * sd[2]));
    for (std::int64_t k = 0; k < sd[2]; ++k)
      for (std::int64_t j = 0; j < sd[1]; ++j)
        for (std::int64_t i = 0; i < sd[0]; ++i)
          copy[std::size_t(i + sd[0] * (j + sd[1] * k))] = src[vol.index(lo[0] + i, lo[1] + j, lo[2] + k)];
    fleet::volume_view sub = vol.view();
    sub.data = src + vol.index(lo[0], lo[1], lo[2]);
    sub.dims = sd;
    sub.increments = {1, p.dims[0], p.dims[0] * p.dims[1]};
    sub.extent_begin = lo;
    fleet::volume_view cv = sub;
    cv.data = copy.data();
    cv.increments = {0, 0, 0};
    fleet::cut_plane(sub, opt, a);
    fleet::cut_plane(cv, opt, b);
    expect_same_cut(a, b);
  }
}

TEST(PlaneCut, BitwiseTheSameOnEveryBackendAndThreadCount) {
  fleet::data_gen::field_params p;
  p.kind = fleet::data_gen::field_kind::wavelet;
  p.dims = {70, 64, 66};
  const auto vol = fleet::data_gen::make_field(p);
  std::vector<double> extra(std::size_t(2 * vol.sample_count()));
  for (std::size_t i = 0; i < extra.size(); ++i) extra[i] = std::sin(double(i));
  // Oblique, and planes along an axis or nearly so, whose few rows each hold a whole row of
  // cells: the passes split those rows into several tasks; and planes facing x, whose rows run
  // along y or z.
  for (const std::array<double, 3> normal :
       {std::array<double, 3>{0.3, 0.5, 0.81}, {0.0, 0.0, 1.0}, {0.0, 1.0, 0.0}, {0.01, 0.02, 1.0},
        {1.0, 0.0, 0.0}, {0.81, 0.5, 0.3}, {0.9, -0.42, 0.1}}) {
    SCOPED_TRACE("normal " + std::to_string(normal[0]) + "," + std::to_string(normal[1]) + "," +
                 std::to_string(normal[2]));
    fleet::plane_cut_options opt;
    opt.origin = {1.5, -2.25, 3.0};
    opt.normal = normal;
    opt.compute_normals = true;
    fleet::point_array_view a;
    a.name = "extra";
    a.data = extra.data();
    a.type = fleet::scalar_type::float64;
    a.components = 2;
    opt.interpolate = {a};
    fleet::triangle_mesh ref;
    {
      fleet::smp::scoped_backend seq(fleet::smp::backend::sequential);
      fleet::cut_plane(vol.view(), opt, ref);
    }
    ASSERT_GT(ref.cell_count(), 1000);
    fleet::plane_cut_workspace ws;
    for (fleet::smp::backend b : fleet::smp::available_backends())
      for (int threads : {1, 2, 3}) {
        SCOPED_TRACE(std::string(fleet::smp::backend_name(b)) + " x" + std::to_string(threads));
        fleet::smp::scoped_backend sb(b, threads);
        fleet::triangle_mesh m;
        fleet::cut_plane(vol.view(), opt, m, &ws);
        ASSERT_EQ(m.point_count(), ref.point_count());
        ASSERT_EQ(m.cell_count(), ref.cell_count());
        EXPECT_EQ(0, std::memcmp(m.points.data(), ref.points.data(), 12 * m.point_count()));
        EXPECT_EQ(0, std::memcmp(m.normals.data(), ref.normals.data(), 12 * m.point_count()));
        EXPECT_EQ(0, std::memcmp(m.scalars.data(), ref.scalars.data(), 4 * m.point_count()));
        EXPECT_EQ(0, std::memcmp(m.attributes[0].data(), ref.attributes[0].data(), 16 * m.point_count()));
        EXPECT_EQ(0, std::memcmp(m.cells.data(), ref.cells.data(), 12 * m.cell_count()));
      }
  }
}

TEST(PlaneCut, BadInputIsAFleetError) {
  const std::array<std::int64_t, 3> d{6, 6, 6};
  const auto f = linear_field(d);
  fleet::triangle_mesh m;
  auto expect_error = [&](fleet::volume_view v, fleet::plane_cut_options o) {
    EXPECT_THROW(fleet::cut_plane(v, o, m), fleet::error);
  };
  fleet::plane_cut_options o;
  o.normal = {0, 0, 0};
  expect_error(view_of(f, d), o);
  o = {};
  o.origin = {std::nan(""), 0, 0};
  expect_error(view_of(f, d), o);
  o = {};
  o.normal = {std::numeric_limits<double>::infinity(), 0, 1};
  expect_error(view_of(f, d), o);
  o = {};
  o.normal = {1e-320, 0, 0};  // denormal: vanishes or not, but never crashes
  EXPECT_NO_FATAL_FAILURE({ try { fleet::cut_plane(view_of(f, d), o, m); } catch (const fleet::error&) {} });
  o = {};
  o.origin = {1e308, 1e308, 1e308};
  o.normal = {1e308, 1e308, 1e308};
  expect_error(view_of(f, d), o);
  o = {};
  fleet::volume_view flat = view_of(f, {6, 6, 1});
  expect_error(flat, o);
  fleet::volume_view none = view_of(f, d);
  none.data = nullptr;
  expect_error(none, o);
  fleet::point_array_view a;
  a.name = "a";
  o.interpolate = {a};
  expect_error(view_of(f, d), o);
}

TEST(PlaneCut, CancellationAndMemoryLimit) {
  const std::array<std::int64_t, 3> d{30, 30, 30};
  const auto f = linear_field(d);
  fleet::triangle_mesh m;
  fleet::plane_cut_options o;
  o.origin = {0, 0, 10.5};
  std::atomic<bool> stop{true};
  o.cancel = &stop;
  EXPECT_THROW(fleet::cut_plane(view_of(f, d), o, m), fleet::cancelled);
  o.cancel = nullptr;
  o.progress = [](double x) { return x < 0.3; };
  EXPECT_THROW(fleet::cut_plane(view_of(f, d), o, m), fleet::cancelled);
  o.progress = nullptr;
  o.memory_limit = 1000;
  EXPECT_THROW(fleet::cut_plane(view_of(f, d), o, m), fleet::memory_limit_error);
  o.memory_limit = 0;
  EXPECT_NO_THROW(fleet::cut_plane(view_of(f, d), o, m));
  EXPECT_EQ(m.point_count(), 30 * 30);
}

}  // namespace
