// fleet::cut_plane against VTK's own plane cutters, the independent references:
// vtkFlyingEdgesPlaneCutter (the same classification, so the same points and triangles, on
// every plane, degenerate ones included; planes facing x, whose rows Fleet runs along y or z,
// are here only where that holds too: fleet/plane_cut.h) and vtkCutter with a vtkPlane (synchronized templates
// over the plane function evaluated at every sample: the same polygons wherever no sample lies
// exactly on the plane). Welded surfaces are compared cell by cell (support/mesh_compare.h),
// interpolated values within float rounding.
#include <gtest/gtest.h>

#include <vtkCutter.h>
#include <vtkDataArray.h>
#include <vtkFlyingEdgesPlaneCutter.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkNew.h>
#include <vtkPlane.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkShortArray.h>
#include <vtkSmartPointer.h>
#include <vtkFloatArray.h>

#include <array>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "fleet/data_gen.h"
#include "fleet/plane_cut.h"
#include "support/fleet_mesh.h"
#include "support/mesh_compare.h"
#include "support/vtk_filter_checks.h"
#include "support/vtk_image.h"
#include "support/vtk_leak_scope.h"
#include "support/vtk_mesh.h"
#include "support/vtk_sequential.h"

namespace {

using fleet::test::compare_surfaces;
using fleet::test::plain_mesh;
using fleet::test::to_image;
using fleet::test::to_plain;
using fleet::test::transform_of;
using V3 = std::array<double, 3>;

struct plane {
  std::string name;
  V3 origin, normal;
};

/// World position of continuous index @p ijk (counted from the first sample) of @p img.
V3 world_of(vtkImageData* img, const V3& ijk) {
  const fleet::test::grid_transform g = transform_of(img);
  V3 w;
  for (int r = 0; r < 3; ++r)
    w[r] = g.offset[r] + g.A[3 * r] * ijk[0] + g.A[3 * r + 1] * ijk[1] + g.A[3 * r + 2] * ijk[2];
  return w;
}

/// A world normal whose index-space image is @p n (n_world = A^-T n for diagonal A; for the
/// tests' rotations the direction's own rows do the rest).
V3 world_normal(vtkImageData* img, const V3& n) {
  const double* sp = img->GetSpacing();
  const double* d = img->GetDirectionMatrix()->GetData();
  const V3 s = {n[0] / sp[0], n[1] / sp[1], n[2] / sp[2]};
  V3 w;
  for (int r = 0; r < 3; ++r) w[r] = d[3 * r] * s[0] + d[3 * r + 1] * s[1] + d[3 * r + 2] * s[2];
  return w;
}

/// Planes given in index space (through index points, index normals), mapped to the world.
std::vector<plane> planes_for(vtkImageData* img) {
  int dims[3];
  img->GetDimensions(dims);
  const double mx = dims[0] - 1, my = dims[1] - 1, mz = dims[2] - 1;
  const double cx = std::floor(mx / 2), cy = std::floor(my / 2), cz = std::floor(mz / 2);
  std::vector<std::pair<std::string, std::pair<V3, V3>>> idx = {
      {"x between samples", {{cx + 0.37, cy, cz}, {1, 0, 0}}},
      {"y between samples", {{cx, cy + 0.61, cz}, {0, 1, 0}}},
      {"z between samples", {{cx, cy, cz + 0.25}, {0, 0, 1}}},
      {"-z between samples", {{cx, cy, cz + 0.25}, {0, 0, -1}}},
      {"x at a sample", {{cx, cy, cz}, {1, 0, 0}}},
      {"-x at a sample", {{cx, cy, cz}, {-1, 0, 0}}},
      {"y at a sample", {{cx, cy, cz}, {0, 1, 0}}},
      {"-y at a sample", {{cx, cy, cz}, {0, -1, 0}}},
      {"z at a sample", {{cx, cy, cz}, {0, 0, 1}}},
      {"-z at a sample", {{cx, cy, cz}, {0, 0, -1}}},
      {"x min face", {{0, cy, cz}, {1, 0, 0}}},
      {"-x min face", {{0, cy, cz}, {-1, 0, 0}}},
      {"x max face", {{mx, cy, cz}, {1, 0, 0}}},
      {"-x max face", {{mx, cy, cz}, {-1, 0, 0}}},
      {"y min face", {{cx, 0, cz}, {0, 1, 0}}},
      {"-y max face", {{cx, my, cz}, {0, -1, 0}}},
      {"z min face", {{cx, cy, 0}, {0, 0, 1}}},
      {"-z min face", {{cx, cy, 0}, {0, 0, -1}}},
      {"z max face", {{cx, cy, mz}, {0, 0, 1}}},
      {"oblique", {{cx + 0.3, cy - 0.2, cz + 0.1}, {0.3, 0.5, 0.81}}},
      // Facing x: Fleet's rows run along y, then z (fleet/plane_cut.h), VTK's along x.
      {"oblique facing x", {{cx + 0.31, cy - 0.17, cz + 0.23}, {0.81, 0.5, 0.3}}},
      {"oblique facing -x", {{cx - 0.29, cy + 0.13, cz - 0.21}, {-0.9, 0.42, -0.1}}},
      {"oblique steep", {{cx, cy, cz + 0.4}, {0.05, -0.02, 1}}},
      {"oblique along x", {{cx, cy + 0.3, cz}, {0.01, 1, 1}}},
      {"oblique through samples", {{cx, cy, cz}, {1, 1, 0}}},
      {"diagonal through samples", {{cx, cy, cz}, {1, -1, 1}}},
      {"corner only", {{0, 0, 0}, {1, 1, 1}}},
      {"-corner only", {{0, 0, 0}, {-1, -1, -1}}},
      {"far corner only", {{mx, my, mz}, {1, 1, 1}}},
      {"edge only", {{0, 0, cz}, {-1, -1, 0}}},
      {"max edge only", {{mx, my, cz}, {1, 1, 0}}},
      {"missing", {{mx + 3 + 0.2 * my + 0.1 * mz, cy, cz}, {1, 0.2, 0.1}}},
      {"missing below", {{-2.5 - 0.1 * my, cy, cz}, {-1, 0.1, 0}}},
  };
  std::vector<plane> out;
  for (auto& [name, on] : idx) out.push_back({name, world_of(img, on.first), world_normal(img, on.second)});
  return out;
}

/// True when the plane passes exactly through a sample (vtkCutter then may classify it
/// differently from the flying-edges cutter).
bool through_samples(const std::string& name) {
  return name.find("at a sample") != std::string::npos || name.find("face") != std::string::npos ||
         name.find("through samples") != std::string::npos || name.find("only") != std::string::npos;
}

fleet::volume_view view_of(vtkImageData* img, const char* array = "scalars") {
  vtkDataArray* a = img->GetPointData()->GetArray(array);
  fleet::volume_view v;
  v.data = a->GetVoidPointer(0);
  v.type = fleet::scalar_type::float32;
  for (fleet::scalar_type t :
       {fleet::scalar_type::int8, fleet::scalar_type::uint8, fleet::scalar_type::int16,
        fleet::scalar_type::uint16, fleet::scalar_type::int32, fleet::scalar_type::uint32,
        fleet::scalar_type::int64, fleet::scalar_type::uint64, fleet::scalar_type::float32,
        fleet::scalar_type::float64})
    if (fleet::test::vtk_type(t) == a->GetDataType()) v.type = t;
  v.components = a->GetNumberOfComponents();
  int ext[6], dims[3];
  img->GetExtent(ext);
  img->GetDimensions(dims);
  for (int c = 0; c < 3; ++c) {
    v.dims[c] = dims[c];
    v.extent_begin[c] = ext[2 * c];
    v.spacing[c] = img->GetSpacing()[c];
    v.origin[c] = img->GetOrigin()[c];
  }
  std::memcpy(v.direction.data(), img->GetDirectionMatrix()->GetData(), 9 * sizeof(double));
  return v;
}

vtkSmartPointer<vtkPolyData> vtk_flying_edges(vtkImageData* img, const plane& p, bool normals,
                                              bool attributes) {
  vtkNew<vtkPlane> pl;
  pl->SetOrigin(p.origin.data());
  pl->SetNormal(p.normal.data());
  vtkNew<vtkFlyingEdgesPlaneCutter> f;
  f->SetInputData(img);
  f->SetPlane(pl);
  f->SetComputeNormals(normals);
  f->SetInterpolateAttributes(attributes);
  {
    fleet::test::vtk_leak_scope vtk_leaks;
    f->Update();
  }
  return f->GetOutput();
}

vtkSmartPointer<vtkPolyData> vtk_cutter(vtkImageData* img, const plane& p) {
  vtkNew<vtkPlane> pl;
  pl->SetOrigin(p.origin.data());
  pl->SetNormal(p.normal.data());
  vtkNew<vtkCutter> f;
  f->SetInputData(img);
  f->SetCutFunction(pl);
  f->Update();
  return f->GetOutput();
}

/// Fleet's cut of @p img; @p row_axis, when given, gets the axis its rows ran along.
plain_mesh fleet_cut(vtkImageData* img, const plane& p, bool normals,
                     const std::vector<fleet::point_array_view>& extra = {},
                     int* row_axis = nullptr) {
  fleet::plane_cut_options opt;
  opt.origin = p.origin;
  opt.normal = p.normal;
  opt.compute_normals = normals;
  opt.interpolate = extra;
  fleet::triangle_mesh m;
  const fleet::plane_cut_stats st = fleet::cut_plane(view_of(img), opt, m);
  if (row_axis) *row_axis = st.row_axis;
  plain_mesh out = to_plain(m);
  for (std::size_t a = 0; a < m.layout.attributes.size(); ++a) {
    const auto& at = m.layout.attributes[a];
    plain_mesh::array& dst = out.arrays[at.name];
    dst.components = at.components;
    const std::size_t n = std::size_t(m.point_count() * at.components);
    dst.values.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      dst.values[i] = at.type == fleet::scalar_type::float64
                          ? reinterpret_cast<const double*>(m.attributes[a].data())[i]
                          : reinterpret_cast<const float*>(m.attributes[a].data())[i];
  }
  out.arrays.erase("scalars");
  return out;
}

double scalar_range(vtkImageData* img) {
  double r[2];
  img->GetPointData()->GetArray("scalars")->GetRange(r);
  return std::max(1.0, r[1] - r[0]);
}

/// Same points, triangles and values as vtkFlyingEdgesPlaneCutter; same polygons as vtkCutter
/// where no sample lies on the plane.
/// Values compare within @p scalar_tol of the range (float rounding), or within @p abs_tol
/// when larger (integer outputs: truncated doubles, which rounding can move by one unit).
void check_all_planes(vtkImageData* img, bool against_cutter = true, double scalar_tol = 2e-6,
                      double abs_tol = 0) {
  const fleet::test::grid_transform g = transform_of(img);
  const double tol = std::max(abs_tol, scalar_tol * scalar_range(img));
  for (const plane& p : planes_for(img)) {
    SCOPED_TRACE(p.name);
    const plain_mesh a = fleet_cut(img, p, false);
    vtkSmartPointer<vtkPolyData> fe = vtk_flying_edges(img, p, false, false);
    const plain_mesh b = to_plain(fe, "scalars");
    EXPECT_EQ(a.points.size(), b.points.size());
    EXPECT_EQ(a.triangles.size(), b.triangles.size());
    const fleet::test::surface_diff d = compare_surfaces(a, b, g);
    EXPECT_TRUE(d.same_surface()) << d.first_problem << " (" << d.unmatched_points
                                  << " unmatched points, " << d.cells_differing << " cells differ)";
    EXPECT_LE(d.max_scalar_diff, tol);
    if (p.name.rfind("missing", 0) == 0) {
      EXPECT_EQ(a.points.size(), 0u);
    }
    if (against_cutter && !through_samples(p.name)) {
      const plain_mesh c = to_plain(vtk_cutter(img, p), "scalars");
      const fleet::test::surface_diff dc = compare_surfaces(a, c, g);
      EXPECT_TRUE(dc.same_surface()) << "vtkCutter: " << dc.first_problem;
      EXPECT_EQ(dc.triangles_a, dc.triangles_b);
      EXPECT_LE(dc.max_scalar_diff, tol);
    }
  }
}

fleet::data_gen::field_params wavelet(std::array<std::int64_t, 3> dims,
                                      fleet::scalar_type t = fleet::scalar_type::float32) {
  fleet::data_gen::field_params p;
  p.kind = fleet::data_gen::field_kind::wavelet;
  p.dims = dims;
  p.type = t;
  return p;
}

TEST(PlaneCutVtk, WaveletEveryPlane) {
  const auto vol = fleet::data_gen::make_field(wavelet({23, 19, 17}));
  check_all_planes(to_image(vol));
}

TEST(PlaneCutVtk, RandomPlanesOnSmallVolumes) {
  // Small volumes of every shape from 2 to 9 samples an axis and random planes through them, a
  // third of them facing x (Fleet's rows then along y or z): VTK's points and triangles each
  // time (a random plane passes through no sample).
  std::mt19937 rng(20261225);
  std::uniform_int_distribution<int> side(2, 9);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), at(0.0, 1.0);
  int along[3] = {0, 0, 0};
  for (int n = 0; n < 150; ++n) {
    const std::array<std::int64_t, 3> d{side(rng), side(rng), side(rng)};
    const auto vol = fleet::data_gen::make_field(wavelet(d));
    vtkSmartPointer<vtkImageData> img = to_image(vol);
    V3 normal{unit(rng), unit(rng), unit(rng)};
    if (n % 3 == 0) normal[0] = 1.0 + at(rng);  // facing x
    const V3 idx{at(rng) * double(d[0] - 1), at(rng) * double(d[1] - 1), at(rng) * double(d[2] - 1)};
    const plane p{"random", world_of(img, idx), world_normal(img, normal)};
    SCOPED_TRACE(::testing::Message() << "dims " << d[0] << "x" << d[1] << "x" << d[2] << ", normal "
                                      << normal[0] << "," << normal[1] << "," << normal[2]);
    int rows = 0;
    const plain_mesh a = fleet_cut(img, p, false, {}, &rows);
    ++along[rows];
    const plain_mesh b = to_plain(vtk_flying_edges(img, p, false, false), "scalars");
    ASSERT_EQ(a.points.size(), b.points.size());
    ASSERT_EQ(a.triangles.size(), b.triangles.size());
    const fleet::test::surface_diff diff = compare_surfaces(a, b, transform_of(img));
    EXPECT_TRUE(diff.same_surface()) << diff.first_problem;
    EXPECT_LE(diff.max_scalar_diff, 1e-3);
  }
  // The rows ran along every axis.
  EXPECT_GT(along[0], 0);
  EXPECT_GT(along[1], 0);
  EXPECT_GT(along[2], 0);
}

TEST(PlaneCutVtk, SphereAndGyroidPlacedVolumes) {
  for (auto kind : {fleet::data_gen::field_kind::sphere, fleet::data_gen::field_kind::gyroid}) {
    fleet::data_gen::field_params p;
    p.kind = kind;
    p.dims = {20, 26, 15};
    p.spacing = {0.5, 0.25, 2.0};
    p.origin = {-3, 4, 1.5};
    p.extent_begin = std::array<std::int64_t, 3>{2, -5, 7};
    SCOPED_TRACE(fleet::data_gen::field_kind_name(kind));
    const auto vol = fleet::data_gen::make_field(p);
    check_all_planes(to_image(vol));
  }
}

TEST(PlaneCutVtk, EveryScalarType) {
  for (fleet::scalar_type t :
       {fleet::scalar_type::int8, fleet::scalar_type::uint8, fleet::scalar_type::int16,
        fleet::scalar_type::uint16, fleet::scalar_type::int32, fleet::scalar_type::uint32,
        fleet::scalar_type::int64, fleet::scalar_type::uint64, fleet::scalar_type::float32,
        fleet::scalar_type::float64}) {
    SCOPED_TRACE(fleet::scalar_type_name(t));
    const auto vol = fleet::data_gen::make_field(wavelet({13, 12, 11}, t));
    // Integer outputs are truncated doubles on both sides (within one unit of each other). VTK
    // 9.1 subtracts unsigned samples in their own type on boundary edges, wrapping around (by
    // 2^32 on uint32 data): unsigned values are checked against the exact reference only.
    vtkSmartPointer<vtkImageData> img = to_image(vol);
    const bool is_float = t == fleet::scalar_type::float32 || t == fleet::scalar_type::float64;
    const bool is_unsigned = t == fleet::scalar_type::uint8 || t == fleet::scalar_type::uint16 ||
                             t == fleet::scalar_type::uint32 || t == fleet::scalar_type::uint64;
    const fleet::test::grid_transform g = transform_of(img);
    for (const plane& p : planes_for(img)) {
      SCOPED_TRACE(p.name);
      const plain_mesh a = fleet_cut(img, p, false);
      const plain_mesh b = to_plain(vtk_flying_edges(img, p, false, false), "scalars");
      EXPECT_EQ(a.points.size(), b.points.size());
      const fleet::test::surface_diff d = compare_surfaces(a, b, g);
      EXPECT_TRUE(d.same_surface()) << d.first_problem;
      if (!is_unsigned) {
        EXPECT_LE(d.max_scalar_diff, is_float ? 1e-3 : 1.0);
      }
      // The exact reference for every type: each point's value is the interpolation, in double,
      // of the two samples of its grid edge (found from the point's position), truncated.
      for (std::size_t n = 0; n < a.points.size(); ++n) {
        const V3 idx = g.to_index(a.points[n]);
        int axis = 0;
        std::array<std::int64_t, 3> ijk{};
        for (int q = 0; q < 3; ++q) {
          ijk[q] = std::llround(idx[q]);
          if (std::abs(idx[q] - double(ijk[q])) > std::abs(idx[axis] - double(ijk[axis]))) axis = q;
        }
        ijk[axis] = std::min<std::int64_t>(std::max<std::int64_t>(0, std::int64_t(std::floor(idx[axis]))),
                                           vol.dims()[axis] - 2);
        const double f = idx[axis] - double(ijk[axis]);
        std::array<std::int64_t, 3> ijk1 = ijk;
        ++ijk1[axis];
        const double s0 = vol.value(ijk[0], ijk[1], ijk[2]), s1 = vol.value(ijk1[0], ijk1[1], ijk1[2]);
        const double expect = s0 + f * (s1 - s0);
        ASSERT_NEAR(a.scalars[n], is_float ? expect : std::trunc(expect),
                    1.0 + 1e-5 * std::abs(s1 - s0) + 1e-6 * std::abs(s0))
            << "point " << n;
      }
    }
  }
}

TEST(PlaneCutVtk, RotatedDirectionAndNegativeSpacing) {
  const auto vol = fleet::data_gen::make_field(wavelet({17, 15, 13}));
  vtkSmartPointer<vtkImageData> img = to_image(vol);
  img->SetSpacing(0.5, -1.25, 2.0);
  img->SetOrigin(1.0, -2.0, 0.5);
  const double c = std::cos(0.4), s = std::sin(0.4);
  // A rotation about z then a permutation-free tilt about x.
  const double ca = std::cos(-0.3), sa = std::sin(-0.3);
  const double rz[9] = {c, -s, 0, s, c, 0, 0, 0, 1};
  const double rx[9] = {1, 0, 0, 0, ca, -sa, 0, sa, ca};
  double dir[9];
  for (int r = 0; r < 3; ++r)
    for (int q = 0; q < 3; ++q) dir[3 * r + q] = rz[3 * r] * rx[q] + rz[3 * r + 1] * rx[3 + q] + rz[3 * r + 2] * rx[6 + q];
  for (bool rotated : {false, true}) {
  SCOPED_TRACE(rotated ? "rotated" : "negative spacing only");
  if (rotated) img->SetDirectionMatrix(dir);
  // Planes through samples compare with VTK only up to the rounding of the two index-space
  // mappings: keep the generic ones here.
  const fleet::test::grid_transform g = transform_of(img);
  for (const plane& p : planes_for(img)) {
    if (through_samples(p.name)) continue;
    SCOPED_TRACE(p.name);
    const plain_mesh a = fleet_cut(img, p, false);
    const plain_mesh b = to_plain(vtk_flying_edges(img, p, false, false), "scalars");
    EXPECT_EQ(a.points.size(), b.points.size());
    const fleet::test::surface_diff d = compare_surfaces(a, b, g);
    EXPECT_TRUE(d.same_surface()) << d.first_problem;
    EXPECT_LE(d.max_scalar_diff, 1e-3);
    // VTK 9.1's vtkCutter cuts an image as if its direction were the identity (its
    // synchronized-templates path ignores the direction matrix): it is a reference for the
    // negative spacing only.
    if (rotated) continue;
    const plain_mesh cc = to_plain(vtk_cutter(img, p), "scalars");
    const fleet::test::surface_diff dc = compare_surfaces(a, cc, g);
    EXPECT_TRUE(dc.same_surface()) << "vtkCutter: " << dc.first_problem;
  }
  }
}

TEST(PlaneCutVtk, NormalsAndAttributes) {
  const auto vol = fleet::data_gen::make_field(wavelet({16, 14, 12}));
  vtkSmartPointer<vtkImageData> img = to_image(vol);
  const vtkIdType n = img->GetNumberOfPoints();
  vtkNew<vtkFloatArray> vec;
  vec->SetName("vec");
  vec->SetNumberOfComponents(3);
  vec->SetNumberOfTuples(n);
  vtkNew<vtkShortArray> lab;
  lab->SetName("lab");
  lab->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i) {
    vec->SetTuple3(i, double(i % 7), -double(i % 13) * 0.5, double(i) * 1e-3);
    lab->SetValue(i, static_cast<short>((i * 37) % 1000 - 500));
  }
  img->GetPointData()->AddArray(vec);
  img->GetPointData()->AddArray(lab);
  std::vector<fleet::point_array_view> extra(2);
  extra[0].name = "vec";
  extra[0].data = vec->GetVoidPointer(0);
  extra[0].type = fleet::scalar_type::float32;
  extra[0].components = 3;
  extra[1].name = "lab";
  extra[1].data = lab->GetVoidPointer(0);
  extra[1].type = fleet::scalar_type::int16;
  const fleet::test::grid_transform g = transform_of(img);
  for (const plane& p : planes_for(img)) {
    SCOPED_TRACE(p.name);
    // vtkPlane's normal as given, unit length here so that VTK's (unnormalized) normal compares.
    plane q = p;
    const double len = std::sqrt(q.normal[0] * q.normal[0] + q.normal[1] * q.normal[1] + q.normal[2] * q.normal[2]);
    for (double& x : q.normal) x /= len;
    const plain_mesh a = fleet_cut(img, q, true, extra);
    vtkSmartPointer<vtkPolyData> fe = vtk_flying_edges(img, q, true, true);
    const plain_mesh b = to_plain(fe, "scalars");
    ASSERT_EQ(a.points.size(), b.points.size());
    const fleet::test::surface_diff d = compare_surfaces(a, b, g);
    EXPECT_TRUE(d.same_surface()) << d.first_problem;
    EXPECT_LE(d.max_normal_diff, 1e-6);
    EXPECT_LE(d.max_array_diff, 1e-5);
    if (a.points.empty()) continue;
    EXPECT_TRUE(fe->GetPointData()->GetArray("vec") && fe->GetPointData()->GetArray("lab"));
    EXPECT_EQ(fe->GetPointData()->GetArray("lab")->GetDataType(), VTK_FLOAT);
  }
}

TEST(PlaneCutVtk, RealMri) {
  FLEET_SKIP_LARGE_VTK_COMPARISON_UNDER_TSAN();
  vtkSmartPointer<vtkNIFTIImageReader> reader = fleet::test::read_mri_volume();
  if (!reader) GTEST_SKIP() << "no MRI volume installed (see fleet::data_gen::find_mri_volume)";
  vtkImageData* img = reader->GetOutput();
  img->GetPointData()->GetScalars()->SetName("scalars");
  check_all_planes(img, true, 1e-5, img->GetPointData()->GetScalars()->GetDataType() == VTK_FLOAT ||
                                          img->GetPointData()->GetScalars()->GetDataType() == VTK_DOUBLE
                                      ? 0.0
                                      : 1.0);
}

}  // namespace
