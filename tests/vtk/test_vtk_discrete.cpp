// vtkFleetDiscreteFlyingEdges3D against vtkDiscreteFlyingEdges3D, both run through a VTK
// pipeline on the same label maps: the same oriented triangles, the same (point, normal,
// gradient, label) tuples as multisets, the same arrays and defaults; GenerateValues; errors,
// abort, determinism over backends and threads, and InterpolateAttributes' values.
#include <gtest/gtest.h>
#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkDiscreteFlyingEdges3D.h>
#include <vtkDoubleArray.h>
#include <vtkExecutive.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkShortArray.h>
#include <vtkSmartPointer.h>
#include <vtkTrivialProducer.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <string>
#include <vector>

#include "fleet/data_gen.h"
#include "fleet/vtk/vtkFleetDiscreteFlyingEdges3D.h"
#include "support/mesh_compare.h"
#include "support/triangle_compare.h"
#include "support/vtk_filter_checks.h"
#include "support/vtk_image.h"
#include "support/vtk_mesh.h"
#include "support/vtk_sequential.h"

namespace {

using fleet::test::error_catcher;
using fleet::test::plain_mesh;

/// A seeded Voronoi label map (labels 1..cells) as a vtkImageData, placed off the origin.
vtkSmartPointer<vtkImageData> label_image(std::array<std::int64_t, 3> dims, int cells,
                                          fleet::scalar_type type = fleet::scalar_type::uint16) {
  auto img = fleet::test::to_image(fleet::data_gen::make_voronoi_labels(dims, cells, 7, type));
  img->SetSpacing(0.5, 1.0, 1.5);
  img->SetOrigin(-3, 2, 1);
  return img;
}

/// (x, y, z, normal, gradient, scalar) of every point, sorted.
std::vector<std::array<double, 10>> point_tuples(const plain_mesh& m) {
  std::vector<std::array<double, 10>> out(m.points.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    auto& t = out[i];
    t.fill(0);
    for (int c = 0; c < 3; ++c) t[c] = m.points[i][c];
    if (!m.normals.empty())
      for (int c = 0; c < 3; ++c) t[3 + c] = m.normals[i][c];
    if (!m.gradients.empty())
      for (int c = 0; c < 3; ++c) t[6 + c] = m.gradients[i][c];
    if (!m.scalars.empty()) t[9] = m.scalars[i];
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// @p ours and @p vtk: the same oriented triangles and the same point tuples (to float
/// rounding), and the same point arrays.
void expect_same_output(vtkPolyData* ours, vtkPolyData* vtk, vtkImageData* img,
                        const std::string& what) {
  ASSERT_EQ(ours->GetNumberOfPoints(), vtk->GetNumberOfPoints()) << what;
  ASSERT_EQ(ours->GetNumberOfCells(), vtk->GetNumberOfCells()) << what;
  ASSERT_GT(vtk->GetNumberOfCells(), 0) << what;
  const plain_mesh a = fleet::test::to_plain(ours, "scalars");
  const plain_mesh b = fleet::test::to_plain(vtk, "scalars");
  const auto d = fleet::test::compare_triangles(a, b, fleet::test::transform_of(img));
  EXPECT_TRUE(d.same()) << what << ": " << d.example;
  const auto ta = point_tuples(a), tb = point_tuples(b);
  ASSERT_EQ(ta.size(), tb.size());
  std::size_t bad = 0;
  for (std::size_t i = 0; i < ta.size(); ++i)
    for (int c = 0; c < 10; ++c)
      if (std::abs(ta[i][c] - tb[i][c]) > 1e-5 * (1 + std::abs(tb[i][c]))) {
        ++bad;
        break;
      }
  EXPECT_EQ(bad, 0u) << what << ": points, normals, gradients or labels differ";
  vtkPointData* pa = ours->GetPointData();
  vtkPointData* pb = vtk->GetPointData();
  ASSERT_EQ(pa->GetNumberOfArrays(), pb->GetNumberOfArrays()) << what;
  for (int n = 0; n < pb->GetNumberOfArrays(); ++n) {
    vtkDataArray* y = pb->GetArray(n);
    vtkDataArray* x = pa->GetArray(y->GetName());
    ASSERT_NE(x, nullptr) << what << ": no array " << y->GetName();
    EXPECT_EQ(x->GetDataType(), y->GetDataType()) << what << ": " << y->GetName();
    EXPECT_EQ(x->GetNumberOfComponents(), y->GetNumberOfComponents()) << what;
  }
  EXPECT_EQ(ours->GetPoints()->GetDataType(), vtk->GetPoints()->GetDataType());
  EXPECT_EQ(pa->GetNormals() != nullptr, pb->GetNormals() != nullptr) << what;
  EXPECT_EQ(pa->GetScalars() != nullptr, pb->GetScalars() != nullptr) << what;
}

template <class Filter>
vtkSmartPointer<Filter> make_filter(vtkTrivialProducer* source) {
  auto f = vtkSmartPointer<Filter>::New();
  f->SetInputConnection(source->GetOutputPort());
  return f;
}

}  // namespace

TEST(VtkFleetDiscreteFlyingEdges3D, IsAVtkDiscreteFlyingEdges3DWithTheSameDefaults) {
  vtkNew<vtkFleetDiscreteFlyingEdges3D> ours;
  vtkNew<vtkDiscreteFlyingEdges3D> vtk;
  vtkDiscreteFlyingEdges3D* base = ours;
  EXPECT_TRUE(ours->IsA("vtkDiscreteFlyingEdges3D"));
  EXPECT_EQ(base->GetComputeNormals(), vtk->GetComputeNormals());
  EXPECT_EQ(base->GetComputeGradients(), vtk->GetComputeGradients());
  EXPECT_EQ(base->GetComputeScalars(), vtk->GetComputeScalars());
  EXPECT_EQ(base->GetInterpolateAttributes(), vtk->GetInterpolateAttributes());
  EXPECT_EQ(base->GetArrayComponent(), vtk->GetArrayComponent());
  EXPECT_EQ(base->GetNumberOfContours(), vtk->GetNumberOfContours());
  EXPECT_STREQ(ours->GetBackend(), "");
  EXPECT_EQ(ours->GetNumberOfThreads(), 0);
  EXPECT_TRUE(ours->GetReuseBuffers());
}

TEST(VtkFleetDiscreteFlyingEdges3D, ManyLabelsGiveVtkDiscreteFlyingEdges3DOutput) {
  vtkNew<vtkTrivialProducer> source;
  auto img = label_image({33, 29, 25}, 40);
  source->SetOutput(img);
  auto ours = make_filter<vtkFleetDiscreteFlyingEdges3D>(source);
  auto vtk = make_filter<vtkDiscreteFlyingEdges3D>(source);
  // Labels in no particular order, one absent (41) and the background (0) too.
  const std::vector<double> labels{17, 3, 41, 0, 25, 1, 40, 9, 12, 33, 2, 8};
  for (std::size_t n = 0; n < labels.size(); ++n) {
    ours->SetValue(int(n), labels[n]);
    vtk->SetValue(int(n), labels[n]);
  }
  for (int arrays = 0; arrays < 4; ++arrays) {
    // normals+scalars (the default), + gradients, nothing, scalars only
    const bool normals = arrays < 2, gradients = arrays == 1, scalars = arrays != 2;
    for (vtkDiscreteFlyingEdges3D* f : {static_cast<vtkDiscreteFlyingEdges3D*>(ours), vtk.Get()}) {
      f->SetComputeNormals(normals);
      f->SetComputeGradients(gradients);
      f->SetComputeScalars(scalars);
      f->Update();
    }
    expect_same_output(ours->GetOutput(), vtk->GetOutput(), img,
                       "arrays case " + std::to_string(arrays));
  }
  // A new input through the pipeline: both re-execute.
  auto img2 = label_image({20, 31, 22}, 15, fleet::scalar_type::int32);
  source->SetOutput(img2);
  ours->Update();
  vtk->Update();
  expect_same_output(ours->GetOutput(), vtk->GetOutput(), img2, "int32 input");
}

TEST(VtkFleetDiscreteFlyingEdges3D, GenerateValuesGivesEveryLabel) {
  vtkNew<vtkTrivialProducer> source;
  auto img = label_image({24, 26, 28}, 20, fleet::scalar_type::uint8);
  source->SetOutput(img);
  auto ours = make_filter<vtkFleetDiscreteFlyingEdges3D>(source);
  auto vtk = make_filter<vtkDiscreteFlyingEdges3D>(source);
  ours->GenerateValues(20, 1, 20);
  vtk->GenerateValues(20, 1, 20);
  ours->Update();
  vtk->Update();
  EXPECT_EQ(ours->GetNumberOfContours(), 20);
  expect_same_output(ours->GetOutput(), vtk->GetOutput(), img, "GenerateValues(20, 1, 20)");
  // Every label's points carry its value: all 20 appear.
  vtkDataArray* s = ours->GetOutput()->GetPointData()->GetScalars();
  ASSERT_NE(s, nullptr);
  std::vector<bool> seen(21, false);
  for (vtkIdType i = 0; i < s->GetNumberOfTuples(); ++i) seen[std::size_t(s->GetComponent(i, 0))] = true;
  EXPECT_EQ(std::count(seen.begin() + 1, seen.end(), true), 20);
}

TEST(VtkFleetDiscreteFlyingEdges3D, BackendsAndThreadsGiveIdenticalOutput) {
  auto img = label_image({41, 37, 30}, 60);
  vtkNew<vtkFleetDiscreteFlyingEdges3D> ref;
  ref->SetInputData(img);
  ref->GenerateValues(60, 1, 60);
  ref->ComputeGradientsOn();
  ref->SetBackend("sequential");
  ref->SetNumberOfThreads(1);
  ref->Update();
  vtkPolyData* y = ref->GetOutput();
  ASSERT_GT(y->GetNumberOfCells(), 0);
  for (const char* b : {"sequential", "openmp", "tbb"})
    for (int threads : {1, 2, 3}) {
      vtkNew<vtkFleetDiscreteFlyingEdges3D> f;
      f->SetInputData(img);
      f->GenerateValues(60, 1, 60);
      f->ComputeGradientsOn();
      f->SetBackend(b);
      f->SetNumberOfThreads(threads);
      f->Update();
      vtkPolyData* x = f->GetOutput();
      ASSERT_EQ(x->GetNumberOfPoints(), y->GetNumberOfPoints());
      ASSERT_EQ(x->GetNumberOfCells(), y->GetNumberOfCells());
      const std::size_t np = std::size_t(y->GetNumberOfPoints());
      EXPECT_EQ(0, std::memcmp(x->GetPoints()->GetData()->GetVoidPointer(0),
                               y->GetPoints()->GetData()->GetVoidPointer(0), 12 * np))
          << b << threads;
      for (const char* name : {"Normals", "Gradients", "scalars"}) {
        vtkDataArray* ax = x->GetPointData()->GetArray(name);
        vtkDataArray* ay = y->GetPointData()->GetArray(name);
        ASSERT_TRUE(ax && ay) << name;
        EXPECT_EQ(0, std::memcmp(ax->GetVoidPointer(0), ay->GetVoidPointer(0),
                                 np * ay->GetNumberOfComponents() * ay->GetDataTypeSize()))
            << name << " " << b << threads;
      }
      EXPECT_EQ(0, std::memcmp(x->GetPolys()->GetConnectivityArray()->GetVoidPointer(0),
                               y->GetPolys()->GetConnectivityArray()->GetVoidPointer(0),
                               sizeof(std::int32_t) * 3 * std::size_t(y->GetNumberOfCells())))
          << b << threads;
    }
}

TEST(VtkFleetDiscreteFlyingEdges3D, UnknownArrayNameFailsWithAnError) {
  vtkNew<vtkFleetDiscreteFlyingEdges3D> f;
  f->SetInputData(label_image({10, 10, 10}, 5));
  f->SetValue(0, 1);
  f->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "no such array");
  error_catcher errors(f);
  EXPECT_EQ(f->GetExecutive()->Update(), 0);
  EXPECT_GE(errors.errors, 1);
  EXPECT_NE(errors.last.find("no scalar array"), std::string::npos) << errors.last;
  EXPECT_EQ(f->GetOutput()->GetNumberOfPoints(), 0);
}

TEST(VtkFleetDiscreteFlyingEdges3D, ThinImageFailsWithAnError) {
  vtkNew<vtkFleetDiscreteFlyingEdges3D> f;
  f->SetInputData(label_image({10, 10, 1}, 5));
  f->SetValue(0, 1);
  error_catcher errors(f);
  EXPECT_EQ(f->GetExecutive()->Update(), 0);
  EXPECT_GE(errors.errors, 1);
  EXPECT_NE(errors.last.find("at least 2 samples"), std::string::npos) << errors.last;
}

TEST(VtkFleetDiscreteFlyingEdges3D, ProgressEventsAndAbort) {
  auto img = label_image({30, 30, 30}, 30);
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
  vtkNew<vtkFleetDiscreteFlyingEdges3D> f;
  f->SetInputData(img);
  f->GenerateValues(30, 1, 30);
  f->AddObserver(vtkCommand::ProgressEvent, cb);
  f->Update();
  ASSERT_GT(f->GetOutput()->GetNumberOfPoints(), 0);
  ASSERT_GE(w.progress.size(), 3u);
  EXPECT_DOUBLE_EQ(w.progress.back(), 1.0);
  // Aborting from the observer: the request succeeds with an empty output and no error.
  w.progress.clear();
  w.abort_at_second = true;
  error_catcher errors(f);
  f->SetValue(0, 2.0);
  EXPECT_EQ(f->GetExecutive()->Update(), 1);
  EXPECT_EQ(f->GetOutput()->GetNumberOfPoints(), 0);
  EXPECT_EQ(errors.errors, 0);
}

TEST(VtkFleetDiscreteFlyingEdges3D, InterpolateAttributesGivesEachEdgesMean) {
  // VTK 9.1's own filter cannot be the reference here: with InterpolateAttributes on, its output
  // arrays have no tuples, and with several arrays it corrupts its heap. So the triangles and
  // the other arrays are VTK's (its run without InterpolateAttributes), and each point's
  // interpolated values are checked against the two samples of the edge its position names.
  auto img = label_image({19, 17, 14}, 9);
  const vtkIdType n = img->GetNumberOfPoints();
  vtkNew<vtkFloatArray> f32;
  vtkNew<vtkDoubleArray> f64;
  vtkNew<vtkShortArray> i16;
  vtkNew<vtkUnsignedCharArray> u8;
  const std::vector<vtkDataArray*> extra{f32, f64, i16, u8};
  f32->SetName("f32");
  f64->SetName("f64");
  f64->SetNumberOfComponents(3);
  i16->SetName("i16");
  u8->SetName("u8");
  for (vtkDataArray* a : extra) a->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i) {
    f32->SetValue(i, std::sin(0.37f * float(i)) * 100.0f);
    for (int c = 0; c < 3; ++c) f64->SetComponent(i, c, std::cos(0.11 * double(i) + c) / 3.0);
    i16->SetValue(i, static_cast<short>((i * 7919) % 65536 - 32768));
    u8->SetValue(i, static_cast<unsigned char>(i * 31));
  }
  for (vtkDataArray* a : extra) img->GetPointData()->AddArray(a);
  const auto g = fleet::test::transform_of(img);
  const int* dims = img->GetDimensions();
  for (bool normals : {false, true}) {
    const std::string what = normals ? "InterpolateAttributes, normals" : "InterpolateAttributes";
    vtkNew<vtkFleetDiscreteFlyingEdges3D> ours;
    vtkNew<vtkDiscreteFlyingEdges3D> vtk;
    for (vtkDiscreteFlyingEdges3D* f : {static_cast<vtkDiscreteFlyingEdges3D*>(ours), vtk.Get()}) {
      f->SetInputData(img);
      f->GenerateValues(9, 1, 9);
      f->SetComputeNormals(normals);
    }
    ours->InterpolateAttributesOn();
    error_catcher warnings(ours);
    ours->Update();
    vtk->Update();
    EXPECT_EQ(warnings.warnings, 0);
    vtkPolyData* out = ours->GetOutput();
    vtkNew<vtkPolyData> rest;  // ours less the interpolated arrays: VTK's output
    rest->ShallowCopy(out);
    for (vtkDataArray* a : extra) rest->GetPointData()->RemoveArray(a->GetName());
    expect_same_output(rest, vtk->GetOutput(), img, what);

    std::size_t wrong = 0;
    for (vtkDataArray* a : extra) {
      vtkDataArray* o = out->GetPointData()->GetArray(a->GetName());
      ASSERT_NE(o, nullptr) << what << ": no " << a->GetName();
      // As vtkFlyingEdges3D's attributes: double stays double, every other type is float.
      EXPECT_EQ(o->GetDataType(), a->GetDataType() == VTK_DOUBLE ? VTK_DOUBLE : VTK_FLOAT);
      ASSERT_EQ(o->GetNumberOfComponents(), a->GetNumberOfComponents());
      ASSERT_EQ(o->GetNumberOfTuples(), out->GetNumberOfPoints());
      for (vtkIdType p = 0; p < out->GetNumberOfPoints(); ++p) {
        std::array<double, 3> x;
        out->GetPoint(p, x.data());
        const auto u = g.to_index(x);
        std::array<vtkIdType, 3> lo, hi;
        for (int c = 0; c < 3; ++c) {
          lo[c] = vtkIdType(std::floor(u[c] + 1e-4));
          hi[c] = vtkIdType(std::ceil(u[c] - 1e-4));
        }
        const vtkIdType s0 = lo[0] + dims[0] * (lo[1] + vtkIdType(dims[1]) * lo[2]);
        const vtkIdType s1 = hi[0] + dims[0] * (hi[1] + vtkIdType(dims[1]) * hi[2]);
        for (int c = 0; c < a->GetNumberOfComponents(); ++c) {
          const double v0 = a->GetComponent(s0, c), v1 = a->GetComponent(s1, c);
          const double mean = v0 + 0.5 * (v1 - v0);
          const double want = o->GetDataType() == VTK_DOUBLE ? mean : double(float(mean));
          wrong += o->GetComponent(p, c) != want;
        }
      }
    }
    EXPECT_EQ(wrong, 0u) << what << ": interpolated values that are not their edge's mean";
  }
}
