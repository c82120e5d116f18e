// fleet::pick_surface and fleet::pick_plane (include/fleet/pick.h) against independent
// references: a brute-force Moller-Trumbore intersection (double) of the ray with every triangle
// of the mesh fleet::flying_edges_3d extracts, the mesh's own points and normals (a hit's
// triangle must be one of the mesh's, bitwise), and analytic fields for the plane pick.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "fleet/data_gen.h"
#include "fleet/flying_edges.h"
#include "fleet/pick.h"
#include "fleet/smp.h"
#include "support/ray_hits.h"

namespace {

namespace dg = fleet::data_gen;
using fleet::pick_ray;
using fleet::surface_hit;
using fleet::triangle_mesh;
using fleet::volume_view;
using fleet::test::cross;
using fleet::test::dot;
using fleet::test::sub;
using fleet::test::text;
using fleet::test::unit;
using fleet::test::vec3;

/// The mesh and a lookup of its triangles by their three points (bitwise).
struct reference_mesh {
  triangle_mesh mesh;
  std::map<std::array<std::uint32_t, 9>, std::int64_t> by_points;
  vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};

  vec3 point(std::int64_t id) const { return fleet::test::mesh_point(mesh, id); }
  std::array<std::uint32_t, 9> key(const std::array<std::array<float, 3>, 3>& v) const {
    std::array<std::uint32_t, 9> k{};
    std::memcpy(k.data(), v.data(), sizeof k);
    return k;
  }
};

reference_mesh extract(const volume_view& v, double value,
                       const std::vector<fleet::point_array_view>& arrays = {}) {
  reference_mesh r;
  fleet::contour_options o;
  o.values = {value};
  o.compute_normals = true;
  o.interpolate = arrays;
  fleet::flying_edges_3d(v, o, r.mesh);
  for (std::int64_t t = 0; t < r.mesh.cell_count(); ++t) {
    std::array<std::array<float, 3>, 3> p;
    for (int q = 0; q < 3; ++q)
      for (int a = 0; a < 3; ++a) p[q][a] = r.mesh.points[3 * r.mesh.cell_vertex(t, q) + a];
    r.by_points.emplace(r.key(p), t);
  }
  for (std::int64_t i = 0; i < r.mesh.point_count(); ++i)
    for (int a = 0; a < 3; ++a) {
      r.lo[a] = std::min(r.lo[a], double(r.mesh.points[3 * i + a]));
      r.hi[a] = std::max(r.hi[a], double(r.mesh.points[3 * i + a]));
    }
  return r;
}

/// The nearest t in [0, tmax] where the ray meets a triangle of the mesh (for_each_ray_hit),
/// +infinity for none.
double brute_first_hit(const reference_mesh& r, const vec3& o, const vec3& d, double tmax,
                       double slack) {
  double best = std::numeric_limits<double>::infinity();
  fleet::test::for_each_ray_hit(r.mesh, o, d, tmax, slack,
                                [&](double t, std::int64_t, bool) { best = std::min(best, t); });
  return best;
}

/// Checks one pick against the brute force and the mesh. Returns whether it hit.
bool check_ray(const volume_view& v, double value, const reference_mesh& r, const vec3& o,
               const vec3& dir, const std::string& where, double tmax = 1e300) {
  const vec3 d = unit(dir);
  pick_ray ray;
  ray.origin = o;
  ray.direction = dir;
  ray.max_distance = tmax;
  const auto hit = fleet::pick_surface(v, value, ray);
  const double diag = std::sqrt(dot(sub(r.hi, r.lo), sub(r.hi, r.lo))) + 1.0;
  const double loose = brute_first_hit(r, o, d, tmax, 1e-7);
  const double strict = brute_first_hit(r, o, d, tmax, -1e-7);
  const double tol = 1e-6 * (diag + std::sqrt(dot(o, o)));
  if (std::isfinite(strict)) {
    EXPECT_TRUE(hit.has_value()) << where << ": the mesh is hit at t = " << strict << " (ray "
                                 << text(o) << " along " << text(dir) << ")";
  }
  if (!std::isfinite(loose)) {
    EXPECT_FALSE(hit.has_value()) << where
                                  << ": no triangle is near the ray, but the pick hit at t = "
                                  << hit->distance;
  }
  if (!hit) return false;
  const surface_hit& h = *hit;
  if (std::isfinite(loose)) {
    EXPECT_GE(h.distance, loose - tol) << where;
    if (std::isfinite(strict)) {
      EXPECT_LE(h.distance, strict + tol) << where;
    }
  }
  EXPECT_GE(h.distance, 0.0) << where;
  EXPECT_LE(h.distance, tmax) << where;
  // The triangle is one of the mesh's, with the mesh's normals.
  const auto it = r.by_points.find(r.key(h.vertices));
  EXPECT_NE(it, r.by_points.end()) << where << ": the hit triangle is not one of the mesh's";
  if (it != r.by_points.end()) {
    for (int q = 0; q < 3; ++q) {
      const std::int64_t id = r.mesh.cell_vertex(it->second, q);
      for (int a = 0; a < 3; ++a)
        EXPECT_EQ(h.vertex_normals[q][a], r.mesh.normals[3 * id + a]) << where << " vertex " << q;
    }
  }
  // Never NaN; the position lies on the ray at the distance.
  for (int a = 0; a < 3; ++a) {
    EXPECT_TRUE(std::isfinite(h.position[a]) && std::isfinite(h.normal[a]) &&
                std::isfinite(h.face_normal[a]))
        << where;
    EXPECT_NEAR(h.position[a], o[a] + h.distance * d[a], tol) << where;
  }
  double wsum = 0.0;
  for (double w : h.barycentric) {
    EXPECT_GE(w, 0.0);
    EXPECT_LE(w, 1.0);
    wsum += w;
  }
  EXPECT_NEAR(wsum, 1.0, 1e-12) << where;
  return true;
}

/// Ray origins and directions of every kind around the mesh's bounds (pick_test_rays).
struct ray_set {
  std::vector<std::pair<vec3, vec3>> rays;
};

ray_set make_rays(const reference_mesh& r, const volume_view& v, int random_count, unsigned seed) {
  return {fleet::test::pick_test_rays(r.mesh, r.lo, r.hi, v, random_count, seed)};
}

/// A volume's samples with a placement of our own.
struct placed {
  dg::volume vol;
  volume_view view;
};

placed make_placed(dg::field_kind kind, std::array<std::int64_t, 3> dims, fleet::scalar_type type,
                   std::array<double, 3> spacing = {1, 1, 1},
                   std::array<double, 3> origin = {0, 0, 0},
                   std::array<std::int64_t, 3> extent = {0, 0, 0},
                   std::array<double, 9> direction = {1, 0, 0, 0, 1, 0, 0, 0, 1}) {
  dg::field_params p;
  p.kind = kind;
  p.dims = dims;
  p.type = type;
  p.periods = 2.0;
  placed r{dg::make_field(p), {}};
  r.view = r.vol.view();
  r.view.spacing = spacing;
  r.view.origin = origin;
  r.view.extent_begin = extent;
  r.view.direction = direction;
  return r;
}

double iso_of(dg::field_kind kind, std::array<std::int64_t, 3> dims, fleet::scalar_type type) {
  dg::field_params p;
  p.kind = kind;
  p.dims = dims;
  p.type = type;
  p.periods = 2.0;
  return dg::to_stored_value(p, dg::suggested_iso_value(p));
}

void run_field(const placed& pl, double value, int rays, unsigned seed, const std::string& name,
               int min_hits) {
  const reference_mesh r = extract(pl.view, value);
  ASSERT_GT(r.mesh.cell_count(), 0) << name;
  const ray_set s = make_rays(r, pl.view, rays, seed);
  int hits = 0;
  for (std::size_t n = 0; n < s.rays.size(); ++n) {
    hits += check_ray(pl.view, value, r, s.rays[n].first, s.rays[n].second,
                      name + " ray " + std::to_string(n));
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_GE(hits, min_hits) << name;
}

// A rotation by angles about z, then y, then x.
std::array<double, 9> rotation(double az, double ay, double ax) {
  const double cz = std::cos(az), sz = std::sin(az), cy = std::cos(ay), sy = std::sin(ay),
               cx = std::cos(ax), sx = std::sin(ax);
  const double Rz[9] = {cz, -sz, 0, sz, cz, 0, 0, 0, 1};
  const double Ry[9] = {cy, 0, sy, 0, 1, 0, -sy, 0, cy};
  const double Rx[9] = {1, 0, 0, 0, cx, -sx, 0, sx, cx};
  auto mul = [](const double* a, const double* b) {
    std::array<double, 9> m{};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        for (int k = 0; k < 3; ++k) m[3 * r + c] += a[3 * r + k] * b[3 * k + c];
    return m;
  };
  const auto zy = mul(Ry, Rz);
  return mul(Rx, zy.data());
}

TEST(PickSurface, SphereMatchesBruteForce) {
  const std::array<std::int64_t, 3> d{28, 30, 26};
  const placed pl = make_placed(dg::field_kind::sphere, d, fleet::scalar_type::float32);
  run_field(pl, iso_of(dg::field_kind::sphere, d, fleet::scalar_type::float32), 1500, 1, "sphere",
            300);
}

TEST(PickSurface, GyroidMatchesBruteForce) {
  const std::array<std::int64_t, 3> d{30, 26, 28};
  const placed pl = make_placed(dg::field_kind::gyroid, d, fleet::scalar_type::float64);
  run_field(pl, 0.1, 1200, 2, "gyroid", 400);
}

TEST(PickSurface, WaveletMatchesBruteForce) {
  const std::array<std::int64_t, 3> d{25, 21, 23};
  const placed pl = make_placed(dg::field_kind::wavelet, d, fleet::scalar_type::float32, {1, 1, 1},
                                {0, 0, 0}, {-12, -10, -11});
  run_field(pl, 157.09, 1200, 3, "wavelet", 200);
}

TEST(PickSurface, ExtentAnisotropicSpacingAndOrigin) {
  const std::array<std::int64_t, 3> d{24, 20, 22};
  const placed pl = make_placed(dg::field_kind::gyroid, d, fleet::scalar_type::float32,
                                {0.7, 1.3, 0.45}, {10.5, -3.25, 7.0}, {5, -7, 100});
  run_field(pl, -0.2, 1000, 4, "anisotropic", 300);
}

TEST(PickSurface, MirroredPlacement) {
  const std::array<std::int64_t, 3> d{22, 24, 20};
  for (const auto& sp :
       {std::array<double, 3>{-1.0, 1.0, 1.0}, std::array<double, 3>{-0.8, -1.1, 0.9},
        std::array<double, 3>{-1.0, -1.0, -1.0}}) {
    const placed pl = make_placed(dg::field_kind::gyroid, d, fleet::scalar_type::float32, sp,
                                  {3, 4, -5}, {-3, 2, 1});
    run_field(pl, 0.3, 600, 5, "mirrored " + std::to_string(sp[0]) + "," + std::to_string(sp[1]),
              150);
  }
  // A direction matrix with determinant -1 (a reflection).
  const placed pl = make_placed(dg::field_kind::gyroid, d, fleet::scalar_type::float32, {1, 1, 1},
                                {0, 0, 0}, {0, 0, 0}, {0, 1, 0, 1, 0, 0, 0, 0, 1});
  run_field(pl, 0.3, 600, 6, "reflected direction", 150);
}

TEST(PickSurface, RotatedPlacement) {
  const std::array<std::int64_t, 3> d{24, 22, 20};
  const placed pl = make_placed(dg::field_kind::gyroid, d, fleet::scalar_type::float32,
                                {0.9, 1.1, 1.2}, {-4, 2, 9}, {2, 3, -4}, rotation(0.5, -0.3, 1.1));
  run_field(pl, 0.0, 1200, 7, "rotated", 300);
  // Rotated and mirrored at once.
  const placed pm = make_placed(dg::field_kind::sphere, d, fleet::scalar_type::float32,
                                {-1.0, 1.0, -0.8}, {1, 1, 1}, {0, 0, 0}, rotation(2.0, 0.7, -0.4));
  run_field(pm, 7.0, 800, 8, "rotated mirrored", 150);
}

TEST(PickSurface, EveryScalarType) {
  const std::array<std::int64_t, 3> d{20, 18, 22};
  for (fleet::scalar_type t :
       {fleet::scalar_type::int8, fleet::scalar_type::uint8, fleet::scalar_type::int16,
        fleet::scalar_type::uint16, fleet::scalar_type::int32, fleet::scalar_type::uint32,
        fleet::scalar_type::int64, fleet::scalar_type::uint64, fleet::scalar_type::float32,
        fleet::scalar_type::float64}) {
    const placed pl = make_placed(dg::field_kind::sphere, d, t, {1, 1, 1}, {0, 0, 0}, {1, -2, 3});
    // A fractional value for the integer types: their exact thresholds are picked up too.
    const double iso = iso_of(dg::field_kind::sphere, d, t) + 0.5;
    run_field(pl, iso, 300, 9, fleet::scalar_type_name(t), 60);
  }
}

TEST(PickSurface, RaysAlongGridLinesThroughCellCornersHitWhereTheMeshIs) {
  // A sphere of radius exactly on sample positions: crossings at t = 0 or 1 put mesh points on
  // grid vertices, and rays along grid lines then pass through them.
  const std::array<std::int64_t, 3> d{21, 21, 21};
  const placed pl = make_placed(dg::field_kind::sphere, d, fleet::scalar_type::float32);
  const double value = 6.0;  // the centre is at sample 10: (16, 10, 10) lies on the surface
  const reference_mesh r = extract(pl.view, value);
  int hits = 0;
  for (int j = 0; j < 21; ++j)
    for (int k = 0; k < 21; k += 2) {
      hits += check_ray(pl.view, value, r, {-5.0, double(j), double(k)}, {1, 0, 0},
                        "grid line +x " + std::to_string(j) + "," + std::to_string(k));
      hits += check_ray(pl.view, value, r, {25.0, double(j), double(k) + 0.5}, {-1, 0, 0},
                        "face -x " + std::to_string(j) + "," + std::to_string(k));
      hits += check_ray(pl.view, value, r, {double(j), -3.0, double(k)}, {0, 1, 0}, "grid line +y");
      hits +=
          check_ray(pl.view, value, r, {double(j), double(k), 30.0}, {0, 0, -1}, "grid line -z");
      // Diagonals through cell corners.
      hits += check_ray(pl.view, value, r, {-3.0, double(j) - 3.0, double(k) - 3.0}, {1, 1, 1},
                        "diagonal");
      if (::testing::Test::HasFailure()) return;
    }
  EXPECT_GT(hits, 200);
  // The ray straight at the point (16, 10, 10) on the surface hits exactly there.
  pick_ray ray;
  ray.origin = {30, 10, 10};
  ray.direction = {-1, 0, 0};
  const auto h = fleet::pick_surface(pl.view, value, ray);
  ASSERT_TRUE(h);
  EXPECT_DOUBLE_EQ(h->position[0], 16.0);
  EXPECT_DOUBLE_EQ(h->distance, 14.0);
  // Against the gradient: the distance grows outwards, so the normal points at the centre.
  EXPECT_NEAR(h->normal[0], -1.0, 1e-6);
}

TEST(PickSurface, GrazingRaysTangentToTheSphere) {
  const std::array<std::int64_t, 3> d{32, 32, 32};
  const placed pl = make_placed(dg::field_kind::sphere, d, fleet::scalar_type::float32);
  const double radius = 9.0;
  const reference_mesh r = extract(pl.view, radius);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const vec3 c{15.5, 15.5, 15.5};
  for (int n = 0; n < 400; ++n) {
    const vec3 dir = unit({u(rng), u(rng), u(rng)});
    vec3 side = unit(cross(dir, unit({u(rng), u(rng), u(rng)})));
    const double off = radius * (1.0 + 0.02 * u(rng));  // just inside or outside the tangent
    const vec3 o = {c[0] + side[0] * off - dir[0] * 30, c[1] + side[1] * off - dir[1] * 30,
                    c[2] + side[2] * off - dir[2] * 30};
    check_ray(pl.view, radius, r, o, dir, "grazing " + std::to_string(n));
    if (::testing::Test::HasFailure()) return;
  }
}

TEST(PickSurface, MaxDistanceAndOriginsOnTheSurface) {
  const std::array<std::int64_t, 3> d{24, 24, 24};
  const placed pl = make_placed(dg::field_kind::sphere, d, fleet::scalar_type::float32);
  const double value = 8.0;
  const reference_mesh r = extract(pl.view, value);
  pick_ray ray;
  ray.origin = {-10, 11.5, 11.5};
  ray.direction = {2, 0, 0};
  const auto far = fleet::pick_surface(pl.view, value, ray);
  ASSERT_TRUE(far);
  EXPECT_NEAR(far->distance, 10 + 11.5 - 8.0, 0.05);
  ray.max_distance = far->distance * 0.999;
  EXPECT_FALSE(fleet::pick_surface(pl.view, value, ray));
  ray.max_distance = far->distance;
  const auto exact = fleet::pick_surface(pl.view, value, ray);
  ASSERT_TRUE(exact);
  EXPECT_EQ(exact->distance, far->distance);
  ray.max_distance = 0.0;
  EXPECT_FALSE(fleet::pick_surface(pl.view, value, ray));
  // From the hit itself onwards: the same point at distance 0 or the far side; never behind.
  ray.max_distance = 1e9;
  ray.origin = far->position;
  const auto again = fleet::pick_surface(pl.view, value, ray);
  ASSERT_TRUE(again);
  // The same triangle at distance ~0 (or, rounded just behind the origin, the far side).
  EXPECT_TRUE(again->distance < 1e-4 || std::fabs(again->distance - 16.0) < 0.05)
      << again->distance;
  check_ray(pl.view, value, r, {11.5, 11.5, 11.5}, {0.3, -0.2, 0.9}, "from the centre", 100);
  check_ray(pl.view, value, r, {11.5, 11.5, 11.5}, {0.3, -0.2, 0.9}, "from the centre, short", 3.0);
}

TEST(PickSurface, NoHitWithoutSurface) {
  const std::array<std::int64_t, 3> d{16, 16, 16};
  // Values above and below every sample (and beyond the type's range).
  const std::vector<std::pair<fleet::scalar_type, std::vector<double>>> cases = {
      {fleet::scalar_type::uint8, {1e30, -1e30, 300.0, -1.0, 1e19}},
      {fleet::scalar_type::float32, {1e30, -1e30, 300.0, -1.0}},
      {fleet::scalar_type::int64, {1e30, -1e30, 1e19, -2e15}}};
  for (const auto& [t, values] : cases) {
    const placed pl = make_placed(dg::field_kind::sphere, d, t);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (double value : values) {
      for (int n = 0; n < 200; ++n) {
        pick_ray ray;
        ray.origin = {8 + 20 * u(rng), 8 + 20 * u(rng), 8 + 20 * u(rng)};
        ray.direction = {u(rng), u(rng), u(rng) + 1e-3};
        EXPECT_FALSE(fleet::pick_surface(pl.view, value, ray)) << value;
      }
    }
  }
}

TEST(PickSurface, AttributesInterpolateAsTheMeshDoes) {
  const std::array<std::int64_t, 3> d{20, 22, 18};
  const placed pl = make_placed(dg::field_kind::gyroid, d, fleet::scalar_type::float32, {1, 1, 1},
                                {0, 0, 0}, {0, 0, 0}, rotation(0.2, 0.1, 0.3));
  // Two extra arrays: a 3-component uint16 and a 1-component double.
  const std::int64_t n = d[0] * d[1] * d[2];
  std::vector<std::uint16_t> a(3 * n);
  std::vector<double> b(n);
  for (std::int64_t i = 0; i < n; ++i) {
    a[3 * i] = static_cast<std::uint16_t>(i % 1000);
    a[3 * i + 1] = static_cast<std::uint16_t>((i * 7) % 65535);
    a[3 * i + 2] = static_cast<std::uint16_t>(i / 3);
    b[i] = std::sin(0.01 * double(i));
  }
  std::vector<fleet::point_array_view> arrays(2);
  arrays[0].name = "a";
  arrays[0].data = a.data();
  arrays[0].type = fleet::scalar_type::uint16;
  arrays[0].components = 3;
  arrays[1].name = "b";
  arrays[1].data = b.data();
  arrays[1].type = fleet::scalar_type::float64;
  const reference_mesh r = extract(pl.view, 0.2, arrays);
  fleet::pick_options po;
  po.interpolate = arrays;
  const ray_set s = make_rays(r, pl.view, 300, 12);
  int hits = 0;
  for (const auto& [o, dir] : s.rays) {
    pick_ray ray;
    ray.origin = o;
    ray.direction = dir;
    const auto h = fleet::pick_surface(pl.view, 0.2, ray, po);
    if (!h) continue;
    ++hits;
    const auto it = r.by_points.find(r.key(h->vertices));
    ASSERT_NE(it, r.by_points.end());
    ASSERT_EQ(h->attributes.size(), 4u);
    const float* oa = reinterpret_cast<const float*>(r.mesh.attributes[0].data());
    const double* ob = reinterpret_cast<const double*>(r.mesh.attributes[1].data());
    double ea[3] = {0, 0, 0}, eb = 0;
    for (int q = 0; q < 3; ++q) {
      const std::int64_t id = r.mesh.cell_vertex(it->second, q);
      for (int c = 0; c < 3; ++c) ea[c] += h->barycentric[q] * double(oa[3 * id + c]);
      eb += h->barycentric[q] * ob[id];
    }
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(h->attributes[c], ea[c], 1e-9 * (1 + std::fabs(ea[c])));
    EXPECT_NEAR(h->attributes[3], eb, 1e-12);
  }
  EXPECT_GT(hits, 100);
}

TEST(PickSurface, RowRangesChangeNothingAndBackendsAgree) {
  const std::array<std::int64_t, 3> d{70, 40, 36};  // rows of more than one 64-sample segment
  const placed pl = make_placed(dg::field_kind::gyroid, d, fleet::scalar_type::float32);
  const fleet::row_minmax ranges(pl.view);
  fleet::pick_options po;
  po.ranges = &ranges;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<pick_ray> rays(500);
  for (auto& ray : rays) {
    ray.origin = {35 + 60 * u(rng), 20 + 40 * u(rng), 18 + 40 * u(rng)};
    ray.direction = {u(rng), u(rng), u(rng)};
  }
  for (double value : {-0.9, 0.0, 0.7, 1.4}) {
    std::vector<std::optional<surface_hit>> plain;
    for (const auto& ray : rays) plain.push_back(fleet::pick_surface(pl.view, value, ray));
    for (fleet::smp::backend b : fleet::smp::available_backends())
      for (int threads : {1, 2, 3}) {
        fleet::smp::scoped_backend scope(b, threads);
        const fleet::row_minmax rr(pl.view);
        fleet::pick_options o2;
        o2.ranges = &rr;
        for (std::size_t n = 0; n < rays.size(); ++n) {
          const auto h = fleet::pick_surface(pl.view, value, rays[n], o2);
          ASSERT_EQ(h.has_value(), plain[n].has_value());
          if (!h) continue;
          EXPECT_EQ(std::memcmp(&h->position, &plain[n]->position, sizeof h->position), 0);
          EXPECT_EQ(h->distance, plain[n]->distance);
          EXPECT_EQ(h->cell, plain[n]->cell);
          EXPECT_EQ(h->triangle, plain[n]->triangle);
          EXPECT_EQ(h->normal, plain[n]->normal);
        }
      }
  }
  // Ranges of another view are refused.
  const placed other = make_placed(dg::field_kind::gyroid, d, fleet::scalar_type::float32);
  EXPECT_THROW(fleet::pick_surface(other.view, 0.0, rays[0], po), fleet::error);
}

TEST(PickSurface, NaNSamplesNeverGiveNaN) {
  const std::array<std::int64_t, 3> d{18, 18, 18};
  placed pl = make_placed(dg::field_kind::sphere, d, fleet::scalar_type::float32);
  float* s = pl.vol.data_as<float>();
  std::mt19937 rng(9);
  for (int n = 0; n < 400; ++n) s[rng() % (18 * 18 * 18)] = std::nanf("");
  for (int n = 0; n < 40; ++n) s[rng() % (18 * 18 * 18)] = std::numeric_limits<float>::infinity();
  const reference_mesh r = extract(pl.view, 6.0);
  const ray_set rs = make_rays(r, pl.view, 400, 13);
  for (const auto& [o, dir] : rs.rays) {
    pick_ray ray;
    ray.origin = o;
    ray.direction = dir;
    const auto h = fleet::pick_surface(pl.view, 6.0, ray);
    if (!h) continue;
    for (int a = 0; a < 3; ++a)
      ASSERT_TRUE(std::isfinite(h->position[a]) && std::isfinite(h->normal[a]) &&
                  std::isfinite(h->face_normal[a]));
    ASSERT_TRUE(std::isfinite(h->distance));
    EXPECT_NE(r.by_points.find(r.key(h->vertices)), r.by_points.end());
  }
}

TEST(PickSurface, StridedMultiComponentView) {
  // The contoured component of an interleaved two-component volume, read through increments.
  const std::array<std::int64_t, 3> d{16, 18, 20};
  const placed src = make_placed(dg::field_kind::sphere, d, fleet::scalar_type::float32);
  const std::int64_t n = d[0] * d[1] * d[2];
  std::vector<float> two(2 * n);
  const float* s = src.vol.data_as<float>();
  for (std::int64_t i = 0; i < n; ++i) {
    two[2 * i] = -s[i];
    two[2 * i + 1] = s[i];
  }
  volume_view v = src.view;
  v.data = two.data();
  v.components = 2;
  v.component = 1;
  const reference_mesh r = extract(v, 5.5);
  const ray_set rs = make_rays(r, v, 300, 14);
  int hits = 0;
  for (const auto& [o, dir] : rs.rays) hits += check_ray(v, 5.5, r, o, dir, "strided");
  EXPECT_GT(hits, 50);
}

TEST(PickSurface, BadInputIsRefused) {
  const placed pl = make_placed(dg::field_kind::sphere, {8, 8, 8}, fleet::scalar_type::float32);
  pick_ray ok;
  ok.origin = {-1, 3, 3};
  ok.direction = {1, 0, 0};
  EXPECT_NO_THROW(fleet::pick_surface(pl.view, 2.0, ok));
  auto bad = ok;
  bad.direction = {0, 0, 0};
  EXPECT_THROW(fleet::pick_surface(pl.view, 2.0, bad), fleet::error);
  bad = ok;
  bad.direction[1] = std::nan("");
  EXPECT_THROW(fleet::pick_surface(pl.view, 2.0, bad), fleet::error);
  bad = ok;
  bad.origin[2] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(fleet::pick_surface(pl.view, 2.0, bad), fleet::error);
  bad = ok;
  bad.max_distance = -1;
  EXPECT_THROW(fleet::pick_surface(pl.view, 2.0, bad), fleet::error);
  bad.max_distance = std::nan("");
  EXPECT_THROW(fleet::pick_surface(pl.view, 2.0, bad), fleet::error);
  EXPECT_THROW(fleet::pick_surface(pl.view, std::nan(""), ok), fleet::error);
  volume_view v = pl.view;
  v.dims[2] = 1;
  EXPECT_THROW(fleet::pick_surface(v, 2.0, ok), fleet::error);
  v = pl.view;
  v.data = nullptr;
  EXPECT_THROW(fleet::pick_surface(v, 2.0, ok), fleet::error);
  v = pl.view;
  v.spacing[0] = 0;
  EXPECT_THROW(fleet::pick_surface(v, 2.0, ok), fleet::error);
  fleet::pick_options po;
  po.interpolate.resize(1);
  EXPECT_THROW(fleet::pick_surface(pl.view, 2.0, ok, po), fleet::error);
  // Tiny and huge directions are the same ray.
  auto tiny = ok;
  tiny.direction = {1e-300, 0, 0};
  auto huge = ok;
  huge.direction = {1e300, 0, 0};
  const auto a = fleet::pick_surface(pl.view, 2.0, ok), b = fleet::pick_surface(pl.view, 2.0, tiny),
             c = fleet::pick_surface(pl.view, 2.0, huge);
  ASSERT_TRUE(a && b && c);
  EXPECT_EQ(a->distance, b->distance);
  EXPECT_EQ(a->distance, c->distance);
}

// --- pick_plane -----------------------------------------------------------------------------

TEST(PickPlane, TrilinearValueOfALinearFieldIsExact) {
  // value = 2i - 3j + 0.5k + 7 at structured index (i, j, k): trilinear interpolation is exact.
  const std::array<std::int64_t, 3> d{9, 7, 8};
  std::vector<double> s(d[0] * d[1] * d[2]);
  const std::array<std::int64_t, 3> e{-2, 4, 1};
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i)
        s[i + d[0] * (j + d[1] * k)] =
            2.0 * double(i + e[0]) - 3.0 * double(j + e[1]) + 0.5 * double(k + e[2]) + 7.0;
  volume_view v;
  v.data = s.data();
  v.type = fleet::scalar_type::float64;
  v.dims = d;
  v.extent_begin = e;
  v.spacing = {0.5, -1.5, 2.0};
  v.origin = {1, 2, 3};
  v.direction = rotation(0.3, 0.4, -0.2);
  auto world = [&](const vec3& q) {
    vec3 w;
    for (int r = 0; r < 3; ++r) {
      w[r] = v.origin[r];
      for (int c = 0; c < 3; ++c) w[r] += v.direction[3 * r + c] * v.spacing[c] * q[c];
    }
    return w;
  };
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int hits = 0;
  for (int n = 0; n < 300; ++n) {
    // A plane through a point inside the volume, a ray through another point of the plane.
    const vec3 q = {e[0] + u(rng) * 8, e[1] + u(rng) * 6, e[2] + u(rng) * 7};
    const vec3 p = world(q);
    const vec3 nrm = unit({u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5});
    const vec3 dir = unit({u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5});
    pick_ray ray;
    ray.origin = {p[0] - 20 * dir[0], p[1] - 20 * dir[1], p[2] - 20 * dir[2]};
    ray.direction = dir;
    const auto h = fleet::pick_plane(v, p, nrm, ray);
    if (std::fabs(dot(nrm, dir)) < 1e-3) continue;
    ASSERT_TRUE(h) << n;  // p itself is on the plane and the ray passes through it
    ++hits;
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(h->position[a], p[a], 1e-9);
    EXPECT_NEAR(h->distance, 20.0, 1e-9);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(h->index[a], q[a], 1e-9);
    EXPECT_NEAR(h->value, 2 * q[0] - 3 * q[1] + 0.5 * q[2] + 7, 1e-9);
  }
  EXPECT_GT(hits, 250);
  // Parallel, behind, outside the volume, past max_distance.
  const vec3 p = world({2, 6, 4});
  pick_ray ray;
  ray.origin = world({2, 6, -10});
  ray.direction = sub(p, ray.origin);
  const vec3 axis_z = unit(sub(world({0, 0, 1}), world({0, 0, 0})));
  ASSERT_TRUE(fleet::pick_plane(v, p, axis_z, ray));
  EXPECT_FALSE(
      fleet::pick_plane(v, p, cross(axis_z, unit(sub(world({1, 0, 0}), world({0, 0, 0})))), ray));
  ray.direction = {-ray.direction[0], -ray.direction[1], -ray.direction[2]};
  EXPECT_FALSE(fleet::pick_plane(v, p, axis_z, ray));
  pick_ray outside;
  outside.origin = world({30, 6, -10});
  outside.direction = sub(world({30, 6, 4}), outside.origin);
  EXPECT_FALSE(fleet::pick_plane(v, p, axis_z, outside));
  ray.direction = sub(p, ray.origin);
  ray.max_distance = 1.0;
  EXPECT_FALSE(fleet::pick_plane(v, p, axis_z, ray));
  EXPECT_THROW(fleet::pick_plane(v, p, {0, 0, 0}, ray), fleet::error);
  EXPECT_THROW(fleet::pick_plane(v, {std::nan(""), 0, 0}, axis_z, ray), fleet::error);
}

}  // namespace
