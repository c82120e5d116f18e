// vtkFleetFlyingEdges2D, and single slices through vtkFleetFlyingEdges3D, against VTK's own
// filters: vtkMarchingSquares (all 16 square cases, synthetic images, MRI slices: the same
// directed segments) and vtkFlyingEdges2D (synthetic images, slices of a real MRI volume along
// each axis, every scalar type: the same segments), and vtkContourFilter for the 3D filter's
// slices. Where VTK 9.1 is wrong the test says so and builds an exact reference from VTK's own
// output instead: vtkFlyingEdges2D puts XZ and YZ images' points in the XY plane, wraps around
// on unsigned differences, and turns one segment of square case 9 against the others (so its
// output is compared without direction; vtkMarchingSquares checks the direction);
// vtkMarchingSquares misplaces contours when the extent does not start at 0 (it gets the image
// re-based to extent 0 at the same place in the world).
#include <gtest/gtest.h>

#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkCommand.h>
#include <vtkContourFilter.h>
#include <vtkDataArray.h>
#include <vtkExecutive.h>
#include <vtkExtractVOI.h>
#include <vtkFlyingEdges2D.h>
#include <vtkFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkIdList.h>
#include <vtkImageCast.h>
#include <vtkImageData.h>
#include <vtkMarchingSquares.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <cmath>
#include <string>

#include "fleet/data_gen.h"
#include "fleet/vtk/vtkFleetFlyingEdges2D.h"
#include "fleet/vtk/vtkFleetFlyingEdges3D.h"
#include "support/line_compare.h"
#include "support/vtk_filter_checks.h"
#include "support/vtk_image.h"

namespace {

using fleet::test::compare_segments;
using fleet::test::error_catcher;
using fleet::test::plain_lines;
using fleet::test::to_image;

plain_lines to_lines(vtkPolyData* pd) {
  plain_lines out;
  out.points.resize(static_cast<std::size_t>(pd->GetNumberOfPoints()));
  for (vtkIdType i = 0; i < pd->GetNumberOfPoints(); ++i) pd->GetPoint(i, out.points[i].data());
  auto it = vtk::TakeSmartPointer(pd->GetLines()->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell()) {
    vtkIdList* ids = it->GetCurrentCell();
    // vtkMarchingSquares may emit polylines; split them into segments.
    for (vtkIdType k = 0; k + 1 < ids->GetNumberOfIds(); ++k)
      out.segments.push_back({ids->GetId(k), ids->GetId(k + 1)});
  }
  return out;
}

template <class Filter>
vtkSmartPointer<vtkPolyData> run(vtkImageData* img, std::initializer_list<double> values,
                                 bool scalars = true) {
  vtkNew<Filter> f;
  f->SetInputData(img);
  int n = 0;
  for (double v : values) f->SetValue(n++, v);
  if constexpr (!std::is_same_v<Filter, vtkMarchingSquares>) f->SetComputeScalars(scalars);
  f->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(f->GetOutput());
  return out;
}

/// The axis along which @p img is one sample thick.
int normal_of(vtkImageData* img) {
  int d[3];
  img->GetDimensions(d);
  return d[0] == 1 ? 0 : d[1] == 1 ? 1 : 2;
}

/// vtkFlyingEdges2D's output with its points put where they belong. VTK 9.1 walks an XZ or YZ
/// image's samples in the right order, but places every point as if the image spanned x and y:
/// at origin + spacing * index with x's and y's origin and spacing, and z's origin. This recovers
/// the index coordinates (a, b) from that and places them on the image's own axes.
plain_lines vtk_fe2d_reference(vtkImageData* img, std::initializer_list<double> values) {
  plain_lines l = to_lines(run<vtkFlyingEdges2D>(img, values));
  const int n = normal_of(img);
  if (n == 2) return l;
  const int a = n == 0 ? 1 : 0, b = 2;
  const double* o = img->GetOrigin();
  const double* h = img->GetSpacing();
  int ext[6];
  img->GetExtent(ext);
  for (auto& p : l.points) {
    const double qa = (p[0] - o[0]) / h[0], qb = (p[1] - o[1]) / h[1];
    p[a] = o[a] + qa * h[a];
    p[b] = o[b] + qb * h[b];
    p[n] = o[n] + ext[2 * n] * h[n];
  }
  return l;
}

/// vtkMarchingSquares's output. VTK 9.1's vtkMarchingSquares misplaces (and miscounts) the
/// contours of an image whose extent does not start at 0; the same image re-based to extent 0,
/// with its origin moved by extent * spacing, lies at the same place in the world and is
/// contoured right.
plain_lines vtk_ms_reference(vtkImageData* img, std::initializer_list<double> values) {
  int ext[6];
  img->GetExtent(ext);
  double o[3];
  img->GetOrigin(o);
  const double* h = img->GetSpacing();
  vtkNew<vtkImageData> based;
  based->ShallowCopy(img);
  based->SetExtent(0, ext[1] - ext[0], 0, ext[3] - ext[2], 0, ext[5] - ext[4]);
  based->SetOrigin(o[0] + ext[0] * h[0], o[1] + ext[2] * h[1], o[2] + ext[4] * h[2]);
  return to_lines(run<vtkMarchingSquares>(based, values));
}

void expect_same_lines(const plain_lines& ours, const plain_lines& ref, bool directed,
                       const std::string& what, double tol = 1e-4) {
  EXPECT_EQ(ours.segments.size(), ref.segments.size()) << what;
  const auto d = compare_segments(ours, ref, tol, directed);
  EXPECT_TRUE(d.same()) << what << ": " << d.only_in_a << " only ours, " << d.only_in_b
                        << " only VTK's; " << d.first;
}

vtkSmartPointer<vtkImageData> square_case(int c, int normal) {
  auto img = vtkSmartPointer<vtkImageData>::New();
  int d[3] = {2, 2, 2};
  d[normal] = 1;
  img->SetDimensions(d);
  img->SetOrigin(10, 20, 30);
  img->SetSpacing(0.5, 2.0, 1.5);
  vtkNew<vtkFloatArray> s;
  s->SetName("s");
  s->SetNumberOfTuples(4);
  for (int v = 0; v < 4; ++v) s->SetValue(v, ((c >> v) & 1) ? 1.0f : 0.0f);
  img->GetPointData()->SetScalars(s);
  return img;
}

vtkSmartPointer<vtkImageData> field_image(fleet::data_gen::field_kind kind,
                                          std::array<std::int64_t, 3> dims,
                                          fleet::scalar_type type = fleet::scalar_type::float32) {
  fleet::data_gen::field_params p;
  p.kind = kind;
  p.dims = dims;
  p.type = type;
  p.spacing = {0.5, 0.75, 1.25};
  p.origin = {-3, 2, 7};
  p.periods = 3;
  return to_image(fleet::data_gen::make_field(p));
}

// --- The 16 cases --------------------------------------------------------------------------------

TEST(VtkFleetFlyingEdges2D, All16SquareCasesGiveVtkMarchingSquaresSegmentsOnEveryPlane) {
  for (int normal = 0; normal < 3; ++normal)
    for (int c = 0; c < 16; ++c) {
      auto img = square_case(c, normal);
      const plain_lines ours = to_lines(run<vtkFleetFlyingEdges2D>(img, {0.5}));
      const std::string what = "case " + std::to_string(c) + " normal " + std::to_string(normal);
      // vtkMarchingSquares places points right on every plane and orients every segment as
      // Fleet does (inside on the left): compared directed.
      expect_same_lines(ours, vtk_ms_reference(img, {0.5}), true, what + " MS");
      // vtkFlyingEdges2D 9.1 has the same segments, but turns the second segment of case 9
      // (the one around corner 3) the other way: compared undirected.
      expect_same_lines(ours, vtk_fe2d_reference(img, {0.5}), false, what + " FE2D");
    }
}

// --- vtkFlyingEdges2D on synthetic images --------------------------------------------------------

TEST(VtkFleetFlyingEdges2D, SyntheticImagesGiveVtkFlyingEdges2DSegmentsAndArrays) {
  using fleet::data_gen::field_kind;
  for (field_kind kind : {field_kind::sphere, field_kind::gyroid, field_kind::wavelet,
                          field_kind::noise, field_kind::marschner_lobb})
    for (int normal = 0; normal < 3; ++normal) {
      std::array<std::int64_t, 3> dims{157, 131, 97};
      dims[normal] = 1;
      auto img = field_image(kind, dims);
      double range[2];
      img->GetPointData()->GetScalars()->GetRange(range);
      const double v0 = range[0] + 0.3 * (range[1] - range[0]);
      const double v1 = range[0] + 0.55 * (range[1] - range[0]);
      auto ours = run<vtkFleetFlyingEdges2D>(img, {v0, v1});
      const std::string what = std::string(fleet::data_gen::field_kind_name(kind)) + " normal " +
                               std::to_string(normal);
      ASSERT_GT(ours->GetNumberOfLines(), 50) << what;
      auto vtk = run<vtkFlyingEdges2D>(img, {v0, v1});
      EXPECT_EQ(ours->GetNumberOfPoints(), vtk->GetNumberOfPoints()) << what;
      expect_same_lines(to_lines(ours), vtk_fe2d_reference(img, {v0, v1}), false, what);
      expect_same_lines(to_lines(ours), vtk_ms_reference(img, {v0, v1}), true,
                        what + " (marching squares)");
      // The same output arrays: the input scalars' name and type, as the active scalars.
      vtkDataArray* s = ours->GetPointData()->GetScalars();
      vtkDataArray* vs = vtk->GetPointData()->GetScalars();
      ASSERT_TRUE(s && vs) << what;
      EXPECT_STREQ(s->GetName(), vs->GetName());
      EXPECT_EQ(s->GetDataType(), vs->GetDataType());
      EXPECT_EQ(ours->GetPointData()->GetNumberOfArrays(), vtk->GetPointData()->GetNumberOfArrays());
      EXPECT_EQ(ours->GetPoints()->GetDataType(), VTK_FLOAT);
      EXPECT_EQ(ours->GetNumberOfPolys(), 0);
    }
}

TEST(VtkFleetFlyingEdges2D, EveryScalarTypeGivesTheSegmentsOfVtkOnAFloatCopy) {
  // vtkFlyingEdges2D 9.1 takes s1 - s0 in the input type, so unsigned images whose values fall
  // along an edge get wrapped crossings. Its output on a float copy of the same (small integer)
  // values is exact, and is the reference for every type.
  auto img = field_image(fleet::data_gen::field_kind::sphere, {120, 1, 90});
  vtkNew<vtkImageCast> to_float;
  to_float->SetInputData(img);
  to_float->SetOutputScalarTypeToFloat();
  for (int type : {VTK_SIGNED_CHAR, VTK_UNSIGNED_CHAR, VTK_SHORT, VTK_UNSIGNED_SHORT, VTK_INT,
                   VTK_UNSIGNED_INT, VTK_LONG_LONG, VTK_UNSIGNED_LONG_LONG, VTK_FLOAT, VTK_DOUBLE}) {
    vtkNew<vtkImageCast> cast;
    cast->SetInputData(img);
    cast->SetOutputScalarType(type);
    cast->Update();
    vtkNew<vtkImageCast> back;
    back->SetInputData(cast->GetOutput());
    back->SetOutputScalarTypeToFloat();
    back->Update();
    auto ours = run<vtkFleetFlyingEdges2D>(cast->GetOutput(), {20.5, 11.0});
    ASSERT_GT(ours->GetNumberOfLines(), 20) << type;
    EXPECT_EQ(ours->GetPointData()->GetScalars()->GetDataType(), type);
    expect_same_lines(to_lines(ours), vtk_fe2d_reference(back->GetOutput(), {20.5, 11.0}), false,
                      "type " + std::to_string(type));
  }
}

// --- A real MRI volume, sliced along each axis ---------------------------------------------------

TEST(VtkFleetFlyingEdges2D, RealMriSlicesAlongEachAxisGiveVtkSegments) {
  const auto reader = fleet::test::read_mri_volume();
  if (!reader) GTEST_SKIP() << "no MRI volume (install insighttoolkit5-examples)";
  int ext[6];
  reader->GetOutput()->GetExtent(ext);
  for (int normal = 0; normal < 3; ++normal)
    for (double frac : {0.35, 0.5, 0.7}) {
      int voi[6] = {ext[0], ext[1], ext[2], ext[3], ext[4], ext[5]};
      const int at = ext[2 * normal] + int(frac * (ext[2 * normal + 1] - ext[2 * normal]));
      voi[2 * normal] = voi[2 * normal + 1] = at;
      vtkNew<vtkExtractVOI> slice;
      slice->SetInputConnection(reader->GetOutputPort());
      slice->SetVOI(voi);
      slice->Update();
      vtkImageData* img = slice->GetOutput();
      const std::string what = "normal " + std::to_string(normal) + " at " + std::to_string(at);
      for (double iso : {40.5, 100.5, 151.5}) {
        auto ours = run<vtkFleetFlyingEdges2D>(img, {iso});
        ASSERT_GT(ours->GetNumberOfLines(), 10) << what << " iso " << iso;
        expect_same_lines(to_lines(ours), vtk_fe2d_reference(img, {iso}), false,
                          what + " iso " + std::to_string(iso));
        // And directed against vtkMarchingSquares, which needs no fixing on any plane.
        expect_same_lines(to_lines(ours), vtk_ms_reference(img, {iso}), true,
                          what + " (marching squares) iso " + std::to_string(iso));
      }
    }
}

// --- Single slices through vtkFleetFlyingEdges3D -------------------------------------------------

TEST(VtkFleetFlyingEdges3D, SingleSliceGivesItsContourLinesAsVtkContourFilterDoes) {
  // A smooth image with no ambiguous pixel at the values used (checked below): there the
  // contour filter (which joins inside corners across a saddle) and Flying Edges (which
  // separates them) cannot differ.
  for (int normal = 0; normal < 3; ++normal) {
    std::array<std::int64_t, 3> dims{90, 70, 50};
    dims[normal] = 1;
    auto img = field_image(fleet::data_gen::field_kind::sphere, dims);
    const double iso = 12.0;
    vtkNew<vtkFleetFlyingEdges3D> f;
    f->SetInputData(img);
    f->SetValue(0, iso);
    error_catcher c(f);
    f->Update();
    EXPECT_EQ(c.errors, 0) << c.last;
    vtkPolyData* ours = f->GetOutput();
    ASSERT_GT(ours->GetNumberOfLines(), 50);
    EXPECT_EQ(ours->GetNumberOfPolys(), 0);
    EXPECT_NE(ours->GetPointData()->GetScalars(), nullptr);
    auto cf = run<vtkContourFilter>(img, {iso});
    expect_same_lines(to_lines(ours), to_lines(cf), false, "normal " + std::to_string(normal));
    // And exactly what the 2D filter gives.
    auto two = run<vtkFleetFlyingEdges2D>(img, {iso});
    expect_same_lines(to_lines(ours), to_lines(two), true, "2D, normal " + std::to_string(normal),
                      0.0);
    // vtkFlyingEdges3D 9.1 itself fails on a slice (no output).
    auto vtk3d = vtkSmartPointer<vtkPolyData>::New();
    {
      vtkNew<vtkFlyingEdges3D> g;
      g->SetInputData(img);
      g->SetValue(0, iso);
      error_catcher quiet(g);
      g->Update();
      vtk3d->DeepCopy(g->GetOutput());
    }
    EXPECT_EQ(vtk3d->GetNumberOfCells(), 0);
  }
}

TEST(VtkFleetFlyingEdges3D, ImagesWithoutCellsGiveAnEmptyOutputAndAWarning) {
  for (auto dims : {std::array<int, 3>{1, 1, 1}, std::array<int, 3>{7, 1, 1},
                    std::array<int, 3>{1, 1, 9}}) {
    vtkNew<vtkImageData> img;
    img->SetDimensions(dims.data());
    vtkNew<vtkFloatArray> s;
    s->SetNumberOfTuples(dims[0] * dims[1] * dims[2]);
    for (vtkIdType n = 0; n < s->GetNumberOfTuples(); ++n) s->SetValue(n, float(n));
    img->GetPointData()->SetScalars(s);
    vtkNew<vtkFleetFlyingEdges3D> f;
    error_catcher c(f);
    f->SetInputData(img);
    f->SetValue(0, 0.5);
    EXPECT_EQ(f->GetExecutive()->Update(), 1);
    EXPECT_EQ(c.errors, 0);
    EXPECT_EQ(c.warnings, 1);
    EXPECT_NE(c.last_warning.find("no cells"), std::string::npos) << c.last_warning;
    EXPECT_EQ(f->GetOutput()->GetNumberOfPoints(), 0);
  }
}

// --- API, options, errors --------------------------------------------------------------------------

TEST(VtkFleetFlyingEdges2D, IsADropInVtkFlyingEdges2D) {
  vtkNew<vtkFleetFlyingEdges2D> ours;
  vtkNew<vtkFlyingEdges2D> vtk;
  EXPECT_TRUE(vtkFlyingEdges2D::SafeDownCast(ours.GetPointer()) != nullptr);
  EXPECT_EQ(ours->GetComputeScalars(), vtk->GetComputeScalars());
  EXPECT_EQ(ours->GetArrayComponent(), vtk->GetArrayComponent());
  EXPECT_EQ(ours->GetNumberOfContours(), vtk->GetNumberOfContours());
  ours->GenerateValues(5, 0.0, 1.0);
  EXPECT_EQ(ours->GetNumberOfContours(), 5);
  EXPECT_DOUBLE_EQ(ours->GetValue(4), 1.0);
  EXPECT_STREQ(ours->GetBackend(), "");
  EXPECT_EQ(ours->GetNumberOfThreads(), 0);
  EXPECT_TRUE(ours->GetReuseBuffers());
  std::ostringstream os;
  ours->Print(os);
  EXPECT_NE(os.str().find("Backend"), std::string::npos);
}

TEST(VtkFleetFlyingEdges2D, ComputeScalarsOffAndComponentSelection) {
  auto img = field_image(fleet::data_gen::field_kind::sphere, {80, 60, 1});
  auto off = run<vtkFleetFlyingEdges2D>(img, {10.0}, false);
  EXPECT_EQ(off->GetPointData()->GetNumberOfArrays(), 0);
  // A two-component array whose component 1 is the field: ArrayComponent 1 gives its contours.
  vtkDataArray* s = img->GetPointData()->GetScalars();
  vtkNew<vtkFloatArray> two;
  two->SetName("two");
  two->SetNumberOfComponents(2);
  two->SetNumberOfTuples(s->GetNumberOfTuples());
  for (vtkIdType n = 0; n < s->GetNumberOfTuples(); ++n) {
    two->SetComponent(n, 0, 0.0);
    two->SetComponent(n, 1, s->GetComponent(n, 0));
  }
  vtkNew<vtkImageData> img2;
  img2->CopyStructure(img);
  img2->GetPointData()->SetScalars(two);
  vtkNew<vtkFleetFlyingEdges2D> f;
  f->SetInputData(img2);
  f->SetValue(0, 10.0);
  f->SetArrayComponent(1);
  f->Update();
  expect_same_lines(to_lines(f->GetOutput()), to_lines(run<vtkFleetFlyingEdges2D>(img, {10.0})),
                    true, "component 1", 0.0);
  f->SetArrayComponent(2);
  error_catcher c(f);
  f->Update();
  EXPECT_EQ(c.errors, 1);
  EXPECT_EQ(f->GetOutput()->GetNumberOfPoints(), 0);
}

TEST(VtkFleetFlyingEdges2D, BackendsAndThreadsGiveIdenticalOutput) {
  auto img = field_image(fleet::data_gen::field_kind::gyroid, {301, 257, 1});
  auto ref = run<vtkFleetFlyingEdges2D>(img, {0.2});
  for (const char* b : {"sequential", "openmp", "tbb"})
    for (int threads : {1, 2, 3}) {
      vtkNew<vtkFleetFlyingEdges2D> f;
      f->SetInputData(img);
      f->SetValue(0, 0.2);
      f->SetBackend(b);
      if (std::string(f->GetBackend()) != b) continue;  // not compiled in
      f->SetNumberOfThreads(threads);
      f->Update();
      expect_same_lines(to_lines(f->GetOutput()), to_lines(ref), true,
                        std::string(b) + " x" + std::to_string(threads), 0.0);
      EXPECT_EQ(f->GetOutput()->GetNumberOfPoints(), ref->GetNumberOfPoints());
    }
}

TEST(VtkFleetFlyingEdges2D, ReExecutionReusesOutputArrays) {
  auto img = field_image(fleet::data_gen::field_kind::sphere, {200, 200, 1});
  vtkNew<vtkFleetFlyingEdges2D> f;
  f->SetInputData(img);
  f->SetValue(0, 30.0);
  f->Update();
  void* first = f->GetOutput()->GetPoints()->GetVoidPointer(0);
  f->SetValue(0, 29.0);  // a slightly smaller contour: fits in the same arrays
  f->Update();
  EXPECT_EQ(f->GetOutput()->GetPoints()->GetVoidPointer(0), first);
  expect_same_lines(to_lines(f->GetOutput()), vtk_fe2d_reference(img, {29.0}), false, "reused");
}

TEST(VtkFleetFlyingEdges2D, BadInputIsAnErrorAndAnEmptyOutput) {
  {  // a 3D volume
    auto img = field_image(fleet::data_gen::field_kind::sphere, {10, 10, 10});
    vtkNew<vtkFleetFlyingEdges2D> f;
    error_catcher c(f);
    f->SetInputData(img);
    f->SetValue(0, 2.0);
    EXPECT_EQ(f->GetExecutive()->Update(), 0);
    EXPECT_EQ(c.errors, 1);
    EXPECT_NE(c.last.find("one sample thick"), std::string::npos) << c.last;
    EXPECT_EQ(f->GetOutput()->GetNumberOfPoints(), 0);
  }
  {  // no scalars
    vtkNew<vtkImageData> img;
    img->SetDimensions(5, 5, 1);
    vtkNew<vtkFleetFlyingEdges2D> f;
    error_catcher c(f);
    f->SetInputData(img);
    f->SetValue(0, 2.0);
    EXPECT_EQ(f->GetExecutive()->Update(), 0);
    EXPECT_NE(c.last.find("no scalar array"), std::string::npos) << c.last;
  }
  {  // unknown backend: refused, setting unchanged
    vtkNew<vtkFleetFlyingEdges2D> f;
    error_catcher c(f);
    f->SetBackend("cuda");
    EXPECT_EQ(c.errors, 1);
    EXPECT_STREQ(f->GetBackend(), "");
  }
}

TEST(VtkFleetFlyingEdges2D, ProgressEventsAndAbort) {
  auto img = field_image(fleet::data_gen::field_kind::sphere, {300, 200, 1});
  vtkNew<vtkFleetFlyingEdges2D> f;
  f->SetInputData(img);
  f->SetValue(0, 20.0);
  f->SetValue(1, 30.0);
  int events = 0;
  vtkNew<vtkCallbackCommand> cb;
  cb->SetClientData(&events);
  cb->SetCallback([](vtkObject* o, unsigned long, void* n, void*) {
    ++*static_cast<int*>(n);
    if (*static_cast<int*>(n) == 2) static_cast<vtkAlgorithm*>(o)->AbortExecuteOn();
  });
  f->AddObserver(vtkCommand::ProgressEvent, cb);
  f->Update();
  EXPECT_GE(events, 2);
  EXPECT_EQ(f->GetOutput()->GetNumberOfPoints(), 0);  // aborted: empty
  f->RemoveAllObservers();
  f->AbortExecuteOff();
  f->Modified();
  f->Update();
  EXPECT_GT(f->GetOutput()->GetNumberOfLines(), 100);
}

}  // namespace
