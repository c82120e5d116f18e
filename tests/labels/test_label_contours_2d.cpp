// label_contours_2d and vtkFleetDiscreteFlyingEdges2D against vtkDiscreteFlyingEdges2D (one VTK
// run per label): the same oriented segments and points per label, the label as scalars; images
// in the XZ plane; determinism; bad input.
#include <gtest/gtest.h>

#include <vtkCellArray.h>
#include <vtkDiscreteFlyingEdges2D.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "fleet/data_gen.h"
#include "fleet/label_surfaces.h"
#include "fleet/smp.h"
#include "fleet/vtk/vtkFleetDiscreteFlyingEdges2D.h"
#include "support/scalar_types.h"
#include "support/vtk_image.h"
#include "support/vtk_sequential.h"

namespace {

// Unit spacing, origin 0: points on multiples of 0.5, keyed exactly by twice them.
using key = std::array<std::int64_t, 3>;
using segment = std::array<key, 2>;

key key_of(const double* p) {
  return {std::llround(2.0 * p[0]), std::llround(2.0 * p[1]), std::llround(2.0 * p[2])};
}

/// A label's lines: oriented segments and points (keys), and the scalars seen.
struct lines {
  std::multiset<segment> segments;
  std::set<key> points;
  std::int64_t point_count = 0;
  std::set<double> scalars;
};

lines lines_of(vtkPolyData* pd, vtkIdType p0, vtkIdType p1, vtkIdType c0, vtkIdType c1) {
  lines l;
  vtkDataArray* s = pd->GetPointData()->GetScalars();
  for (vtkIdType p = p0; p < p1; ++p) {
    double x[3];
    pd->GetPoint(p, x);
    l.points.insert(key_of(x));
    ++l.point_count;
    if (s) l.scalars.insert(s->GetTuple1(p));
  }
  vtkCellArray* ca = pd->GetLines();
  for (vtkIdType c = c0; c < c1; ++c) {
    vtkIdType n;
    const vtkIdType* ids;
    ca->GetCellAtId(c, n, ids);
    EXPECT_EQ(n, 2);
    EXPECT_TRUE(ids[0] >= p0 && ids[0] < p1 && ids[1] >= p0 && ids[1] < p1);
    double a[3], b[3];
    pd->GetPoint(ids[0], a);
    pd->GetPoint(ids[1], b);
    l.segments.insert({key_of(a), key_of(b)});
  }
  return l;
}

lines vtk_lines(vtkImageData* img, double label) {
  vtkNew<vtkDiscreteFlyingEdges2D> f;
  f->SetInputData(img);
  f->SetValue(0, label);
  f->ComputeScalarsOn();
  f->Update();
  vtkPolyData* o = f->GetOutput();
  return lines_of(o, 0, o->GetNumberOfPoints(), 0, o->GetNumberOfCells());
}

/// @p m as a vtkPolyData-free view: label n's lines of a label_contours_2d output.
lines fleet_lines(const fleet::triangle_mesh& m, const fleet::label_surfaces_result& r,
                  std::size_t n) {
  lines l;
  for (std::int64_t p = r.point_offsets[n]; p < r.point_offsets[n + 1]; ++p) {
    const double x[3] = {m.points[3 * p], m.points[3 * p + 1], m.points[3 * p + 2]};
    l.points.insert(key_of(x));
    ++l.point_count;
    if (m.layout.scalars)
      l.scalars.insert(fleet::test::with_scalar_type(m.layout.scalars_type, [&](auto tag) {
        typename decltype(tag)::type v;
        std::memcpy(&v, m.scalars.data() + p * sizeof v, sizeof v);
        return double(v);
      }));
  }
  for (std::int64_t c = r.cell_offsets[n]; c < r.cell_offsets[n + 1]; ++c) {
    const std::int64_t a = m.cell_vertex(c, 0), b = m.cell_vertex(c, 1);
    EXPECT_TRUE(a >= r.point_offsets[n] && a < r.point_offsets[n + 1]);
    EXPECT_TRUE(b >= r.point_offsets[n] && b < r.point_offsets[n + 1]);
    const double pa[3] = {m.points[3 * a], m.points[3 * a + 1], m.points[3 * a + 2]};
    const double pb[3] = {m.points[3 * b], m.points[3 * b + 1], m.points[3 * b + 2]};
    l.segments.insert({key_of(pa), key_of(pb)});
  }
  return l;
}

template <class F>
fleet::data_gen::volume make_image(std::array<std::int64_t, 3> dims, fleet::scalar_type type, F f) {
  fleet::data_gen::volume vol(dims, type, {1, 1, 1}, {0, 0, 0}, {0, 0, 0});
  fleet::test::with_scalar_type(type, [&](auto tag) {
    using T = typename decltype(tag)::type;
    T* p = vol.data_as<T>();
    for (std::int64_t k = 0; k < dims[2]; ++k)
      for (std::int64_t j = 0; j < dims[1]; ++j)
        for (std::int64_t i = 0; i < dims[0]; ++i) p[vol.index(i, j, k)] = T(f(i, j, k));
    return 0;
  });
  return vol;
}

/// A 2D Voronoi map with @p cells seeds (labels 1..cells), on random seeds.
std::vector<double> voronoi_2d(std::int64_t w, std::int64_t h, int cells, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<std::array<double, 2>> s(static_cast<std::size_t>(cells));
  for (auto& p : s) p = {double(rng() % 1000) / 1000.0 * double(w), double(rng() % 1000) / 1000.0 * double(h)};
  std::vector<double> out(std::size_t(w * h));
  for (std::int64_t j = 0; j < h; ++j)
    for (std::int64_t i = 0; i < w; ++i) {
      int best = 0;
      double bd = 1e300;
      for (int c = 0; c < cells; ++c) {
        const double dx = double(i) - s[std::size_t(c)][0], dy = double(j) - s[std::size_t(c)][1];
        if (dx * dx + dy * dy < bd) {
          bd = dx * dx + dy * dy;
          best = c;
        }
      }
      out[std::size_t(i + w * j)] = double(best + 1);
    }
  return out;
}

std::multiset<segment> unoriented(const std::multiset<segment>& s) {
  std::multiset<segment> out;
  for (segment g : s) {
    if (g[1] < g[0]) std::swap(g[0], g[1]);
    out.insert(g);
  }
  return out;
}

/// Segments (of an XY image @p vol) that do not run with @p label on their left: brute force,
/// the corners of the segment's pixel strictly left of it must all hold the label.
std::int64_t misoriented(const fleet::data_gen::volume& vol, const std::multiset<segment>& segs,
                         double label) {
  const fleet::volume_view v = vol.view();
  auto at = [&](std::int64_t i, std::int64_t j) {
    return fleet::test::with_scalar_type(v.type, [&](auto tag) {
      using T = typename decltype(tag)::type;
      return double(static_cast<const T*>(v.data)[i + v.dims[0] * j]);
    });
  };
  std::int64_t bad = 0;
  for (const segment& g : segs) {
    const std::int64_t px = (g[0][0] + g[1][0]) / 4, py = (g[0][1] + g[1][1]) / 4;
    const std::int64_t dx = g[1][0] - g[0][0], dy = g[1][1] - g[0][1];
    int left = 0, wrong = 0;
    for (int c = 0; c < 4; ++c) {
      const std::int64_t cx = 2 * (px + (c & 1)), cy = 2 * (py + (c >> 1));
      if (dx * (cy - g[0][1]) - dy * (cx - g[0][0]) <= 0) continue;
      ++left;
      wrong += at(px + (c & 1), py + (c >> 1)) != label;
    }
    bad += left == 0 || wrong > 0;
  }
  return bad;
}

void expect_vtk_2d(const fleet::data_gen::volume& vol, const fleet::label_options& opt,
                   const std::string& what) {
  fleet::triangle_mesh m;
  const fleet::label_surfaces_result r = fleet::label_contours_2d(vol.view(), opt, m);
  EXPECT_EQ(m.layout.vertices_per_cell, 2);
  EXPECT_FALSE(m.layout.normals);
  vtkSmartPointer<vtkImageData> img = fleet::test::to_image(vol);
  std::int64_t segments = 0;
  for (std::size_t n = 0; n < r.labels.size(); ++n) {
    const lines ours = fleet_lines(m, r, n);
    const lines vtk = vtk_lines(img, r.labels[n]);
    // The same segments. VTK 9.1 orients the segment around corner (1, 1) of an ambiguous
    // pixel with the label at corners (0, 0) and (1, 1) the wrong way round (the label on its
    // right): orientation is checked by brute force instead.
    EXPECT_EQ(unoriented(ours.segments), unoriented(vtk.segments)) << what << ", label " << r.labels[n];
    EXPECT_EQ(misoriented(vol, ours.segments, r.labels[n]), 0) << what << ", label " << r.labels[n];
    if (misoriented(vol, vtk.segments, r.labels[n]) == 0) {
      EXPECT_EQ(ours.segments, vtk.segments) << what << ", label " << r.labels[n];
    }
    EXPECT_EQ(ours.points, vtk.points) << what << ", label " << r.labels[n];
    EXPECT_EQ(ours.point_count, vtk.point_count) << what << ": points shared as VTK shares them";
    if (!ours.points.empty()) {
      EXPECT_EQ(ours.scalars, std::set<double>{r.labels[n]}) << what;
    }
    segments += std::int64_t(ours.segments.size());
  }
  EXPECT_GT(segments, 0) << what;
}

TEST(LabelContours2D, VoronoiGivesVtkDiscreteFlyingEdges2DPerLabel) {
  const std::vector<double> v = voronoi_2d(61, 47, 25, 3);
  const auto vol = make_image({61, 47, 1}, fleet::scalar_type::uint16,
                              [&](auto i, auto j, auto) { return v[std::size_t(i + 61 * j)]; });
  expect_vtk_2d(vol, {}, "voronoi");
}

TEST(LabelContours2D, NoiseInEveryTypeGivesVtkLines) {
  // Random labels: every pixel case, ambiguous ones included.
  std::mt19937 rng(5);
  std::vector<double> v(23 * 19);
  for (double& x : v) x = double(rng() % 4);
  for (fleet::scalar_type t : {fleet::scalar_type::int8, fleet::scalar_type::int16,
                               fleet::scalar_type::int32, fleet::scalar_type::int64,
                               fleet::scalar_type::float32, fleet::scalar_type::float64}) {
    // A border of 0 (no label): VTK 9.1 misplaces a point of the image's last row (a 2x2
    // image with the label at (1, 1) only gives a segment of zero length).
    const auto vol = make_image({23, 19, 1}, t, [&](auto i, auto j, auto) {
      if (i == 0 || j == 0 || i == 22 || j == 18) return 0.0;
      return v[std::size_t(i + 23 * j)] * 3 - 2;  // labels -2, 1, 4, 7 (0 is none of them)
    });
    fleet::label_options o;
    o.select = fleet::label_selection::list;
    o.labels = {7, -2, 1, 4};
    expect_vtk_2d(vol, o, fleet::scalar_type_name(t));
  }
}

TEST(LabelContours2D, VtkFilterMatchesVtkDiscreteFlyingEdges2D) {
  const std::vector<double> v = voronoi_2d(40, 33, 12, 8);
  const auto vol = make_image({40, 33, 1}, fleet::scalar_type::int16,
                              [&](auto i, auto j, auto) { return v[std::size_t(i + 40 * j)]; });
  vtkSmartPointer<vtkImageData> img = fleet::test::to_image(vol);
  vtkNew<vtkFleetDiscreteFlyingEdges2D> ours;
  vtkNew<vtkDiscreteFlyingEdges2D> theirs;
  for (vtkDiscreteFlyingEdges2D* f : {static_cast<vtkDiscreteFlyingEdges2D*>(ours.Get()),
                                      static_cast<vtkDiscreteFlyingEdges2D*>(theirs.Get())}) {
    f->SetInputData(img);
    f->GenerateValues(12, 1, 12);
    f->Update();
  }
  vtkPolyData* a = ours->GetOutput();
  vtkPolyData* b = theirs->GetOutput();
  ASSERT_EQ(a->GetNumberOfPoints(), b->GetNumberOfPoints());
  ASSERT_EQ(a->GetNumberOfCells(), b->GetNumberOfCells());
  const lines la = lines_of(a, 0, a->GetNumberOfPoints(), 0, a->GetNumberOfCells());
  const lines lb = lines_of(b, 0, b->GetNumberOfPoints(), 0, b->GetNumberOfCells());
  EXPECT_EQ(la.segments, lb.segments);
  ASSERT_NE(a->GetPointData()->GetScalars(), nullptr);
  EXPECT_EQ(a->GetPointData()->GetScalars()->GetDataType(),
            b->GetPointData()->GetScalars()->GetDataType());
  // Fleet writes the labels in the order given (VTK 9.1's vtkDiscreteFlyingEdges2D was seen to
  // write them last to first here): the first point is label 1's, the last label 12's.
  EXPECT_EQ(a->GetPointData()->GetScalars()->GetTuple1(0), 1.0);
  EXPECT_EQ(a->GetPointData()->GetScalars()->GetTuple1(a->GetNumberOfPoints() - 1), 12.0);
  // Bad input: a 3D image is an error, not a crash.
  auto vol3 = fleet::data_gen::make_voronoi_labels({6, 6, 6}, 3, 1);
  ours->SetInputData(fleet::test::to_image(vol3));
  ours->Update();
  EXPECT_EQ(ours->GetOutput()->GetNumberOfCells(), 0);
}

TEST(LabelContours2D, XZImageLiesInItsPlane) {
  const std::vector<double> v = voronoi_2d(21, 18, 7, 2);
  const auto xy = make_image({21, 18, 1}, fleet::scalar_type::uint8,
                             [&](auto i, auto j, auto) { return v[std::size_t(i + 21 * j)]; });
  const auto xz = make_image({21, 1, 18}, fleet::scalar_type::uint8,
                             [&](auto i, auto, auto k) { return v[std::size_t(i + 21 * k)]; });
  fleet::triangle_mesh a, b;
  const auto ra = fleet::label_contours_2d(xy.view(), {}, a);
  const auto rb = fleet::label_contours_2d(xz.view(), {}, b);
  ASSERT_EQ(ra.point_offsets, rb.point_offsets);
  ASSERT_EQ(ra.cell_offsets, rb.cell_offsets);
  for (std::int64_t p = 0; p < a.point_count(); ++p) {
    EXPECT_EQ(a.points[3 * p], b.points[3 * p]);
    EXPECT_EQ(a.points[3 * p + 1], b.points[3 * p + 2]);
    EXPECT_EQ(b.points[3 * p + 1], 0.0f);
  }
  for (std::int64_t c = 0; c < 2 * a.cell_count(); ++c) EXPECT_EQ(a.cells[c], b.cells[c]);
}

TEST(LabelContours2D, BitwiseIdenticalOnEveryBackendAndThreadCount) {
  const std::vector<double> v = voronoi_2d(301, 257, 150, 4);
  const auto vol = make_image({301, 257, 1}, fleet::scalar_type::uint16,
                              [&](auto i, auto j, auto) { return v[std::size_t(i + 301 * j)]; });
  fleet::triangle_mesh ref;
  {
    fleet::smp::scoped_backend seq(fleet::smp::backend::sequential);
    fleet::label_contours_2d(vol.view(), {}, ref);
  }
  ASSERT_GT(ref.cell_count(), 1000);
  for (auto be : fleet::smp::available_backends())
    for (int threads : {1, 2, 3}) {
      fleet::smp::scoped_backend scope(be, threads);
      fleet::triangle_mesh m;
      fleet::label_contours_2d(vol.view(), {}, m);
      ASSERT_EQ(m.point_count(), ref.point_count());
      ASSERT_EQ(m.cell_count(), ref.cell_count());
      EXPECT_EQ(0, std::memcmp(m.points.data(), ref.points.data(), std::size_t(12 * ref.point_count())));
      EXPECT_EQ(0, std::memcmp(m.cells.data(), ref.cells.data(), std::size_t(8 * ref.cell_count())));
      EXPECT_EQ(0, std::memcmp(m.scalars.data(), ref.scalars.data(), std::size_t(2 * ref.point_count())));
    }
}

TEST(LabelContours2D, BadInputIsAClearError) {
  const auto vol = fleet::data_gen::make_voronoi_labels({6, 6, 6}, 3, 1);
  fleet::triangle_mesh m;
  EXPECT_THROW(fleet::label_contours_2d(vol.view(), {}, m), fleet::error);
  const auto img = make_image({6, 5, 1}, fleet::scalar_type::uint8, [](auto i, auto, auto) { return double(i % 2); });
  fleet::label_options o;
  o.shared_boundaries = true;
  EXPECT_THROW(fleet::label_contours_2d(img.view(), o, m), fleet::error);
  o = {};
  o.select = fleet::label_selection::list;
  EXPECT_THROW(fleet::label_contours_2d(img.view(), o, m), fleet::error);
  o = {};
  const std::vector<float> values(30, 1.0f);
  o.interpolate = {{"a", values.data(), fleet::scalar_type::float32, 1, {0, 0, 0}}};
  EXPECT_THROW(fleet::label_contours_2d(img.view(), o, m), fleet::error);  // no 2D arrays
}

}  // namespace
