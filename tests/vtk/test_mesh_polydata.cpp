// fleet::vtk::to_polydata: a core mesh as a vtkPolyData without a copy. The surface it shows is
// checked against vtkFlyingEdges3D on the same image (the independent reference: same points,
// triangles, normals, gradients, scalars and attributes), and its arrays' lifetime against the
// mesh's: shallow copies keep the mesh alive, the last array to go releases it, a reallocated
// array lets go of it, and a progressive_contour's surfaces reach VTK the same way.
#include <gtest/gtest.h>

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkFloatArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <cstdlib>
#include <memory>

#include "fleet/data_gen.h"
#include "fleet/flying_edges.h"
#include "fleet/flying_edges_2d.h"
#include "fleet/interactive.h"
#include "fleet/vtk/mesh_polydata.h"
#include "support/mesh_compare.h"
#include "support/vtk_image.h"
#include "support/vtk_mesh.h"

namespace {

// The VTK reference runs serially (TSan cannot follow VTK's TBB threads).
const bool kVtkSequential = [] { return setenv("VTK_SMP_BACKEND_IN_USE", "Sequential", 1) == 0; }();

using fleet::test::compare_surfaces;
using fleet::test::to_plain;

fleet::data_gen::volume tangle(int n) {
  fleet::data_gen::field_params p;
  p.kind = fleet::data_gen::field_kind::tangle;
  p.dims = {n, n + 3, n - 2};
  p.spacing = {0.5, 0.25, 1.0};
  p.origin = {-3.0, 1.0, 2.0};
  return fleet::data_gen::make_field(p);
}

std::shared_ptr<fleet::triangle_mesh> contour(const fleet::data_gen::volume& vol, double iso,
                                              bool everything) {
  fleet::contour_options o;
  o.values = {iso};
  o.compute_normals = true;
  o.compute_gradients = everything;
  o.compute_scalars = everything;
  auto mesh = std::make_shared<fleet::triangle_mesh>();
  fleet::flying_edges_3d(vol.view(), o, *mesh);
  return mesh;
}

fleet::test::grid_transform transform_of(const fleet::data_gen::volume& v) {
  fleet::test::grid_transform g;
  for (int a = 0; a < 3; ++a) {
    g.A[4 * a] = v.spacing()[a];
    g.offset[a] = v.origin()[a];
  }
  return g;
}

TEST(MeshPolyData, ShowsTheSurfaceVtkFlyingEdges3DMakes) {
  ASSERT_TRUE(kVtkSequential);
  const auto vol = tangle(33);
  const double iso = 0.1;
  auto pd = fleet::vtk::to_polydata(contour(vol, iso, true), "s");

  auto img = fleet::test::to_image(vol);
  img->GetPointData()->GetScalars()->SetName("s");
  vtkNew<vtkFlyingEdges3D> fe;
  fe->SetInputData(img);
  fe->SetValue(0, iso);
  fe->SetComputeNormals(true);
  fe->SetComputeGradients(true);
  fe->SetComputeScalars(true);
  fe->Update();
  vtkPolyData* ref = fe->GetOutput();
  ASSERT_GT(ref->GetNumberOfPolys(), 1000);

  EXPECT_EQ(pd->GetNumberOfPoints(), ref->GetNumberOfPoints());
  EXPECT_EQ(pd->GetNumberOfPolys(), ref->GetNumberOfPolys());
  EXPECT_EQ(pd->GetNumberOfLines(), 0);
  EXPECT_FALSE(pd->GetPolys()->IsStorage64Bit());
  ASSERT_NE(pd->GetPointData()->GetNormals(), nullptr);
  ASSERT_NE(pd->GetPointData()->GetScalars(), nullptr);
  EXPECT_STREQ(pd->GetPointData()->GetScalars()->GetName(), "s");
  EXPECT_EQ(pd->GetPointData()->GetScalars()->GetDataType(), VTK_FLOAT);
  ASSERT_NE(pd->GetPointData()->GetArray("Gradients"), nullptr);
  const auto d = compare_surfaces(to_plain(pd, "s"), to_plain(ref, "s"), transform_of(vol));
  EXPECT_TRUE(d.same_surface()) << d.first_problem;
  EXPECT_LE(d.max_normal_diff, 1e-5);
  EXPECT_LE(d.max_gradient_diff, 1e-5);
  EXPECT_LE(d.max_scalar_diff, 1e-6);
}

TEST(MeshPolyData, PointsIntoTheMeshWithoutACopy) {
  const auto vol = tangle(24);
  auto mesh = contour(vol, 0.1, false);
  auto pd = fleet::vtk::to_polydata(mesh);
  EXPECT_EQ(pd->GetPoints()->GetData()->GetVoidPointer(0), static_cast<void*>(mesh->points.data()));
  EXPECT_EQ(pd->GetPointData()->GetNormals()->GetVoidPointer(0),
            static_cast<void*>(mesh->normals.data()));
  EXPECT_EQ(pd->GetPolys()->GetConnectivityArray()->GetVoidPointer(0),
            static_cast<void*>(mesh->cells.data()));
  // The offsets are the one array of its own: 0, 3, 6, ...
  vtkDataArray* off = pd->GetPolys()->GetOffsetsArray();
  ASSERT_EQ(off->GetNumberOfTuples(), mesh->cell_count() + 1);
  for (vtkIdType i = 0; i <= mesh->cell_count(); ++i) ASSERT_EQ(off->GetComponent(i, 0), 3.0 * i);
  // Cell by cell the mesh's own ids.
  vtkIdType npts;
  const vtkIdType* pts;
  for (vtkIdType c = 0; c < mesh->cell_count(); c += 97) {
    pd->GetPolys()->GetCellAtId(c, npts, pts);
    ASSERT_EQ(npts, 3);
    for (int v = 0; v < 3; ++v) ASSERT_EQ(pts[v], mesh->cell_vertex(c, v));
  }
}

TEST(MeshPolyData, ArraysKeepTheMeshAliveUntilTheLastGoes) {
  const auto vol = tangle(20);
  auto mesh = contour(vol, 0.1, true);
  std::weak_ptr<const fleet::triangle_mesh> watch = mesh;
  const float first_x = mesh->points[0];
  auto pd = fleet::vtk::to_polydata(std::move(mesh));
  EXPECT_FALSE(watch.expired());  // only the poly data's arrays hold it now

  auto copy = vtkSmartPointer<vtkPolyData>::New();
  copy->ShallowCopy(pd);
  pd = nullptr;
  ASSERT_FALSE(watch.expired());
  EXPECT_EQ(copy->GetPoint(0)[0], double(first_x));

  // A filter-style pass-through: one array outlives both poly data.
  vtkSmartPointer<vtkDataArray> normals = copy->GetPointData()->GetNormals();
  copy = nullptr;
  ASSERT_FALSE(watch.expired());
  EXPECT_EQ(normals->GetNumberOfComponents(), 3);
  normals = nullptr;
  EXPECT_TRUE(watch.expired());
}

TEST(MeshPolyData, AReallocatedArrayLetsGoOfTheMesh) {
  const auto vol = tangle(20);
  auto mesh = contour(vol, 0.1, false);
  std::weak_ptr<const fleet::triangle_mesh> watch = mesh;
  const vtkIdType n = mesh->point_count();
  auto pd = fleet::vtk::to_polydata(std::move(mesh));
  vtkSmartPointer<vtkDataArray> normals = pd->GetPointData()->GetNormals();
  const double last = normals->GetComponent(n - 1, 2);
  pd = nullptr;
  ASSERT_FALSE(watch.expired());
  // Growing the array copies it into VTK's own memory and releases the mesh's.
  normals->InsertNextTuple3(0.0, 0.0, 1.0);
  EXPECT_TRUE(watch.expired());
  EXPECT_EQ(normals->GetNumberOfTuples(), n + 1);
  EXPECT_EQ(normals->GetComponent(n - 1, 2), last);
}

TEST(MeshPolyData, LinesFromThe2DCoreAndAnEmptyMesh) {
  fleet::data_gen::field_params p;
  p.kind = fleet::data_gen::field_kind::sphere;
  p.dims = {40, 30, 1};
  const auto img = fleet::data_gen::make_field(p);
  fleet::contour_2d_options o;
  o.values = {fleet::data_gen::suggested_iso_value(p)};
  auto lines = std::make_shared<fleet::triangle_mesh>();
  fleet::flying_edges_2d(img.view(), o, *lines);
  ASSERT_GT(lines->cell_count(), 10);
  auto pd = fleet::vtk::to_polydata(lines);
  EXPECT_EQ(pd->GetNumberOfPolys(), 0);
  EXPECT_EQ(pd->GetNumberOfLines(), lines->cell_count());
  EXPECT_EQ(pd->GetLines()->GetOffsetsArray()->GetComponent(1, 0), 2.0);

  auto empty = fleet::vtk::to_polydata(contour(tangle(12), 1e9, false));
  EXPECT_EQ(empty->GetNumberOfPoints(), 0);
  EXPECT_EQ(empty->GetNumberOfPolys(), 0);
}

TEST(MeshPolyData, RefusesNullAndInconsistentMeshes) {
  EXPECT_THROW(fleet::vtk::to_polydata(nullptr), fleet::error);
  auto bad = std::make_shared<fleet::triangle_mesh>();
  bad->layout.points = 10;  // no buffers behind it
  EXPECT_THROW(fleet::vtk::to_polydata(bad), fleet::error);
}

TEST(MeshPolyData, ProgressiveSurfacesGoToVtkAndBackToTheSession) {
  const auto vol = tangle(40);
  fleet::interactive_options io;
  io.preview_rate = {2, 2, 2};
  fleet::progressive_contour session(vol.view(), io);
  const fleet::interactive_result low = session.request(0.1);
  auto full = session.wait(30.0);
  ASSERT_TRUE(full.has_value());
  ASSERT_TRUE(full->full_resolution());
  auto shown = fleet::vtk::to_polydata(full->mesh);
  EXPECT_EQ(shown->GetNumberOfPolys(), full->mesh->cell_count());
  EXPECT_EQ(shown->GetPoints()->GetData()->GetVoidPointer(0),
            static_cast<const void*>(full->mesh->points.data()));
  std::weak_ptr<const fleet::triangle_mesh> watch = full->mesh;
  full.reset();
  EXPECT_FALSE(watch.expired());  // VTK still shows it: the session must not reuse it
  // The surface on screen is the one the core makes for the full volume.
  auto direct = contour(vol, 0.1, false);
  EXPECT_EQ(shown->GetNumberOfPoints(), direct->point_count());
  for (vtkIdType i = 0; i < shown->GetNumberOfPoints(); i += 53)
    for (int r = 0; r < 3; ++r) ASSERT_EQ(shown->GetPoint(i)[r], double(direct->points[3 * i + r]));
  shown = nullptr;
  EXPECT_TRUE(watch.expired());
  EXPECT_GT(low.mesh->cell_count(), 0);
}

}  // namespace
