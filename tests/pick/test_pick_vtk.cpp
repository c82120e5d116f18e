// Picking against VTK's own picker: fleet::pick_surface and vtkFleetSurfacePicker against
// vtkCellPicker (with a vtkStaticCellLocator) on the mesh vtkFleetFlyingEdges3D outputs, on
// synthetic fields and a real MRI volume (skipped where none is installed); the picker's cell id,
// normal and value; its 3D-ray, plain-ray and display-position picks.
#include <gtest/gtest.h>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellPicker.h>
#include <vtkDataArray.h>
#include <vtkDiscreteFlyingEdges3D.h>
#include <vtkNIFTIImageReader.h>
#include <vtkPointData.h>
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
#include <filesystem>
#include <set>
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

/// fleet::pick_labels against vtkCellPicker (with a static locator) on vtkDiscreteFlyingEdges3D's
/// surfaces of every label of @p image: the same hit position; the same label, or, where the
/// two labels meet there (VTK's picker takes either side's triangle), a cell holding both.
/// Returns the rays both hit at the same place.
int compare_labels_with_cell_picker(vtkImageData* image, int rays, unsigned seed,
                                    int max_disagree, const std::string& name) {
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  std::set<double> present;
  for (vtkIdType i = 0; i < scalars->GetNumberOfTuples(); ++i) present.insert(scalars->GetTuple1(i));
  present.erase(0.0);
  vtkNew<vtkDiscreteFlyingEdges3D> discrete;
  discrete->SetInputData(image);
  int n_values = 0;
  for (double l : present) discrete->SetValue(n_values++, l);
  discrete->ComputeNormalsOff();
  discrete->ComputeScalarsOn();
  discrete->Update();
  vtkPolyData* out = discrete->GetOutput();
  EXPECT_GT(out->GetNumberOfCells(), 100) << name;
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(out);
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  vtkNew<vtkRenderer> renderer;
  renderer->AddActor(actor);
  vtkNew<vtkRenderWindow> window;  // never rendered: the picker asks the renderer's camera
  window->SetSize(400, 300);
  window->AddRenderer(renderer);
  window->SetOffScreenRendering(1);
  renderer->ResetCamera();
  vtkNew<vtkStaticCellLocator> locator;
  locator->SetDataSet(out);
  locator->BuildLocator();
  vtkNew<vtkCellPicker> cell_picker;
  cell_picker->AddLocator(locator);
  cell_picker->SetTolerance(1e-9);
  vtkDataArray* out_labels = out->GetPointData()->GetScalars();

  const std::optional<fleet::volume_view> view = fleet::test::view_of(image);
  EXPECT_TRUE(view.has_value()) << name << ": scalars of VTK type " << scalars->GetDataType();
  if (!view) return 0;
  const fleet::volume_view& v = *view;
  auto sample = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    int ijk[3] = {int(i), int(j), int(k)};
    return scalars->GetTuple1(image->ComputePointId(ijk));
  };

  double b[6];
  image->GetBounds(b);
  const vec3 c = {(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2};
  const double ext_len = std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) +
                                   (b[5] - b[4]) * (b[5] - b[4]));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  int same = 0, disagree = 0, other_side = 0;
  for (int n = 0; n < rays; ++n) {
    double p1[3], p2[3];
    for (int a = 0; a < 3; ++a) {
      p1[a] = c[a] + u(rng) * 2.0 * ext_len;
      p2[a] = c[a] + u(rng) * 0.6 * ext_len;
    }
    const double len = dist(p1, p2);
    for (int a = 0; a < 3; ++a) p2[a] = p1[a] + (p2[a] - p1[a]) / len * 3.0 * ext_len;
    const int ref = cell_picker->Pick3DPoint(p1, p2, renderer);
    fleet::pick_ray ray;
    ray.origin = {p1[0], p1[1], p1[2]};
    ray.direction = {p2[0] - p1[0], p2[1] - p1[1], p2[2] - p1[2]};
    ray.max_distance = 3.0 * ext_len;
    const auto hit = fleet::pick_labels(v, ray);
    if (bool(ref) != hit.has_value()) {
      ++disagree;
      continue;
    }
    if (!hit) continue;
    const double* rp = cell_picker->GetPickPosition();
    EXPECT_LT(dist(rp, hit->position.data()), 1e-5 * ext_len) << name << " ray " << n;
    if (dist(rp, hit->position.data()) < 1e-5 * ext_len) ++same;
    vtkNew<vtkIdList> ids;
    out->GetCellPoints(cell_picker->GetCellId(), ids);
    const double vtk_label = out_labels->GetTuple1(ids->GetId(0));
    if (vtk_label != hit->label) {
      ++other_side;
      bool has_ours = false, has_vtks = false;
      for (int q = 0; q < 8; ++q) {
        const double s8 = sample(hit->cell[0] + (q & 1), hit->cell[1] + ((q >> 1) & 1),
                                 hit->cell[2] + ((q >> 2) & 1));
        has_ours = has_ours || s8 == hit->label;
        has_vtks = has_vtks || s8 == vtk_label;
      }
      EXPECT_TRUE(has_ours && has_vtks)
          << name << " ray " << n << ": Fleet picked label " << hit->label << ", VTK "
          << vtk_label << ", not both in the hit cell";
      // Where two labels' surfaces meet at the hit, Fleet names the one the ray enters.
      EXPECT_TRUE(hit->entering) << name << " ray " << n << ": Fleet picked label " << hit->label
                                 << " (left), VTK " << vtk_label;
    }
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_LE(disagree, max_disagree) << name;
  // VTK takes either side's triangle where two labels meet; most hits are elsewhere.
  EXPECT_LT(other_side, same / 2 + 1) << name;
  return same;
}

TEST(PickVtk, LabelMapAgreesWithCellPickerOnDiscreteFlyingEdges) {
  vtkNew<vtkImageData> img;
  img->SetDimensions(30, 28, 26);
  img->SetSpacing(0.8, 1.1, 0.9);
  img->SetOrigin(-4, 3, 1);
  img->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* p = static_cast<unsigned char*>(img->GetScalarPointer());
  for (int k = 0; k < 26; ++k)
    for (int j = 0; j < 28; ++j)
      for (int i = 0; i < 30; ++i) {
        const double x = i - 14.2, y = j - 13.1, z = k - 12.7, r = std::sqrt(x * x + y * y + z * z);
        *p++ = r < 4 ? 5 : (std::abs(x) < 7 && std::abs(y) < 6 && std::abs(z) < 6) ? 3
                       : r < 11.5                                               ? (x > 0 ? 2 : 1)
                                                                                : 0;
      }
  EXPECT_GT(compare_labels_with_cell_picker(img, 800, 7, 4, "synthetic labels"), 300);
}

TEST(PickVtk, RealSegmentationAgreesWithCellPicker) {
  const char* path =
      "/usr/share/doc/insighttoolkit5-examples/examples/Data/KmeansTest_T1KmeansPrelimSegmentation.nii.gz";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no " << path << " (insighttoolkit5-examples)";
  vtkNew<vtkNIFTIImageReader> reader;
  reader->SetFileName(path);
  reader->Update();
  EXPECT_GT(compare_labels_with_cell_picker(reader->GetOutput(), 500, 8, 6, "k-means segmentation"),
            150);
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
