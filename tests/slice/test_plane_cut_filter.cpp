// vtkFleetFlyingEdgesPlaneCutter in a VTK pipeline against vtkFlyingEdgesPlaneCutter: the same
// points, triangles, arrays (names, types, active attributes) and values; re-execution when the
// plane moves (the plane's modification time); SetSampleRate(k) against vtkExtractVOI with that
// rate followed by vtkFlyingEdgesPlaneCutter; errors as failed requests.
#include <gtest/gtest.h>

#include <vtkDataArray.h>
#include <vtkExtractVOI.h>
#include <vtkFlyingEdgesPlaneCutter.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPlane.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkTrivialProducer.h>

#include <cmath>

#include "fleet/data_gen.h"
#include "fleet/vtk/vtkFleetFlyingEdgesPlaneCutter.h"
#include "support/mesh_compare.h"
#include "support/vtk_filter_checks.h"
#include "support/vtk_image.h"
#include "support/vtk_leak_scope.h"
#include "support/vtk_mesh.h"
#include "support/vtk_sequential.h"

namespace {

using fleet::test::compare_surfaces;
using fleet::test::to_plain;
using fleet::test::transform_of;

vtkSmartPointer<vtkImageData> wavelet_image(int n, bool unit_spacing = false) {
  fleet::data_gen::field_params p;
  p.kind = fleet::data_gen::field_kind::wavelet;
  p.dims = {n, n + 3, n - 2};
  auto img = fleet::test::to_image(fleet::data_gen::make_field(p));
  if (!unit_spacing) img->SetSpacing(0.5, 1.0, 0.75);
  vtkNew<vtkFloatArray> extra;
  extra->SetName("extra");
  extra->SetNumberOfComponents(2);
  extra->SetNumberOfTuples(img->GetNumberOfPoints());
  for (vtkIdType i = 0; i < img->GetNumberOfPoints(); ++i) extra->SetTuple2(i, std::sin(0.01 * i), double(i % 17));
  img->GetPointData()->AddArray(extra);
  return img;
}

void expect_same(vtkPolyData* a, vtkPolyData* b, vtkImageData* grid) {
  ASSERT_EQ(a->GetNumberOfPoints(), b->GetNumberOfPoints());
  ASSERT_EQ(a->GetNumberOfCells(), b->GetNumberOfCells());
  const fleet::test::surface_diff d =
      compare_surfaces(to_plain(a, "scalars"), to_plain(b, "scalars"), transform_of(grid));
  EXPECT_TRUE(d.same_surface()) << d.first_problem;
  EXPECT_LE(d.max_scalar_diff, 1e-3);
  EXPECT_LE(d.max_array_diff, 1e-5);
  EXPECT_LE(d.max_normal_diff, 1e-6);
  for (int n = 0; n < b->GetPointData()->GetNumberOfArrays(); ++n) {
    vtkDataArray* vb = b->GetPointData()->GetArray(n);
    vtkDataArray* va = a->GetPointData()->GetArray(vb->GetName());
    ASSERT_TRUE(va) << vb->GetName();
    EXPECT_EQ(va->GetDataType(), vb->GetDataType()) << vb->GetName();
    EXPECT_EQ(va->GetNumberOfComponents(), vb->GetNumberOfComponents()) << vb->GetName();
  }
  EXPECT_EQ(a->GetPointData()->GetNumberOfArrays(), b->GetPointData()->GetNumberOfArrays());
  ASSERT_TRUE(a->GetPointData()->GetScalars());
  EXPECT_STREQ(a->GetPointData()->GetScalars()->GetName(), "scalars");
  EXPECT_EQ(a->GetPointData()->GetNormals() != nullptr, b->GetPointData()->GetNormals() != nullptr);
}

TEST(PlaneCutFilter, DropInForVtkFlyingEdgesPlaneCutterInAPipeline) {
  // Unit spacing: there VTK's normals are the plane's on every point (elsewhere VTK 9.1 gives
  // interior points the normal mapped to index space; Fleet gives the plane's everywhere).
  vtkSmartPointer<vtkImageData> img = wavelet_image(24, true);
  vtkNew<vtkTrivialProducer> src;
  src->SetOutput(img);
  vtkNew<vtkPlane> plane;
  plane->SetOrigin(1.0, -0.5, 0.3);
  plane->SetNormal(0.3 / 1.0, 0.5, 0.81);
  const double* nrm = plane->GetNormal();
  const double len = std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
  plane->SetNormal(nrm[0] / len, nrm[1] / len, nrm[2] / len);
  vtkNew<vtkFleetFlyingEdgesPlaneCutter> fleet_cut;
  vtkNew<vtkFlyingEdgesPlaneCutter> vtk_cut;
  EXPECT_TRUE(fleet_cut->IsA("vtkFlyingEdgesPlaneCutter"));
  EXPECT_EQ(fleet_cut->GetComputeNormals(), vtk_cut->GetComputeNormals());
  EXPECT_EQ(fleet_cut->GetInterpolateAttributes(), vtk_cut->GetInterpolateAttributes());
  EXPECT_EQ(fleet_cut->GetArrayComponent(), vtk_cut->GetArrayComponent());
  for (vtkFlyingEdgesPlaneCutter* f : {static_cast<vtkFlyingEdgesPlaneCutter*>(fleet_cut), vtk_cut.Get()}) {
    f->SetInputConnection(src->GetOutputPort());
    f->SetPlane(plane);
  }
  fleet_cut->SetBackend("sequential");
  fleet_cut->SetNumberOfThreads(2);
  for (bool normals : {false, true})
    for (bool attributes : {false, true}) {
      SCOPED_TRACE(std::string(normals ? "normals" : "") + (attributes ? " attributes" : ""));
      fleet_cut->SetComputeNormals(normals);
      vtk_cut->SetComputeNormals(normals);
      fleet_cut->SetInterpolateAttributes(attributes);
      vtk_cut->SetInterpolateAttributes(attributes);
      fleet_cut->Update();
      {
        fleet::test::vtk_leak_scope vtk_leaks;
        vtk_cut->Update();
      }
      ASSERT_GT(vtk_cut->GetOutput()->GetNumberOfCells(), 100);
      expect_same(fleet_cut->GetOutput(), vtk_cut->GetOutput(), img);
    }
  // The plane moves: both re-execute (the filter's MTime includes the plane's).
  const vtkIdType before = fleet_cut->GetOutput()->GetNumberOfCells();
  plane->SetOrigin(3.0, 2.0, -1.0);
  plane->SetNormal(0, 0, 1);
  fleet_cut->Update();
  {
    fleet::test::vtk_leak_scope vtk_leaks;
    vtk_cut->Update();
  }
  EXPECT_NE(fleet_cut->GetOutput()->GetNumberOfCells(), before);
  expect_same(fleet_cut->GetOutput(), vtk_cut->GetOutput(), img);
  EXPECT_GT(fleet_cut->GetLastCutCells(), 0);
}

TEST(PlaneCutFilter, SampleRateIsExtractVoiThenVtkCutter) {
  vtkSmartPointer<vtkImageData> img = wavelet_image(30);
  vtkNew<vtkPlane> plane;
  plane->SetOrigin(0.7, 0.2, -0.4);
  plane->SetNormal(-0.48, 0.6, 0.64);
  for (int k : {2, 3}) {
    SCOPED_TRACE(k);
    vtkNew<vtkExtractVOI> voi;
    voi->SetInputData(img);
    voi->SetVOI(img->GetExtent());
    voi->SetSampleRate(k, k, k);
    vtkNew<vtkFlyingEdgesPlaneCutter> ref;
    ref->SetInputConnection(voi->GetOutputPort());
    ref->SetPlane(plane);
    ref->SetInterpolateAttributes(true);
    {
      fleet::test::vtk_leak_scope vtk_leaks;
      ref->Update();
    }
    vtkNew<vtkFleetFlyingEdgesPlaneCutter> f;
    f->SetInputData(img);
    f->SetPlane(plane);
    f->SetInterpolateAttributes(true);
    f->SetSampleRate(k);
    f->Update();
    ASSERT_GT(ref->GetOutput()->GetNumberOfCells(), 10);
    expect_same(f->GetOutput(), ref->GetOutput(), voi->GetOutput());
  }
}

TEST(PlaneCutFilter, ErrorsFailTheRequest) {
  vtkSmartPointer<vtkImageData> img = wavelet_image(10);
  vtkNew<vtkPlane> plane;
  plane->SetNormal(0, 0, 0);
  vtkNew<vtkFleetFlyingEdgesPlaneCutter> f;
  fleet::test::error_catcher errors(f);
  f->SetInputData(img);
  f->SetPlane(plane);
  f->Update();
  EXPECT_GE(errors.errors, 1);
  EXPECT_EQ(f->GetOutput()->GetNumberOfPoints(), 0);
  plane->SetNormal(0, 0, 1);
  f->SetSampleRate(100);
  f->Update();
  EXPECT_GE(errors.errors, 2);
  f->SetSampleRate(1);
  f->Update();
  EXPECT_GT(f->GetOutput()->GetNumberOfPoints(), 0);
  f->SetBackend("no-such-backend");
  EXPECT_GE(errors.errors, 3);
}

}  // namespace
