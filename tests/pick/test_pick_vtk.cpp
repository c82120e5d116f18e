// Picking against VTK's own picker: fleet::pick_surface and vtkFleetSurfacePicker against
// vtkCellPicker (with a vtkStaticCellLocator) on the mesh vtkFleetFlyingEdges3D outputs, on
// synthetic fields and a real MRI volume (skipped where none is installed); the picker's cell id,
// normal and value; its 3D-ray, plain-ray and display-position picks.
#include <gtest/gtest.h>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellPicker.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkStaticCellLocator.h>

#include <array>
#include <cmath>
#include <random>
#include <string>

#include "fleet/data_gen.h"
#include "fleet/pick.h"
#include "fleet/vtk/vtkFleetFlyingEdges3D.h"
#include "fleet/vtk/vtkFleetSurfacePicker.h"
#include "support/vtk_filter_checks.h"
#include "support/vtk_image.h"
#include "support/vtk_sequential.h"

namespace {

namespace dg = fleet::data_gen;
using vec3 = std::array<double, 3>;

double dist(const double* a, const double* b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

/// A scene with the filter's output in a renderer (never rendered), vtkCellPicker on it with a
/// static cell locator, and Fleet's picker on the filter.
struct scene {
  vtkNew<vtkFleetFlyingEdges3D> filter;
  vtkNew<vtkPolyDataMapper> mapper;
  vtkNew<vtkActor> actor;
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkRenderWindow> window;
  vtkNew<vtkCellPicker> cell_picker;
  vtkNew<vtkStaticCellLocator> locator;
  vtkNew<vtkFleetSurfacePicker> picker;

  scene(vtkImageData* image, double value) {
    filter->SetInputData(image);
    filter->SetValue(0, value);
    filter->Update();
    mapper->SetInputConnection(filter->GetOutputPort());
    mapper->Update();
    actor->SetMapper(mapper);
    renderer->AddActor(actor);
    window->SetSize(400, 300);
    window->AddRenderer(renderer);
    window->SetOffScreenRendering(1);
    renderer->ResetCamera();
    locator->SetDataSet(filter->GetOutput());
    locator->BuildLocator();
    cell_picker->AddLocator(locator);
    cell_picker->SetTolerance(1e-9);
    picker->SetSurfaceFilter(filter);
  }
};

/// Random rays through the image's bounds; both pickers on each. Returns the number of rays both
/// hit at the same place; fails past @p max_disagree rays where one hits and the other does not
/// (grazing rays, which either may take).
int compare_with_cell_picker(scene& s, vtkImageData* image, int rays, unsigned seed,
                             int max_disagree, const std::string& name) {
  double b[6];
  image->GetBounds(b);
  const vec3 c = {(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2};
  const double ext = std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) +
                               (b[5] - b[4]) * (b[5] - b[4]));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  int same = 0, disagree = 0;
  vtkPolyData* out = s.filter->GetOutput();
  for (int n = 0; n < rays; ++n) {
    double p1[3], p2[3];
    for (int a = 0; a < 3; ++a) {
      p1[a] = c[a] + u(rng) * 2.0 * ext;
      p2[a] = c[a] + u(rng) * 0.6 * ext;
    }
    const double len = dist(p1, p2);
    // Long enough to cross the whole volume.
    for (int a = 0; a < 3; ++a) p2[a] = p1[a] + (p2[a] - p1[a]) / len * 3.0 * ext;
    const int ref = s.cell_picker->Pick3DPoint(p1, p2, s.renderer);
    const double dir[3] = {p2[0] - p1[0], p2[1] - p1[1], p2[2] - p1[2]};
    const int ours = s.picker->Pick3DRay(p1, dir);
    if (ref != ours) {
      ++disagree;
      continue;
    }
    if (!ours) continue;
    const double* rp = s.cell_picker->GetPickPosition();
    const double* op = s.picker->GetPickPosition();
    EXPECT_LT(dist(rp, op), 1e-5 * ext) << name << " ray " << n;
    if (dist(rp, op) < 1e-5 * ext) ++same;
    // The cell id is the output's triangle holding the hit: vtkCellPicker's own, unless the ray
    // met two triangles at the same point (an edge or a vertex) and each took another.
    const vtkIdType id = s.picker->GetCellId();
    EXPECT_GE(id, 0) << name << " ray " << n;
    if (id >= 0 && id != s.cell_picker->GetCellId()) {
      vtkNew<vtkIdList> a, bb;
      out->GetCellPoints(id, a);
      out->GetCellPoints(s.cell_picker->GetCellId(), bb);
      int shared = 0;
      for (vtkIdType i = 0; i < 3; ++i)
        for (vtkIdType j = 0; j < 3; ++j) shared += a->GetId(i) == bb->GetId(j);
      EXPECT_GE(shared, 1) << name << " ray " << n << ": cell " << id << " vs "
                           << s.cell_picker->GetCellId();
    }
    // Normals: vtkCellPicker interpolates the output's point normals too.
    const double* rn = s.cell_picker->GetPickNormal();
    const double* on = s.picker->GetPickNormal();
    const double dot = rn[0] * on[0] + rn[1] * on[1] + rn[2] * on[2];
    EXPECT_GT(dot, 0.999) << name << " ray " << n;
    EXPECT_EQ(s.picker->GetPickedValue(), s.filter->GetValue(0));
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_LE(disagree, max_disagree) << name;
  return same;
}

vtkSmartPointer<vtkImageData> field_image(dg::field_kind kind, std::array<std::int64_t, 3> dims,
                                          std::array<double, 3> spacing = {1, 1, 1},
                                          std::array<double, 3> origin = {0, 0, 0}) {
  dg::field_params p;
  p.kind = kind;
  p.dims = dims;
  p.spacing = spacing;
  p.origin = origin;
  p.periods = 2.0;
  return fleet::test::to_image(dg::make_field(p));
}

TEST(PickVtk, SphereAgreesWithCellPicker) {
  auto img = field_image(dg::field_kind::sphere, {40, 36, 32}, {0.5, 0.7, 0.9}, {-3, 2, 1});
  scene s(img, 7.0);
  EXPECT_GT(compare_with_cell_picker(s, img, 1500, 1, 3, "sphere"), 300);
}

TEST(PickVtk, GyroidAgreesWithCellPicker) {
  auto img = field_image(dg::field_kind::gyroid, {48, 40, 44});
  scene s(img, 0.2);
  EXPECT_GT(compare_with_cell_picker(s, img, 1500, 2, 5, "gyroid"), 800);
}

TEST(PickVtk, WaveletAgreesWithCellPicker) {
  dg::field_params p = dg::vtk_wavelet_params({-20, 20, -15, 18, -10, 12});
  auto img = fleet::test::to_image(dg::make_field(p));
  scene s(img, 157.09);
  EXPECT_GT(compare_with_cell_picker(s, img, 1500, 3, 3, "wavelet"), 300);
}

TEST(PickVtk, RealMriAgreesWithCellPicker) {
  const auto reader = fleet::test::read_mri_volume();
  if (!reader) GTEST_SKIP() << "no MRI volume (install insighttoolkit5-examples)";
  vtkImageData* img = reader->GetOutput();
  for (double iso : {80.0, 151.5}) {
    scene s(img, iso);
    EXPECT_GT(compare_with_cell_picker(s, img, 800, 4, 8, "MRI at " + std::to_string(iso)), 100);
  }
}

TEST(PickVtk, PickerFollowsTheFiltersValueAndSampleRate) {
  auto img = field_image(dg::field_kind::sphere, {33, 33, 33});
  scene s(img, 10.0);
  const double o[3] = {-20, 16, 16}, d[3] = {1, 0, 0};
  ASSERT_TRUE(s.picker->Pick3DRay(o, d));
  EXPECT_NEAR(s.picker->GetPickPosition()[0], 6.0, 1e-3);
  EXPECT_NEAR(s.picker->GetPickNormal()[0], 1.0, 1e-3);  // against the gradient: outwards here
  EXPECT_NEAR(s.picker->GetPickDistance(), 26.0, 1e-3);
  EXPECT_EQ(s.picker->GetCellIJK()[0], 6);
  // A new value: no rebuild, the new surface (and, once the filter ran, its cell id).
  s.filter->SetValue(0, 12.0);
  ASSERT_TRUE(s.picker->Pick3DRay(o, d));
  EXPECT_NEAR(s.picker->GetPickPosition()[0], 4.0, 1e-3);
  s.filter->Update();
  ASSERT_TRUE(s.picker->Pick3DRay(o, d));
  const vtkIdType id = s.picker->GetCellId();
  ASSERT_GE(id, 0);
  vtkNew<vtkIdList> pts;
  s.filter->GetOutput()->GetCellPoints(id, pts);
  for (vtkIdType q = 0; q < 3; ++q) {
    double x[3];
    s.filter->GetOutput()->GetPoint(pts->GetId(q), x);
    EXPECT_NEAR(x[0], 4.0, 1.0);
  }
  // Two values: the nearer surface wins, with its value; the cell id is in that value's part.
  s.filter->SetValue(1, 6.0);
  s.filter->Update();
  const double inside[3] = {16, 16, 16};
  ASSERT_TRUE(s.picker->Pick3DRay(inside, d));
  EXPECT_EQ(s.picker->GetPickedValue(), 6.0);
  EXPECT_NEAR(s.picker->GetPickPosition()[0], 22.0, 1e-3);
  ASSERT_GE(s.picker->GetCellId(), 0);
  s.filter->GetOutput()->GetCellPoints(s.picker->GetCellId(), pts);
  double x[3];
  s.filter->GetOutput()->GetPoint(pts->GetId(0), x);
  EXPECT_NEAR(x[0], 22.0, 1.0);
  // A strided sample rate: the drawn (coarse) surface is picked.
  s.filter->SetNumberOfContours(1);
  s.filter->SetValue(0, 10.0);
  s.filter->SetSampleRate(4);
  s.filter->Update();
  ASSERT_TRUE(s.picker->Pick3DRay(o, d));
  ASSERT_GE(s.picker->GetCellId(), 0);
  s.filter->GetOutput()->GetCellPoints(s.picker->GetCellId(), pts);
  s.filter->GetOutput()->GetPoint(pts->GetId(0), x);
  EXPECT_NEAR(x[0], s.picker->GetPickPosition()[0], 4.0);
}

TEST(PickVtk, Pick3DRayOrientationAndDisplayPick) {
  auto img = field_image(dg::field_kind::sphere, {33, 33, 33});
  scene s(img, 10.0);
  // Orientation (angle, axis) turns the view direction (0, 0, -1): none is straight down -z.
  double pos[3] = {16, 16, 40};
  double none[4] = {0, 0, 0, 1};
  ASSERT_TRUE(s.picker->Pick3DRay(pos, none, s.renderer));
  EXPECT_NEAR(s.picker->GetPickPosition()[2], 26.0, 1e-3);
  ASSERT_TRUE(s.cell_picker->Pick3DRay(pos, none, s.renderer));
  EXPECT_LT(dist(s.cell_picker->GetPickPosition(), s.picker->GetPickPosition()), 1e-4);
  // 90 degrees about x takes (0, 0, -1) to (0, 1, 0).
  double below[3] = {16, -10, 16};
  double up[4] = {90, 1, 0, 0};
  ASSERT_TRUE(s.picker->Pick3DRay(below, up, s.renderer));
  EXPECT_NEAR(s.picker->GetPickPosition()[1], 6.0, 1e-3);
  ASSERT_TRUE(s.cell_picker->Pick3DRay(below, up, s.renderer));
  EXPECT_LT(dist(s.cell_picker->GetPickPosition(), s.picker->GetPickPosition()), 1e-4);
  // Through the camera: the same points as vtkCellPicker at a grid of pixels.
  s.renderer->GetActiveCamera()->Azimuth(30);
  s.renderer->GetActiveCamera()->Elevation(20);
  s.renderer->ResetCameraClippingRange();
  int hits = 0, mismatch = 0;
  for (int y = 10; y < 300; y += 20)
    for (int x = 10; x < 400; x += 20) {
      const int r = s.cell_picker->Pick(x, y, 0, s.renderer);
      const int o = s.picker->Pick(x, y, 0, s.renderer);
      if (r != o) {
        ++mismatch;
        continue;
      }
      if (!o) continue;
      ++hits;
      EXPECT_LT(dist(s.cell_picker->GetPickPosition(), s.picker->GetPickPosition()), 1e-3)
          << x << "," << y;
    }
  EXPECT_GT(hits, 50);
  EXPECT_LE(mismatch, 2);
}

TEST(PickVtk, ErrorsFailThePick) {
  vtkNew<vtkFleetSurfacePicker> picker;
  fleet::test::error_catcher catcher(picker);
  const double o[3] = {0, 0, 0}, d[3] = {1, 0, 0};
  EXPECT_EQ(picker->Pick3DRay(o, d), 0);  // no filter
  EXPECT_GE(catcher.errors, 1);
  vtkNew<vtkFleetFlyingEdges3D> f;
  picker->SetSurfaceFilter(f);
  EXPECT_EQ(picker->Pick3DRay(o, d), 0);  // no input
  const double zero[3] = {0, 0, 0};
  auto img = field_image(dg::field_kind::sphere, {9, 9, 9});
  f->SetInputData(img);
  f->SetValue(0, 2.0);
  EXPECT_EQ(picker->Pick3DRay(o, zero), 0);  // a zero direction
  EXPECT_GE(catcher.errors, 3);
}

}  // namespace
