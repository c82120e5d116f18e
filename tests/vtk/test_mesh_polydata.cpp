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

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <vector>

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

TEST(MeshPolyData, AttributesEdgeIdsAndIntegerScalarsKeepTheirTypes) {
  // An int16 volume with a two-component double attribute and edge ids: every array keeps the
  // core's type and name, and holds the core's values.
  fleet::data_gen::field_params p;
  p.kind = fleet::data_gen::field_kind::sphere;
  p.dims = {20, 18, 16};
  p.type = fleet::scalar_type::int16;
  const auto vol = fleet::data_gen::make_field(p);
  std::vector<double> attr(static_cast<std::size_t>(2 * vol.sample_count()));
  for (std::size_t i = 0; i < attr.size(); ++i) attr[i] = 0.5 * double(i);
  fleet::contour_options o;
  o.values = {fleet::data_gen::to_stored_value(p, 6.0)};
  o.compute_edge_ids = true;
  o.interpolate.push_back({"velocity", attr.data(), fleet::scalar_type::float64, 2, {0, 0, 0}});
  auto mesh = std::make_shared<fleet::triangle_mesh>();
  fleet::flying_edges_3d(vol.view(), o, *mesh);
  ASSERT_GT(mesh->point_count(), 100);
  auto pd = fleet::vtk::to_polydata(mesh, "density");
  vtkPointData* pt = pd->GetPointData();
  ASSERT_NE(pt->GetScalars(), nullptr);
  EXPECT_STREQ(pt->GetScalars()->GetName(), "density");
  EXPECT_EQ(pt->GetScalars()->GetDataType(), VTK_SHORT);
  vtkDataArray* ids = pt->GetArray("EdgeIds");
  ASSERT_NE(ids, nullptr);
  EXPECT_EQ(ids->GetDataType(), VTK_LONG_LONG);
  vtkDataArray* v = pt->GetArray("velocity");
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->GetDataType(), VTK_DOUBLE);
  EXPECT_EQ(v->GetNumberOfComponents(), 2);
  const auto* av = reinterpret_cast<const double*>(mesh->attributes[0].data());
  const auto* sv = reinterpret_cast<const std::int16_t*>(mesh->scalars.data());
  for (vtkIdType i = 0; i < pd->GetNumberOfPoints(); i += 7) {
    ASSERT_EQ(ids->GetComponent(i, 0), double(mesh->edge_ids[i]));
    ASSERT_EQ(v->GetComponent(i, 1), av[2 * i + 1]);
    ASSERT_EQ(pt->GetScalars()->GetComponent(i, 0), double(sv[i]));
  }
}

TEST(MeshPolyData, SixtyFourBitConnectivity) {
  // Meshes of more than 2^31 - 1 points store 64-bit ids (too large to build here): the same
  // triangles, copied into cells64, must come out as 64-bit cell storage.
  auto mesh = contour(tangle(16), 0.1, false);
  ASSERT_GT(mesh->cell_count(), 0);
  const std::size_t n = static_cast<std::size_t>(3 * mesh->cell_count());
  mesh->cells64.resize(n);
  for (std::size_t i = 0; i < n; ++i) mesh->cells64[i] = mesh->cells[i];
  mesh->use_64bit_ids = true;
  auto pd = fleet::vtk::to_polydata(mesh);
  ASSERT_TRUE(pd->GetPolys()->IsStorage64Bit());
  EXPECT_EQ(pd->GetPolys()->GetConnectivityArray()->GetVoidPointer(0),
            static_cast<void*>(mesh->cells64.data()));
  vtkIdType npts;
  const vtkIdType* pts;
  for (vtkIdType c = 0; c < mesh->cell_count(); ++c) {
    pd->GetPolys()->GetCellAtId(c, npts, pts);
    ASSERT_EQ(npts, 3);
    for (int k = 0; k < 3; ++k) ASSERT_EQ(pts[k], mesh->cells[3 * c + k]);
  }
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
