// Flying Edges 3D gives VTK's own triangles: the core's case table is
// vtkMarchingCubesTriangleCases renumbered (read from the VTK this test links), and the core's
// output equals vtkMarchingCubes' and vtkFlyingEdges3D's as oriented triangles, diagonal for
// diagonal, on every cube case, on synthetic fields and on a real MRI volume. (tests/vtk
// compares the VTK filter's other outputs: normals, gradients, attributes.)
#include <gtest/gtest.h>

#include <vtkFlyingEdges3D.h>
#include <vtkHexahedron.h>
#include <vtkImageData.h>
#include <vtkMarchingCubes.h>
#include <vtkMarchingCubesTriangleCases.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "fleet/data_gen.h"
#include "fleet/flying_edges.h"
#include "flying_edges/case_tables.h"
#include "support/fleet_mesh.h"
#include "support/mesh_compare.h"
#include "support/triangle_compare.h"
#include "support/vtk_filter_checks.h"
#include "support/vtk_image.h"
#include "support/vtk_mesh.h"
#include "support/vtk_sequential.h"

namespace {

using fleet::test::plain_mesh;

// --- The table ------------------------------------------------------------------------------

// VTK's corner (vtkHexahedron order, which vtkMarchingCubes indexes its cases by) of each of
// Fleet's corners, found by position.
std::array<int, 8> vtk_corners() {
  vtkNew<vtkHexahedron> hex;
  const double* pc = hex->GetParametricCoords();
  std::array<int, 8> m{};
  m.fill(-1);
  for (int c = 0; c < 8; ++c)
    for (int v = 0; v < 8; ++v)
      if (pc[3 * v] == (c & 1) && pc[3 * v + 1] == ((c >> 1) & 1) &&
          pc[3 * v + 2] == ((c >> 2) & 1))
        m[c] = v;
  return m;
}

TEST(VtkTriangles, EveryCaseIsVtkMarchingCubesTriangleCases) {
  const auto corner = vtk_corners();
  for (int c = 0; c < 8; ++c) ASSERT_GE(corner[c], 0) << "corner " << c;
  // Fleet's edge of each VTK edge, from the core's own kEdgeCorners.
  std::array<int, 12> edge{};
  for (int ve = 0; ve < 12; ++ve) {
    const vtkIdType* p = vtkHexahedron::GetEdgeArray(ve);
    edge[ve] = -1;
    for (int e = 0; e < 12; ++e) {
      const int a = corner[fleet::detail::kEdgeCorners[e][0]],
                b = corner[fleet::detail::kEdgeCorners[e][1]];
      if ((p[0] == a && p[1] == b) || (p[0] == b && p[1] == a)) edge[ve] = e;
    }
    ASSERT_GE(edge[ve], 0) << "VTK edge " << ve;
  }
  const vtkMarchingCubesTriangleCases* vtk = vtkMarchingCubesTriangleCases::GetCases();
  const auto& ours = fleet::detail::cube_cases();
  for (int k = 0; k < 256; ++k) {
    int index = 0;
    for (int c = 0; c < 8; ++c)
      if ((k >> c) & 1) index |= 1 << corner[c];
    std::vector<int> want;
    for (const EDGE_LIST* e = vtk[index].edges; *e >= 0; ++e) want.push_back(edge[*e]);
    const fleet::detail::cube_case& cs = ours[k];
    std::vector<int> have(cs.edges.begin(), cs.edges.begin() + 3 * cs.triangles);
    EXPECT_EQ(have, want) << "case " << k << " (VTK's case " << index << ")";
    // The mask is the crossed edges, which are the edges the triangles use.
    unsigned used = 0;
    for (int e : want) used |= 1u << e;
    EXPECT_EQ(cs.edge_mask, used) << "case " << k;
  }
}

// --- Oriented triangles -----------------------------------------------------------------------

template <class Filter>
vtkSmartPointer<vtkPolyData> vtk_contour(vtkImageData* img, double value) {
  vtkNew<Filter> f;
  f->SetInputData(img);
  f->SetValue(0, value);
  f->SetComputeNormals(false);
  f->SetComputeGradients(false);
  f->SetComputeScalars(false);
  f->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(f->GetOutput());
  return out;
}

/// The core on @p img's scalars (contiguous, one component).
plain_mesh fleet_contour(vtkImageData* img, fleet::scalar_type type, double value) {
  fleet::volume_view v;
  v.data = img->GetScalarPointer();
  v.type = type;
  int ext[6];
  img->GetExtent(ext);
  for (int a = 0; a < 3; ++a) {
    v.dims[a] = ext[2 * a + 1] - ext[2 * a] + 1;
    v.extent_begin[a] = ext[2 * a];
    v.origin[a] = img->GetOrigin()[a];
    v.spacing[a] = img->GetSpacing()[a];
  }
  fleet::contour_options o;
  o.values = {value};
  fleet::triangle_mesh m;
  fleet::flying_edges_3d(v, o, m);
  return fleet::test::to_plain(m);
}

/// Fleet's triangles on @p img at @p value are vtkMarchingCubes' and vtkFlyingEdges3D's.
void expect_vtk_triangles(vtkImageData* img, fleet::scalar_type type, double value,
                          const std::string& what) {
  const plain_mesh ours = fleet_contour(img, type, value);
  const auto g = fleet::test::transform_of(img);
  const plain_mesh mc = fleet::test::to_plain(vtk_contour<vtkMarchingCubes>(img, value));
  const plain_mesh fe = fleet::test::to_plain(vtk_contour<vtkFlyingEdges3D>(img, value));
  for (const auto& [name, ref] :
       {std::pair{"vtkMarchingCubes", &mc}, std::pair{"vtkFlyingEdges3D", &fe}}) {
    const fleet::test::triangle_diff d = fleet::test::compare_triangles(ours, *ref, g);
    EXPECT_GT(d.kept_a, 0) << what;
    EXPECT_EQ(d.kept_a, d.kept_b) << what << " against " << name;
    EXPECT_EQ(d.only_a + d.only_b, 0) << what << " against " << name << ": " << d.only_a
                                      << " triangles of " << d.kept_a << " differ; " << d.example;
  }
}

TEST(VtkTriangles, EveryCubeCaseGivesVtkMarchingCubesTrianglesInOrder) {
  for (int k = 0; k < 256; ++k) {
    const auto img = fleet::test::to_image(fleet::data_gen::make_cube_case(k));
    const plain_mesh ours = fleet_contour(img, fleet::scalar_type::float32, 0.5);
    const plain_mesh mc = fleet::test::to_plain(vtk_contour<vtkMarchingCubes>(img, 0.5));
    const plain_mesh fe = fleet::test::to_plain(vtk_contour<vtkFlyingEdges3D>(img, 0.5));
    // One cell: both write its case's triangles in table order, so the two lists name the same
    // points vertex for vertex.
    auto positions = [](const plain_mesh& m) {
      std::vector<std::array<double, 3>> p;
      for (const auto& t : m.triangles)
        for (int n = 0; n < 3; ++n) p.push_back(m.points[static_cast<std::size_t>(t[n])]);
      return p;
    };
    auto near = [](const std::vector<std::array<double, 3>>& x,
                   const std::vector<std::array<double, 3>>& y) {
      if (x.size() != y.size()) return false;
      for (std::size_t i = 0; i < x.size(); ++i)
        for (int a = 0; a < 3; ++a)
          if (std::abs(x[i][a] - y[i][a]) > 1e-6) return false;
      return true;
    };
    EXPECT_TRUE(near(positions(ours), positions(mc)))
        << "case " << k << " against vtkMarchingCubes";
    const fleet::test::triangle_diff d = fleet::test::compare_triangles(ours, fe, fleet::test::transform_of(img));
    EXPECT_EQ(d.kept_a, d.kept_b) << "case " << k;
    EXPECT_EQ(d.only_a + d.only_b, 0) << "case " << k << " against vtkFlyingEdges3D: " << d.example;
  }
}

class VtkTrianglesOnFields : public ::testing::TestWithParam<fleet::data_gen::field_kind> {};

TEST_P(VtkTrianglesOnFields, SameOrientedTriangles) {
  fleet::data_gen::field_params p;
  p.kind = GetParam();
  p.dims = {47, 39, 43};
  p.periods = 3;
  const auto vol = fleet::data_gen::make_field(p);
  const auto img = fleet::test::to_image(vol);
  double range[2];
  img->GetPointData()->GetScalars()->GetRange(range);
  // Values inside the range, and one that equals a sample exactly (points on corners, welded,
  // and the triangles they flatten, dropped).
  const double exact =
      img->GetPointData()->GetScalars()->GetComponent(21 * 39 * 47 + 17 * 47 + 13, 0);
  for (double iso :
       {range[0] + 0.3 * (range[1] - range[0]), range[0] + 0.55 * (range[1] - range[0]), exact})
    expect_vtk_triangles(
        img, p.type, iso,
        std::string(fleet::data_gen::field_kind_name(p.kind)) + " at " + std::to_string(iso));
}

INSTANTIATE_TEST_SUITE_P(
    Fields, VtkTrianglesOnFields,
    ::testing::Values(fleet::data_gen::field_kind::sphere, fleet::data_gen::field_kind::gyroid,
                      fleet::data_gen::field_kind::tangle, fleet::data_gen::field_kind::wavelet),
    [](const auto& p) { return std::string(fleet::data_gen::field_kind_name(p.param)); });

TEST(VtkTriangles, RealMriVolumeGivesVtkTriangles) {
  FLEET_SKIP_LARGE_VTK_COMPARISON_UNDER_TSAN();
  const auto reader = fleet::test::read_mri_volume();
  if (!reader) GTEST_SKIP() << "no MRI volume (install insighttoolkit5-examples)";
  vtkImageData* img = reader->GetOutput();
  ASSERT_EQ(img->GetNumberOfScalarComponents(), 1);
  fleet::scalar_type type;
  switch (img->GetScalarType()) {
    case VTK_SHORT: type = fleet::scalar_type::int16; break;
    case VTK_UNSIGNED_CHAR: type = fleet::scalar_type::uint8; break;
    case VTK_UNSIGNED_SHORT: type = fleet::scalar_type::uint16; break;
    case VTK_FLOAT: type = fleet::scalar_type::float32; break;
    default: GTEST_SKIP() << "MRI volume of VTK scalar type " << img->GetScalarType();
  }
  for (double iso : {30.0, 80.0, 100.0, 151.5})
    expect_vtk_triangles(img, type, iso, "MRI at " + std::to_string(iso));
}

}  // namespace
