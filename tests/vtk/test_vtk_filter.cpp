// vtkFleetFlyingEdges3D against VTK's own filters, the independent references:
// vtkMarchingCubes (same polygons in every cell, all 256 cube cases, synthetic fields, a real MRI
// volume) and vtkFlyingEdges3D (same points, normals, gradients, scalars and attributes, with
// every option on, every scalar type and a placed, rotated image). Where VTK 9.1 itself is wrong,
// the test says so and compares with an exact reference instead.
#include <gtest/gtest.h>

#include <vtkBitArray.h>
#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkExecutive.h>
#include <vtkFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkMarchingCubes.h>
#include <vtkNew.h>
#include <vtkWeakPointer.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkShortArray.h>
#include <vtkSmartPointer.h>
#include <vtkTypeInt32Array.h>
#include <vtkUnsignedIntArray.h>
#include <vtkUnsignedShortArray.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "fleet/data_gen.h"
#include "fleet/vtk/vtkFleetFlyingEdges3D.h"
#include "support/mesh_compare.h"
#include "support/vtk_filter_checks.h"
#include "support/vtk_image.h"
#include "support/vtk_mesh.h"
#include "support/vtk_sequential.h"

namespace {

using fleet::test::compare_surfaces;
using fleet::test::error_catcher;
using fleet::test::to_image;
using fleet::test::to_plain;
using fleet::test::transform_of;
using fleet::test::vtk_type;

template <class Filter>
vtkSmartPointer<vtkPolyData> run(vtkImageData* img, std::initializer_list<double> values,
                                 bool normals = true, bool gradients = false,
                                 bool scalars = false, bool attributes = false) {
  vtkNew<Filter> f;
  f->SetInputData(img);
  int n = 0;
  for (double v : values) f->SetValue(n++, v);
  f->SetComputeNormals(normals);
  f->SetComputeGradients(gradients);
  f->SetComputeScalars(scalars);
  if constexpr (!std::is_same_v<Filter, vtkMarchingCubes>) f->SetInterpolateAttributes(attributes);
  f->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(f->GetOutput());
  return out;
}

void expect_same_surface(vtkImageData* img, vtkPolyData* ours, vtkPolyData* ref,
                         double normal_tol, const std::string& what) {
  const auto d = compare_surfaces(to_plain(ours), to_plain(ref), transform_of(img));
  EXPECT_TRUE(d.same_surface()) << what << ": " << d.first_problem << " (points " << d.points_a
                                << " vs " << d.points_b << ", unmatched " << d.unmatched_points
                                << ", cells differing " << d.cells_differing << " of "
                                << d.cells_compared << ")";
  EXPECT_GT(d.triangles_a, 0) << what;
  if (normal_tol > 0) {
    EXPECT_LE(d.max_normal_diff, normal_tol) << what;
  }
}

// --- vtkMarchingCubes -------------------------------------------------------------------------

TEST(VtkFleetFlyingEdges3D, All256CubeCasesGiveVtkMarchingCubesPolygons) {
  int same_triangles = 0;
  for (int c = 0; c < 256; ++c) {
    auto img = to_image(fleet::data_gen::make_cube_case(c));
    auto ours = run<vtkFleetFlyingEdges3D>(img, {0.5}, false);
    auto mc = run<vtkMarchingCubes>(img, {0.5}, false);
    ASSERT_EQ(ours->GetNumberOfPoints(), mc->GetNumberOfPoints()) << "case " << c;
    const auto d = compare_surfaces(to_plain(ours), to_plain(mc), transform_of(img));
    EXPECT_TRUE(d.same_surface()) << "case " << c << ": " << d.first_problem;
    same_triangles += ours->GetNumberOfCells() == mc->GetNumberOfCells();
  }
  // The polygons are the same in every case, and so is the triangle count (a polygon of n
  // vertices makes n - 2 triangles); tests/flying_edges/test_fe3d_vtk_triangles.cpp checks the
  // triangles themselves against VTK's.
  EXPECT_EQ(same_triangles, 256);
}

class SyntheticVsMarchingCubes : public ::testing::TestWithParam<fleet::data_gen::field_kind> {};

TEST_P(SyntheticVsMarchingCubes, SamePolygonsAndNormals) {
  fleet::data_gen::field_params p;
  p.kind = GetParam();
  p.dims = {37, 29, 33};
  p.periods = 3;
  const auto vol = fleet::data_gen::make_field(p);
  auto img = to_image(vol);
  double range[2];
  img->GetPointData()->GetScalars()->GetRange(range);
  // Iso values inside the range, and one that equals a sample exactly.
  const double exact = img->GetPointData()->GetScalars()->GetComponent(17 * 29 * 37 + 13 * 37 + 11, 0);
  for (double iso : {range[0] + 0.3 * (range[1] - range[0]), range[0] + 0.55 * (range[1] - range[0]), exact}) {
    auto ours = run<vtkFleetFlyingEdges3D>(img, {iso});
    auto mc = run<vtkMarchingCubes>(img, {iso});
    expect_same_surface(img, ours, mc, 1e-5,
                        std::string(fleet::data_gen::field_kind_name(p.kind)) + " at " + std::to_string(iso));
  }
}

INSTANTIATE_TEST_SUITE_P(Fields, SyntheticVsMarchingCubes,
                         ::testing::Values(fleet::data_gen::field_kind::sphere,
                                           fleet::data_gen::field_kind::gyroid,
                                           fleet::data_gen::field_kind::tangle,
                                           fleet::data_gen::field_kind::wavelet,
                                           fleet::data_gen::field_kind::noise,
                                           fleet::data_gen::field_kind::marschner_lobb),
                         [](const auto& p) { return std::string(fleet::data_gen::field_kind_name(p.param)); });

TEST(VtkFleetFlyingEdges3D, RealMriVolumeGivesVtkMarchingCubesPolygons) {
  FLEET_SKIP_LARGE_VTK_COMPARISON_UNDER_TSAN();
  const auto reader = fleet::test::read_mri_volume();
  if (!reader) GTEST_SKIP() << "no MRI volume (install insighttoolkit5-examples)";
  vtkImageData* img = reader->GetOutput();
  ASSERT_GT(img->GetNumberOfPoints(), 100000);
  for (double iso : {30.0, 80.0, 100.0, 151.5}) {
    auto ours = run<vtkFleetFlyingEdges3D>(img, {iso});
    auto mc = run<vtkMarchingCubes>(img, {iso});
    expect_same_surface(img, ours, mc, 1e-5, "MRI at " + std::to_string(iso));
  }
}

// --- vtkFlyingEdges3D -------------------------------------------------------------------------

class EveryTypeVsFlyingEdges3D : public ::testing::TestWithParam<fleet::scalar_type> {};

TEST_P(EveryTypeVsFlyingEdges3D, AllOptionsOnPlacedRotatedImage) {
  fleet::data_gen::field_params p;
  p.kind = fleet::data_gen::field_kind::gyroid;
  p.type = GetParam();
  p.dims = {31, 26, 22};
  p.periods = 2.5;
  p.spacing = {0.5, 1.25, 2.0};
  p.origin = {-3.0, 4.0, 1.5};
  p.extent_begin = std::array<std::int64_t, 3>{-7, 3, -11};
  const auto vol = fleet::data_gen::make_field(p);
  auto img = to_image(vol);
  const double th = 0.4;
  const double R[9] = {std::cos(th), -std::sin(th), 0, std::sin(th) * 0.6, std::cos(th) * 0.6, -0.8,
                       std::sin(th) * 0.8, std::cos(th) * 0.8, 0.6};
  img->SetDirectionMatrix(R);
  // An extra array to interpolate: two components of a type different from the scalars'.
  vtkNew<vtkUnsignedShortArray> extra;
  extra->SetName("extra");
  extra->SetNumberOfComponents(2);
  extra->SetNumberOfTuples(img->GetNumberOfPoints());
  for (vtkIdType n = 0; n < img->GetNumberOfPoints(); ++n) {
    extra->SetTypedComponent(n, 0, static_cast<unsigned short>(n % 1000));
    extra->SetTypedComponent(n, 1, static_cast<unsigned short>(7 * (n % 13)));
  }
  img->GetPointData()->AddArray(extra);
  double range[2];
  img->GetPointData()->GetScalars()->GetRange(range);
  const double iso = range[0] + 0.42 * (range[1] - range[0]);
  auto ours = run<vtkFleetFlyingEdges3D>(img, {iso}, true, true, true, true);
  // VTK 9.1 takes differences in the input type: on uint32/uint64 data the points wrap off their
  // edges, and on int32 data (values up to +-2e9 here) the gradient differences overflow. For
  // those types the exact reference is vtkFlyingEdges3D on a float64 copy (every value here is
  // an integer below 2^53, so the copy is exact).
  const bool vtk_wrong = p.type == fleet::scalar_type::uint32 ||
                         p.type == fleet::scalar_type::uint64 || p.type == fleet::scalar_type::int32;
  vtkSmartPointer<vtkImageData> ref_img = img;
  if (vtk_wrong) {
    ref_img = vtkSmartPointer<vtkImageData>::New();
    ref_img->DeepCopy(img);
    vtkNew<vtkDoubleArray> wide;
    wide->SetName("scalars");
    wide->DeepCopy(img->GetPointData()->GetScalars());
    wide->SetName("scalars");
    ref_img->GetPointData()->SetScalars(wide);
  }
  auto ref = run<vtkFlyingEdges3D>(ref_img, {iso}, true, true, true, true);
  const auto d = compare_surfaces(to_plain(ours, "scalars"), to_plain(ref, "scalars"), transform_of(img));
  EXPECT_TRUE(d.same_surface()) << d.first_problem;
  EXPECT_EQ(ours->GetNumberOfPoints(), ref->GetNumberOfPoints());
  EXPECT_EQ(ours->GetNumberOfCells(), ref->GetNumberOfCells());
  EXPECT_LE(d.max_normal_diff, 1e-5);
  EXPECT_LE(d.max_gradient_diff, 1e-5);
  // The reference's float64 scalars hold the contour value itself; ours, the input type's.
  EXPECT_LE(d.max_scalar_diff, vtk_wrong ? 1.0 : 0.0);
  // VTK interpolates attributes with a float parameter: values up to 1000 differ by up to
  // 1000 * 2^-24 or so.
  EXPECT_LE(d.max_array_diff, 1e-4);
  if (vtk_wrong) return;  // the reference's array types are float64's, not the input's
  // The same arrays, names, types and roles as VTK's.
  vtkPointData* a = ours->GetPointData();
  vtkPointData* b = ref->GetPointData();
  ASSERT_EQ(a->GetNumberOfArrays(), b->GetNumberOfArrays());
  for (int n = 0; n < b->GetNumberOfArrays(); ++n) {
    vtkDataArray* rb = b->GetArray(n);
    vtkDataArray* ra = a->GetArray(rb->GetName());
    ASSERT_NE(ra, nullptr) << rb->GetName();
    EXPECT_EQ(ra->GetDataType(), rb->GetDataType()) << rb->GetName();
    EXPECT_EQ(ra->GetNumberOfComponents(), rb->GetNumberOfComponents()) << rb->GetName();
  }
  EXPECT_STREQ(a->GetScalars()->GetName(), b->GetScalars()->GetName());
  EXPECT_STREQ(a->GetNormals()->GetName(), "Normals");
  EXPECT_STREQ(a->GetVectors()->GetName(), "Gradients");
  EXPECT_EQ(ours->GetPoints()->GetDataType(), ref->GetPoints()->GetDataType());
}

INSTANTIATE_TEST_SUITE_P(Types, EveryTypeVsFlyingEdges3D,
                         ::testing::Values(fleet::scalar_type::int8, fleet::scalar_type::uint8,
                                           fleet::scalar_type::int16, fleet::scalar_type::uint16,
                                           fleet::scalar_type::int32, fleet::scalar_type::uint32,
                                           fleet::scalar_type::int64, fleet::scalar_type::uint64,
                                           fleet::scalar_type::float32, fleet::scalar_type::float64),
                         [](const auto& p) { return std::string(fleet::scalar_type_name(p.param)); });

TEST(VtkFleetFlyingEdges3D, UnsignedWrapAroundWhereVtkFlyingEdges3DIsWrong) {
  // Samples 4e9 and 10 along x: VTK 9.1's vtkFlyingEdges3D computes s1 - s0 in uint32 and puts
  // the crossing off the edge. vtkMarchingCubes computes in double: it is the reference here.
  vtkNew<vtkImageData> img;
  img->SetDimensions(4, 3, 3);
  vtkNew<vtkUnsignedIntArray> s;
  s->SetName("s");
  s->SetNumberOfTuples(36);
  for (int n = 0; n < 36; ++n) s->SetValue(n, (n % 4) < 2 ? 4000000000u : 10u);
  img->GetPointData()->SetScalars(s);
  auto ours = run<vtkFleetFlyingEdges3D>(img, {1.0e9});
  auto mc = run<vtkMarchingCubes>(img, {1.0e9});
  auto fe = run<vtkFlyingEdges3D>(img, {1.0e9});
  expect_same_surface(img, ours, mc, 1e-5, "uint32 vs vtkMarchingCubes");
  const double expect_x = 1.0 + (1.0e9 - 4.0e9) / (10.0 - 4.0e9);
  for (vtkIdType n = 0; n < ours->GetNumberOfPoints(); ++n)
    EXPECT_NEAR(ours->GetPoint(n)[0], expect_x, 1e-6);
  bool vtk_off = false;
  for (vtkIdType n = 0; n < fe->GetNumberOfPoints(); ++n)
    vtk_off |= std::abs(fe->GetPoint(n)[0] - expect_x) > 1e-3;
  EXPECT_TRUE(vtk_off) << "vtkFlyingEdges3D got uint32 right: the VTK bug this test documents is gone";
}

TEST(VtkFleetFlyingEdges3D, ArrayComponentIsHonoured) {
  // vtkFlyingEdges3D 9.1 ignores ArrayComponent in 3D; the exact reference is the same filter on
  // the chosen component extracted into its own array.
  fleet::data_gen::field_params p;
  p.kind = fleet::data_gen::field_kind::tangle;
  p.dims = {24, 25, 26};
  const auto vol = fleet::data_gen::make_field(p);
  auto single = to_image(vol);
  vtkDataArray* src = single->GetPointData()->GetScalars();
  vtkNew<vtkImageData> multi;
  multi->CopyStructure(single);
  vtkNew<vtkFloatArray> three;
  three->SetName("three");
  three->SetNumberOfComponents(3);
  three->SetNumberOfTuples(src->GetNumberOfTuples());
  for (vtkIdType n = 0; n < src->GetNumberOfTuples(); ++n) {
    three->SetComponent(n, 0, -100.0);
    three->SetComponent(n, 1, 100.0);
    three->SetComponent(n, 2, src->GetComponent(n, 0));
  }
  multi->GetPointData()->SetScalars(three);
  double range[2];
  src->GetRange(range);
  const double iso = 0.5 * (range[0] + range[1]);
  vtkNew<vtkFleetFlyingEdges3D> f;
  f->SetInputData(multi);
  f->SetValue(0, iso);
  f->SetArrayComponent(2);
  f->Update();
  auto ref = run<vtkFlyingEdges3D>(single, {iso});
  expect_same_surface(single, f->GetOutput(), ref, 1e-5, "component 2");
  EXPECT_EQ(f->GetOutput()->GetNumberOfPoints(), ref->GetNumberOfPoints());
}

// --- The filter's API and VTK idiom ----------------------------------------------------------

TEST(VtkFleetFlyingEdges3D, IsAVtkFlyingEdges3DWithTheSameDefaults) {
  vtkNew<vtkFleetFlyingEdges3D> ours;
  vtkNew<vtkFlyingEdges3D> ref;
  vtkFlyingEdges3D* base = vtkFlyingEdges3D::SafeDownCast(ours.GetPointer());
  ASSERT_NE(base, nullptr);
  EXPECT_TRUE(ours->IsA("vtkFlyingEdges3D"));
  EXPECT_EQ(base->GetComputeNormals(), ref->GetComputeNormals());
  EXPECT_EQ(base->GetComputeGradients(), ref->GetComputeGradients());
  EXPECT_EQ(base->GetComputeScalars(), ref->GetComputeScalars());
  EXPECT_EQ(base->GetInterpolateAttributes(), ref->GetInterpolateAttributes());
  EXPECT_EQ(base->GetArrayComponent(), ref->GetArrayComponent());
  EXPECT_EQ(base->GetNumberOfContours(), ref->GetNumberOfContours());
  base->GenerateValues(3, 0.0, 1.0);
  EXPECT_EQ(base->GetNumberOfContours(), 3);
  EXPECT_DOUBLE_EQ(base->GetValue(1), 0.5);
  double vals[3];
  base->GetValues(vals);
  EXPECT_DOUBLE_EQ(vals[2], 1.0);
  EXPECT_EQ(ours->GetNumberOfThreads(), 0);
  EXPECT_STREQ(ours->GetBackend(), "");
}

TEST(VtkFleetFlyingEdges3D, OutputUses32BitConnectivityAndSeveralValues) {
  fleet::data_gen::field_params p;
  p.dims = {40, 40, 40};
  auto img = to_image(fleet::data_gen::make_field(p));
  auto ours = run<vtkFleetFlyingEdges3D>(img, {5.0, 9.0, 12.0});
  auto ref = run<vtkFlyingEdges3D>(img, {5.0, 9.0, 12.0});
  EXPECT_FALSE(ours->GetPolys()->IsStorage64Bit());
  expect_same_surface(img, ours, ref, 1e-5, "three values");
}

TEST(VtkFleetFlyingEdges3D, SetInputArrayToProcessPicksANonActiveArray) {
  fleet::data_gen::field_params p;
  p.dims = {20, 21, 22};
  auto img = to_image(fleet::data_gen::make_field(p));
  vtkNew<vtkDoubleArray> other;
  other->SetName("other");
  other->SetNumberOfTuples(img->GetNumberOfPoints());
  for (vtkIdType n = 0; n < img->GetNumberOfPoints(); ++n)
    other->SetValue(n, -img->GetPointData()->GetScalars()->GetComponent(n, 0));
  img->GetPointData()->AddArray(other);
  vtkNew<vtkFleetFlyingEdges3D> a;
  vtkNew<vtkFlyingEdges3D> b;
  for (vtkFlyingEdges3D* f : {static_cast<vtkFlyingEdges3D*>(a.GetPointer()), static_cast<vtkFlyingEdges3D*>(b.GetPointer())}) {
    f->SetInputData(img);
    f->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "other");
    f->SetValue(0, -6.0);
    f->Update();
  }
  ASSERT_GT(b->GetOutput()->GetNumberOfPoints(), 0);
  expect_same_surface(img, a->GetOutput(), b->GetOutput(), 1e-5, "array 'other'");
}

/// The distance field of a 48^3 sphere (data_gen's default field), for re-execution tests.
vtkSmartPointer<vtkImageData> sphere_image_48() {
  fleet::data_gen::field_params p;
  p.dims = {48, 48, 48};
  return to_image(fleet::data_gen::make_field(p));
}

/// A filter on @p img at iso value @p v, executed once.
vtkSmartPointer<vtkFleetFlyingEdges3D> executed_filter(vtkImageData* img, double v) {
  auto f = vtkSmartPointer<vtkFleetFlyingEdges3D>::New();
  f->SetInputData(img);
  f->SetValue(0, v);
  f->Update();
  return f;
}

TEST(VtkFleetFlyingEdges3D, ReExecutionReusesOutputBuffers) {
  auto img = sphere_image_48();
  auto f = executed_filter(img, 12.0);
  const void* pts = f->GetOutput()->GetPoints()->GetData()->GetVoidPointer(0);
  const void* conn = f->GetOutput()->GetPolys()->GetConnectivityArray()->GetVoidPointer(0);
  const vtkIdType n_big = f->GetOutput()->GetNumberOfPoints();
  f->SetValue(0, 10.0);  // a smaller sphere: fits in the same memory
  f->Update();
  EXPECT_LT(f->GetOutput()->GetNumberOfPoints(), n_big);
  EXPECT_EQ(f->GetOutput()->GetPoints()->GetData()->GetVoidPointer(0), pts);
  EXPECT_EQ(f->GetOutput()->GetPolys()->GetConnectivityArray()->GetVoidPointer(0), conn);
  auto ref = run<vtkFlyingEdges3D>(img, {10.0});
  expect_same_surface(img, f->GetOutput(), ref, 1e-5, "after reuse");
  // An array someone else still holds is never overwritten.
  vtkSmartPointer<vtkDataArray> kept = f->GetOutput()->GetPoints()->GetData();
  std::vector<float> before(static_cast<const float*>(kept->GetVoidPointer(0)),
                            static_cast<const float*>(kept->GetVoidPointer(0)) + 3 * kept->GetNumberOfTuples());
  f->SetValue(0, 8.0);
  f->Update();
  EXPECT_NE(f->GetOutput()->GetPoints()->GetData(), kept.GetPointer());
  EXPECT_EQ(0, std::memcmp(before.data(), kept->GetVoidPointer(0), before.size() * sizeof(float)));
}

TEST(VtkFleetFlyingEdges3D, ReExecutionOnALargerSurfaceGrowsTheSameArrays) {
  auto img = sphere_image_48();
  auto f = executed_filter(img, 6.0);
  const vtkIdType n_small = f->GetOutput()->GetNumberOfPoints();
  // Weak pointers: a new array could be allocated where a freed one stood.
  vtkWeakPointer<vtkDataArray> pts = f->GetOutput()->GetPoints()->GetData();
  vtkWeakPointer<vtkDataArray> conn = f->GetOutput()->GetPolys()->GetConnectivityArray();
  f->SetValue(0, 16.0);  // about seven times the points: past the arrays' room
  f->Update();
  ASSERT_GT(f->GetOutput()->GetNumberOfPoints(), 4 * n_small);
  // The same arrays, grown (their blocks keep the pages they had), not new ones.
  ASSERT_NE(pts.GetPointer(), nullptr);
  ASSERT_NE(conn.GetPointer(), nullptr);
  EXPECT_EQ(f->GetOutput()->GetPoints()->GetData(), pts.GetPointer());
  EXPECT_EQ(f->GetOutput()->GetPolys()->GetConnectivityArray(), conn.GetPointer());
  auto ref = run<vtkFlyingEdges3D>(img, {16.0});
  expect_same_surface(img, f->GetOutput(), ref, 1e-5, "after growing");
  f->SetValue(0, 6.0);  // and back: fits
  f->Update();
  expect_same_surface(img, f->GetOutput(), run<vtkFlyingEdges3D>(img, {6.0}), 1e-5, "after shrinking");
}

TEST(VtkFleetFlyingEdges3D, BackendsAndThreadsGiveIdenticalOutput) {
  fleet::data_gen::field_params p;
  p.kind = fleet::data_gen::field_kind::gyroid;
  p.dims = {50, 45, 40};
  auto img = to_image(fleet::data_gen::make_field(p));
  vtkNew<vtkFleetFlyingEdges3D> ref;
  ref->SetInputData(img);
  ref->SetValue(0, 0.2);
  ref->ComputeGradientsOn();
  ref->SetBackend("sequential");
  ref->Update();
  for (const char* b : {"sequential", "openmp", "tbb"})
    for (int threads : {1, 2, 4}) {
      vtkNew<vtkFleetFlyingEdges3D> f;
      f->SetInputData(img);
      f->SetValue(0, 0.2);
      f->ComputeGradientsOn();
      f->SetBackend(b);
      f->SetNumberOfThreads(threads);
      f->Update();
      vtkPolyData* x = f->GetOutput();
      vtkPolyData* y = ref->GetOutput();
      ASSERT_EQ(x->GetNumberOfPoints(), y->GetNumberOfPoints());
      EXPECT_EQ(0, std::memcmp(x->GetPoints()->GetData()->GetVoidPointer(0),
                               y->GetPoints()->GetData()->GetVoidPointer(0),
                               sizeof(float) * 3 * y->GetNumberOfPoints())) << b << threads;
      EXPECT_EQ(0, std::memcmp(x->GetPointData()->GetNormals()->GetVoidPointer(0),
                               y->GetPointData()->GetNormals()->GetVoidPointer(0),
                               sizeof(float) * 3 * y->GetNumberOfPoints())) << b << threads;
      EXPECT_EQ(0, std::memcmp(x->GetPolys()->GetConnectivityArray()->GetVoidPointer(0),
                               y->GetPolys()->GetConnectivityArray()->GetVoidPointer(0),
                               sizeof(std::int32_t) * 3 * y->GetNumberOfCells())) << b << threads;
    }
}

TEST(VtkFleetFlyingEdges3D, BadImagesGiveClearErrorsOrEmptyOutput) {
  auto image_with = [](int nx, int ny, int nz, vtkIdType tuples) {
    auto img = vtkSmartPointer<vtkImageData>::New();
    img->SetDimensions(nx, ny, nz);
    vtkNew<vtkFloatArray> a;
    a->SetName("s");
    a->SetNumberOfTuples(tuples);
    for (vtkIdType n = 0; n < tuples; ++n) a->SetValue(n, float(n % 7));
    img->GetPointData()->SetScalars(a);
    return img;
  };
  auto run_on = [](vtkImageData* img, int& errors, std::string& last) {
    vtkNew<vtkFleetFlyingEdges3D> f;
    error_catcher c(f);
    f->SetInputData(img);
    f->SetValue(0, 3.5);
    const int ok = f->GetExecutive()->Update();
    errors = c.errors;
    last = c.last;
    EXPECT_EQ(f->GetOutput()->GetNumberOfPoints(), 0);
    return ok;
  };
  int errors = 0;
  std::string last;
  // An array shorter than the extent: refused, never read past its end.
  EXPECT_EQ(run_on(image_with(6, 6, 6, 100), errors, last), 0);
  EXPECT_NE(last.find("tuples"), std::string::npos) << last;
  // (1x1x1 and single slices: tests/vtk/test_vtk_filter2d.cpp.)
  // Non-finite spacing, zero spacing, a singular direction matrix.
  {
    auto img = image_with(5, 5, 5, 125);
    img->SetSpacing(1.0, std::numeric_limits<double>::quiet_NaN(), 1.0);
    EXPECT_EQ(run_on(img, errors, last), 0);
    EXPECT_NE(last.find("spacing"), std::string::npos) << last;
    img->SetSpacing(1.0, 0.0, 1.0);
    EXPECT_EQ(run_on(img, errors, last), 0);
    EXPECT_NE(last.find("spacing"), std::string::npos) << last;
  }
  {
    auto img = image_with(5, 5, 5, 125);
    const double singular[9] = {1, 0, 0, 1, 0, 0, 0, 0, 1};
    img->SetDirectionMatrix(singular);
    EXPECT_EQ(run_on(img, errors, last), 0);
    EXPECT_NE(last.find("singular"), std::string::npos) << last;
  }
  // An empty image (a zero-length axis): an empty output, no error.
  {
    vtkNew<vtkImageData> empty;
    empty->SetExtent(0, -1, 0, 4, 0, 4);
    vtkNew<vtkFloatArray> a;
    a->SetName("s");
    empty->GetPointData()->SetScalars(a);
    EXPECT_EQ(run_on(empty, errors, last), 1);
    EXPECT_EQ(errors, 0);
  }
}

TEST(VtkFleetFlyingEdges3D, ProgressEventsAndAbort) {
  fleet::data_gen::field_params p;
  p.dims = {40, 40, 40};
  auto img = to_image(fleet::data_gen::make_field(p));
  struct watcher {
    std::vector<double> progress;
    bool abort_at_second = false;
  } w;
  vtkNew<vtkCallbackCommand> cb;
  cb->SetClientData(&w);
  cb->SetCallback([](vtkObject* caller, unsigned long, void* self, void* data) {
    auto* me = static_cast<watcher*>(self);
    me->progress.push_back(*static_cast<double*>(data));
    if (me->abort_at_second && me->progress.size() == 2)
      static_cast<vtkAlgorithm*>(caller)->AbortExecuteOn();
  });
  vtkNew<vtkFleetFlyingEdges3D> f;
  f->SetInputData(img);
  f->SetValue(0, 10.0);
  f->AddObserver(vtkCommand::ProgressEvent, cb);
  f->Update();
  ASSERT_GT(f->GetOutput()->GetNumberOfPoints(), 0);
  ASSERT_GE(w.progress.size(), 3u);
  EXPECT_DOUBLE_EQ(w.progress.back(), 1.0);
  // Aborting from the observer: the request succeeds with an empty output and no error.
  w.progress.clear();
  w.abort_at_second = true;
  error_catcher errors(f);
  f->SetValue(0, 11.0);
  EXPECT_EQ(f->GetExecutive()->Update(), 1);
  EXPECT_EQ(f->GetOutput()->GetNumberOfPoints(), 0);
  EXPECT_EQ(errors.errors, 0);
}

TEST(VtkFleetFlyingEdges3D, ErrorsFailTheRequestWithAMessage) {
  fleet::data_gen::field_params p;
  p.dims = {10, 10, 10};
  auto img = to_image(fleet::data_gen::make_field(p));
  auto expect_error = [](vtkFleetFlyingEdges3D* f, const char* what, const char* needle) {
    error_catcher c(f);
    const int ok = f->GetExecutive()->Update();
    EXPECT_EQ(ok, 0) << what;
    EXPECT_GE(c.errors, 1) << what;
    EXPECT_NE(c.last.find(needle), std::string::npos) << what << ": " << c.last;
    EXPECT_EQ(f->GetOutput()->GetNumberOfPoints(), 0) << what;
  };
  {  // no scalars
    vtkNew<vtkImageData> empty;
    empty->SetDimensions(5, 5, 5);
    vtkNew<vtkFleetFlyingEdges3D> f;
    f->SetInputData(empty);
    f->SetValue(0, 1);
    expect_error(f, "no scalars", "no scalar array");
  }
  {  // component out of range
    vtkNew<vtkFleetFlyingEdges3D> f;
    f->SetInputData(img);
    f->SetValue(0, 1);
    f->SetArrayComponent(3);
    expect_error(f, "component", "out of range");
  }
  {  // unsupported type
    vtkNew<vtkImageData> bits;
    bits->SetDimensions(4, 4, 4);
    vtkNew<vtkBitArray> b;
    b->SetName("bits");
    b->SetNumberOfTuples(64);
    bits->GetPointData()->SetScalars(b);
    vtkNew<vtkFleetFlyingEdges3D> f;
    f->SetInputData(bits);
    f->SetValue(0, 0.5);
    expect_error(f, "bit array", "unsupported type");
  }
  {  // unknown backend: refused at once, the setting is unchanged
    vtkNew<vtkFleetFlyingEdges3D> f;
    error_catcher c(f);
    f->SetBackend("cuda");
    EXPECT_EQ(c.errors, 1);
    EXPECT_NE(c.last.find("available"), std::string::npos) << c.last;
    EXPECT_STREQ(f->GetBackend(), "");
  }
  {  // "default" (ParaView's menu entry) is the process-wide default, as "" is
    vtkNew<vtkFleetFlyingEdges3D> f;
    error_catcher c(f);
    f->SetBackend("sequential");
    f->SetBackend("default");
    EXPECT_EQ(c.errors, 0);
    EXPECT_STREQ(f->GetBackend(), "");
  }
}

}  // namespace
