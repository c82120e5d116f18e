// Flying Edges 2D core, checked against independent references: a brute-force marching squares
// written here (per pixel, no rows, no bits, no prefix sums), analytic contours (a circle's
// length), topology (closed loops, shared points) and determinism. Comparisons with VTK's
// vtkFlyingEdges2D and vtkMarchingSquares live in tests/vtk.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "fleet/flying_edges_2d.h"
#include "fleet/smp.h"
#include "flying_edges/isa.h"
#include "support/fleet_mesh.h"
#include "support/brute_force.h"
#include "support/scalar_types.h"
#include "support/line_compare.h"

namespace {

using fleet::contour_2d_options;
using fleet::scalar_type;
using fleet::triangle_mesh;
using fleet::volume_view;
using fleet::test::brute_force_lines;
using fleet::test::plain_lines;
using fleet::test::value_at;

contour_2d_options values(std::vector<double> v) {
  contour_2d_options o;
  o.values = std::move(v);
  return o;
}

triangle_mesh contour(const volume_view& v, const contour_2d_options& o) {
  triangle_mesh m;
  fleet::flying_edges_2d(v, o, m);
  return m;
}

/// A (na x nb) image stored contiguously, placed in the plane normal to axis @p normal.
template <class T>
volume_view plane_view(const std::vector<T>& s, std::int64_t na, std::int64_t nb, int normal) {
  volume_view v;
  v.data = s.data();
  v.type = fleet::scalar_type_of<T>();
  const int a = normal == 0 ? 1 : 0, b = normal == 2 ? 1 : 2;
  v.dims[normal] = 1;
  v.dims[a] = na;
  v.dims[b] = nb;
  v.increments[normal] = na * nb;  // any value: the axis has one sample
  v.increments[a] = 1;
  v.increments[b] = na;
  return v;
}

/// The contour value @p c as the image's scalar type holds it (the output scalar's value).
double value_at_cast(const volume_view& v, double c) {
  return fleet::test::with_scalar_type(v.type, [c](auto tag) {
    return static_cast<double>(static_cast<typename decltype(tag)::type>(c));
  });
}

void expect_matches_brute_force(const volume_view& v, const contour_2d_options& o,
                                const std::string& what) {
  const triangle_mesh m = contour(v, o);
  const plain_lines got = fleet::test::to_plain_lines(m);
  const plain_lines want = brute_force_lines(v, o.values);
  ASSERT_EQ(got.segments.size(), want.segments.size()) << what;
  const auto d = fleet::test::compare_segments(got, want, 1e-4, /*directed=*/true);
  EXPECT_TRUE(d.same()) << what << ": " << d.first;
  for (std::size_t p = 0; p < got.scalars.size() && o.compute_scalars; ++p) {
    // The scalar is the contour value of the point's own contour, cast to the input type.
    bool found = false;
    for (double c : o.values) found |= std::abs(got.scalars[p] - value_at_cast(v, c)) == 0;
    if (!found) {
      ADD_FAILURE() << what << ": point " << p << " scalar " << got.scalars[p];
      break;
    }
  }
}

}  // namespace

// --- The 16 cases, brute force, every type and plane --------------------------------------------

TEST(FlyingEdges2D, EverySquareCaseMatchesBruteForceOnEveryPlane) {
  for (int normal = 0; normal < 3; ++normal)
    for (int c = 0; c < 16; ++c) {
      std::vector<float> s(4);
      for (int k = 0; k < 4; ++k) s[k] = ((c >> k) & 1) ? 1.0f : 0.0f;
      volume_view v = plane_view(s, 2, 2, normal);
      v.origin = {10, 20, 30};
      const triangle_mesh m = contour(v, values({0.5}));
      const int expected = (c == 0 || c == 15) ? 0 : (c == 6 || c == 9) ? 2 : 1;
      EXPECT_EQ(m.cell_count(), expected) << "case " << c << " normal " << normal;
      expect_matches_brute_force(v, values({0.5}), "case " + std::to_string(c));
      // The collapsed axis keeps the image's coordinate exactly.
      for (std::int64_t p = 0; p < m.point_count(); ++p)
        EXPECT_EQ(m.points[3 * p + normal], float(v.origin[normal]));
    }
}

template <class T>
void random_images_match_brute_force(std::uint32_t seed) {
  std::mt19937 rng(seed);
  for (int trial = 0; trial < 12; ++trial) {
    std::uniform_int_distribution<int> dim(2, 150), small(2, 9), plane(0, 2), lvl(0, 6);
    const std::int64_t na = trial % 3 == 0 ? small(rng) : dim(rng);
    const std::int64_t nb = trial % 4 == 0 ? small(rng) : dim(rng);
    std::vector<T> s(static_cast<std::size_t>(na * nb));
    // Few levels, so that ties with the contour value, runs of equal samples and saddles occur.
    for (auto& x : s) x = static_cast<T>(lvl(rng) * (std::is_signed_v<T> ? 1 : 2));
    volume_view v = plane_view(s, na, nb, plane(rng));
    v.origin = {1.5, -2.0, 0.25};
    v.spacing = {0.5, 2.0, 1.5};
    v.extent_begin = {-3, 4, -7};
    contour_2d_options o = values({2.0, 3.5, 0.0});
    expect_matches_brute_force(v, o,
                               std::string(fleet::scalar_type_name(v.type)) + " trial " +
                                   std::to_string(trial));
  }
}

TEST(FlyingEdges2D, RandomImagesOfEveryTypeMatchBruteForce) {
  random_images_match_brute_force<std::int8_t>(1);
  random_images_match_brute_force<std::uint8_t>(2);
  random_images_match_brute_force<std::int16_t>(3);
  random_images_match_brute_force<std::uint16_t>(4);
  random_images_match_brute_force<std::int32_t>(5);
  random_images_match_brute_force<std::uint32_t>(6);
  random_images_match_brute_force<std::int64_t>(7);
  random_images_match_brute_force<std::uint64_t>(8);
  random_images_match_brute_force<float>(9);
  random_images_match_brute_force<double>(10);
}

TEST(FlyingEdges2D, WideRowsCrossWordBoundaries) {
  // Rows of 64 k + {-1, 0, 1} samples, contours on both sides of every word boundary.
  for (std::int64_t na : {63, 64, 65, 127, 128, 129, 200}) {
    const std::int64_t nb = 37;
    std::vector<double> s(static_cast<std::size_t>(na * nb));
    for (std::int64_t j = 0; j < nb; ++j)
      for (std::int64_t i = 0; i < na; ++i)
        s[static_cast<std::size_t>(j * na + i)] = std::sin(0.37 * i) + std::cos(0.41 * j);
    expect_matches_brute_force(plane_view(s, na, nb, 2), values({0.3, -1.2}),
                               "na " + std::to_string(na));
  }
}

TEST(FlyingEdges2D, RowsThatChangeStateWithoutCrossingAlongThem) {
  // Row 0 all inside, row 1 all outside: every b-edge is crossed and no a-edge is.
  std::vector<float> s(100 * 3);
  for (int i = 0; i < 100; ++i) {
    s[i] = 1.0f;
    s[100 + i] = 0.0f;
    s[200 + i] = 1.0f;
  }
  const triangle_mesh m = contour(plane_view(s, 100, 3, 2), values({0.5}));
  EXPECT_EQ(m.point_count(), 200);
  EXPECT_EQ(m.cell_count(), 198);
  expect_matches_brute_force(plane_view(s, 100, 3, 2), values({0.5}), "bands");
}

TEST(FlyingEdges2D, StridedSlicesAndComponentsMatchBruteForce) {
  // A 3-component 23 x 19 x 17 volume; contour its component 1 on a slice normal to each axis,
  // through views into the volume's own memory (rows not contiguous for the YZ slice).
  const std::int64_t nx = 23, ny = 19, nz = 17, nc = 3;
  std::vector<float> vol(static_cast<std::size_t>(nx * ny * nz * nc));
  for (std::int64_t k = 0; k < nz; ++k)
    for (std::int64_t j = 0; j < ny; ++j)
      for (std::int64_t i = 0; i < nx; ++i)
        for (std::int64_t c = 0; c < nc; ++c)
          vol[static_cast<std::size_t>(((k * ny + j) * nx + i) * nc + c)] =
              float(std::sin(0.3 * i + c) * std::cos(0.25 * j) + 0.1 * k - 0.5 * c);
  const std::array<std::int64_t, 3> inc{nc, nc * nx, nc * nx * ny};
  for (int normal = 0; normal < 3; ++normal) {
    volume_view v;
    v.type = scalar_type::float32;
    v.components = 3;
    v.component = 1;
    v.dims = {nx, ny, nz};
    v.dims[normal] = 1;
    v.increments = inc;
    const std::int64_t at = 7;  // the slice index along the normal
    v.data = vol.data() + at * inc[normal];
    v.extent_begin[normal] = at;
    v.origin = {0.5, 1.5, -2.5};
    expect_matches_brute_force(v, values({0.1}), "normal " + std::to_string(normal));
  }
}

TEST(FlyingEdges2D, RotatedImagesMatchBruteForce) {
  std::vector<double> s(41 * 29);
  for (int j = 0; j < 29; ++j)
    for (int i = 0; i < 41; ++i) s[j * 41 + i] = std::hypot(i - 20.3, j - 14.1);
  for (int normal = 0; normal < 3; ++normal) {
    volume_view v = plane_view(s, 41, 29, normal);
    v.direction = {0.6, -0.8, 0, 0.8, 0.6, 0, 0, 0, 1};
    v.spacing = {-0.5, 0.75, 1.25};  // a mirrored axis as well
    expect_matches_brute_force(v, values({9.5}), "normal " + std::to_string(normal));
  }
}

// --- Analytic contours and topology ----------------------------------------------------------

TEST(FlyingEdges2D, CircleLengthConvergesToTwoPiR) {
  const double r = 0.6;
  double prev = 1e9;
  for (std::int64_t n : {32, 64, 128, 256, 512}) {
    const double h = 2.0 / double(n - 1);
    std::vector<float> s(static_cast<std::size_t>(n * n));
    for (std::int64_t j = 0; j < n; ++j)
      for (std::int64_t i = 0; i < n; ++i)
        s[static_cast<std::size_t>(j * n + i)] = float(std::hypot(-1 + h * i, -1 + h * j));
    volume_view v = plane_view(s, n, n, 2);
    v.origin = {-1, -1, 0};
    v.spacing = {h, h, 1};
    const plain_lines l = fleet::test::to_plain_lines(contour(v, values({r})));
    const double err = std::abs(fleet::test::total_length(l) - 2 * std::numbers::pi * r);
    EXPECT_LT(err, prev) << n;
    EXPECT_LT(err / (2 * std::numbers::pi * r), 2.0 / double(n * n) * 40) << n;  // O(h^2)
    prev = err;
    // One closed, consistently oriented loop, every crossing one shared point.
    EXPECT_EQ(fleet::test::unbalanced_points(l, 1e-7), 0) << n;
    EXPECT_EQ(fleet::test::duplicate_points(l, 1e-7), 0) << n;
    // Counter-clockwise about the inside (values >= r lie outside the circle here, so the loop
    // around the disc of lower values turns clockwise): signed area = -pi r^2.
    double area2 = 0;
    for (const auto& sg : l.segments)
      area2 += l.points[sg[0]][0] * l.points[sg[1]][1] - l.points[sg[1]][0] * l.points[sg[0]][1];
    EXPECT_NEAR(0.5 * area2, -std::numbers::pi * r * r, 0.01) << n;
  }
}

TEST(FlyingEdges2D, ContoursOfSmoothFieldsAreClosedAndShareTheirPoints) {
  const std::int64_t na = 300, nb = 200;
  std::vector<float> s(static_cast<std::size_t>(na * nb));
  for (std::int64_t j = 0; j < nb; ++j)
    for (std::int64_t i = 0; i < na; ++i)
      // A window that is 0 on the border keeps every contour of |value| > 0 off it: closed loops.
      s[static_cast<std::size_t>(j * na + i)] =
          float(std::sin(0.05 * i) * std::sin(0.07 * j) *
                std::sin(std::numbers::pi * double(i) / double(na - 1)) *
                std::sin(std::numbers::pi * double(j) / double(nb - 1)));
  const auto m = contour(plane_view(s, na, nb, 2), values({0.3, -0.3}));
  const plain_lines l = fleet::test::to_plain_lines(m);
  ASSERT_GT(l.segments.size(), 1000u);
  EXPECT_EQ(fleet::test::unbalanced_points(l, 1e-6), 0);
  EXPECT_EQ(fleet::test::duplicate_points(l, 1e-6), 0);
}

TEST(FlyingEdges2D, SeveralValuesConcatenateSingleValueOutputs) {
  std::vector<double> s(90 * 70);
  for (int j = 0; j < 70; ++j)
    for (int i = 0; i < 90; ++i) s[j * 90 + i] = std::sin(0.1 * i) + std::cos(0.13 * j);
  const volume_view v = plane_view(s, 90, 70, 1);
  const triangle_mesh all = contour(v, values({0.2, -0.4, 1.1}));
  std::int64_t points = 0, cells = 0;
  for (double c : {0.2, -0.4, 1.1}) {
    const triangle_mesh one = contour(v, values({c}));
    ASSERT_GT(one.cell_count(), 0);
    for (std::int64_t p = 0; p < one.point_count() * 3; ++p)
      ASSERT_EQ(one.points[p], all.points[points * 3 + p]);
    for (std::int64_t e = 0; e < one.cell_count() * 2; ++e)
      ASSERT_EQ(one.cells[e] + points, all.cells[cells * 2 + e]);
    points += one.point_count();
    cells += one.cell_count();
  }
  EXPECT_EQ(points, all.point_count());
  EXPECT_EQ(cells, all.cell_count());
}

TEST(FlyingEdges2D, UnsignedDifferencesNeverWrapAround) {
  // 10 -> 4000000000 on uint32: a wrap-around difference would put the crossing far off.
  std::vector<std::uint32_t> s = {10u, 4000000000u, 10u, 4000000000u};
  const triangle_mesh m = contour(plane_view(s, 2, 2, 2), values({2000000005.0}));
  ASSERT_EQ(m.cell_count(), 1);
  for (std::int64_t p = 0; p < 2; ++p) EXPECT_NEAR(m.points[3 * p], 0.5, 1e-6);
}

TEST(FlyingEdges2D, NaNAndInfiniteSamplesNeverGiveNaNCoordinates) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> s = {0, 1, nan, 2, inf, -inf, 3, nan, 0.5f, 1, 2, -1};
  volume_view v = plane_view(s, 4, 3, 2);
  const triangle_mesh m = contour(v, values({0.7}));
  ASSERT_GT(m.cell_count(), 0);
  for (std::int64_t p = 0; p < m.point_count() * 3; ++p) EXPECT_TRUE(std::isfinite(m.points[p]));
  expect_matches_brute_force(v, values({0.7}), "nan");
}

TEST(FlyingEdges2D, ScalarsAreOptionalAndOfTheInputType) {
  std::vector<std::int16_t> s = {0, 10, 20, 30};
  contour_2d_options o = values({4.6});
  const triangle_mesh with = contour(plane_view(s, 2, 2, 2), o);
  EXPECT_TRUE(with.layout.scalars);
  EXPECT_EQ(with.layout.scalars_type, scalar_type::int16);
  EXPECT_EQ(with.layout.vertices_per_cell, 2);
  EXPECT_FALSE(with.layout.normals);
  o.compute_scalars = false;
  const triangle_mesh without = contour(plane_view(s, 2, 2, 2), o);
  EXPECT_FALSE(without.layout.scalars);
  EXPECT_EQ(without.cell_count(), with.cell_count());
}

TEST(FlyingEdges2D, InvalidInputIsAClearError) {
  std::vector<float> s(64, 0.0f);
  auto throws = [&](volume_view v, contour_2d_options o, const char* what) {
    triangle_mesh m;
    try {
      fleet::flying_edges_2d(v, o, m);
      ADD_FAILURE() << "no error for " << what;
    } catch (const fleet::error& e) {
      EXPECT_NE(std::string(e.what()).find("fleet"), std::string::npos) << what;
    }
    EXPECT_EQ(m.cell_count(), 0) << what;
  };
  volume_view v = plane_view(s, 8, 8, 2);
  throws(v, values({}), "no values");
  throws(v, values({std::numeric_limits<double>::quiet_NaN()}), "NaN value");
  volume_view cube = v;
  cube.dims = {4, 4, 4};
  throws(cube, values({0.5}), "a 3D volume");
  volume_view line = v;
  line.dims = {8, 1, 1};
  throws(line, values({0.5}), "a line");
  volume_view one = v;
  one.dims = {1, 1, 1};
  throws(one, values({0.5}), "one sample");
  volume_view null = v;
  null.data = nullptr;
  throws(null, values({0.5}), "null data");
  volume_view spacing = v;
  spacing.spacing[0] = 0;
  throws(spacing, values({0.5}), "zero spacing");
  EXPECT_EQ(fleet::image_normal_axis(v), 2);
  EXPECT_EQ(fleet::image_normal_axis(cube), -1);
  EXPECT_EQ(fleet::image_normal_axis(line), -1);
}

// --- Determinism and the run-time choices ------------------------------------------------------

TEST(FlyingEdges2D, OutputIsBitwiseIdenticalOnEveryBackendThreadCountAndIsa) {
  const std::int64_t na = 517, nb = 389;
  std::vector<float> s(static_cast<std::size_t>(na * nb));
  for (std::int64_t j = 0; j < nb; ++j)
    for (std::int64_t i = 0; i < na; ++i)
      s[static_cast<std::size_t>(j * na + i)] = float(std::sin(0.031 * i) * std::cos(0.027 * j));
  const volume_view v = plane_view(s, na, nb, 1);
  const contour_2d_options o = values({0.1, -0.3});
  triangle_mesh ref;
  {
    fleet::smp::scoped_backend seq(fleet::smp::backend::sequential, 1);
    fleet::detail::set_isa(fleet::detail::isa::generic);
    fleet::flying_edges_2d(v, o, ref);
    fleet::detail::set_isa(fleet::detail::isa::best);
  }
  ASSERT_GT(ref.cell_count(), 2000);
  auto same = [](const auto& x, const auto& y) {
    return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0;
  };
  // The AVX2 copy, and the best one the CPU has (AVX-512 where it can).
  for (auto copy : {fleet::detail::isa::avx2, fleet::detail::isa::best})
    for (auto b : fleet::smp::available_backends())
      for (int threads : {1, 2, 3, 4}) {
        fleet::smp::scoped_backend scope(b, threads);
        triangle_mesh m;
        fleet::detail::set_isa(copy);
        fleet::flying_edges_2d(v, o, m);
        fleet::detail::set_isa(fleet::detail::isa::best);
        const std::string where = std::string(fleet::smp::backend_name(b)) + " x" +
                                  std::to_string(threads) +
                                  (copy == fleet::detail::isa::avx2 ? ", avx2" : ", best");
        EXPECT_TRUE(same(m.points, ref.points)) << where;
        EXPECT_TRUE(same(m.scalars, ref.scalars)) << where;
        EXPECT_TRUE(same(m.cells, ref.cells)) << where;
      }
}

TEST(FlyingEdges2D, ProgressRisesToOneAndCanCancel) {
  std::vector<float> s(50 * 40);
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 50; ++i) s[j * 50 + i] = float(std::sin(0.3 * i) + 0.1 * j);
  contour_2d_options o = values({0.2, 0.5, 0.8});
  std::vector<double> seen;
  o.progress = [&](double f) {
    seen.push_back(f);
    return true;
  };
  triangle_mesh m;
  fleet::flying_edges_2d(plane_view(s, 50, 40, 2), o, m);
  ASSERT_GE(seen.size(), 6u);
  for (std::size_t k = 1; k < seen.size(); ++k) EXPECT_GE(seen[k], seen[k - 1]);
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);
  int calls = 0;
  o.progress = [&](double) { return ++calls < 3; };
  triangle_mesh out;
  EXPECT_THROW(fleet::flying_edges_2d(plane_view(s, 50, 40, 2), o, out), fleet::cancelled);
  EXPECT_EQ(calls, 3);
}

TEST(FlyingEdges2D, ReusedWorkspaceAndMeshGiveTheSameResult) {
  std::vector<double> big(400 * 300), small(50 * 20);
  for (std::size_t k = 0; k < big.size(); ++k) big[k] = std::sin(0.01 * double(k));
  for (std::size_t k = 0; k < small.size(); ++k) small[k] = std::cos(0.1 * double(k));
  fleet::contour_workspace ws;
  triangle_mesh reused;
  for (const auto* img : {&big, &small, &big}) {
    const std::int64_t na = img == &big ? 400 : 50, nb = img == &big ? 300 : 20;
    const volume_view v = plane_view(*img, na, nb, 2);
    fleet::flying_edges_2d(v, values({0.25}), reused, &ws);
    const triangle_mesh fresh = contour(v, values({0.25}));
    ASSERT_EQ(reused.cell_count(), fresh.cell_count());
    EXPECT_EQ(std::memcmp(reused.points.data(), fresh.points.data(),
                          sizeof(float) * 3 * fresh.point_count()), 0);
    EXPECT_EQ(std::memcmp(reused.cells.data(), fresh.cells.data(),
                          sizeof(std::int32_t) * 2 * fresh.cell_count()), 0);
  }
}

TEST(FlyingEdges2D, OutputBeyondTheMemoryLimitIsRefusedBeforeAllocating) {
  std::vector<float> s(200 * 150);
  for (int j = 0; j < 150; ++j)
    for (int i = 0; i < 200; ++i) s[j * 200 + i] = float(std::sin(0.2 * i) * std::cos(0.15 * j));
  contour_2d_options o = values({0.1});
  const triangle_mesh all = contour(plane_view(s, 200, 150, 2), o);
  ASSERT_GT(all.cell_count(), 500);
  const std::uint64_t bytes = std::uint64_t(all.point_count()) * 4 * (3 + 1) +
                              std::uint64_t(all.cell_count()) * 2 * 4;
  o.memory_limit = bytes + 100000;
  EXPECT_EQ(contour(plane_view(s, 200, 150, 2), o).cell_count(), all.cell_count());
  o.memory_limit = bytes - 1;
  triangle_mesh m;
  try {
    fleet::flying_edges_2d(plane_view(s, 200, 150, 2), o, m);
    ADD_FAILURE() << "no error";
  } catch (const fleet::error& e) {
    EXPECT_NE(std::string(e.what()).find("memory limit"), std::string::npos) << e.what();
  }
  EXPECT_EQ(m.point_count(), 0);  // never allocated
}
