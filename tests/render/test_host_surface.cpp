// fleet-host's surface path against VTK's own filters: the surface its session shows at once (a
// strided view through the core) must be the one vtkExtractVOI with the same sample rate
// followed by vtkFlyingEdges3D gives, and the full-resolution surface that follows must match
// vtkFlyingEdges3D on the whole volume: the same triangle count, and every point of ours at a
// point of VTK's.
#include <gtest/gtest.h>

#include <vtkCellArray.h>
#include <vtkExtractVOI.h>
#include <vtkFloatArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkFlyingEdgesPlaneCutter.h>
#include <vtkPlane.h>
#include <vtkImageData.h>
#include <vtkMath.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPointLocator.h>
#include <vtkPolyData.h>

#include <cmath>
#include <cstdlib>
#include <optional>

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

TEST(HostSurface, TheImmediateSurfaceIsVtkExtractVoisAtTheStride) {
  for (int stride : {2, 3, 4}) {
    // 61 = 4 * 15 + 1 and 3 * 20 + 1, 2 * 30 + 1: no sample is dropped; 58 drops some for 3, 4.
    for (int n : {61, 58}) {
      fleet::host::loaded_volume vol = fleet::host::load_generated("tangle", n);
      auto session = fleet::host::make_session(vol.view, stride, 0.0);
      const fleet::interactive_result low = session->request(3.0);
      EXPECT_EQ(low.rate, (fleet::sample_rate{stride, stride, stride}));
      vtkNew<vtkPolyData> ours;
      fleet::host::show(ours, low.mesh);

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

TEST(HostSurface, TheStrideShortensOnAShortAxis) {
  fleet::volume_view v;
  v.data = &v;  // never read
  v.dims = {40, 3, 9};
  EXPECT_EQ(fleet::host::host_rate(v, 4), (fleet::sample_rate{4, 2, 4}));
  EXPECT_EQ(fleet::host::host_rate(v, 1), (fleet::sample_rate{1, 1, 1}));
  // The session's view at that rate: dims (n - 1) / k + 1.
  EXPECT_EQ(fleet::strided_view(v, fleet::host::host_rate(v, 4)).dims,
            (std::array<std::int64_t, 3>{10, 2, 3}));
}

TEST(HostSurface, TheFullResolutionSurfaceFollowsAndIsVtkFlyingEdges3Ds) {
  fleet::host::loaded_volume vol = fleet::host::load_generated("sphere", 40);
  auto session = fleet::host::make_session(vol.view, 4, 0.0);
  vtkNew<vtkPolyData> ours;
  auto img = as_image(vol.generated);
  vtkNew<vtkFlyingEdges3D> fe;
  fe->SetInputData(img);
  // A second value refills the same poly data (no stale triangles).
  for (const double iso : {vol.iso, vol.iso * 0.5}) {
    const fleet::interactive_result low = session->request(iso);
    EXPECT_FALSE(low.full_resolution());
    auto full = session->wait(30.0);
    ASSERT_TRUE(full.has_value());
    ASSERT_TRUE(full->full_resolution());
    EXPECT_EQ(full->value, iso);
    fleet::host::show(ours, full->mesh);
    fe->SetValue(0, iso);
    fe->Update();
    SCOPED_TRACE("iso " + std::to_string(iso));
    EXPECT_EQ(full->stats.cells, fe->GetOutput()->GetNumberOfPolys());
    expect_same_surface(ours, fe->GetOutput(), 1e-6);
  }
}

TEST(HostSurface, StrideOneIsFullResolutionAtOnce) {
  fleet::host::loaded_volume vol = fleet::host::load_generated("sphere", 30);
  auto session = fleet::host::make_session(vol.view, 1, 0.0);
  const fleet::interactive_result r = session->request(vol.iso);
  EXPECT_TRUE(r.full_resolution());
  EXPECT_FALSE(session->wait(0.2).has_value());  // nothing left to refine
}

TEST(HostSurface, TheSliceSessionsFullCutIsVtkFlyingEdgesPlaneCutters) {
  fleet::host::loaded_volume vol = fleet::host::load_generated("tangle", 41);
  auto slicer = fleet::host::make_slice_session(vol.view, 4, 0.0);
  const std::array<double, 3> origin{0.03, -0.02, 0.05}, normal{0.2, 0.4, 0.9};
  const std::uint64_t g = slicer->request(origin, normal);
  std::optional<fleet::slice_result> r;
  do r = slicer->wait(30.0);
  while (r && !(r->generation == g && r->full_resolution()));
  ASSERT_TRUE(r.has_value());
  vtkNew<vtkPolyData> ours;
  fleet::host::show(ours, r->mesh);
  ASSERT_NE(ours->GetPointData()->GetScalars(), nullptr);  // the data, for the lookup table

  auto img = as_image(vol.generated);
  vtkNew<vtkPlane> plane;
  plane->SetOrigin(origin.data());
  plane->SetNormal(normal.data());
  vtkNew<vtkFlyingEdgesPlaneCutter> cut;
  cut->SetInputData(img);
  cut->SetPlane(plane);
  cut->Update();
  vtkPolyData* ref = cut->GetOutput();
  ASSERT_GT(ref->GetNumberOfPolys(), 0);
  EXPECT_EQ(ours->GetNumberOfPolys(), ref->GetNumberOfPolys());
  EXPECT_EQ(ours->GetNumberOfPoints(), ref->GetNumberOfPoints());
  vtkNew<vtkPointLocator> loc;
  loc->SetDataSet(ref);
  loc->BuildLocator();
  double worst = 0, worst_value = 0;
  vtkDataArray* ref_values = ref->GetPointData()->GetScalars();
  for (vtkIdType i = 0; i < ours->GetNumberOfPoints(); ++i) {
    double p[3], q[3];
    ours->GetPoint(i, p);
    const vtkIdType j = loc->FindClosestPoint(p);
    ref->GetPoint(j, q);
    worst = std::max(worst, std::sqrt(vtkMath::Distance2BetweenPoints(p, q)));
    worst_value = std::max(worst_value, std::abs(ours->GetPointData()->GetScalars()->GetTuple1(i) -
                                                 ref_values->GetTuple1(j)));
  }
  EXPECT_LT(worst, 1e-5);
  EXPECT_LT(worst_value, 1e-3);
}

TEST(HostSurface, LoadErrors) {
  EXPECT_THROW(fleet::host::load_generated("teapot", 16), fleet::error);
  EXPECT_THROW(fleet::host::load_generated("sphere", 1), fleet::error);
  EXPECT_THROW(fleet::host::load_vti("/nonexistent/volume.vti"), fleet::error);
}

}  // namespace
