// fleet::pick_labels (include/fleet/pick.h) against a brute-force Moller-Trumbore intersection
// (double) of the ray with every triangle of every label's surface that fleet::label_surfaces
// extracts (itself checked against vtkDiscreteFlyingEdges3D in tests/labels): the hit must be
// the first along the ray, on a triangle of the hit label's surface (bitwise), entering or
// leaving the label as that triangle faces the ray.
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
#include "fleet/label_surfaces.h"
#include "fleet/pick.h"
#include "support/ray_hits.h"

namespace {

using fleet::label_hit;
using fleet::label_options;
using fleet::pick_ray;
using fleet::volume_view;
using fleet::test::cross;
using fleet::test::dot;
using fleet::test::sub;
using fleet::test::text;
using fleet::test::unit;
using fleet::test::vec3;

/// Every label's surface, each triangle with its label, and a lookup by the three points.
struct reference {
  fleet::triangle_mesh mesh;
  std::vector<double> tri_label;
  std::multimap<std::array<std::uint32_t, 9>, std::int64_t> by_points;
  vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  bool mirrored = false;

  vec3 point(std::int64_t id) const { return fleet::test::mesh_point(mesh, id); }
  static std::array<std::uint32_t, 9> key(const std::array<std::array<float, 3>, 3>& v) {
    std::array<std::uint32_t, 9> k{};
    std::memcpy(k.data(), v.data(), sizeof k);
    return k;
  }
};

reference extract(const volume_view& v, const label_options& opt) {
  reference r;
  label_options o = opt;
  o.compute_normals = false;
  const auto res = fleet::label_surfaces(v, o, r.mesh);
  r.tri_label.resize(std::size_t(r.mesh.cell_count()));
  for (std::size_t n = 0; n < res.labels.size(); ++n)
    for (std::int64_t t = res.cell_offsets[n]; t < res.cell_offsets[n + 1]; ++t)
      r.tri_label[std::size_t(t)] = res.labels[n];
  for (std::int64_t t = 0; t < r.mesh.cell_count(); ++t) {
    std::array<std::array<float, 3>, 3> p;
    for (int q = 0; q < 3; ++q)
      for (int a = 0; a < 3; ++a) p[q][a] = r.mesh.points[3 * r.mesh.cell_vertex(t, q) + a];
    r.by_points.emplace(reference::key(p), t);
  }
  for (std::int64_t i = 0; i < r.mesh.point_count(); ++i)
    for (int a = 0; a < 3; ++a) {
      r.lo[a] = std::min(r.lo[a], double(r.mesh.points[3 * i + a]));
      r.hi[a] = std::max(r.hi[a], double(r.mesh.points[3 * i + a]));
    }
  // The orientation of the index-to-world map: direction * diag(spacing).
  double A[9];
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col)
      A[3 * row + col] = v.direction[3 * row + col] * v.spacing[col];
  const double det = A[0] * (A[4] * A[8] - A[5] * A[7]) - A[1] * (A[3] * A[8] - A[5] * A[6]) +
                     A[2] * (A[3] * A[7] - A[4] * A[6]);
  r.mirrored = det < 0;
  return r;
}

/// One brute-force hit: distance, triangle, and whether the ray enters its label there.
struct brute_hit {
  double t = std::numeric_limits<double>::infinity();
  std::int64_t tri = -1;
  bool entering = false;
};

/// Every triangle the ray meets (for_each_ray_hit), nearest first; entering: the triangle faces
/// the ray as the map's orientation draws it (mirrored maps flip the winding).
std::vector<brute_hit> brute_hits(const reference& r, const vec3& o, const vec3& d, double tmax,
                                  double slack) {
  std::vector<brute_hit> out;
  fleet::test::for_each_ray_hit(r.mesh, o, d, tmax, slack,
                                [&](double t, std::int64_t tri, bool faces) {
                                  out.push_back({t, tri, faces != r.mirrored});
                                });
  std::sort(out.begin(), out.end(),
            [](const brute_hit& x, const brute_hit& y) { return x.t < y.t; });
  return out;
}

/// Checks one pick against the brute force. Returns whether it hit.
bool check_ray(const volume_view& v, const label_options& opt, const reference& r, const vec3& o,
               const vec3& dir, const std::string& where, double cell) {
  const vec3 d = unit(dir);
  pick_ray ray;
  ray.origin = o;
  ray.direction = dir;
  const auto hit = fleet::pick_labels(v, ray, opt);
  const double diag = std::sqrt(dot(sub(r.hi, r.lo), sub(r.hi, r.lo))) + 1.0;
  const auto loose = brute_hits(r, o, d, 1e300, 1e-7);
  const auto strict = brute_hits(r, o, d, 1e300, -1e-7);
  const double tol = 1e-6 * (diag + std::sqrt(dot(o, o)));
  const std::string ray_text = " (ray " + text(o) + " along " + text(dir) + ")";
  if (!strict.empty()) {
    EXPECT_TRUE(hit.has_value()) << where << ": the surfaces are hit at t = " << strict[0].t
                                 << ray_text;
  }
  if (loose.empty()) {
    EXPECT_FALSE(hit.has_value()) << where << ": no triangle is near the ray, but the pick hit"
                                  << ray_text;
  }
  if (!hit) return false;
  const label_hit& h = *hit;
  if (!loose.empty()) {
    EXPECT_GE(h.distance, loose[0].t - tol) << where << ray_text;
    if (!strict.empty()) {
      EXPECT_LE(h.distance, strict[0].t + tol) << where << ray_text;
    }
  }
  // The hit triangle is one of the hit label's triangles, bitwise, entering as it faces.
  bool found = false;
  const auto range = r.by_points.equal_range(reference::key(h.vertices));
  for (auto it = range.first; it != range.second; ++it) {
    if (r.tri_label[std::size_t(it->second)] != h.label) continue;
    found = true;
    const vec3 a = r.point(r.mesh.cell_vertex(it->second, 0));
    const vec3 e1 = sub(r.point(r.mesh.cell_vertex(it->second, 1)), a);
    const vec3 e2 = sub(r.point(r.mesh.cell_vertex(it->second, 2)), a);
    EXPECT_EQ(h.entering, (dot(cross(e1, e2), d) < 0) != r.mirrored) << where << ray_text;
    EXPECT_EQ(h.front_face, dot(cross(e1, e2), d) < 0) << where << ray_text;
  }
  EXPECT_TRUE(found) << where << ": the hit triangle is not one of label " << h.label
                     << "'s triangles" << ray_text;
  // Where an entering triangle lies at the same place as the first one (the two sides of a
  // boundary between labels), the pick names the label entered.
  // (Clear hits only: a label's surface can have a crack at a vertex, where VTK's case table
  // triangulates an ambiguous face differently on its two sides, and a ray through the vertex
  // slips through.)
  if (!h.entering)
    for (const brute_hit& b : strict) {
      if (std::fabs(b.t - h.distance) > 1e-10 * cell) continue;
      EXPECT_FALSE(b.entering) << where << ": label " << r.tri_label[std::size_t(b.tri)]
                               << " is entered at t = " << b.t << ", the pick left label "
                               << h.label << " at t = " << h.distance << " (" << text(h.position)
                               << ")" << ray_text;
    }
  for (int a = 0; a < 3; ++a) {
    EXPECT_TRUE(std::isfinite(h.position[a]) && std::isfinite(h.face_normal[a])) << where;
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

/// Rays of every kind around the surfaces (pick_test_rays): through mesh vertices and along grid
/// lines they run through the edge midpoints where the points lie.
std::vector<std::pair<vec3, vec3>> make_rays(const reference& r, const volume_view& v, int count,
                                             unsigned seed) {
  return fleet::test::pick_test_rays(r.mesh, r.lo, r.hi, v, count, seed);
}

/// A label map of @p T filled from f(i, j, k), placed as given.
template <class T, class F>
fleet::data_gen::volume make_map(std::array<std::int64_t, 3> dims, F f) {
  constexpr fleet::scalar_type type = std::is_same_v<T, std::uint8_t>   ? fleet::scalar_type::uint8
                                      : std::is_same_v<T, std::int16_t> ? fleet::scalar_type::int16
                                      : std::is_same_v<T, float> ? fleet::scalar_type::float32
                                                                 : fleet::scalar_type::int32;
  fleet::data_gen::volume vol(dims, type, {1, 1, 1}, {0, 0, 0}, {0, 0, 0});
  T* p = vol.data_as<T>();
  for (std::int64_t k = 0; k < dims[2]; ++k)
    for (std::int64_t j = 0; j < dims[1]; ++j)
      for (std::int64_t i = 0; i < dims[0]; ++i) p[vol.index(i, j, k)] = static_cast<T>(f(i, j, k));
  return vol;
}

/// Nested and touching regions on a background of 0: boundaries with the background and
/// between labels.
double organs(std::int64_t i, std::int64_t j, std::int64_t k) {
  const double x = double(i) - 12.3, y = double(j) - 11.7, z = double(k) - 10.9;
  const double r = std::sqrt(x * x + y * y + z * z);
  if (r < 3.2) return 5;
  if (std::abs(x) < 6 && std::abs(y) < 5 && std::abs(z) < 6) return 3;
  if (r < 9.1) return x > 0 ? 2 : 1;
  if (std::abs(x + 8) < 2.5 && std::abs(y - 7) < 3) return 7;
  return 0;
}

/// A smooth field cut into six bands: many label-to-label boundaries, no background.
double bands(std::int64_t i, std::int64_t j, std::int64_t k) {
  const double f = std::sin(0.31 * double(i)) + std::cos(0.27 * double(j) + 0.4) +
                   std::sin(0.23 * double(k) + 0.13 * double(i));
  return std::floor((f + 3.0) * 1.0);
}

double cell_size(const volume_view& v) {
  double c = 1e300;
  for (int col = 0; col < 3; ++col) {
    double s = 0;
    for (int row = 0; row < 3; ++row) {
      const double a = v.direction[3 * row + col] * v.spacing[col];
      s += a * a;
    }
    c = std::min(c, std::sqrt(s));
  }
  return c;
}

/// Checks every ray of make_rays(): at least @p min_hits hits, some entering, at least
/// @p min_labels labels hit, and, with @p leaves, some leaving a label (rays that start inside
/// a region bordering unselected values).
void run(const volume_view& v, const label_options& opt, int rays, unsigned seed,
         const std::string& name, int min_hits, int min_labels, bool leaves) {
  const reference r = extract(v, opt);
  ASSERT_GT(r.mesh.cell_count(), 0) << name;
  const auto set = make_rays(r, v, rays, seed);
  int hits = 0, entering = 0, leaving = 0;
  std::map<double, int> labels_hit;
  for (std::size_t n = 0; n < set.size(); ++n) {
    const vec3& o = set[n].first;
    const vec3& d = set[n].second;
    if (check_ray(v, opt, r, o, d, name + " ray " + std::to_string(n), cell_size(v))) {
      ++hits;
      pick_ray ray;
      ray.origin = o;
      ray.direction = d;
      const auto h = fleet::pick_labels(v, ray, opt);
      ++labels_hit[h->label];
      (h->entering ? entering : leaving) += 1;
    }
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_GE(hits, min_hits) << name;
  EXPECT_GT(entering, 0) << name;
  EXPECT_GE(int(labels_hit.size()), min_labels) << name;
  if (leaves) {
    EXPECT_GT(leaving, 0) << name << ": no ray left a label";
  }
}

TEST(PickLabels, NestedRegionsMatchBruteForce) {
  const auto vol = make_map<std::uint8_t>({26, 25, 23}, organs);
  run(vol.view(), {}, 400, 1, "organs", 150, 4, true);
}

TEST(PickLabels, BandsWithLabelToLabelBoundariesMatchBruteForce) {
  const auto vol = make_map<std::int16_t>({30, 28, 26}, bands);
  // Every value is a label: where a ray leaves one it enters the next, and the pick names that.
  run(vol.view(), {}, 400, 2, "bands", 250, 3, false);
}

TEST(PickLabels, SelectionList) {
  const auto vol = make_map<std::uint8_t>({26, 25, 23}, organs);
  label_options list;
  list.select = fleet::label_selection::list;
  list.labels = {5, 2, 300};  // 300 cannot be a uint8 label: no surface, no error
  run(vol.view(), list, 300, 3, "list", 60, 2, true);
}

TEST(PickLabels, SelectionRange) {
  const auto vol = make_map<std::uint8_t>({26, 25, 23}, organs);
  label_options range;
  range.select = fleet::label_selection::range;
  range.range_first = 0;  // the background counts in a range
  range.range_last = 2.5;
  run(vol.view(), range, 300, 4, "range", 60, 2, true);
}

TEST(PickLabels, SelectionAllButAnotherBackground) {
  const auto vol = make_map<std::uint8_t>({26, 25, 23}, organs);
  label_options bg;
  bg.background = 3;
  run(vol.view(), bg, 300, 5, "background 3", 60, 3, true);
}

TEST(PickLabels, RotatedMirroredAndAnisotropicPlacement) {
  auto vol = make_map<float>({26, 25, 23}, organs);
  volume_view v = vol.view();
  v.spacing = {0.7, -1.3, 0.9};  // one negative spacing: a mirror
  v.origin = {10, -4, 2.5};
  v.extent_begin = {-3, 5, 2};
  const double c = std::cos(0.5), s = std::sin(0.5);
  v.direction = {c, -s, 0, s, c, 0, 0, 0, 1};
  run(v, {}, 300, 6, "mirrored float", 100, 4, true);
  v.spacing = {0.7, 1.3, 0.9};
  run(v, {}, 300, 7, "rotated float", 100, 4, true);
}

TEST(PickLabels, NaNIsNoLabelAndNeverGivesNaN) {
  auto vol = make_map<float>({20, 20, 20}, [](std::int64_t i, std::int64_t j, std::int64_t k) {
    if ((i * 7 + j * 3 + k) % 23 == 0) return std::numeric_limits<double>::quiet_NaN();
    return organs(i, j, k);
  });
  run(vol.view(), {}, 300, 8, "NaN", 80, 3, true);
}

TEST(PickLabels, NoSurfaceNoHit) {
  const auto flat = make_map<std::uint8_t>({8, 8, 8}, [](auto, auto, auto) { return 4; });
  pick_ray ray;
  ray.origin = {-5, 3.3, 3.1};
  ray.direction = {1, 0.01, 0.02};
  // A volume of one label has no boundary, but its box's border has none either.
  EXPECT_FALSE(fleet::pick_labels(flat.view(), ray).has_value());
  const auto vol = make_map<std::uint8_t>({26, 25, 23}, organs);
  label_options absent;
  absent.select = fleet::label_selection::list;
  absent.labels = {9};
  ray.origin = {-5, 11.7, 10.9};
  EXPECT_FALSE(fleet::pick_labels(vol.view(), ray, absent).has_value());
  ASSERT_TRUE(fleet::pick_labels(vol.view(), ray).has_value());
  // Pointing away, and stopped short by max_distance.
  ray.direction = {-1, 0, 0};
  EXPECT_FALSE(fleet::pick_labels(vol.view(), ray).has_value());
  ray.direction = {1, 0, 0};
  ray.max_distance = 2.0;
  EXPECT_FALSE(fleet::pick_labels(vol.view(), ray).has_value());
}

TEST(PickLabels, BadInputIsRefused) {
  const auto vol = make_map<std::uint8_t>({8, 8, 8}, organs);
  pick_ray ray;
  label_options shared;
  shared.shared_boundaries = true;
  EXPECT_THROW(fleet::pick_labels(vol.view(), ray, shared), fleet::error);
  label_options empty;
  empty.select = fleet::label_selection::list;
  EXPECT_THROW(fleet::pick_labels(vol.view(), ray, empty), fleet::error);
  label_options reversed;
  reversed.select = fleet::label_selection::range;
  reversed.range_first = 3;
  reversed.range_last = 1;
  EXPECT_THROW(fleet::pick_labels(vol.view(), ray, reversed), fleet::error);
  pick_ray zero;
  zero.direction = {0, 0, 0};
  EXPECT_THROW(fleet::pick_labels(vol.view(), zero), fleet::error);
  const auto thin = make_map<std::uint8_t>({8, 1, 8}, organs);
  EXPECT_THROW(fleet::pick_labels(thin.view(), ray), fleet::error);
}

}  // namespace
