// The shared-boundary form of label_surfaces against brute force over the voxels and against
// vtkDiscreteFlyingEdges3D per label: every boundary face once with the right label pair, each
// label's faces a closed, consistently oriented surface, the per-label triangles where the
// triangle table allows them, the same vertices and a bounded volume difference where it does
// not; determinism; the VTK filter's BoundaryLabels.
#include <gtest/gtest.h>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDiscreteFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "fleet/data_gen.h"
#include "fleet/label_surfaces.h"
#include "fleet/smp.h"
#include "fleet/vtk/vtkFleetDiscreteFlyingEdges3D.h"
#include "support/scalar_types.h"
#include "support/vtk_image.h"
#include "support/vtk_sequential.h"

namespace {

// Every test volume has unit spacing, origin 0 and extent 0, so a point's world coordinates are
// its index coordinates; all points lie on multiples of 0.5, keyed exactly by twice them.
using key = std::array<std::int64_t, 3>;
using cell_id = std::array<std::int64_t, 3>;
constexpr double kNaNKey = -1e300;  // NaN in a pair, for ordered containers

key key_of(const float* p) {
  return {std::llround(2.0 * p[0]), std::llround(2.0 * p[1]), std::llround(2.0 * p[2])};
}
key key_of(const double* p) {
  return {std::llround(2.0 * p[0]), std::llround(2.0 * p[1]), std::llround(2.0 * p[2])};
}
double pair_key(double v) { return std::isnan(v) ? kNaNKey : v; }

bool same_region(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }
bool comes_first(double a, double b) {
  if (std::isnan(a)) return false;
  if (std::isnan(b)) return true;
  return a > b;
}

/// The label map as doubles.
struct label_map {
  std::array<std::int64_t, 3> dims{};
  std::vector<double> v;
  double at(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return v[std::size_t(i + dims[0] * (j + dims[1] * k))];
  }
  double corner(const cell_id& c, int m) const {
    return at(c[0] + (m & 1), c[1] + ((m >> 1) & 1), c[2] + ((m >> 2) & 1));
  }
};

label_map read_map(const fleet::data_gen::volume& vol) {
  label_map m;
  const fleet::volume_view view = vol.view();
  for (int a = 0; a < 3; ++a) m.dims[a] = view.dims[a];
  fleet::test::with_scalar_type(view.type, [&](auto tag) {
    using T = typename decltype(tag)::type;
    const T* p = vol.data_as<T>();
    for (std::int64_t k = 0; k < m.dims[2]; ++k)
      for (std::int64_t j = 0; j < m.dims[1]; ++j)
        for (std::int64_t i = 0; i < m.dims[0]; ++i) m.v.push_back(double(p[vol.index(i, j, k)]));
    return 0;
  });
  return m;
}

/// A map of @p type from f(i, j, k) (a double).
template <class F>
fleet::data_gen::volume make_map(std::array<std::int64_t, 3> dims, fleet::scalar_type type, F f) {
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

/// A Voronoi map with a border of 0 around it: no label but the background touches the border.
fleet::data_gen::volume padded_voronoi(std::array<std::int64_t, 3> dims, std::int64_t cells, std::uint64_t seed) {
  const auto inner = fleet::data_gen::make_voronoi_labels(dims, cells, seed);
  const label_map m = read_map(inner);
  return make_map({dims[0] + 2, dims[1] + 2, dims[2] + 2}, inner.view().type,
                  [&](std::int64_t i, std::int64_t j, std::int64_t k) {
                    if (i == 0 || j == 0 || k == 0 || i > dims[0] || j > dims[1] || k > dims[2])
                      return 0.0;
                    return m.at(i - 1, j - 1, k - 1);
                  });
}

/// The shared output in exact keys.
struct shared_out {
  fleet::label_surfaces_result res;
  std::vector<key> points;
  std::vector<std::array<std::int64_t, 3>> tris;
  std::vector<std::array<double, 2>> pairs;
};

shared_out run_shared(const fleet::volume_view& v, fleet::label_options opt) {
  opt.shared_boundaries = true;
  fleet::triangle_mesh m;
  shared_out o;
  o.res = fleet::label_surfaces(v, opt, m);
  EXPECT_TRUE(m.layout.cell_labels);
  EXPECT_EQ(m.layout.cell_labels_type, v.type);
  EXPECT_FALSE(m.layout.scalars);
  for (std::int64_t p = 0; p < m.point_count(); ++p) o.points.push_back(key_of(&m.points[3 * p]));
  const std::size_t sz = fleet::scalar_type_size(v.type);
  for (std::int64_t t = 0; t < m.cell_count(); ++t) {
    o.tris.push_back({m.cell_vertex(t, 0), m.cell_vertex(t, 1), m.cell_vertex(t, 2)});
    std::array<double, 2> pr{};
    for (int s = 0; s < 2; ++s)
      pr[s] = fleet::test::with_scalar_type(v.type, [&](auto tag) {
        typename decltype(tag)::type x;
        std::memcpy(&x, m.cell_labels.data() + (2 * t + s) * sz, sizeof x);
        return double(x);
      });
    o.pairs.push_back(pr);
  }
  return o;
}

cell_id cell_of(const key& a, const key& b, const key& c) {
  // A triangle's vertices lie on its cell and never all on one face: its centroid is inside.
  cell_id out{};
  for (int q = 0; q < 3; ++q) out[q] = (a[q] + b[q] + c[q]) / 6;
  return out;
}

using oriented = std::array<key, 3>;
/// A triangle's vertices rotated to start at the smallest (its orientation kept).
oriented canonical(key a, key b, key c) {
  oriented t{a, b, c};
  const int m = t[1] < t[0] ? (t[2] < t[1] ? 2 : 1) : (t[2] < t[0] ? 2 : 0);
  std::rotate(t.begin(), t.begin() + m, t.end());
  return t;
}

/// vtkDiscreteFlyingEdges3D's triangles for @p label, by cell.
std::map<cell_id, std::multiset<oriented>> vtk_triangles(vtkImageData* img, double label,
                                                         std::set<key>* points = nullptr) {
  vtkNew<vtkDiscreteFlyingEdges3D> f;
  f->SetInputData(img);
  f->SetValue(0, label);
  f->ComputeNormalsOff();
  f->Update();
  vtkPolyData* out = f->GetOutput();
  std::map<cell_id, std::multiset<oriented>> by_cell;
  vtkIdType n;
  const vtkIdType* ids;
  auto* polys = out->GetPolys();
  polys->InitTraversal();
  while (polys->GetNextCell(n, ids)) {
    key k[3];
    for (int q = 0; q < 3; ++q) {
      double x[3];
      out->GetPoint(ids[q], x);
      k[q] = key_of(x);
      if (points) points->insert(k[q]);
    }
    by_cell[cell_of(k[0], k[1], k[2])].insert(canonical(k[0], k[1], k[2]));
  }
  return by_cell;
}

/// Signed volume enclosed by triangles (index units).
double volume_of(const std::vector<oriented>& tris) {
  double v = 0;
  for (const oriented& t : tris) {
    const double a[3] = {t[0][0] / 2.0, t[0][1] / 2.0, t[0][2] / 2.0};
    const double b[3] = {t[1][0] / 2.0, t[1][1] / 2.0, t[1][2] / 2.0};
    const double c[3] = {t[2][0] / 2.0, t[2][1] / 2.0, t[2][2] / 2.0};
    v += a[0] * (b[1] * c[2] - b[2] * c[1]) + a[1] * (b[2] * c[0] - b[0] * c[2]) +
         a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  return v / 6.0;
}

/// The regions at a cell's corners.
int regions(const label_map& m, const cell_id& c) {
  std::vector<double> seen;
  for (int q = 0; q < 8; ++q) {
    const double x = m.corner(c, q);
    bool dup = false;
    for (double s : seen) dup = dup || same_region(s, x);
    if (!dup) seen.push_back(x);
  }
  return int(seen.size());
}

bool has_ambiguous_face(const label_map& m, const cell_id& c) {
  static const int faces[6][4] = {{0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                  {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}};
  for (const auto& f : faces) {
    const double a = m.corner(c, f[0]), b = m.corner(c, f[1]), cc = m.corner(c, f[2]),
                 d = m.corner(c, f[3]);
    if (same_region(a, cc) && same_region(b, d) && !same_region(a, b)) return true;
  }
  return false;
}

/// Every check of the shared form on one map (@p selected: the labels given a surface).
struct shared_report {
  std::int64_t labels_checked = 0, cells_three_plus = 0, cells_complement = 0, pinched_edges = 0;
  double max_volume_gap = 0, max_gap_bound_ratio = 0, max_voxel_gap_ratio = 0;
};

shared_report check_shared(const fleet::data_gen::volume& vol, const fleet::label_options& opt,
                           const std::string& what, bool compare_vtk = true) {
  shared_report rep;
  const label_map m = read_map(vol);
  const shared_out o = run_shared(vol.view(), opt);
  EXPECT_TRUE(o.res.point_offsets.empty()) << what;
  const std::set<double> selected(o.res.labels.begin(), o.res.labels.end());
  auto is_selected = [&](double x) { return !std::isnan(x) && selected.count(x) > 0; };

  // Points: each once.
  {
    std::set<key> distinct(o.points.begin(), o.points.end());
    EXPECT_EQ(distinct.size(), o.points.size()) << what << ": a point twice";
  }
  // Brute force: per cell, the pairs its edges separate (one side selected).
  std::map<cell_id, std::set<std::array<double, 2>>> expected;
  for (std::int64_t k = 0; k + 1 < m.dims[2]; ++k)
    for (std::int64_t j = 0; j + 1 < m.dims[1]; ++j)
      for (std::int64_t i = 0; i + 1 < m.dims[0]; ++i) {
        const cell_id c{i, j, k};
        for (int a = 0; a < 8; ++a)
          for (int b = 0; b < 8; ++b) {
            const int d = a ^ b;
            if (!(d == 1 || d == 2 || d == 4) || a > b) continue;  // the 12 edges
            const double x = m.corner(c, a), y = m.corner(c, b);
            if (same_region(x, y) || !(is_selected(x) || is_selected(y))) continue;
            const double f = comes_first(x, y) ? x : y, s = comes_first(x, y) ? y : x;
            expected[c].insert({pair_key(f), pair_key(s)});
          }
      }
  // Every triangle: in a cell that separates its pair, in the documented order; no triangle twice.
  std::map<cell_id, std::set<std::array<double, 2>>> found;
  std::set<std::array<std::int64_t, 3>> seen_tris;
  for (std::size_t t = 0; t < o.tris.size(); ++t) {
    const auto& tr = o.tris[t];
    const cell_id c = cell_of(o.points[tr[0]], o.points[tr[1]], o.points[tr[2]]);
    const double f = o.pairs[t][0], s = o.pairs[t][1];
    if (!comes_first(f, s)) {
      ADD_FAILURE() << what << ": pair (" << f << ", " << s << ") not larger first";
      return rep;
    }
    const std::array<double, 2> pk{pair_key(f), pair_key(s)};
    if (!expected[c].count(pk)) {
      ADD_FAILURE() << what << ": triangle " << t << " pair (" << f << ", " << s
                    << ") not separated in cell " << c[0] << "," << c[1] << "," << c[2];
      return rep;
    }
    found[c].insert(pk);
    auto sorted = tr;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_TRUE(seen_tris.insert(sorted).second) << what << ": triangle " << t << " twice";
  }
  // Every separated pair of every cell has its faces there.
  std::int64_t missing = 0;
  for (const auto& [c, pairs] : expected)
    for (const auto& pk : pairs) missing += found[c].count(pk) == 0;
  EXPECT_EQ(missing, 0) << what << ": (cell, pair) boundaries with no face";

  vtkSmartPointer<vtkImageData> img = fleet::test::to_image(vol);
  for (double label : o.res.labels) {
    bool on_border = false;
    std::int64_t voxels = 0;
    for (std::int64_t k = 0; k < m.dims[2]; ++k)
      for (std::int64_t j = 0; j < m.dims[1]; ++j)
        for (std::int64_t i = 0; i < m.dims[0]; ++i)
          if (m.at(i, j, k) == label) {
            ++voxels;
            on_border = on_border || i == 0 || j == 0 || k == 0 || i == m.dims[0] - 1 ||
                        j == m.dims[1] - 1 || k == m.dims[2] - 1;
          }
    if (voxels == 0) continue;
    // The label's faces, oriented out of it.
    std::vector<oriented> faces;
    std::map<cell_id, std::multiset<oriented>> by_cell;
    std::map<std::pair<std::int64_t, std::int64_t>, int> directed;
    for (std::size_t t = 0; t < o.tris.size(); ++t) {
      const bool first = o.pairs[t][0] == label, second = o.pairs[t][1] == label;
      if (!first && !second) continue;
      auto tr = o.tris[t];
      if (second) std::swap(tr[1], tr[2]);
      for (int q = 0; q < 3; ++q) ++directed[{tr[q], tr[(q + 1) % 3]}];
      const oriented ct = canonical(o.points[tr[0]], o.points[tr[1]], o.points[tr[2]]);
      faces.push_back(ct);
      by_cell[cell_of(ct[0], ct[1], ct[2])].insert(ct);
    }
    if (!on_border) {
      // Closed and consistently oriented: every directed edge as often as its reverse; once
      // each, except on an edge from a cell centre to a face centre (a label on both ends of
      // one diagonal of the face, two other values on the other: the label pinches there).
      std::int64_t bad = 0, pinched = 0;
      for (const auto& [e, n] : directed) {
        auto it = directed.find({e.second, e.first});
        bad += it == directed.end() || it->second != n;
        if (n != 1) {
          const key& a = o.points[std::size_t(e.first)];
          const key& b = o.points[std::size_t(e.second)];
          const int ha = int(a[0] & 1) + int(a[1] & 1) + int(a[2] & 1);
          const int hb = int(b[0] & 1) + int(b[1] & 1) + int(b[2] & 1);
          EXPECT_TRUE(n == 2 && ha + hb == 5) << what << ", label " << label << ": edge used " << n << " times";
          ++pinched;
        }
      }
      EXPECT_EQ(bad, 0) << what << ", label " << label << ": open or misoriented edges";
      rep.pinched_edges += pinched;
      ++rep.labels_checked;
    }
    if (!compare_vtk) continue;
    std::set<key> vtk_points;
    auto vtk = vtk_triangles(img, label, &vtk_points);
    double gap_bound = 0, mixed = 0;
    std::set<cell_id> cells;
    for (const auto& [c, t] : vtk) cells.insert(c);
    for (const auto& [c, t] : by_cell) cells.insert(c);
    for (const cell_id& c : cells) {
      ++mixed;
      const int nr = regions(m, c);
      bool first = true;
      for (int q = 0; q < 8; ++q)
        if (!same_region(m.corner(c, q), label) && comes_first(m.corner(c, q), label)) first = false;
      if (nr == 2 && first) {
        // The cell takes the larger label's case: its per-label triangles exactly.
        EXPECT_EQ(by_cell[c], vtk[c]) << what << ", label " << label << ", cell " << c[0] << ","
                                      << c[1] << "," << c[2] << " (larger of two)";
      } else if (nr == 2) {
        // The smaller label gets the larger's case reversed: equal unless an ambiguous face.
        if (by_cell[c] != vtk[c]) {
          EXPECT_TRUE(has_ambiguous_face(m, c))
              << what << ", label " << label << ": differs in a cell with no ambiguous face";
          ++rep.cells_complement;
          gap_bound += 1;
        }
      } else {
        ++rep.cells_three_plus;
        gap_bound += 1;
      }
      // The same vertices: VTK's, and centres only where there are 3+ regions.
      std::set<key> ours, theirs;
      for (const oriented& t : by_cell[c]) ours.insert(t.begin(), t.end());
      for (const oriented& t : vtk[c]) theirs.insert(t.begin(), t.end());
      for (const key& p : theirs) EXPECT_TRUE(ours.count(p)) << what << ": a vertex of VTK's missing";
      for (const key& p : ours)
        if (!theirs.count(p)) {
          const int halves = int(p[0] & 1) + int(p[1] & 1) + int(p[2] & 1);
          EXPECT_TRUE(nr >= 3 && halves >= 2) << what << ": an extra vertex that is no centre";
        }
    }
    if (on_border) continue;
    std::vector<oriented> vtk_all;
    for (const auto& [c, t] : vtk) vtk_all.insert(vtk_all.end(), t.begin(), t.end());
    const double vs = volume_of(faces), vv = volume_of(vtk_all);
    EXPECT_GT(vs, 0) << what << ", label " << label << ": faces not oriented out of the label";
    EXPECT_LE(std::abs(vs - vv), gap_bound + 1e-9) << what << ", label " << label;
    EXPECT_LE(std::abs(vv - double(voxels)), mixed + 1e-9) << what << ", label " << label;
    rep.max_volume_gap = std::max(rep.max_volume_gap, std::abs(vs - vv));
    if (gap_bound > 0)
      rep.max_gap_bound_ratio = std::max(rep.max_gap_bound_ratio, std::abs(vs - vv) / gap_bound);
    rep.max_voxel_gap_ratio =
        std::max(rep.max_voxel_gap_ratio, std::abs(vs - double(voxels)) / double(voxels));
  }
  return rep;
}

void print(const shared_report& r, const std::string& what) {
  std::printf("[%s] labels closed: %lld (pinched edges %lld), 3+ region cells: %lld, complement cells: %lld, max "
              "|V_shared - V_label| %.3f (max %.3f of the bound), max |V_shared - voxels| / "
              "voxels %.3f\n",
              what.c_str(), (long long)r.labels_checked, (long long)r.pinched_edges, (long long)r.cells_three_plus,
              (long long)r.cells_complement, r.max_volume_gap, r.max_gap_bound_ratio,
              r.max_voxel_gap_ratio);
}

TEST(LabelShared, VoronoiFacesOnceClosedAndAgainstVtk) {
  const auto vol = padded_voronoi({26, 23, 21}, 30, 4);
  const shared_report r = check_shared(vol, {}, "voronoi");
  EXPECT_EQ(r.labels_checked, 30);
  EXPECT_GT(r.cells_three_plus, 100);  // the map exercises the 3+ construction
  print(r, "voronoi");
}

TEST(LabelShared, NoiseMapWithEveryCellMixed) {
  // Four labels at random inside a border of 0: every kind of cell, most with 3+ regions.
  std::mt19937 rng(12);
  std::vector<double> v(14 * 13 * 12);
  for (double& x : v) x = double(1 + rng() % 4);
  const auto vol = make_map({14, 13, 12}, fleet::scalar_type::int16, [&](auto i, auto j, auto k) {
    if (i == 0 || j == 0 || k == 0 || i == 13 || j == 12 || k == 11) return 0.0;
    return v[std::size_t(i + 14 * (j + 13 * k))];
  });
  const shared_report r = check_shared(vol, {}, "noise");
  EXPECT_EQ(r.labels_checked, 4);
  EXPECT_GT(r.cells_complement, 0);  // and the ambiguous two-value cells
  EXPECT_GT(r.pinched_edges, 0);
  print(r, "noise");
}

TEST(LabelShared, TwoLabelsOnlyGiveTheLargerLabelsSurface) {
  // Nested boxes: every cell has at most two regions, so the larger label's faces are its
  // per-label surface, triangle for triangle.
  const auto vol = make_map({16, 15, 14}, fleet::scalar_type::uint8, [](auto i, auto j, auto k) {
    if (i >= 5 && i <= 9 && j >= 5 && j <= 9 && k >= 5 && k <= 8) return 7.0;
    if (i >= 2 && i <= 12 && j >= 2 && j <= 12 && k >= 2 && k <= 11) return 3.0;
    return 0.0;
  });
  const shared_report r = check_shared(vol, {}, "boxes");
  EXPECT_EQ(r.cells_three_plus, 0);
  EXPECT_EQ(r.labels_checked, 2);
}

TEST(LabelShared, ListSelectsFacesWithASelectedSide) {
  const auto vol = padded_voronoi({20, 19, 18}, 16, 9);
  fleet::label_options o;
  o.select = fleet::label_selection::list;
  o.labels = {5, 3};
  const shared_report r = check_shared(vol, o, "list");
  EXPECT_EQ(r.labels_checked, 2);
}

TEST(LabelShared, NaNIsOneRegionSecondInItsPairs) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const auto vol = make_map({15, 14, 13}, fleet::scalar_type::float32, [&](auto i, auto j, auto k) {
    if (i == 0 || j == 0 || k == 0 || i == 14 || j == 13 || k == 12) return 0.0;
    if ((i * 7 + j * 3 + k) % 11 == 0) return double(nan);
    const double x = i - 7.2, y = j - 6.6, z = k - 6.1;
    return x * x + y * y + z * z < 12 ? 2.0 : 1.0;
  });
  const shared_report r = check_shared(vol, {}, "NaN", /*compare_vtk=*/false);
  EXPECT_EQ(r.labels_checked, 2);
  const shared_out o = run_shared(vol.view(), {});
  std::int64_t with_nan = 0;
  for (const auto& p : o.pairs) {
    EXPECT_FALSE(std::isnan(p[0]));
    with_nan += std::isnan(p[1]);
  }
  EXPECT_GT(with_nan, 0);
}

TEST(LabelShared, BitwiseIdenticalOnEveryBackendAndThreadCount) {
  const auto vol = fleet::data_gen::make_voronoi_labels({37, 33, 31}, 120, 2);
  fleet::label_options o;
  o.shared_boundaries = true;
  o.compute_gradients = true;
  fleet::triangle_mesh ref;
  {
    fleet::smp::scoped_backend seq(fleet::smp::backend::sequential);
    fleet::label_surfaces(vol.view(), o, ref);
  }
  ASSERT_GT(ref.cell_count(), 1000);
  for (auto b : fleet::smp::available_backends())
    for (int threads : {1, 2, 3}) {
      fleet::smp::scoped_backend scope(b, threads);
      fleet::triangle_mesh m;
      fleet::label_surfaces(vol.view(), o, m);
      const std::string what = std::string(fleet::smp::backend_name(b)) + " x" + std::to_string(threads);
      ASSERT_EQ(m.point_count(), ref.point_count()) << what;
      ASSERT_EQ(m.cell_count(), ref.cell_count()) << what;
      const std::size_t np = std::size_t(3 * ref.point_count()), nc = std::size_t(ref.cell_count());
      EXPECT_EQ(0, std::memcmp(m.points.data(), ref.points.data(), np * 4)) << what;
      EXPECT_EQ(0, std::memcmp(m.normals.data(), ref.normals.data(), np * 4)) << what;
      EXPECT_EQ(0, std::memcmp(m.gradients.data(), ref.gradients.data(), np * 4)) << what;
      EXPECT_EQ(0, std::memcmp(m.cells.data(), ref.cells.data(), 3 * nc * 4)) << what;
      EXPECT_EQ(0, std::memcmp(m.cell_labels.data(), ref.cell_labels.data(), 2 * nc * 2)) << what;
    }
}

TEST(LabelShared, NormalsPointOutOfTheLargerLabel) {
  // The discrete normal (against the label gradient) points from the larger label to the
  // smaller, as the triangles of the shared form face.
  const auto vol = padded_voronoi({18, 17, 16}, 12, 3);
  fleet::label_options o;
  o.shared_boundaries = true;
  fleet::triangle_mesh m;
  fleet::label_surfaces(vol.view(), o, m);
  std::int64_t agree = 0, total = 0;
  for (std::int64_t t = 0; t < m.cell_count(); ++t) {
    const float* p[3];
    double nsum[3] = {0, 0, 0};
    for (int q = 0; q < 3; ++q) {
      p[q] = &m.points[3 * m.cell_vertex(t, q)];
      for (int a = 0; a < 3; ++a) nsum[a] += m.normals[3 * m.cell_vertex(t, q) + a];
    }
    const double e1[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
    const double e2[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
    const double fn[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                          e1[0] * e2[1] - e1[1] * e2[0]};
    const double d = fn[0] * nsum[0] + fn[1] * nsum[1] + fn[2] * nsum[2];
    agree += d > 0;
    total += d != 0;
  }
  EXPECT_GT(double(agree), 0.95 * double(total));
}

TEST(LabelShared, SinkWithoutCellLabelsIsAnError) {
  struct no_pairs final : fleet::mesh_sink {
    fleet::triangle_mesh inner;
    fleet::mesh_buffers allocate(const fleet::mesh_layout& l) override {
      fleet::mesh_buffers b = inner.allocate(l);
      b.cell_labels = nullptr;
      return b;
    }
  } sink;
  const auto vol = fleet::data_gen::make_voronoi_labels({8, 8, 8}, 4, 1);
  fleet::label_options o;
  o.shared_boundaries = true;
  EXPECT_THROW(fleet::label_surfaces(vol.view(), o, sink), fleet::error);
}

TEST(LabelShared, VtkFilterWritesBoundaryLabels) {
  const auto vol = padded_voronoi({17, 16, 15}, 10, 6);
  vtkSmartPointer<vtkImageData> img = fleet::test::to_image(vol);
  vtkNew<vtkFleetDiscreteFlyingEdges3D> f;
  f->SetInputData(img);
  f->GenerateValues(10, 1, 10);
  f->SharedBoundariesOn();
  f->Update();
  vtkPolyData* out = f->GetOutput();
  vtkDataArray* bl = out->GetCellData()->GetArray("BoundaryLabels");
  ASSERT_NE(bl, nullptr);
  EXPECT_EQ(bl->GetNumberOfComponents(), 2);
  EXPECT_EQ(bl->GetDataType(), img->GetPointData()->GetScalars()->GetDataType());
  EXPECT_EQ(out->GetCellData()->GetScalars(), bl);
  fleet::label_options o;
  o.select = fleet::label_selection::range;
  o.range_first = 1;
  o.range_last = 10;
  const shared_out core = run_shared(vol.view(), o);
  ASSERT_EQ(out->GetNumberOfCells(), vtkIdType(core.tris.size()));
  ASSERT_EQ(out->GetNumberOfPoints(), vtkIdType(core.points.size()));
  for (vtkIdType c = 0; c < out->GetNumberOfCells(); ++c) {
    EXPECT_EQ(bl->GetComponent(c, 0), core.pairs[std::size_t(c)][0]);
    EXPECT_EQ(bl->GetComponent(c, 1), core.pairs[std::size_t(c)][1]);
  }
  // Off again: VTK's per-label output, no cell array.
  f->SharedBoundariesOff();
  f->Update();
  EXPECT_EQ(f->GetOutput()->GetCellData()->GetArray("BoundaryLabels"), nullptr);
}

}  // namespace
