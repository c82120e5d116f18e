// vtkFleetFlyingEdges3D::SetSampleRate and vtkFleetLowResInteraction against VTK's own
// pipeline: vtkExtractVOI with the same sample rate followed by vtkFlyingEdges3D (and by the
// full-resolution vtkFleetFlyingEdges3D), triangle for triangle; the averaged mode against
// vtkFlyingEdges3D on an explicitly averaged image built here.
#include <gtest/gtest.h>
#include <vtkCommand.h>
#include <vtkExtractVOI.h>
#include <vtkFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <cmath>
#include <cstring>
#include <string>

#include "fleet/data_gen.h"
#include "fleet/vtk/vtkFleetFlyingEdges3D.h"
#include "fleet/vtk/vtkFleetLowResInteraction.h"
#include "support/mesh_compare.h"
#include "support/vtk_filter_checks.h"
#include "support/vtk_mesh.h"

namespace {

using fleet::test::compare_surfaces;
using fleet::test::to_plain;
using fleet::test::transform_of;
namespace dg = fleet::data_gen;

vtkSmartPointer<vtkImageData> image_of(dg::field_kind kind, std::array<std::int64_t, 3> dims,
                                       std::array<int, 3> extent_begin = {0, 0, 0}) {
  dg::field_params p;
  p.kind = kind;
  p.dims = dims;
  p.periods = 3;
  p.spacing = {0.5, 0.75, 1.25};
  p.origin = {-3.0, 2.0, 0.5};
  p.extent_begin = std::array<std::int64_t, 3>{extent_begin[0], extent_begin[1], extent_begin[2]};
  const dg::volume vol = dg::make_field(p);
  const fleet::volume_view v = vol.view();
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetExtent(extent_begin[0], extent_begin[0] + int(dims[0]) - 1, extent_begin[1],
                 extent_begin[1] + int(dims[1]) - 1, extent_begin[2],
                 extent_begin[2] + int(dims[2]) - 1);
  img->SetSpacing(v.spacing.data());
  img->SetOrigin(v.origin.data());
  vtkNew<vtkFloatArray> a;
  a->SetName("scalars");
  a->SetNumberOfTuples(v.sample_count());
  std::memcpy(a->GetVoidPointer(0), v.data, v.sample_count() * sizeof(float));
  img->GetPointData()->SetScalars(a);
  return img;
}

vtkSmartPointer<vtkPolyData> copy_of(vtkPolyData* p) {
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(p);
  return out;
}

/// VTK's way: vtkExtractVOI with a sample rate, then a contour filter.
template <class Filter>
vtkSmartPointer<vtkPolyData> voi_then(vtkImageData* img, std::array<int, 3> rate, double value,
                                      vtkSmartPointer<vtkImageData>* coarse = nullptr) {
  vtkNew<vtkExtractVOI> voi;
  voi->SetInputData(img);
  voi->SetVOI(img->GetExtent());
  voi->SetSampleRate(rate[0], rate[1], rate[2]);
  vtkNew<Filter> f;
  f->SetInputConnection(voi->GetOutputPort());
  f->SetValue(0, value);
  f->SetComputeNormals(true);
  f->Update();
  if (coarse) {
    *coarse = vtkSmartPointer<vtkImageData>::New();
    (*coarse)->DeepCopy(voi->GetOutput());
  }
  return copy_of(f->GetOutput());
}

vtkSmartPointer<vtkPolyData> fleet_at(vtkImageData* img, std::array<int, 3> rate, double value,
                                      int mode = VTK_FLEET_SAMPLE_STRIDED) {
  vtkNew<vtkFleetFlyingEdges3D> f;
  f->SetInputData(img);
  f->SetValue(0, value);
  f->SetSampleRate(rate[0], rate[1], rate[2]);
  f->SetSampleMode(mode);
  f->Update();
  return copy_of(f->GetOutput());
}

void expect_same_surface(vtkImageData* grid, vtkPolyData* ours, vtkPolyData* ref,
                         const std::string& what) {
  ASSERT_EQ(ref->GetNumberOfPolys(), ours->GetNumberOfPolys()) << what;
  ASSERT_EQ(ref->GetNumberOfPoints(), ours->GetNumberOfPoints()) << what;
  const auto d = compare_surfaces(to_plain(ours), to_plain(ref), transform_of(grid));
  EXPECT_TRUE(d.same_surface()) << what << ": " << d.first_problem << " (unmatched "
                                << d.unmatched_points << ", cells differing " << d.cells_differing
                                << " of " << d.cells_compared << ")";
  EXPECT_LE(d.max_normal_diff, 1e-5) << what;
}

/// Point coordinates and triangles identical, value for value.
void expect_identical(vtkPolyData* a, vtkPolyData* b, const std::string& what) {
  ASSERT_EQ(a->GetNumberOfPoints(), b->GetNumberOfPoints()) << what;
  ASSERT_EQ(a->GetNumberOfPolys(), b->GetNumberOfPolys()) << what;
  for (vtkIdType i = 0; i < a->GetNumberOfPoints(); ++i) {
    double p[3], q[3];
    a->GetPoint(i, p);
    b->GetPoint(i, q);
    ASSERT_TRUE(p[0] == q[0] && p[1] == q[1] && p[2] == q[2]) << what << " point " << i;
  }
  const auto pa = to_plain(a), pb = to_plain(b);
  ASSERT_EQ(pa.triangles, pb.triangles) << what;
}

TEST(VtkSampleRate, EqualsExtractVOIThenFlyingEdges) {
  const std::array<int, 3> rates[] = {{2, 2, 2}, {4, 4, 4}, {8, 8, 8}, {3, 1, 2}};
  struct c {
    dg::field_kind kind;
    double value;
  };
  for (const c& cs : {c{dg::field_kind::sphere, 7.0}, c{dg::field_kind::gyroid, 0.2},
                      c{dg::field_kind::wavelet, 160.0}, c{dg::field_kind::tangle, 0.0}}) {
    // Sizes that the factors do not divide: the last partial cell; an extent not at 0.
    // vtkExtractVOI 9.1 misplaces an axis whose rate is 1 while another axis's is not, when that
    // axis's extent does not start at 0 (it keeps the extent and also moves the origin to the
    // first sample, so the axis is shifted by its extent start): there the y extent starts at 0.
    const auto shifted = image_of(cs.kind, {45, 38, 41}, {-7, 3, 0});
    const auto at_zero_y = image_of(cs.kind, {45, 38, 41}, {-7, 0, 0});
    for (const auto& r : rates) {
      vtkImageData* img = r[1] == 1 ? at_zero_y.Get() : shifted.Get();
      const std::string what = std::string(dg::field_kind_name(cs.kind)) + " rate " +
                               std::to_string(r[0]) + std::to_string(r[1]) + std::to_string(r[2]);
      vtkSmartPointer<vtkImageData> coarse;
      const auto ref = voi_then<vtkFlyingEdges3D>(img, r, cs.value, &coarse);
      const auto ours = fleet_at(img, r, cs.value);
      EXPECT_GT(ours->GetNumberOfPolys(), 0) << what;
      expect_same_surface(coarse, ours, ref, what + " vs vtkFlyingEdges3D");
      // Fleet's full-resolution filter on vtkExtractVOI's output: the very same numbers.
      expect_identical(ours, voi_then<vtkFleetFlyingEdges3D>(img, r, cs.value), what);
    }
  }
}

TEST(VtkSampleRate, RealMriVolume) {
  const auto reader = fleet::test::read_mri_volume();
  if (!reader) GTEST_SKIP() << "no MRI volume (insighttoolkit5-examples)";
  vtkImageData* img = reader->GetOutput();
  for (int k : {2, 4}) {
    vtkSmartPointer<vtkImageData> coarse;
    const auto ref = voi_then<vtkFlyingEdges3D>(img, {k, k, k}, 30.0, &coarse);
    const auto ours = fleet_at(img, {k, k, k}, 30.0);
    expect_same_surface(coarse, ours, ref, "mri rate " + std::to_string(k));
  }
}

TEST(VtkSampleRate, AveragedEqualsExplicitlyAveragedImage) {
  const auto img = image_of(dg::field_kind::gyroid, {42, 39, 37});
  for (int k : {2, 4}) {
    // The mean of each k-block (summed in double, x fastest), placed at the block's centre.
    int dims[3];
    img->GetDimensions(dims);
    const int n[3] = {dims[0] / k, dims[1] / k, dims[2] / k};
    vtkNew<vtkImageData> avg;
    avg->SetDimensions(n[0], n[1], n[2]);
    const double* sp = img->GetSpacing();
    const double* o = img->GetOrigin();
    avg->SetSpacing(sp[0] * k, sp[1] * k, sp[2] * k);
    avg->SetOrigin(o[0] + sp[0] * 0.5 * (k - 1), o[1] + sp[1] * 0.5 * (k - 1),
                   o[2] + sp[2] * 0.5 * (k - 1));
    vtkNew<vtkFloatArray> a;
    a->SetName("scalars");
    a->SetNumberOfTuples(vtkIdType(n[0]) * n[1] * n[2]);
    const float* s = static_cast<const float*>(img->GetScalarPointer());
    vtkIdType out = 0;
    for (int K = 0; K < n[2]; ++K)
      for (int J = 0; J < n[1]; ++J)
        for (int I = 0; I < n[0]; ++I) {
          double sum = 0;
          for (int dz = 0; dz < k; ++dz)
            for (int dy = 0; dy < k; ++dy)
              for (int dx = 0; dx < k; ++dx)
                sum += s[(I * k + dx) + dims[0] * ((J * k + dy) + dims[1] * (K * k + dz))];
          a->SetValue(out++, static_cast<float>(sum * (1.0 / (double(k) * k * k))));
        }
    avg->GetPointData()->SetScalars(a);
    vtkNew<vtkFlyingEdges3D> ref;
    ref->SetInputData(avg);
    ref->SetValue(0, 0.1);
    ref->Update();
    const auto ours = fleet_at(img, {k, k, k}, 0.1, VTK_FLEET_SAMPLE_AVERAGED);
    expect_same_surface(avg, ours, ref->GetOutput(), "averaged k=" + std::to_string(k));
  }
}

TEST(VtkSampleRate, ScrubSkipsRowsAndStaysExact) {
  const auto img = image_of(dg::field_kind::sphere, {50, 50, 50});
  vtkNew<vtkFleetFlyingEdges3D> f;
  f->SetInputData(img);
  vtkIdType skipped = 0;
  for (int step = 0; step < 6; ++step) {
    const double value = 4.0 + 0.5 * step;
    f->SetValue(0, value);
    f->Update();
    // No metadata on a first execution; the second builds it in its first pass (reading every
    // row); the later ones skip rows with it.
    if (step <= 1) {
      EXPECT_EQ(0, f->GetLastRowsSkipped()) << step;
    } else {
      EXPECT_GT(f->GetLastRowsSkipped(), 0) << step;
    }
    skipped += f->GetLastRowsSkipped();
    vtkNew<vtkFlyingEdges3D> ref;
    ref->SetInputData(img);
    ref->SetValue(0, value);
    ref->Update();
    expect_same_surface(img, f->GetOutput(), ref->GetOutput(), "scrub " + std::to_string(step));
  }
  EXPECT_GT(skipped, 0);
  // Changing the samples (and marking them modified) drops the metadata: still exact.
  auto* a = vtkFloatArray::SafeDownCast(img->GetPointData()->GetScalars());
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i) a->SetValue(i, a->GetValue(i) * 0.5f);
  a->Modified();
  f->Modified();
  f->Update();
  vtkNew<vtkFlyingEdges3D> ref;
  ref->SetInputData(img);
  ref->SetValue(0, 6.5);
  ref->Update();
  expect_same_surface(img, f->GetOutput(), ref->GetOutput(), "after the samples changed");
}

TEST(VtkSampleRate, BadRates) {
  const auto img = image_of(dg::field_kind::sphere, {20, 20, 20});
  vtkNew<vtkFleetFlyingEdges3D> f;
  f->SetInputData(img);
  f->SetValue(0, 5.0);
  f->SetSampleRate(0, -3, 1);  // clamped to 1
  int r[3];
  f->GetSampleRate(r);
  EXPECT_EQ(1, r[0]);
  EXPECT_EQ(1, r[1]);
  f->SetSampleRate(20);  // leaves one sample per axis: an error, an empty output
  f->GlobalWarningDisplayOff();
  f->Update();
  EXPECT_EQ(0, f->GetOutput()->GetNumberOfPoints());
  f->SetSampleRate(1);
  f->Update();
  EXPECT_GT(f->GetOutput()->GetNumberOfPoints(), 0);
}

TEST(VtkLowResInteraction, FollowsInteractionEvents) {
  const auto img = image_of(dg::field_kind::tangle, {60, 60, 60});
  vtkNew<vtkFleetFlyingEdges3D> f;
  f->SetInputData(img);
  f->SetValue(0, 0.0);
  vtkNew<vtkFleetLowResInteraction> helper;
  helper->SetFilter(f);
  helper->SetInteractiveSampleRate(4);
  vtkNew<vtkObject> widget;  // any sender of the interaction events
  helper->Observe(widget);

  f->Update();
  const auto full = copy_of(f->GetOutput());
  widget->InvokeEvent(vtkCommand::StartInteractionEvent);
  EXPECT_TRUE(helper->GetInteracting());
  EXPECT_EQ(4, f->GetSampleRate()[0]);
  f->Update();
  {
    vtkSmartPointer<vtkImageData> coarse;
    const auto ref = voi_then<vtkFlyingEdges3D>(img, {4, 4, 4}, 0.0, &coarse);
    expect_same_surface(coarse, f->GetOutput(), ref, "while interacting");
  }
  widget->InvokeEvent(vtkCommand::EndInteractionEvent);
  EXPECT_FALSE(helper->GetInteracting());
  EXPECT_EQ(1, f->GetSampleRate()[0]);
  f->Update();
  expect_identical(f->GetOutput(), full, "after the interaction");

  // After StopObserving the events no longer switch the rate.
  helper->StopObserving();
  widget->InvokeEvent(vtkCommand::StartInteractionEvent);
  EXPECT_EQ(1, f->GetSampleRate()[0]);
}

TEST(VtkLowResInteraction, FrameBudgetAdaptsTheFactor) {
  const auto img = image_of(dg::field_kind::gyroid, {64, 64, 64});
  vtkNew<vtkFleetFlyingEdges3D> f;
  f->SetInputData(img);
  f->SetValue(0, 0.0);
  vtkNew<vtkFleetLowResInteraction> helper;
  helper->SetFilter(f);
  helper->SetInteractiveSampleRate(2);
  helper->SetFrameBudget(1e-9);  // nothing fits: coarser each execution, up to the maximum
  helper->StartInteraction();
  for (int n = 0; n < 4; ++n) {  // a slider drag: a new value each frame
    f->SetValue(0, 0.01 * n);
    f->Update();
  }
  EXPECT_EQ(8, helper->GetInteractiveSampleRate());
  EXPECT_EQ(8, f->GetSampleRate()[0]);
  helper->SetFrameBudget(1e3);  // everything fits: finer, down to 2
  for (int n = 0; n < 4; ++n) {
    f->SetValue(0, 0.1 + 0.01 * n);
    f->Update();
  }
  EXPECT_EQ(2, helper->GetInteractiveSampleRate());
  helper->EndInteraction();
  EXPECT_EQ(1, f->GetSampleRate()[0]);
}

}  // namespace

namespace {

TEST(VtkSampleRate, SingleSliceGivesTheSubsampledSlicesLines) {
  // A 1-sample-thick image goes through the 2D core; the sample rate applies in its plane.
  const auto vol = image_of(dg::field_kind::sphere, {45, 38, 1});
  vtkNew<vtkFleetFlyingEdges3D> ours;
  ours->SetInputData(vol);
  ours->SetValue(0, 7.0);
  ours->SetSampleRate(3);
  ours->Update();
  vtkNew<vtkExtractVOI> voi;
  voi->SetInputData(vol);
  voi->SetVOI(vol->GetExtent());
  voi->SetSampleRate(3, 3, 3);
  vtkNew<vtkFleetFlyingEdges3D> ref;
  ref->SetInputConnection(voi->GetOutputPort());
  ref->SetValue(0, 7.0);
  ref->Update();
  vtkPolyData* a = ours->GetOutput();
  vtkPolyData* b = ref->GetOutput();
  ASSERT_GT(a->GetNumberOfLines(), 0);
  ASSERT_EQ(b->GetNumberOfLines(), a->GetNumberOfLines());
  ASSERT_NO_FATAL_FAILURE(expect_identical(a, b, "slice"));  // lines: the points, exactly
  // Averaged mode on a slice falls back to strided (with a warning): the same lines.
  ours->SetSampleModeToAveraged();
  ours->GlobalWarningDisplayOff();
  ours->Update();
  EXPECT_EQ(b->GetNumberOfLines(), ours->GetOutput()->GetNumberOfLines());
}

}  // namespace
