// VTK's own Flying Edges regression tests, their pipelines run with Fleet's classes in place of
// VTK's and compared with VTK's filters on the same input: Filters/Core/Testing/Cxx/
// TestFlyingEdges.cxx, Filters/Core/Testing/Python/TestFlyingEdges3D.py, TestFlyingEdges2D.py,
// TestFlyingEdges2D2.py, TestFlyingEdges3DWithInterpolation.py, TestFlyingEdgesExtents.py,
// TestFlyingEdges3DThinSlice.py, TestFlyingEdges2DThinPixel.py and TestContourCases.py. VTK
// checks them against baseline images; here the outputs are compared: counts, points, oriented
// triangle sets against VTK's Flying Edges (polygon outlines against Synchronized Templates,
// which triangulates its own way), every array and its range. The
// data files they read (headsq/quarter, fullhead15.png) are replaced by generated volumes of the
// same type, size and spacing.
#include <gtest/gtest.h>

#include <vtkCellArray.h>
#include <vtkCylinder.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFlyingEdges2D.h>
#include <vtkFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkGradientFilter.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkImageReslice.h>
#include <vtkIntArray.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPlane.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataNormals.h>
#include <vtkRTAnalyticSource.h>
#include <vtkSampleFunction.h>
#include <vtkSampleImplicitFunctionFilter.h>
#include <vtkSmartPointer.h>
#include <vtkSphere.h>
#include <vtkSynchronizedTemplates2D.h>
#include <vtkSynchronizedTemplates3D.h>
#include <vtkTrivialProducer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnsignedShortArray.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "fleet/data_gen.h"
#include "fleet/vtk/vtkFleetFlyingEdges2D.h"
#include "fleet/vtk/vtkFleetFlyingEdges3D.h"
#include "support/line_compare.h"
#include "support/mesh_compare.h"
#include "support/triangle_compare.h"
#include "support/vtk_filter_checks.h"
#include "support/vtk_image.h"
#include "support/vtk_mesh.h"
#include "support/vtk_sequential.h"

namespace {

// VTK's reference filters run serially: TSan cannot follow VTK's TBB threads (Debian's VTK and
// libtbb are not instrumented), and would report their reads of Fleet's output as races.
[[maybe_unused]] const bool kVtkSequential =
    [] { return setenv("VTK_SMP_BACKEND_IN_USE", "Sequential", 1) == 0; }();

using fleet::test::compare_segments;
using fleet::test::compare_surfaces;
using fleet::test::error_catcher;
using fleet::test::plain_lines;
using fleet::test::to_image;
using fleet::test::to_plain;
using fleet::test::transform_of;

/// A filter's settings, applied alike to Fleet's class and VTK's.
using configure = std::function<void(vtkAlgorithm*)>;

/// Runs @p f on @p input after @p setup; a deep copy of the output, and no error reported.
vtkSmartPointer<vtkPolyData> run(vtkAlgorithm* f, vtkAlgorithmOutput* input, const configure& setup) {
  error_catcher errors(f);
  f->SetInputConnection(input);
  setup(f);
  f->Update();
  EXPECT_EQ(errors.errors, 0) << f->GetClassName() << ": " << errors.last;
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(vtkPolyData::SafeDownCast(f->GetOutputDataObject(0)));
  return out;
}

/// Every point array of @p ours is in @p ref under the same name, type and width, with the same
/// range (per component, and of the magnitude), and the other way round; so are the bounds.
void expect_same_arrays_and_ranges(vtkPolyData* ours, vtkPolyData* ref, const std::string& what) {
  vtkPointData* a = ours->GetPointData();
  vtkPointData* b = ref->GetPointData();
  ASSERT_EQ(a->GetNumberOfArrays(), b->GetNumberOfArrays()) << what;
  for (int n = 0; n < b->GetNumberOfArrays(); ++n) {
    vtkDataArray* rb = b->GetArray(n);
    ASSERT_NE(rb, nullptr) << what;
    const std::string name = rb->GetName() ? rb->GetName() : "";
    vtkDataArray* ra = name.empty() ? a->GetArray(n) : a->GetArray(name.c_str());
    ASSERT_NE(ra, nullptr) << what << ": no array " << name;
    EXPECT_EQ(ra->GetDataType(), rb->GetDataType()) << what << ": " << name;
    ASSERT_EQ(ra->GetNumberOfComponents(), rb->GetNumberOfComponents()) << what << ": " << name;
    EXPECT_EQ(ra->GetNumberOfTuples(), rb->GetNumberOfTuples()) << what << ": " << name;
    const int nc = rb->GetNumberOfComponents();
    for (int c = nc > 1 ? -1 : 0; c < nc; ++c) {
      double x[2], y[2];
      ra->GetRange(x, c);
      rb->GetRange(y, c);
      const double tol = 1e-5 * std::max({1.0, std::abs(y[0]), std::abs(y[1])});
      EXPECT_NEAR(x[0], y[0], tol) << what << ": " << name << " component " << c << " minimum";
      EXPECT_NEAR(x[1], y[1], tol) << what << ": " << name << " component " << c << " maximum";
    }
  }
  EXPECT_EQ(a->GetScalars() != nullptr, b->GetScalars() != nullptr) << what;
  EXPECT_EQ(a->GetNormals() != nullptr, b->GetNormals() != nullptr) << what;
  double ba[6], bb[6];
  ours->GetBounds(ba);
  ref->GetBounds(bb);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(ba[i], bb[i], 1e-4) << what << ": bounds " << i;
}

/// The 3D comparison: the same point and triangle counts, the same points and polygon outlines
/// in every cell, the same oriented triangles, the same normals, gradients, scalars and
/// interpolated arrays, the same ranges.
void expect_same_surface(vtkImageData* img, vtkPolyData* ours, vtkPolyData* ref,
                         const std::string& what, const char* scalars = nullptr) {
  EXPECT_EQ(ours->GetNumberOfPoints(), ref->GetNumberOfPoints()) << what;
  EXPECT_EQ(ours->GetNumberOfPolys(), ref->GetNumberOfPolys()) << what;
  expect_same_arrays_and_ranges(ours, ref, what);
  if (ref->GetNumberOfPolys() == 0) return;
  const auto d = compare_surfaces(to_plain(ours, scalars), to_plain(ref, scalars), transform_of(img));
  EXPECT_TRUE(d.same_surface()) << what << ": " << d.first_problem << " (unmatched points "
                                << d.unmatched_points << ", cells differing "
                                << d.cells_differing << " of " << d.cells_compared << ")";
  const auto t = fleet::test::compare_triangles(to_plain(ours), to_plain(ref), transform_of(img));
  EXPECT_TRUE(t.same()) << what << ": " << t.only_a << " triangles only Fleet's, " << t.only_b
                        << " only VTK's of " << t.kept_b << "; " << t.example;
  EXPECT_LE(d.max_normal_diff, 1e-4) << what;
  EXPECT_LE(d.max_gradient_diff, 1e-4) << what;
  EXPECT_LE(d.max_scalar_diff, 1e-5) << what;
  EXPECT_LE(d.max_array_diff, 1e-4) << what;
}

plain_lines lines_of(vtkPolyData* pd) {
  plain_lines out;
  out.points.resize(static_cast<std::size_t>(pd->GetNumberOfPoints()));
  for (vtkIdType i = 0; i < pd->GetNumberOfPoints(); ++i) pd->GetPoint(i, out.points[i].data());
  vtkNew<vtkIdList> ids;
  vtkCellArray* lines = pd->GetLines();
  for (vtkIdType c = 0; c < lines->GetNumberOfCells(); ++c) {
    lines->GetCellAtId(c, ids);
    for (vtkIdType k = 0; k + 1 < ids->GetNumberOfIds(); ++k)
      out.segments.push_back({ids->GetId(k), ids->GetId(k + 1)});
  }
  return out;
}

/// The 2D comparison: the same points and segments (up to order and direction), the same arrays.
void expect_same_lines(vtkPolyData* ours, vtkPolyData* ref, const std::string& what) {
  EXPECT_EQ(ours->GetNumberOfPoints(), ref->GetNumberOfPoints()) << what;
  EXPECT_EQ(ours->GetNumberOfLines(), ref->GetNumberOfLines()) << what;
  expect_same_arrays_and_ranges(ours, ref, what);
  const auto d = compare_segments(lines_of(ours), lines_of(ref), 1e-4, false);
  EXPECT_TRUE(d.same()) << what << ": " << d.only_in_a << " only ours, " << d.only_in_b
                        << " only VTK's; " << d.first;
}

template <class F>
configure as(std::function<void(F*)> f) {
  return [f](vtkAlgorithm* a) { f(F::SafeDownCast(a)); };
}

// --- TestFlyingEdges.cxx -------------------------------------------------------------------------

TEST(VtkRegressions, TestFlyingEdgesWaveletSixValuesAllArrays) {
  FLEET_SKIP_LARGE_VTK_COMPARISON_UNDER_TSAN();
  vtkNew<vtkRTAnalyticSource> wavelet;
  wavelet->SetWholeExtent(-63, 64, -63, 64, -63, 64);
  wavelet->SetCenter(0.0, 0.0, 0.0);
  wavelet->Update();
  const auto setup = as<vtkFlyingEdges3D>([](vtkFlyingEdges3D* f) {
    f->GenerateValues(6, 128.0, 225.0);
    f->ComputeNormalsOn();
    f->ComputeGradientsOn();
    f->ComputeScalarsOn();
    f->SetArrayComponent(0);
  });
  vtkNew<vtkFleetFlyingEdges3D> ours;
  vtkNew<vtkFlyingEdges3D> ref;
  auto a = run(ours, wavelet->GetOutputPort(), setup);
  auto b = run(ref, wavelet->GetOutputPort(), setup);
  EXPECT_GT(b->GetNumberOfPolys(), 100000);
  expect_same_surface(wavelet->GetOutput(), a, b, "wavelet 128^3, 6 values", "RTData");
  // The test's mapper colours by the scalars over (128, 225): the six values are all there.
  double r[2];
  a->GetPointData()->GetScalars()->GetRange(r);
  EXPECT_NEAR(r[0], 128.0, 1e-4);
  EXPECT_NEAR(r[1], 225.0, 1e-4);
}

// --- TestFlyingEdges3D.py ------------------------------------------------------------------------

TEST(VtkRegressions, TestFlyingEdges3DSampledSphereAgainstFlyingEdgesAndSynchronizedTemplates) {
  FLEET_SKIP_LARGE_VTK_COMPARISON_UNDER_TSAN();
  vtkNew<vtkSphere> sphere;
  sphere->SetCenter(0.0, 0.0, 0.0);
  sphere->SetRadius(0.25);
  vtkNew<vtkSampleFunction> sample;
  sample->SetImplicitFunction(sphere);
  sample->SetModelBounds(-0.5, 0.5, -0.5, 0.5, -0.5, 0.5);
  sample->SetSampleDimensions(200, 200, 200);
  sample->Update();
  const auto setup = as<vtkFlyingEdges3D>([](vtkFlyingEdges3D* f) {
    f->GenerateValues(3, -0.11, 0.11);
    f->ComputeNormalsOn();
    f->ComputeGradientsOff();
  });
  vtkNew<vtkFleetFlyingEdges3D> ours;
  vtkNew<vtkFlyingEdges3D> ref;
  auto a = run(ours, sample->GetOutputPort(), setup);
  auto b = run(ref, sample->GetOutputPort(), setup);
  expect_same_surface(sample->GetOutput(), a, b, "sampled sphere 200^3, 3 values");
  // The test's second filter: synchronized templates, the same surfaces by another algorithm.
  vtkNew<vtkSynchronizedTemplates3D> st;
  auto c = run(st, sample->GetOutputPort(), [](vtkAlgorithm* f) {
    vtkSynchronizedTemplates3D::SafeDownCast(f)->GenerateValues(3, -0.11, 0.11);
  });
  EXPECT_EQ(a->GetNumberOfPolys(), c->GetNumberOfPolys());
  EXPECT_EQ(a->GetNumberOfPoints(), c->GetNumberOfPoints());
  const auto d = compare_surfaces(to_plain(a), to_plain(c), transform_of(sample->GetOutput()));
  EXPECT_TRUE(d.same_surface()) << "against vtkSynchronizedTemplates3D: " << d.first_problem;
}

TEST(VtkRegressions, TestFlyingEdges3DIntegerSpike) {
  // The script's hand-made image: 6 x 5 x 8 ints, all 0 but one sample of 250, contoured at 200.
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(6, 5, 8);
  vtkNew<vtkIntArray> s;
  s->SetNumberOfTuples(6 * 5 * 8);
  s->Fill(0);
  s->SetValue(222, 250);
  img->GetPointData()->SetScalars(s);
  const auto setup = as<vtkFlyingEdges3D>([](vtkFlyingEdges3D* f) {
    f->SetValue(0, 200.0);
    f->ComputeNormalsOn();
  });
  vtkNew<vtkFleetFlyingEdges3D> ours;
  vtkNew<vtkFlyingEdges3D> ref;
  vtkNew<vtkTrivialProducer> p;
  p->SetOutput(img);
  auto a = run(ours, p->GetOutputPort(), setup);
  auto b = run(ref, p->GetOutputPort(), setup);
  // Sample 222 is (0, 2, 7): on the image's boundary, so only part of the surface around it.
  EXPECT_GT(b->GetNumberOfPolys(), 0);
  expect_same_surface(img, a, b, "integer spike");
}

TEST(VtkRegressions, TestFlyingEdges3DHeadsqSizedVolume) {
  FLEET_SKIP_LARGE_VTK_COMPARISON_UNDER_TSAN();
  // The script's commented-out input, headsq/quarter: 64 x 64 x 93 uint16 (15 bits), spacing
  // 3.2, 3.2, 1.5, contoured at GenerateValues(12, 500, 1150). A generated volume of that type,
  // size and spacing, its values spread over 0 .. 2000.
  fleet::data_gen::field_params fp;
  fp.kind = fleet::data_gen::field_kind::sphere;
  fp.dims = {64, 64, 93};
  fp.type = fleet::scalar_type::float64;
  fp.spacing = {3.2, 3.2, 1.5};
  auto src = to_image(fleet::data_gen::make_field(fp));
  vtkDataArray* d = src->GetPointData()->GetScalars();
  double r[2];
  d->GetRange(r);
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->CopyStructure(src);
  vtkNew<vtkUnsignedShortArray> u;
  u->SetName("ImageFile");
  u->SetNumberOfTuples(d->GetNumberOfTuples());
  for (vtkIdType i = 0; i < d->GetNumberOfTuples(); ++i)
    u->SetValue(i, static_cast<unsigned short>(2000.0 * (d->GetComponent(i, 0) - r[0]) / (r[1] - r[0])));
  img->GetPointData()->SetScalars(u);
  const auto setup = as<vtkFlyingEdges3D>([](vtkFlyingEdges3D* f) {
    f->GenerateValues(12, 500, 1150);
    f->ComputeNormalsOn();
    f->ComputeScalarsOn();
  });
  vtkNew<vtkTrivialProducer> p;
  p->SetOutput(img);
  vtkNew<vtkFleetFlyingEdges3D> ours;
  vtkNew<vtkFlyingEdges3D> ref;
  auto a = run(ours, p->GetOutputPort(), setup);
  auto b = run(ref, p->GetOutputPort(), setup);
  EXPECT_GT(b->GetNumberOfPolys(), 1000);
  expect_same_surface(img, a, b, "headsq-sized uint16, 12 values", "ImageFile");
}

// --- TestFlyingEdges3DWithInterpolation.py -------------------------------------------------------

TEST(VtkRegressions, TestFlyingEdges3DWithInterpolationOfImplicitAttributes) {
  vtkNew<vtkSphere> sphere;
  sphere->SetRadius(0.25);
  vtkNew<vtkSampleFunction> sample;
  sample->SetImplicitFunction(sphere);
  sample->SetModelBounds(-0.5, 0.5, -0.5, 0.5, -0.5, 0.5);
  sample->SetSampleDimensions(100, 100, 100);
  vtkNew<vtkCylinder> cyl;
  cyl->SetRadius(0.1);
  cyl->SetAxis(1, 1, 1);
  vtkNew<vtkSampleImplicitFunctionFilter> attr;
  attr->SetInputConnection(sample->GetOutputPort());
  attr->SetImplicitFunction(cyl);
  attr->ComputeGradientsOn();
  attr->Update();
  const auto setup = as<vtkFlyingEdges3D>([](vtkFlyingEdges3D* f) {
    f->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "scalars");
    f->SetValue(0, 0.25);
    f->ComputeNormalsOn();
    f->ComputeGradientsOn();
    f->ComputeScalarsOn();
    f->InterpolateAttributesOn();
  });
  vtkNew<vtkFleetFlyingEdges3D> ours;
  vtkNew<vtkFlyingEdges3D> ref;
  auto a = run(ours, attr->GetOutputPort(), setup);
  auto b = run(ref, attr->GetOutputPort(), setup);
  for (const char* name : {"Implicit scalars", "Implicit gradients"})
    EXPECT_NE(a->GetPointData()->GetArray(name), nullptr) << name;
  expect_same_surface(vtkImageData::SafeDownCast(attr->GetOutput()), a, b,
                      "sphere with interpolated implicit attributes", "scalars");
}

// --- TestFlyingEdgesExtents.py -------------------------------------------------------------------

TEST(VtkRegressions, TestFlyingEdgesExtentsNegativeExtentsPlanesAndReslicedSlice) {
  // Negative extents: the wavelet's default whole extent, -10 .. 10.
  vtkNew<vtkRTAnalyticSource> source;
  source->Update();
  const auto at = [](double v) {
    return as<vtkFlyingEdges3D>([v](vtkFlyingEdges3D* f) { f->SetValue(0, v); });
  };
  vtkNew<vtkFleetFlyingEdges3D> ours;
  vtkNew<vtkFlyingEdges3D> ref;
  expect_same_surface(source->GetOutput(), run(ours, source->GetOutputPort(), at(150)),
                      run(ref, source->GetOutputPort(), at(150)), "wavelet, negative extents");

  // A contour that cuts no x-edge: the plane y = 0 sampled 100^3 (float).
  vtkNew<vtkPlane> plane;
  plane->SetOrigin(0, 0, 0);
  plane->SetNormal(0, 1, 0);
  vtkNew<vtkSampleFunction> sample;
  sample->SetImplicitFunction(plane);
  sample->SetModelBounds(-10, 10, -10, 10, -10, 10);
  sample->SetSampleDimensions(100, 100, 100);
  sample->SetOutputScalarTypeToFloat();
  sample->Update();
  vtkNew<vtkFleetFlyingEdges3D> ours2;
  vtkNew<vtkFlyingEdges3D> ref2;
  auto a = run(ours2, sample->GetOutputPort(), at(0.0));
  auto b = run(ref2, sample->GetOutputPort(), at(0.0));
  EXPECT_EQ(b->GetNumberOfPolys(), 2 * 99 * 99);
  expect_same_surface(sample->GetOutput(), a, b, "plane y = 0, no x-edge cut");

  // The axial slice of that volume through vtkImageReslice, contoured by the 2D filter.
  vtkNew<vtkMatrix4x4> axial;
  axial->Identity();
  vtkNew<vtkImageReslice> reslice;
  reslice->SetInputConnection(sample->GetOutputPort());
  reslice->SetOutputDimensionality(2);
  reslice->SetResliceAxes(axial);
  reslice->SetInterpolationModeToLinear();
  const auto at2 = as<vtkFlyingEdges2D>([](vtkFlyingEdges2D* f) { f->SetValue(0, 0.0); });
  vtkNew<vtkFleetFlyingEdges2D> ours3;
  vtkNew<vtkFlyingEdges2D> ref3;
  auto c = run(ours3, reslice->GetOutputPort(), at2);
  auto e = run(ref3, reslice->GetOutputPort(), at2);
  EXPECT_EQ(e->GetNumberOfLines(), 99);
  expect_same_lines(c, e, "resliced axial slice");
}

// --- TestFlyingEdges3DThinSlice.py, TestFlyingEdges2DThinPixel.py --------------------------------

TEST(VtkRegressions, ThinSliceAndThinPixel) {
  // One voxel, -1 below and +1 above: one quad (two triangles) at z = 0.5.
  auto voxel = vtkSmartPointer<vtkImageData>::New();
  voxel->SetDimensions(2, 2, 2);
  voxel->AllocateScalars(VTK_FLOAT, 1);
  for (int i = 0; i < 8; ++i) voxel->GetPointData()->GetScalars()->SetTuple1(i, i < 4 ? -1.0 : 1.0);
  const auto setup = as<vtkFlyingEdges3D>([](vtkFlyingEdges3D* f) {
    f->SetValue(0, 0.0);
    f->ComputeNormalsOff();
    f->ComputeGradientsOff();
    f->ComputeScalarsOn();
    f->InterpolateAttributesOff();
  });
  vtkNew<vtkTrivialProducer> p;
  p->SetOutput(voxel);
  vtkNew<vtkFleetFlyingEdges3D> ours;
  vtkNew<vtkFlyingEdges3D> ref;
  auto a = run(ours, p->GetOutputPort(), setup);
  auto b = run(ref, p->GetOutputPort(), setup);
  EXPECT_EQ(b->GetNumberOfPolys(), 2);
  expect_same_surface(voxel, a, b, "thin slice");

  // One pixel, -1 on the first row and +1 on the second: one segment at y = 0.5.
  auto pixel = vtkSmartPointer<vtkImageData>::New();
  pixel->SetDimensions(2, 2, 1);
  pixel->AllocateScalars(VTK_FLOAT, 1);
  for (int i = 0; i < 4; ++i) pixel->GetPointData()->GetScalars()->SetTuple1(i, i < 2 ? -1.0 : 1.0);
  vtkNew<vtkTrivialProducer> q;
  q->SetOutput(pixel);
  const auto at0 = as<vtkFlyingEdges2D>([](vtkFlyingEdges2D* f) { f->SetValue(0, 0.0); });
  vtkNew<vtkFleetFlyingEdges2D> ours2;
  vtkNew<vtkFlyingEdges2D> ref2;
  auto c = run(ours2, q->GetOutputPort(), at0);
  auto e = run(ref2, q->GetOutputPort(), at0);
  EXPECT_EQ(e->GetNumberOfLines(), 1);
  expect_same_lines(c, e, "thin pixel");
}

// --- TestFlyingEdges2D.py, TestFlyingEdges2D2.py -------------------------------------------------

TEST(VtkRegressions, TestFlyingEdges2DLargeSparseImage) {
  // 4000 x 6000 unsigned chars, all 0 but six samples of 100. The script's value, 750, is above
  // every sample: no lines, and no error. At 50, a small loop around each spike.
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(4000, 6000, 1);
  vtkNew<vtkUnsignedCharArray> s;
  s->SetNumberOfTuples(4000 * 6000);
  s->Fill(0);
  for (vtkIdType i : {9, 17, 18, 36, 42, 1000000}) s->SetValue(i, 100);
  img->GetPointData()->SetScalars(s);
  vtkNew<vtkTrivialProducer> p;
  p->SetOutput(img);
  for (double v : {750.0, 50.0}) {
    const auto at = as<vtkFlyingEdges2D>([v](vtkFlyingEdges2D* f) { f->SetValue(0, v); });
    vtkNew<vtkFleetFlyingEdges2D> ours;
    vtkNew<vtkFlyingEdges2D> ref;
    auto a = run(ours, p->GetOutputPort(), at);
    auto b = run(ref, p->GetOutputPort(), at);
    expect_same_lines(a, b, "sparse image at " + std::to_string(v));
    // The script's second filter.
    vtkNew<vtkSynchronizedTemplates2D> st;
    auto c = run(st, p->GetOutputPort(), [v](vtkAlgorithm* f) {
      vtkSynchronizedTemplates2D::SafeDownCast(f)->SetValue(0, v);
    });
    EXPECT_EQ(a->GetNumberOfLines(), c->GetNumberOfLines()) << v;
    if (v > 100) {
      EXPECT_EQ(a->GetNumberOfLines(), 0);
    }
  }
}

TEST(VtkRegressions, TestFlyingEdges2D2TwelveValuesOverTheRange) {
  // fullhead15.png: a 256 x 256 16-bit slice, GenerateValues(12, its range), so that the first
  // and last values equal samples. A slice of the MRI volume where one is installed, else a
  // generated one, as unsigned shorts of spacing 1.
  vtkSmartPointer<vtkImageData> img;
  if (auto reader = fleet::test::read_mri_volume()) {
    vtkNew<vtkImageReslice> slice;
    slice->SetInputConnection(reader->GetOutputPort());
    slice->SetOutputDimensionality(2);
    slice->SetOutputScalarType(VTK_UNSIGNED_SHORT);
    slice->SetOutputSpacing(1, 1, 1);
    slice->SetOutputExtent(0, 255, 0, 255, 0, 0);
    slice->SetInterpolationModeToNearestNeighbor();
    slice->Update();
    img = slice->GetOutput();
  } else {
    fleet::data_gen::field_params fp;
    fp.kind = fleet::data_gen::field_kind::noise;
    fp.dims = {256, 256, 1};
    fp.type = fleet::scalar_type::uint16;
    img = to_image(fleet::data_gen::make_field(fp));
  }
  double range[2];
  img->GetPointData()->GetScalars()->GetRange(range);
  ASSERT_LT(range[0], range[1]);
  vtkNew<vtkTrivialProducer> p;
  p->SetOutput(img);
  const auto setup = as<vtkFlyingEdges2D>(
      [range](vtkFlyingEdges2D* f) { f->GenerateValues(12, range[0], range[1]); });
  vtkNew<vtkFleetFlyingEdges2D> ours;
  vtkNew<vtkFlyingEdges2D> ref;
  auto a = run(ours, p->GetOutputPort(), setup);
  auto b = run(ref, p->GetOutputPort(), setup);
  EXPECT_GT(b->GetNumberOfLines(), 100);
  expect_same_lines(a, b, "16-bit slice, 12 values");
}

// --- TestContourCases.py -------------------------------------------------------------------------

/// The signs of dot(gradient, triangle-orientation normal) at the contour's points for hexahedron
/// case @p c, contoured by @p f: +1 when all are positive, -1 when all are negative, 0 when mixed
/// (an inconsistently oriented case), 2 when the case has no surface.
int orientation_sign(vtkAlgorithm* f, int c) {
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(2, 2, 2);
  vtkNew<vtkDoubleArray> s;
  s->SetName("scalar");
  s->SetNumberOfTuples(8);
  for (int v = 0; v < 8; ++v) s->SetValue(v, (c >> v) & 1);
  img->GetPointData()->SetScalars(s);
  vtkNew<vtkGradientFilter> grad;
  grad->SetInputData(img);
  grad->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "scalar");
  grad->SetResultArrayName("grad");
  auto out = run(f, grad->GetOutputPort(), as<vtkFlyingEdges3D>([](vtkFlyingEdges3D* fe) {
                   fe->SetValue(0, 0.5);
                   fe->ComputeNormalsOff();
                   fe->InterpolateAttributesOn();  // carries "grad" to the contour's points
                 }));
  if (out->GetNumberOfPoints() == 0) return 2;
  vtkNew<vtkPolyDataNormals> normals;
  normals->SetInputData(out);
  normals->ConsistencyOff();
  normals->FlipNormalsOff();
  normals->SplittingOff();
  normals->Update();
  vtkPolyData* n = normals->GetOutput();
  vtkDataArray* g = n->GetPointData()->GetArray("grad");
  vtkDataArray* nn = n->GetPointData()->GetNormals();
  if (!g || !nn) return 3;
  int pos = 0, neg = 0;
  for (vtkIdType i = 0; i < n->GetNumberOfPoints(); ++i) {
    double a[3], b[3];
    g->GetTuple(i, a);
    nn->GetTuple(i, b);
    const double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    pos += d > 0;
    neg += d < 0;
  }
  return neg == 0 ? 1 : pos == 0 ? -1 : 0;
}

TEST(VtkRegressions, TestContourCasesEveryVoxelCaseIsOrientedAsVtkOrientsIt) {
  // The hexahedron part of the test (tetrahedra, wedges and pyramids are not image cells): every
  // case's triangles face one way against the interpolated gradient, the way vtkFlyingEdges3D's
  // face in that case.
  vtkNew<vtkFleetFlyingEdges3D> ours;
  vtkNew<vtkFlyingEdges3D> ref;
  int inconsistent = 0;
  for (int c = 1; c < 255; ++c) {
    const int a = orientation_sign(ours, c);
    const int b = orientation_sign(ref, c);
    EXPECT_NE(a, 0) << "case " << c << " is not consistently oriented";
    EXPECT_EQ(a, b) << "case " << c;
    inconsistent += a == 0;
  }
  EXPECT_EQ(inconsistent, 0);
}

}  // namespace
