// label_surfaces against independent references: per label, the oriented triangles of
// vtkDiscreteFlyingEdges3D and vtkDiscreteMarchingCubes (one VTK run per label) on synthetic
// label maps of every integer type and on ITK's real k-means segmentation; closed, consistently
// oriented surfaces; bitwise determinism over backends and threads; hostile maps.
#include <gtest/gtest.h>

#include <vtkDiscreteFlyingEdges3D.h>
#include <vtkDiscreteMarchingCubes.h>
#include <vtkImageData.h>
#include <vtkNIFTIImageReader.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "fleet/data_gen.h"
#include "fleet/label_surfaces.h"
#include "fleet/smp.h"
#include "support/fleet_mesh.h"
#include "support/mesh_compare.h"
#include "support/triangle_compare.h"
#include "support/vtk_filter_checks.h"
#include "support/vtk_image.h"
#include "support/vtk_mesh.h"
#include "support/vtk_sequential.h"

namespace {

using fleet::test::plain_mesh;

struct labelled {
  fleet::triangle_mesh mesh;
  fleet::label_surfaces_result res;
};

labelled run_labels(const fleet::volume_view& v, const fleet::label_options& opt) {
  labelled out;
  out.res = fleet::label_surfaces(v, opt, out.mesh);
  return out;
}

/// Label n's points and triangles of a label_surfaces output, ids from 0.
plain_mesh label_part(const labelled& l, std::size_t n) {
  const plain_mesh all = fleet::test::to_plain(l.mesh);
  plain_mesh out;
  const std::int64_t p0 = l.res.point_offsets[n], p1 = l.res.point_offsets[n + 1];
  const std::int64_t c0 = l.res.cell_offsets[n], c1 = l.res.cell_offsets[n + 1];
  out.points.assign(all.points.begin() + p0, all.points.begin() + p1);
  if (!all.normals.empty()) out.normals.assign(all.normals.begin() + p0, all.normals.begin() + p1);
  if (!all.scalars.empty()) out.scalars.assign(all.scalars.begin() + p0, all.scalars.begin() + p1);
  for (std::int64_t c = c0; c < c1; ++c) {
    auto t = all.triangles[std::size_t(c)];
    for (auto& id : t) {
      EXPECT_GE(id, p0);
      EXPECT_LT(id, p1);
      id -= p0;
    }
    out.triangles.push_back(t);
  }
  return out;
}

template <class Filter>
plain_mesh vtk_label(vtkImageData* img, double label) {
  vtkNew<Filter> f;
  f->SetInputData(img);
  f->SetValue(0, label);
  f->ComputeNormalsOn();
  f->ComputeScalarsOn();
  f->Update();
  return fleet::test::to_plain(f->GetOutput(), "scalars");
}

/// Every label of @p l against both VTK filters on @p img: the same oriented triangles, point
/// scalars equal to the label.
void expect_vtk_labels(vtkImageData* img, const labelled& l, const std::string& what,
                       bool check_mc = true) {
  ASSERT_EQ(l.res.point_offsets.size(), l.res.labels.size() + 1);
  const auto g = fleet::test::transform_of(img);
  for (std::size_t n = 0; n < l.res.labels.size(); ++n) {
    const double label = l.res.labels[n];
    const plain_mesh ours = label_part(l, n);
    // VTK 9.1 compares a sample once with the label cast to the type and once with the label
    // itself: for a label the type cannot hold (2.5 in an integer map) its surface is neither
    // one label's nor another's. Fleet gives such a label an empty surface (label_surfaces.h).
    if (label != std::floor(label)) {
      EXPECT_TRUE(ours.triangles.empty()) << what << ", label " << label;
      continue;
    }
    for (double s : ours.scalars) ASSERT_EQ(s, label) << what;
    const plain_mesh fe = vtk_label<vtkDiscreteFlyingEdges3D>(img, label);
    const auto d = fleet::test::compare_triangles(ours, fe, g);
    EXPECT_EQ(d.only_a + d.only_b, 0) << what << ", label " << label
                                      << " vs vtkDiscreteFlyingEdges3D: " << d.example;
    EXPECT_EQ(std::int64_t(ours.triangles.size()), std::int64_t(fe.triangles.size()))
        << what << ", label " << label;
    if (check_mc) {
      const plain_mesh mc = vtk_label<vtkDiscreteMarchingCubes>(img, label);
      const auto dm = fleet::test::compare_triangles(ours, mc, g);
      EXPECT_EQ(dm.only_a + dm.only_b, 0) << what << ", label " << label
                                          << " vs vtkDiscreteMarchingCubes: " << dm.example;
    }
  }
}

/// A volume of @p type filled from f(i, j, k) (a value of that type, given as double).
template <class F>
fleet::data_gen::volume make_map(std::array<std::int64_t, 3> dims, fleet::scalar_type type, F f,
                                 std::array<std::int64_t, 3> extent_begin = {0, 0, 0}) {
  fleet::data_gen::volume vol(dims, type, {1, 1, 1}, {0, 0, 0}, extent_begin);
  fleet::test::with_scalar_type(type, [&](auto tag) {
    using T = typename decltype(tag)::type;
    T* p = vol.data_as<T>();
    for (std::int64_t k = 0; k < dims[2]; ++k)
      for (std::int64_t j = 0; j < dims[1]; ++j)
        for (std::int64_t i = 0; i < dims[0]; ++i) p[vol.index(i, j, k)] = f(i, j, k, T{});
    return 0;
  });
  return vol;
}

/// Nested boxes and spheres inside a background of 0: labels lo, mid, hi (of the type).
template <class T>
T nested(std::int64_t i, std::int64_t j, std::int64_t k, T lo, T mid, T hi) {
  const double x = double(i) - 10.3, y = double(j) - 9.7, z = double(k) - 8.9;
  const double r = std::sqrt(x * x + y * y + z * z);
  if (r < 3.5) return hi;
  if (std::abs(x) < 6 && std::abs(y) < 5 && std::abs(z) < 6) return mid;
  if (r < 8.2) return lo;
  return T(0);
}

fleet::label_options vtk_like() {
  fleet::label_options o;
  o.compute_normals = true;
  o.compute_scalars = true;
  return o;
}

// --- Against VTK ------------------------------------------------------------------------------

TEST(LabelSurfaces, VoronoiGivesVtkDiscreteTrianglesPerLabel) {
  const auto vol = fleet::data_gen::make_voronoi_labels({31, 27, 23}, 40, 7);
  const auto img = fleet::test::to_image(vol);
  const labelled l = run_labels(vol.view(), vtk_like());
  ASSERT_EQ(l.res.labels.size(), 40u);
  for (std::size_t n = 0; n < 40; ++n) EXPECT_EQ(l.res.labels[n], double(n + 1));
  EXPECT_GT(l.mesh.cell_count(), 1000);
  expect_vtk_labels(img, l, "voronoi");
}

TEST(LabelSurfaces, NormalsAreVtkDiscreteFlyingEdges3DNormals) {
  const auto vol = fleet::data_gen::make_voronoi_labels({20, 18, 16}, 12, 3);
  const auto img = fleet::test::to_image(vol);
  const labelled l = run_labels(vol.view(), vtk_like());
  const auto g = fleet::test::transform_of(img);
  for (std::size_t n = 0; n < l.res.labels.size(); ++n) {
    const plain_mesh ours = label_part(l, n);
    const plain_mesh fe = vtk_label<vtkDiscreteFlyingEdges3D>(img, l.res.labels[n]);
    const auto d = fleet::test::compare_surfaces(ours, fe, g);
    EXPECT_TRUE(d.same_surface()) << d.first_problem;
    EXPECT_LT(d.max_normal_diff, 1e-5) << "label " << l.res.labels[n];
  }
}

template <class T>
class LabelTypes : public ::testing::Test {};
using all_types = ::testing::Types<std::int8_t, std::uint8_t, std::int16_t, std::uint16_t,
                                   std::int32_t, std::uint32_t, std::int64_t, std::uint64_t,
                                   float, double>;
TYPED_TEST_SUITE(LabelTypes, all_types);

TYPED_TEST(LabelTypes, NestedShapesGiveVtkTriangles) {
  using T = TypeParam;
  const auto type = fleet::scalar_type_of<T>();
  // Labels near the type's lower and upper ends (VTK compares 64-bit labels through double:
  // keep those within 2^53 here; the limits themselves are checked below).
  const T lo = std::is_signed_v<T> ? T(std::numeric_limits<std::int8_t>::min()) : T(1);
  const T hi = std::is_integral_v<T> && sizeof(T) <= 4 ? std::numeric_limits<T>::max() : T(1e6);
  const T mid = T(5);
  const auto vol = make_map({22, 21, 19}, type, [&](auto i, auto j, auto k, auto) {
    return nested<T>(i, j, k, lo, mid, hi);
  });
  const auto img = fleet::test::to_image(vol);
  const labelled l = run_labels(vol.view(), vtk_like());
  ASSERT_EQ(l.res.labels.size(), 3u);
  EXPECT_EQ(l.res.labels[0], double(lo));
  EXPECT_EQ(l.res.labels[2], double(hi));
  EXPECT_EQ(l.mesh.layout.scalars_type, type);
  expect_vtk_labels(img, l, fleet::scalar_type_name(type));
  // Every surface lies inside the volume: closed and consistently oriented.
  for (std::size_t n = 0; n < 3; ++n)
    EXPECT_EQ(fleet::test::bad_edges(label_part(l, n), fleet::test::transform_of(img)), 0)
        << "label " << l.res.labels[n];
}

// Contiguous rows take vector paths (pass 1's change search, the corner loads); a component of
// interleaved samples takes the sample-by-sample ones. Both must give the same bits.
TYPED_TEST(LabelTypes, ComponentOfInterleavedSamplesGivesTheContiguousSurfaces) {
  using T = TypeParam;
  const auto type = fleet::scalar_type_of<T>();
  const auto vol = fleet::data_gen::make_voronoi_labels({37, 19, 17}, 40, 3, type);
  const std::int64_t n = vol.sample_count();
  std::vector<T> pairs(std::size_t(2 * n));
  const T* src = vol.template data_as<T>();
  for (std::int64_t s = 0; s < n; ++s) {
    pairs[std::size_t(2 * s)] = T(s % 7);  // another array's values: must not be read as labels
    pairs[std::size_t(2 * s + 1)] = src[s];
  }
  fleet::volume_view v = vol.view();
  v.data = pairs.data();
  v.components = 2;
  v.component = 1;
  fleet::label_options o = vtk_like();
  o.compute_gradients = true;
  const labelled ref = run_labels(vol.view(), o);
  const labelled got = run_labels(v, o);
  ASSERT_GT(ref.mesh.cell_count(), 0);
  ASSERT_EQ(got.res.labels, ref.res.labels);
  ASSERT_EQ(got.res.point_offsets, ref.res.point_offsets);
  ASSERT_EQ(got.res.cell_offsets, ref.res.cell_offsets);
  const std::size_t np = std::size_t(3 * ref.mesh.point_count());
  EXPECT_EQ(0, std::memcmp(got.mesh.points.data(), ref.mesh.points.data(), np * 4));
  EXPECT_EQ(0, std::memcmp(got.mesh.normals.data(), ref.mesh.normals.data(), np * 4));
  EXPECT_EQ(0, std::memcmp(got.mesh.gradients.data(), ref.mesh.gradients.data(), np * 4));
  EXPECT_EQ(0, std::memcmp(got.mesh.scalars.data(), ref.mesh.scalars.data(), np / 3 * sizeof(T)));
  EXPECT_EQ(0, std::memcmp(got.mesh.cells.data(), ref.mesh.cells.data(),
                           std::size_t(3 * ref.mesh.cell_count()) * sizeof(ref.mesh.cells[0])));
  // And the contiguous run is VTK's.
  expect_vtk_labels(fleet::test::to_image(vol), ref, fleet::scalar_type_name(type), false);
}

TEST(LabelSurfaces, ExtentNotAtZeroSpacingAndOrigin) {
  auto vol = make_map({19, 17, 15}, fleet::scalar_type::uint8,
                      [](auto i, auto j, auto k, auto) {
                        return nested<std::uint8_t>(i, j, k, 1, 2, 3);
                      },
                      {-4, 7, 100});
  fleet::volume_view v = vol.view();
  v.spacing = {0.5, 1.25, 2.0};
  v.origin = {3.0, -1.0, 0.25};
  auto img = fleet::test::to_image(vol);
  img->SetSpacing(v.spacing.data());
  img->SetOrigin(v.origin.data());
  expect_vtk_labels(img, run_labels(v, vtk_like()), "placed");
}

TEST(LabelSurfaces, RotatedDirectionRotatesTheSameTriangles) {
  const auto vol = fleet::data_gen::make_voronoi_labels({16, 15, 14}, 9, 11);
  fleet::volume_view v = vol.view();
  const labelled straight = run_labels(v, vtk_like());
  const double c = std::cos(0.4), s = std::sin(0.4);
  v.direction = {c, -s, 0, s, c, 0, 0, 0, 1};
  const labelled turned = run_labels(v, vtk_like());
  ASSERT_EQ(straight.mesh.point_count(), turned.mesh.point_count());
  ASSERT_EQ(straight.mesh.cell_count(), turned.mesh.cell_count());
  for (std::int64_t p = 0; p < straight.mesh.point_count(); ++p) {
    const float* a = &straight.mesh.points[3 * p];
    const float* b = &turned.mesh.points[3 * p];
    EXPECT_NEAR(b[0], c * a[0] - s * a[1], 1e-4);
    EXPECT_NEAR(b[1], s * a[0] + c * a[1], 1e-4);
    EXPECT_NEAR(b[2], a[2], 1e-5);
    const float* na = &straight.mesh.normals[3 * p];
    const float* nb = &turned.mesh.normals[3 * p];
    EXPECT_NEAR(nb[0], c * na[0] - s * na[1], 1e-5);
    EXPECT_NEAR(nb[1], s * na[0] + c * na[1], 1e-5);
  }
  for (std::int64_t t = 0; t < 3 * straight.mesh.cell_count(); ++t)
    ASSERT_EQ(straight.mesh.cells[t], turned.mesh.cells[t]);
  // The unrotated one is VTK's.
  expect_vtk_labels(fleet::test::to_image(vol), straight, "unrotated", false);
}

TEST(LabelSurfaces, ListInGivenOrderAndRange) {
  const auto vol = fleet::data_gen::make_voronoi_labels({18, 18, 18}, 20, 5);
  const auto img = fleet::test::to_image(vol);
  fleet::label_options o = vtk_like();
  o.select = fleet::label_selection::list;
  o.labels = {9, 3, 17, 9, 100, 2.5};  // a repeat, an absent label, one uint16 cannot hold
  const labelled l = run_labels(vol.view(), o);
  ASSERT_EQ(l.res.labels, (std::vector<double>{9, 3, 17, 100, 2.5}));
  EXPECT_EQ(l.res.point_offsets[3], l.res.point_offsets[5]);  // 100 and 2.5: empty
  EXPECT_GT(l.res.cell_offsets[1], 0);
  expect_vtk_labels(img, l, "list", false);

  o.select = fleet::label_selection::range;
  o.range_first = 4;
  o.range_last = 8;
  const labelled r = run_labels(vol.view(), o);
  ASSERT_EQ(r.res.labels, (std::vector<double>{4, 5, 6, 7, 8}));
  expect_vtk_labels(img, r, "range", false);
  // The range's surfaces are the same as those of 'all', label for label.
  const labelled all = run_labels(vol.view(), vtk_like());
  for (std::size_t n = 0; n < 5; ++n) {
    const auto d = fleet::test::compare_triangles(label_part(r, n), label_part(all, n + 3),
                                                  fleet::test::transform_of(img));
    EXPECT_TRUE(d.same()) << d.example;
  }
}

TEST(LabelSurfaces, BackgroundIsLeftOutOfAll) {
  const auto vol = make_map({12, 12, 12}, fleet::scalar_type::int16, [](auto i, auto j, auto k, auto) {
    return nested<std::int16_t>(i, j, k, -3, 4, 9);
  });
  fleet::label_options o = vtk_like();
  EXPECT_EQ(run_labels(vol.view(), o).res.labels, (std::vector<double>{-3, 4, 9}));
  o.background = 4;
  EXPECT_EQ(run_labels(vol.view(), o).res.labels, (std::vector<double>{-3, 0, 9}));
}

// --- Determinism --------------------------------------------------------------------------------

TEST(LabelSurfaces, BitwiseIdenticalOnEveryBackendAndThreadCount) {
  const auto vol = fleet::data_gen::make_voronoi_labels({41, 37, 33}, 150, 1);
  fleet::label_options o = vtk_like();
  o.compute_gradients = true;
  labelled ref;
  {
    fleet::smp::scoped_backend seq(fleet::smp::backend::sequential);
    ref = run_labels(vol.view(), o);
  }
  ASSERT_GT(ref.mesh.cell_count(), 0);
  for (auto b : fleet::smp::available_backends())
    for (int threads : {1, 2, 3}) {
      fleet::smp::scoped_backend scope(b, threads);
      const labelled l = run_labels(vol.view(), o);
      const std::string what = std::string(fleet::smp::backend_name(b)) + " x" + std::to_string(threads);
      ASSERT_EQ(l.mesh.point_count(), ref.mesh.point_count()) << what;
      ASSERT_EQ(l.mesh.cell_count(), ref.mesh.cell_count()) << what;
      const std::size_t np = std::size_t(3 * ref.mesh.point_count());
      EXPECT_EQ(0, std::memcmp(l.mesh.points.data(), ref.mesh.points.data(), np * 4)) << what;
      EXPECT_EQ(0, std::memcmp(l.mesh.normals.data(), ref.mesh.normals.data(), np * 4)) << what;
      EXPECT_EQ(0, std::memcmp(l.mesh.gradients.data(), ref.mesh.gradients.data(), np * 4)) << what;
      EXPECT_EQ(0, std::memcmp(l.mesh.scalars.data(), ref.mesh.scalars.data(), np / 3 * 2)) << what;
      EXPECT_EQ(0, std::memcmp(l.mesh.cells.data(), ref.mesh.cells.data(),
                               std::size_t(3 * ref.mesh.cell_count()) * 4)) << what;
      EXPECT_EQ(l.res.point_offsets, ref.res.point_offsets) << what;
    }
}

// --- Hostile maps -------------------------------------------------------------------------------

TEST(LabelSurfaces, SingleLabelHasNoSurface) {
  const auto vol = make_map({9, 8, 7}, fleet::scalar_type::uint8, [](auto, auto, auto, auto) {
    return std::uint8_t(7);
  });
  const labelled l = run_labels(vol.view(), vtk_like());
  EXPECT_EQ(l.res.labels, std::vector<double>{7});
  EXPECT_EQ(l.mesh.cell_count(), 0);
  EXPECT_EQ(l.mesh.point_count(), 0);
}

TEST(LabelSurfaces, EveryVoxelADifferentLabel) {
  const auto vol = make_map({10, 9, 8}, fleet::scalar_type::int32, [](auto i, auto j, auto k, auto) {
    return std::int32_t(1 + i + 10 * (j + 9 * k));
  });
  const auto img = fleet::test::to_image(vol);
  const labelled l = run_labels(vol.view(), vtk_like());
  ASSERT_EQ(l.res.labels.size(), 720u);
  // Each interior voxel's surface is a small closed polyhedron around it.
  const auto g = fleet::test::transform_of(img);
  std::int64_t checked = 0;
  for (std::size_t n = 0; n < l.res.labels.size(); n += 37) {
    const plain_mesh ours = label_part(l, n);
    const plain_mesh fe = vtk_label<vtkDiscreteFlyingEdges3D>(img, l.res.labels[n]);
    const auto d = fleet::test::compare_triangles(ours, fe, g);
    EXPECT_TRUE(d.same()) << "label " << l.res.labels[n] << ": " << d.example;
    ++checked;
  }
  EXPECT_GT(checked, 15);
  EXPECT_EQ(l.res.labels[104], 105.0);  // voxel (4, 1, 1), inside the volume
  EXPECT_EQ(fleet::test::bad_edges(label_part(l, 104), g), 0);
  EXPECT_GT(label_part(l, 104).triangles.size(), 0u);
}

template <class T>
void expect_limits_like_small() {
  // Labels at the type's limits give the same surfaces as the same map with small labels.
  // (0, the lowest unsigned value, is the background: covered by every other test.)
  const T lo = std::is_signed_v<T> ? std::numeric_limits<T>::lowest() : T(1);
  const T hi = std::numeric_limits<T>::max();
  const auto type = fleet::scalar_type_of<T>();
  const auto big = make_map({14, 13, 12}, type, [&](auto i, auto j, auto k, auto) {
    return nested<T>(i, j, k, lo, T(hi - 1), hi);
  });
  const auto small = make_map({14, 13, 12}, fleet::scalar_type::uint8, [](auto i, auto j, auto k, auto) {
    return nested<std::uint8_t>(i, j, k, 1, 2, 3);
  });
  const labelled a = run_labels(big.view(), vtk_like());
  const labelled b = run_labels(small.view(), vtk_like());
  ASSERT_EQ(a.res.labels.size(), 3u);
  ASSERT_EQ(a.res.point_offsets, b.res.point_offsets);
  ASSERT_EQ(a.res.cell_offsets, b.res.cell_offsets);
  ASSERT_EQ(0, std::memcmp(a.mesh.points.data(), b.mesh.points.data(),
                           std::size_t(3 * a.mesh.point_count()) * 4));
  ASSERT_EQ(0, std::memcmp(a.mesh.cells.data(), b.mesh.cells.data(),
                           std::size_t(3 * a.mesh.cell_count()) * 4));
  // The scalars are the labels themselves, exactly, in the input's type.
  const T* s = reinterpret_cast<const T*>(a.mesh.scalars.data());
  EXPECT_EQ(s[0], lo);
  EXPECT_EQ(s[a.mesh.point_count() - 1], hi);
}

TEST(LabelSurfaces, LabelsAtTheTypesLimits) {
  expect_limits_like_small<std::int8_t>();
  expect_limits_like_small<std::uint8_t>();
  expect_limits_like_small<std::int16_t>();
  expect_limits_like_small<std::int32_t>();
  expect_limits_like_small<std::uint32_t>();
  expect_limits_like_small<std::int64_t>();
  expect_limits_like_small<std::uint64_t>();
}

TEST(LabelSurfaces, NaNBelongsToNoLabel) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const auto vol = make_map({15, 14, 13}, fleet::scalar_type::float32, [&](auto i, auto j, auto k, auto) {
    if ((i * 7 + j * 3 + k) % 11 == 0) return nan;
    return nested<float>(i, j, k, 1.0f, 2.0f, 3.0f);
  });
  const auto img = fleet::test::to_image(vol);
  const labelled l = run_labels(vol.view(), vtk_like());
  ASSERT_EQ(l.res.labels, (std::vector<double>{1, 2, 3}));  // NaN is never listed
  for (std::int64_t p = 0; p < 3 * l.mesh.point_count(); ++p) ASSERT_TRUE(std::isfinite(l.mesh.points[p]));
  expect_vtk_labels(img, l, "NaN", false);
}

TEST(LabelSurfaces, BadInputIsAClearError) {
  const auto vol = fleet::data_gen::make_voronoi_labels({6, 6, 6}, 3, 1);
  fleet::triangle_mesh m;
  fleet::label_options o;
  fleet::volume_view thin = vol.view();
  thin.dims[2] = 1;
  EXPECT_THROW(fleet::label_surfaces(thin, o, m), fleet::error);
  o.select = fleet::label_selection::list;
  EXPECT_THROW(fleet::label_surfaces(vol.view(), o, m), fleet::error);
  o.labels = {std::nan("")};
  EXPECT_THROW(fleet::label_surfaces(vol.view(), o, m), fleet::error);
  o.select = fleet::label_selection::range;
  o.range_first = 5;
  o.range_last = 2;
  EXPECT_THROW(fleet::label_surfaces(vol.view(), o, m), fleet::error);
  o = {};
  o.memory_limit = 64;
  EXPECT_THROW(fleet::label_surfaces(vol.view(), o, m), fleet::memory_limit_error);
  o = {};
  o.progress = [](double f) { return f < 0.4; };
  EXPECT_THROW(fleet::label_surfaces(vol.view(), o, m), fleet::cancelled);
  std::atomic<bool> stop{true};
  o = {};
  o.cancel = &stop;
  EXPECT_THROW(fleet::label_surfaces(vol.view(), o, m), fleet::cancelled);
}

TEST(LabelSurfaces, InterpolatedArraysAreTheMeanOfEachEdgesEnds) {
  // A Voronoi map at unit spacing from the origin: a point's position is its edge's midpoint in
  // index space, which names the edge's two ends. A float array of two components interleaved
  // with a third value (increments of 3 values a sample) and an int32 array (promoted to
  // float32); each point's tuple must be first end + 0.5 (second - first), in double, rounded.
  const std::array<std::int64_t, 3> dims{13, 11, 9};
  const auto vol = fleet::data_gen::make_voronoi_labels(dims, 7, 3);
  const std::int64_t n = dims[0] * dims[1] * dims[2];
  std::vector<float> interleaved(std::size_t(3 * n));
  std::vector<std::int32_t> ints(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) interleaved[std::size_t(3 * i + c)] = std::sin(0.7f * float(i + c)) * 50;
    ints[std::size_t(i)] = std::int32_t((i * 2654435761u) % 4000000) - 2000000;
  }
  fleet::label_options o = vtk_like();
  fleet::point_array_view two{"two", interleaved.data(), fleet::scalar_type::float32, 2,
                              {3, 3 * dims[0], 3 * dims[0] * dims[1]}};
  fleet::point_array_view one{"one", ints.data(), fleet::scalar_type::int32, 1, {0, 0, 0}};
  o.interpolate = {two, one};
  const labelled l = run_labels(vol.view(), o);
  ASSERT_GT(l.mesh.point_count(), 0);
  ASSERT_EQ(l.mesh.layout.attributes.size(), 2u);
  EXPECT_EQ(l.mesh.layout.attributes[0].name, "two");
  EXPECT_EQ(l.mesh.layout.attributes[0].components, 2);
  EXPECT_EQ(l.mesh.layout.attributes[1].type, fleet::scalar_type::float32);
  const float* a2 = reinterpret_cast<const float*>(l.mesh.attributes[0].data());
  const float* a1 = reinterpret_cast<const float*>(l.mesh.attributes[1].data());
  std::int64_t wrong = 0;
  for (std::int64_t p = 0; p < l.mesh.point_count(); ++p) {
    std::int64_t lo[3], hi[3];
    int half = 0;
    for (int a = 0; a < 3; ++a) {
      const double x = l.mesh.points[std::size_t(3 * p + a)];
      lo[a] = std::int64_t(std::floor(x));
      hi[a] = std::int64_t(std::ceil(x));
      half += lo[a] != hi[a];
    }
    ASSERT_EQ(half, 1) << "point " << p << " is not an edge midpoint";
    const std::int64_t s0 = lo[0] + dims[0] * (lo[1] + dims[1] * lo[2]);
    const std::int64_t s1 = hi[0] + dims[0] * (hi[1] + dims[1] * hi[2]);
    auto mean = [](double v0, double v1) { return float(v0 + 0.5 * (v1 - v0)); };
    for (int c = 0; c < 2; ++c)
      wrong += a2[2 * p + c] != mean(interleaved[std::size_t(3 * s0 + c)],
                                     interleaved[std::size_t(3 * s1 + c)]);
    wrong += a1[p] != mean(ints[std::size_t(s0)], ints[std::size_t(s1)]);
  }
  EXPECT_EQ(wrong, 0);

  // The same surfaces as without arrays, bit for bit.
  fleet::label_options plain = vtk_like();
  const labelled r = run_labels(vol.view(), plain);
  ASSERT_EQ(r.mesh.point_count(), l.mesh.point_count());
  EXPECT_EQ(std::memcmp(r.mesh.points.data(), l.mesh.points.data(),
                        sizeof(float) * 3 * std::size_t(r.mesh.point_count())), 0);
  EXPECT_EQ(std::memcmp(r.mesh.cells.data(), l.mesh.cells.data(),
                        sizeof(std::int32_t) * 3 * std::size_t(r.mesh.cell_count())), 0);

  // Refused where a point is not an edge's midpoint, and for an array without data.
  fleet::triangle_mesh m;
  o.shared_boundaries = true;
  EXPECT_THROW(fleet::label_surfaces(vol.view(), o, m), fleet::error);
  o.shared_boundaries = false;
  o.interpolate[1].data = nullptr;
  EXPECT_THROW(fleet::label_surfaces(vol.view(), o, m), fleet::error);
}

// --- A real segmentation ------------------------------------------------------------------------

TEST(LabelSurfaces, RealKmeansSegmentationGivesVtkTriangles) {
  FLEET_SKIP_LARGE_VTK_COMPARISON_UNDER_TSAN();
  const char* path =
      "/usr/share/doc/insighttoolkit5-examples/examples/Data/KmeansTest_T1KmeansPrelimSegmentation.nii.gz";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no " << path << " (insighttoolkit5-examples)";
  vtkNew<vtkNIFTIImageReader> reader;
  reader->SetFileName(path);
  reader->Update();
  vtkImageData* img = reader->GetOutput();
  ASSERT_EQ(img->GetNumberOfScalarComponents(), 1);
  img->GetPointData()->GetScalars()->SetName("scalars");
  fleet::volume_view v;
  v.data = img->GetScalarPointer();
  switch (img->GetScalarType()) {
    case VTK_UNSIGNED_CHAR: v.type = fleet::scalar_type::uint8; break;
    case VTK_SHORT: v.type = fleet::scalar_type::int16; break;
    case VTK_UNSIGNED_SHORT: v.type = fleet::scalar_type::uint16; break;
    case VTK_INT: v.type = fleet::scalar_type::int32; break;
    default: GTEST_SKIP() << "segmentation of VTK type " << img->GetScalarType();
  }
  int ext[6];
  img->GetExtent(ext);
  for (int a = 0; a < 3; ++a) {
    v.dims[a] = ext[2 * a + 1] - ext[2 * a] + 1;
    v.extent_begin[a] = ext[2 * a];
    v.spacing[a] = img->GetSpacing()[a];
    v.origin[a] = img->GetOrigin()[a];
  }
  const labelled l = run_labels(v, vtk_like());
  ASSERT_GE(l.res.labels.size(), 2u);
  EXPECT_GT(l.mesh.cell_count(), 10000);
  expect_vtk_labels(img, l, "k-means segmentation");
}

}  // namespace
