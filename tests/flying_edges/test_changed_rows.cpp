// The changed-rows path (fleet/changed_rows.h) against a full flying_edges_3d of each step: over
// whole series whose steps change some rows (a band that moves, scattered rows, the volume's
// faces, nothing, everything), every array bitwise equal, for every scalar type class, with and
// without normals, gradients, scalars and edge ids, on an oblique grid, on every backend and
// thread count and instruction-set copy, across 32- and 64-bit ids. find_changed_rows against the
// rows the test itself changed; the reach of a changed row (the rows of cells redone) against the
// rule the header states; and the errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "fleet/changed_rows.h"
#include "fleet/flying_edges.h"
#include "fleet/flying_edges_2d.h"
#include "fleet/smp.h"
#include "flying_edges/isa.h"

namespace {

using fleet::contour_options;
using fleet::scalar_type;
using fleet::triangle_mesh;
using fleet::volume_view;
using dims3 = std::array<std::int64_t, 3>;

/// A still field (a gyroid-like sum of waves) with some rows replaced, per step, by a moving one.
struct series {
  dims3 d;
  std::vector<std::set<std::int64_t>> moved;  // per step: the rows that differ from the still field

  double still(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return std::sin(0.37 * i) * std::cos(0.29 * j) + std::sin(0.31 * j) * std::cos(0.23 * k) +
           std::sin(0.27 * k) * std::cos(0.33 * i);
  }
  /// Step t's value on a moved row: another wave, shifted by the step (never the still one's).
  double moving(std::int64_t i, std::int64_t j, std::int64_t k, int t) const {
    return 0.9 * std::sin(0.21 * i + 0.7 * t) * std::cos(0.19 * j - 0.4 * t) + 0.3 * std::cos(0.17 * k + t) +
           0.013 * (t + 1);
  }
  template <class T>
  std::vector<T> step(int t, double scale) const {
    std::vector<T> v(static_cast<std::size_t>(d[0] * d[1] * d[2]));
    for (std::int64_t k = 0; k < d[2]; ++k)
      for (std::int64_t j = 0; j < d[1]; ++j) {
        const bool m = moved[std::size_t(t)].count(k * d[1] + j) != 0;
        for (std::int64_t i = 0; i < d[0]; ++i)
          v[std::size_t((k * d[1] + j) * d[0] + i)] =
              static_cast<T>(scale * (m ? moving(i, j, k, t) : still(i, j, k)));
      }
    return v;
  }
};

/// Steps of rows moved: a band of rows that moves along z, scattered rows, the six faces' rows,
/// nothing, everything, and a band that leaves a still region behind it.
series make_series(dims3 d) {
  series s{d, {}};
  const std::int64_t ny = d[1], nz = d[2], rows = ny * nz;
  std::mt19937 rng(7);
  auto band = [&](std::int64_t k0, std::int64_t k1) {
    std::set<std::int64_t> r;
    for (std::int64_t k = std::max<std::int64_t>(0, k0); k < std::min(nz, k1); ++k)
      for (std::int64_t j = 0; j < ny; ++j) r.insert(k * ny + j);
    return r;
  };
  s.moved.push_back({});
  s.moved.push_back(band(2, 5));
  s.moved.push_back(band(4, 8));
  s.moved.push_back(band(9, 10));
  {
    std::set<std::int64_t> r;
    std::uniform_int_distribution<std::int64_t> any(0, rows - 1);
    for (int n = 0; n < 25; ++n) r.insert(any(rng));
    s.moved.push_back(r);
  }
  {
    std::set<std::int64_t> r;  // the faces: j = 0, j = ny-1, k = 0, k = nz-1
    for (std::int64_t k = 0; k < nz; ++k) r.insert(k * ny), r.insert(k * ny + ny - 1);
    for (std::int64_t j = 0; j < ny; ++j) r.insert(j), r.insert((nz - 1) * ny + j);
    s.moved.push_back(r);
  }
  s.moved.push_back(s.moved.back());  // the same rows moved again (still differs: t changes)
  s.moved.push_back({});              // back to the still field everywhere
  s.moved.push_back({});              // nothing changes
  s.moved.push_back(band(0, nz));     // everything
  s.moved.push_back(band(nz - 3, nz));
  {
    std::set<std::int64_t> r;  // one row alone
    r.insert((nz / 2) * ny + ny / 2);
    s.moved.push_back(r);
  }
  return s;
}

template <class T>
volume_view view_of(const std::vector<T>& v, dims3 d) {
  volume_view vv;
  vv.data = v.data();
  vv.type = fleet::scalar_type_of<T>();
  vv.dims = d;
  return vv;
}

template <class B>
bool same_bytes(const B& x, const B& y, std::size_t n) {
  return n == 0 || std::memcmp(x.data(), y.data(), n * sizeof(x[0])) == 0;  // empty: maybe null
}

/// Every array of @p a and @p b (as far as their layouts say) bitwise equal.
::testing::AssertionResult identical(const triangle_mesh& a, const triangle_mesh& b) {
  if (a.point_count() != b.point_count() || a.cell_count() != b.cell_count())
    return ::testing::AssertionFailure() << a.point_count() << " points, " << a.cell_count()
                                         << " cells against " << b.point_count() << ", " << b.cell_count();
  const std::size_t n = std::size_t(a.point_count());
  if (!same_bytes(a.points, b.points, 3 * n)) return ::testing::AssertionFailure() << "points differ";
  if (a.layout.normals != b.layout.normals || (a.layout.normals && !same_bytes(a.normals, b.normals, 3 * n)))
    return ::testing::AssertionFailure() << "normals differ";
  if (a.layout.gradients != b.layout.gradients ||
      (a.layout.gradients && !same_bytes(a.gradients, b.gradients, 3 * n)))
    return ::testing::AssertionFailure() << "gradients differ";
  if (a.layout.scalars != b.layout.scalars ||
      (a.layout.scalars && !same_bytes(a.scalars, b.scalars, n * fleet::scalar_type_size(a.layout.scalars_type))))
    return ::testing::AssertionFailure() << "scalars differ";
  if (a.layout.edge_ids != b.layout.edge_ids || (a.layout.edge_ids && !same_bytes(a.edge_ids, b.edge_ids, n)))
    return ::testing::AssertionFailure() << "edge ids differ";
  for (std::int64_t c = 0; c < a.cell_count(); ++c)
    for (int v = 0; v < 3; ++v)
      if (a.cell_vertex(c, v) != b.cell_vertex(c, v))
        return ::testing::AssertionFailure() << "triangle " << c << " vertex " << v << ": "
                                             << a.cell_vertex(c, v) << " against " << b.cell_vertex(c, v);
  return ::testing::AssertionSuccess();
}

struct config {
  const char* name;
  bool normals, gradients, scalars, edge_ids, oblique;
  bool permuted = false;  // a direction that permutes and flips the axes, and reversed winding
};

/// Plays @p s through the changed-rows path (each step from the one before) and through a full
/// extraction, expecting identical output at every step; returns the rows of cells reused.
template <class T>
std::int64_t play(const series& s, const config& cf, double scale, double value,
                  bool ids64_prev = false, bool ids64_next = false) {
  contour_options o;
  o.values = {value};
  o.compute_normals = cf.normals;
  o.compute_gradients = cf.gradients;
  o.compute_scalars = cf.scalars;
  o.compute_edge_ids = cf.edge_ids;
  o.reverse_winding = cf.permuted;
  fleet::contour_workspace ws;
  triangle_mesh meshes[2];
  meshes[0].use_64bit_ids = ids64_prev;
  meshes[1].use_64bit_ids = ids64_next;
  std::vector<T> prev = s.step<T>(0, scale);
  auto geometry = [&](volume_view v) {
    if (cf.oblique) {
      const double c = std::cos(0.4), sn = std::sin(0.4);
      v.direction = {c, -sn, 0, sn * 0.8, c * 0.8, 0.6, -sn * 0.6, -c * 0.6, 0.8};
      v.spacing = {0.7, 1.1, 0.9};
      v.origin = {-3.0, 2.5, 1.0};
      v.extent_begin = {2, -1, 5};
    }
    if (cf.permuted) {
      v.direction = {0, 0, -1, 0, 1, 0, 1, 0, 0};
      v.spacing = {0.7, 1.1, 0.9};
      v.origin = {-3.0, 2.5, 1.0};
    }
    return v;
  };
  fleet::flying_edges_3d(geometry(view_of(prev, s.d)), o, meshes[0], &ws);
  std::int64_t reused = 0;
  std::vector<std::uint8_t> changed(std::size_t(s.d[1] * s.d[2]));
  for (int t = 1; t < int(s.moved.size()); ++t) {
    std::vector<T> cur = s.step<T>(t, scale);
    const volume_view v = geometry(view_of(cur, s.d));
    fleet::find_changed_rows(geometry(view_of(prev, s.d)), v, changed.data());
    triangle_mesh& before = meshes[(t + 1) % 2];
    triangle_mesh& after = meshes[t % 2];
    const fleet::contour_stats st = fleet::flying_edges_3d_changed_rows(v, o, changed.data(), before, after, ws);
    reused += st.rows_reused;
    triangle_mesh full;
    fleet::flying_edges_3d(v, o, full);
    EXPECT_TRUE(identical(after, full)) << cf.name << ", step " << t;
    EXPECT_EQ(st.points, full.point_count());
    EXPECT_EQ(st.cells, full.cell_count());
    prev = std::move(cur);
  }
  return reused;
}

const config kConfigs[] = {
    {"normals", true, false, false, false, false},
    {"nothing but points", false, false, false, false, false},
    {"gradients, scalars and edge ids", true, true, true, true, false},
    {"oblique with normals", true, false, true, false, true},
    {"permuted, reversed, with gradients", true, true, false, false, false, true},
};

TEST(ChangedRows, EveryStepEqualsAFullExtraction) {
  const series s = make_series({70, 23, 19});  // rows of two words, and a partial one
  for (const config& cf : kConfigs) {
    SCOPED_TRACE(cf.name);
    EXPECT_GT(play<float>(s, cf, 1.0, 0.2), 0);
    EXPECT_GT(play<double>(s, cf, 1.0, -0.35), 0);
    EXPECT_GT(play<std::int16_t>(s, cf, 1000.0, 150.0), 0);
    EXPECT_GT(play<std::uint8_t>(s, cf, 0.0, 0.0) + 1, 0);  // scale 0: no surface at all
  }
  // A value the whole still field is above (every row inside but the moved ones).
  EXPECT_GT(play<float>(s, kConfigs[0], 1.0, -2.5) + 1, 0);
}

TEST(ChangedRows, SmallVolumesAndTheirFaces) {
  for (const dims3 d : {dims3{2, 2, 2}, dims3{3, 2, 5}, dims3{65, 3, 2}, dims3{5, 7, 3}}) {
    series s{d, {}};
    s.moved.push_back({});
    for (std::int64_t r = 0; r < d[1] * d[2]; ++r) s.moved.push_back({r});
    s.moved.push_back({0, d[1] * d[2] - 1});
    for (const config& cf : kConfigs) {
      SCOPED_TRACE(std::string(cf.name) + " " + std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" +
                   std::to_string(d[2]));
      play<float>(s, cf, 1.0, 0.1);
    }
  }
}

TEST(ChangedRows, ThirtyTwoAndSixtyFourBitIdsEitherWay) {
  const series s = make_series({40, 17, 15});
  for (bool a : {false, true})
    for (bool b : {false, true}) {
      SCOPED_TRACE(std::to_string(a) + std::to_string(b));
      play<float>(s, kConfigs[0], 1.0, 0.2, a, b);
    }
}

TEST(ChangedRows, EveryBackendThreadCountAndInstructionSetCopy) {
  const series s = make_series({67, 21, 18});
  for (auto b : fleet::smp::available_backends())
    for (int threads : {1, 2, 3}) {
      fleet::smp::scoped_backend scope(b, threads);
      SCOPED_TRACE(std::string(fleet::smp::backend_name(b)) + " x" + std::to_string(threads));
      play<float>(s, kConfigs[2], 1.0, 0.2);
    }
  for (auto i : {fleet::detail::isa::generic, fleet::detail::isa::avx2, fleet::detail::isa::best}) {
    fleet::detail::set_isa(i);
    play<float>(s, kConfigs[0], 1.0, 0.15);
    play<std::int16_t>(s, kConfigs[1], 1000.0, 100.0);
  }
  fleet::detail::set_isa(fleet::detail::isa::best);
}

TEST(ChangedRows, FindChangedRowsMarksExactlyTheRowsThatDiffer) {
  const series s = make_series({33, 12, 11});
  for (int t = 1; t < int(s.moved.size()); ++t) {
    const auto a = s.step<float>(t - 1, 1.0), b = s.step<float>(t, 1.0);
    std::vector<std::uint8_t> marks(std::size_t(12 * 11), 7);
    fleet::find_changed_rows(view_of(a, s.d), view_of(b, s.d), marks.data());
    std::set<std::int64_t> expected = s.moved[std::size_t(t - 1)];
    expected.insert(s.moved[std::size_t(t)].begin(), s.moved[std::size_t(t)].end());
    for (std::int64_t r = 0; r < 12 * 11; ++r)
      EXPECT_EQ(marks[std::size_t(r)], expected.count(r) ? 1 : 0) << "step " << t << " row " << r;
  }
  // A strided view (every other sample of a larger array) and another component.
  const dims3 big{66, 24, 22};
  std::vector<float> x(std::size_t(2 * big[0] * big[1] * big[2]), 1.0f), y = x;
  y[std::size_t(2 * (4 * big[0] * big[1] + 6 * big[0] + 10) + 1)] = 2.0f;  // sample (10, 6, 4), component 1
  y[std::size_t(2 * (8 * big[0] * big[1] + 2 * big[0] + 11))] = 2.0f;       // (11, 2, 8): not sampled
  volume_view va;
  va.type = scalar_type::float32;
  va.components = 2;
  va.dims = {33, 12, 11};
  va.increments = {4, 4 * big[0], 4 * big[0] * big[1]};
  va.data = x.data();
  volume_view vb = va;
  vb.data = y.data();
  std::vector<std::uint8_t> marks(std::size_t(12 * 11));
  fleet::find_changed_rows(va, vb, marks.data());
  for (std::int64_t r = 0; r < 12 * 11; ++r) EXPECT_EQ(marks[std::size_t(r)], r == 2 * 12 + 3 ? 1 : 0) << r;
  // -0 and +0 differ; a NaN equals itself.
  std::vector<float> p(8, 0.0f), q = p;
  q[3] = -0.0f;
  p[5] = q[5] = std::nanf("");
  std::vector<std::uint8_t> two(4);
  fleet::find_changed_rows(view_of(p, {2, 2, 2}), view_of(q, {2, 2, 2}), two.data());
  EXPECT_EQ(two, (std::vector<std::uint8_t>{0, 1, 0, 0}));
}

TEST(ChangedRows, OneChangedRowRedoesTheRowsOfCellsWithinItsReach) {
  // One x-row (j, k) changed: the rows of cells (j', k') with j' in [j - 2, j + 1] and k' likewise
  // (normals), or j' in [j - 2, j] and k' in [k - 1, k] (points alone), are redone, within the
  // volume.
  const dims3 d{20, 16, 14};
  const std::int64_t cells = (d[1] - 1) * (d[2] - 1);
  for (const auto& [j, k] : std::vector<std::pair<std::int64_t, std::int64_t>>{{7, 6}, {0, 0}, {15, 13}, {1, 12}}) {
    series s{d, {{}, {k * d[1] + j}}};
    const std::int64_t jy[2] = {std::max<std::int64_t>(0, j - 2), std::min<std::int64_t>(d[1] - 2, j + 1)};
    const std::int64_t kz[2] = {std::max<std::int64_t>(0, k - 2), std::min<std::int64_t>(d[2] - 2, k + 1)};
    const std::int64_t with_gradients = (jy[1] - jy[0] + 1) * (kz[1] - kz[0] + 1);
    const std::int64_t jp[2] = {std::max<std::int64_t>(0, j - 2), std::min<std::int64_t>(d[1] - 2, j)};
    const std::int64_t kp[2] = {std::max<std::int64_t>(0, k - 1), std::min<std::int64_t>(d[2] - 2, k)};
    const std::int64_t points_only = (jp[1] - jp[0] + 1) * (kp[1] - kp[0] + 1);
    EXPECT_EQ(play<float>(s, kConfigs[0], 1.0, 0.2), cells - with_gradients) << j << " " << k;
    EXPECT_EQ(play<float>(s, kConfigs[1], 1.0, 0.2), cells - points_only) << j << " " << k;
  }
}

TEST(ChangedRows, ProgressReachesOneAndCancellingStops) {
  const series s = make_series({40, 20, 20});
  const auto a = s.step<float>(1, 1.0), b = s.step<float>(2, 1.0);
  std::vector<std::uint8_t> changed(400);
  fleet::find_changed_rows(view_of(a, s.d), view_of(b, s.d), changed.data());
  contour_options o;
  o.values = {0.2};
  fleet::contour_workspace ws;
  triangle_mesh m0, m1;
  fleet::flying_edges_3d(view_of(a, s.d), o, m0, &ws);
  double last = 0;
  o.progress = [&](double f) {
    EXPECT_GE(f, last);
    last = f;
    return true;
  };
  fleet::flying_edges_3d_changed_rows(view_of(b, s.d), o, changed.data(), m0, m1, ws);
  EXPECT_EQ(last, 1.0);
  // Cancelled: fleet::cancelled, and the workspace then holds nothing to update.
  int calls = 0;
  o.progress = [&](double) { return ++calls < 2; };
  triangle_mesh m2;
  EXPECT_THROW(fleet::flying_edges_3d_changed_rows(view_of(a, s.d), o, changed.data(), m1, m2, ws),
               fleet::cancelled);
  o.progress = {};
  EXPECT_THROW(fleet::flying_edges_3d_changed_rows(view_of(a, s.d), o, changed.data(), m1, m2, ws),
               fleet::error);
}

TEST(ChangedRows, WhatCannotBeUpdatedIsAClearError) {
  const series s = make_series({30, 12, 10});
  const auto a = s.step<float>(1, 1.0), b = s.step<float>(2, 1.0);
  std::vector<std::uint8_t> changed(120, 1);
  contour_options o;
  o.values = {0.2};
  auto fresh = [&](fleet::contour_workspace& ws, triangle_mesh& m) {
    fleet::flying_edges_3d(view_of(a, s.d), o, m, &ws);
  };
  auto refused = [&](const contour_options& opt, const volume_view& v, const std::uint8_t* ch,
                     bool use_fresh, const std::string& what) {
    fleet::contour_workspace ws;
    triangle_mesh before, after;
    if (use_fresh) fresh(ws, before);
    try {
      fleet::flying_edges_3d_changed_rows(v, opt, ch, before, after, ws);
      ADD_FAILURE() << what << ": no error";
    } catch (const fleet::error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  const volume_view vb = view_of(b, s.d);
  refused(o, vb, changed.data(), false, "run flying_edges_3d first");
  contour_options other = o;
  other.values = {0.25};
  refused(other, vb, changed.data(), true, "at this value");
  other = o;
  other.compute_normals = false;
  refused(other, vb, changed.data(), true, "with these arrays");
  other = o;
  other.reverse_winding = true;
  refused(other, vb, changed.data(), true, "and winding");
  other = o;
  other.values = {0.2, 0.3};
  refused(other, vb, changed.data(), true, "exactly one contour value");
  other = o;
  other.halo_above[1] = true;
  refused(other, vb, changed.data(), true, "halo");
  fleet::row_minmax r;
  other = o;
  other.build_ranges = &r;
  refused(other, vb, changed.data(), true, "row ranges");
  refused(o, vb, nullptr, true, "changed rows");
  std::vector<float> smaller(std::size_t(30 * 12 * 9));
  refused(o, view_of(smaller, {30, 12, 9}), changed.data(), true, "dims and geometry");
  volume_view moved = vb;
  moved.origin = {1, 0, 0};
  refused(o, moved, changed.data(), true, "dims and geometry");
  {
    fleet::contour_workspace ws;
    triangle_mesh before, wrong, after;
    fresh(ws, before);
    EXPECT_THROW(fleet::flying_edges_3d_changed_rows(vb, o, changed.data(), wrong, after, ws), fleet::error);
  }
  {
    fleet::contour_workspace ws;
    triangle_mesh before;
    fresh(ws, before);
    EXPECT_THROW(fleet::flying_edges_3d_changed_rows(vb, o, changed.data(), before, before, ws), fleet::error);
  }
  {
    // Several values, interpolated attributes, or a 2D run in between leave nothing to update.
    fleet::contour_workspace ws;
    triangle_mesh before, after;
    contour_options two = o;
    two.values = {0.2, 0.2};
    fleet::flying_edges_3d(view_of(a, s.d), two, before, &ws);
    EXPECT_THROW(fleet::flying_edges_3d_changed_rows(vb, o, changed.data(), before, after, ws), fleet::error);
    fresh(ws, before);
    fleet::contour_2d_options o2;
    o2.values = {0.2};
    triangle_mesh lines;
    fleet::flying_edges_2d(view_of(a, {30, 12, 1}), o2, lines, &ws);
    EXPECT_THROW(fleet::flying_edges_3d_changed_rows(vb, o, changed.data(), before, after, ws), fleet::error);
  }
}

}  // namespace
