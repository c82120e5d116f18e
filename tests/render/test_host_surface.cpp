// fleet-host's surface path against VTK's own filters: the low-resolution mode (a strided view
// through the core) must give the surface that vtkExtractVOI with the same sample rate followed
// by vtkFlyingEdges3D gives, and the full-resolution poly data must match vtkFlyingEdges3D on
// the whole volume: the same triangle count, and every point of ours at a point of VTK's.
#include <gtest/gtest.h>

#include <vtkCellArray.h>
#include <vtkExtractVOI.h>
#include <vtkFloatArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkMath.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPointLocator.h>
#include <vtkPolyData.h>

#include <cmath>
#include <cstdlib>

#include "host_surface.h"

namespace {

// The VTK references run serially: their speed does not matter here, and TSan cannot follow the
// threads of VTK's TBB backend (Fleet's own backends are annotated for it).
// (vtkSMPTools.h is not valid C++20 in VTK 9.1, so by VTK's environment variable, read when its
// SMP layer is first used.)
const bool kVtkSequential = [] { return setenv("VTK_SMP_BACKEND_IN_USE", "Sequential", 1) == 0; }();

vtkNew<vtkImageData> as_image(const fleet::data_gen::volume& v) {
  vtkNew<vtkImageData> img;
  img->SetDimensions(int(v.dims()[0]), int(v.dims()[1]), int(v.dims()[2]));
  img->SetSpacing(v.spacing().data());
  img->SetOrigin(v.origin().data());
  vtkNew<vtkFloatArray> a;
  a->SetName("s");
  a->SetArray(const_cast<float*>(v.data_as<float>()), v.sample_count(), 1);
  img->GetPointData()->SetScalars(a);
  return img;
}

// Every point of @p ours lies within @p tol of a point of @p ref, and the triangle counts agree.
void expect_same_surface(vtkPolyData* ours, vtkPolyData* ref, double tol) {
  ASSERT_GT(ref->GetNumberOfPolys(), 0);
  EXPECT_EQ(ours->GetNumberOfPolys(), ref->GetNumberOfPolys());
  EXPECT_EQ(ours->GetNumberOfPoints(), ref->GetNumberOfPoints());
  // vtkPointLocator builds serially (vtkStaticPointLocator would use vtkSMPTools, whose TBB
  // threads TSan cannot follow).
  vtkNew<vtkPointLocator> loc;
  loc->SetDataSet(ref);
  loc->BuildLocator();
  double worst = 0;
  for (vtkIdType i = 0; i < ours->GetNumberOfPoints(); ++i) {
    double p[3], q[3];
    ours->GetPoint(i, p);
    ref->GetPoint(loc->FindClosestPoint(p), q);
    worst = std::max(worst, std::sqrt(vtkMath::Distance2BetweenPoints(p, q)));
  }
  EXPECT_LT(worst, tol);
  ASSERT_NE(ours->GetPointData()->GetNormals(), nullptr);
  EXPECT_EQ(ours->GetPointData()->GetNormals()->GetNumberOfTuples(), ours->GetNumberOfPoints());
}

TEST(HostSurface, StridedViewMatchesExtractVoi) {
  for (int stride : {2, 3, 4}) {
    // 61 = 4 * 15 + 1 and 3 * 20 + 1, 2 * 30 + 1: no sample is dropped; 58 drops some for 3, 4.
    for (int n : {61, 58}) {
      fleet::host::loaded_volume vol = fleet::host::load_generated("tangle", n);
      vtkNew<vtkPolyData> ours;
      fleet::contour_workspace ws;
      fleet::host::contour_into(fleet::host::strided_view(vol.view, stride), 3.0, ours, ws);

      auto img = as_image(vol.generated);
      vtkNew<vtkExtractVOI> voi;
      voi->SetInputData(img);
      voi->SetVOI(0, n - 1, 0, n - 1, 0, n - 1);
      voi->SetSampleRate(stride, stride, stride);
      vtkNew<vtkFlyingEdges3D> fe;
      fe->SetInputConnection(voi->GetOutputPort());
      fe->SetValue(0, 3.0);
      fe->ComputeNormalsOn();
      fe->Update();
      SCOPED_TRACE("stride " + std::to_string(stride) + ", n " + std::to_string(n));
      // vtkExtractVOI keeps the last sample even off the stride (its last cell is shorter); the
      // strided view drops it. Compare where both exist: a VOI that ends on the stride.
      const int last = (n - 1) / stride * stride;
      if (last != n - 1) {
        voi->SetVOI(0, last, 0, last, 0, last);
        fe->Update();
      }
      expect_same_surface(ours, fe->GetOutput(), 1e-5);
    }
  }
}

TEST(HostSurface, FullResolutionMatchesFlyingEdges) {
  fleet::host::loaded_volume vol = fleet::host::load_generated("sphere", 40);
  vtkNew<vtkPolyData> ours;
  fleet::contour_workspace ws;
  const auto st =
      fleet::host::contour_into(fleet::host::strided_view(vol.view, 1), vol.iso, ours, ws);
  auto img = as_image(vol.generated);
  vtkNew<vtkFlyingEdges3D> fe;
  fe->SetInputData(img);
  fe->SetValue(0, vol.iso);
  fe->Update();
  EXPECT_EQ(st.cells, fe->GetOutput()->GetNumberOfPolys());
  expect_same_surface(ours, fe->GetOutput(), 1e-6);
  // Reusing the same poly data for another value refills it (no stale triangles).
  fleet::host::contour_into(vol.view, vol.iso * 0.5, ours, ws);
  fe->SetValue(0, vol.iso * 0.5);
  fe->Update();
  expect_same_surface(ours, fe->GetOutput(), 1e-6);
}

TEST(HostSurface, LoadErrors) {
  EXPECT_THROW(fleet::host::load_generated("teapot", 16), fleet::error);
  EXPECT_THROW(fleet::host::load_generated("sphere", 1), fleet::error);
  EXPECT_THROW(fleet::host::load_vti("/nonexistent/volume.vti"), fleet::error);
}

}  // namespace
