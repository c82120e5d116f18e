// value_index (contour_options::by_value): a scrub that reclassifies only the samples that
// changed side must give, call for call, the surface of a call that classifies every sample.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "fleet/data_gen.h"
#include "fleet/flying_edges.h"
#include "fleet/flying_edges_2d.h"
#include "fleet/smp.h"

namespace {

using fleet::contour_options;
using fleet::scalar_type;
using fleet::triangle_mesh;
using fleet::volume_view;
namespace dg = fleet::data_gen;

void expect_same(const triangle_mesh& a, const triangle_mesh& b, const std::string& what) {
  ASSERT_EQ(a.point_count(), b.point_count()) << what;
  ASSERT_EQ(a.cell_count(), b.cell_count()) << what;
  const std::size_t np = static_cast<std::size_t>(3 * a.point_count());
  if (np == 0) return;
  EXPECT_EQ(0, std::memcmp(a.points.data(), b.points.data(), np * sizeof(float))) << what;
  EXPECT_EQ(0, std::memcmp(a.normals.data(), b.normals.data(), np * sizeof(float))) << what;
  for (std::int64_t c = 0; c < a.cell_count(); ++c)
    for (int v = 0; v < 3; ++v) ASSERT_EQ(a.cell_vertex(c, v), b.cell_vertex(c, v)) << what;
}

/// The surface at @p values classified in full: a new workspace, no index.
triangle_mesh reference(const volume_view& v, std::vector<double> values) {
  contour_options o;
  o.values = std::move(values);
  triangle_mesh m;
  fleet::flying_edges_3d(v, o, m);
  return m;
}

/// A scrub with @p index and one workspace (with or without row ranges): small steps up, a
/// repeat, small steps down, a jump past most of the samples, and back; every call's surface
/// equal to the reference's.
void expect_scrub_matches(const volume_view& v, const fleet::value_index& index, double lo,
                          double hi, const fleet::row_minmax* ranges, const std::string& what) {
  contour_options o;
  o.by_value = &index;
  o.ranges = ranges;
  fleet::contour_workspace ws;
  triangle_mesh m;
  const double mid = 0.5 * (lo + hi), step = 0.004 * (hi - lo);
  std::vector<double> values;
  for (int s = 0; s < 6; ++s) values.push_back(mid + s * step);
  values.push_back(values.back());
  for (int s = 5; s >= -4; --s) values.push_back(mid + s * step);
  values.push_back(lo + 0.9 * (hi - lo));  // past far more than 1/32 of the samples
  values.push_back(lo + 0.9 * (hi - lo) + step);
  std::int64_t reclassified = 0;
  for (std::size_t n = 0; n < values.size(); ++n) {
    o.values = {values[n]};
    const fleet::contour_stats st = fleet::flying_edges_3d(v, o, m, &ws);
    expect_same(reference(v, {values[n]}), m, what + ", value " + std::to_string(n));
    reclassified += st.values_reclassified;
    if (n == 0) {
      EXPECT_EQ(st.values_reclassified, 0) << what;  // nothing to start from
    }
    if (n == values.size() - 2) {
      EXPECT_EQ(st.values_reclassified, 0) << what << ": the jump";
    }
  }
  EXPECT_GE(reclassified, static_cast<std::int64_t>(values.size()) - 3) << what;
}

TEST(ValueIndex, AScrubGivesTheSurfaceOfFullClassificationOnEveryType) {
  // Rows of 131 samples (a partial word), tangle and wavelet; every scalar type data_gen makes.
  for (auto kind : {dg::field_kind::tangle, dg::field_kind::wavelet})
    for (scalar_type t : {scalar_type::float32, scalar_type::float64, scalar_type::int16,
                          scalar_type::uint8, scalar_type::int32, scalar_type::uint16}) {
      dg::field_params p;
      p.kind = kind;
      p.dims = {131, 37, 29};
      p.type = t;
      const auto storage = dg::make_field(p);
      const volume_view v = storage.view();
      // In stored units: an integer volume holds field_range() mapped onto the type's range.
      const auto r = t == scalar_type::float32 || t == scalar_type::float64 ? dg::field_range(p)
                                                                            : dg::stored_range(t);
      const fleet::value_index index(v);
      const std::string what = std::string(fleet::scalar_type_name(t)) + (kind == dg::field_kind::tangle ? " tangle" : " wavelet");
      expect_scrub_matches(v, index, r[0], r[1], nullptr, what);
      const fleet::row_minmax ranges(v);
      expect_scrub_matches(v, index, r[0], r[1], &ranges, what + " with ranges");
    }
}

TEST(ValueIndex, NanSamplesAndAStridedViewOfTwoComponents) {
  // Two interleaved components (the second contoured), a strided view of them, and NaNs.
  const std::array<std::int64_t, 3> d{70, 41, 33};
  std::vector<float> s(static_cast<std::size_t>(2 * d[0] * d[1] * d[2]));
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i) {
        const std::size_t n = static_cast<std::size_t>(i + d[0] * (j + d[1] * k));
        s[2 * n] = 100.0f;
        s[2 * n + 1] = float(std::sin(0.21 * i) * std::cos(0.17 * j) + 0.03 * k);
        if ((i * 7 + j * 3 + k) % 97 == 0) s[2 * n + 1] = std::numeric_limits<float>::quiet_NaN();
      }
  volume_view v;
  v.data = s.data();
  v.type = scalar_type::float32;
  v.dims = d;
  v.components = 2;
  v.component = 1;
  {
    const fleet::value_index index(v);
    EXPECT_LT(index.samples(), d[0] * d[1] * d[2]);  // the NaNs are not listed
    EXPECT_GT(index.samples(), d[0] * d[1] * d[2] * 95 / 100);
    expect_scrub_matches(v, index, -1.0, 2.0, nullptr, "two components with NaNs");
  }
  volume_view strided = v;
  strided.dims = {35, 21, 17};
  strided.increments = {4, 2 * 2 * d[0], 2 * 2 * d[0] * d[1]};
  const fleet::value_index index(strided);
  expect_scrub_matches(strided, index, -1.0, 2.0, nullptr, "strided");
}

TEST(ValueIndex, SeveralValuesInOneCallAndEveryBackend) {
  dg::field_params p;
  p.kind = dg::field_kind::tangle;
  p.dims = {90, 50, 40};
  const auto storage = dg::make_field(p);
  const volume_view v = storage.view();
  const auto r = dg::field_range(p);
  const fleet::value_index index(v);
  const double mid = 0.5 * (r[0] + r[1]), step = 0.003 * (r[1] - r[0]);
  for (auto b : fleet::smp::available_backends())
    for (int threads : {1, 3}) {
      fleet::smp::scoped_backend scope(b, threads);
      contour_options o;
      o.by_value = &index;
      fleet::contour_workspace ws;
      triangle_mesh m;
      for (int s = 0; s < 4; ++s) {
        o.values = {mid + s * step, mid + (s + 1) * step, mid - s * step};
        const fleet::contour_stats st = fleet::flying_edges_3d(v, o, m, &ws);
        expect_same(reference(v, o.values), m, std::string(fleet::smp::backend_name(b)));
        // The later values of a call start from the earlier ones' flags.
        EXPECT_GT(st.values_reclassified, 0);
      }
    }
}

TEST(ValueIndex, AWorkspaceUsedForOtherWorkStartsAgainInFull) {
  dg::field_params p;
  p.kind = dg::field_kind::wavelet;
  p.dims = {80, 60, 50};
  const auto storage = dg::make_field(p);
  const volume_view v = storage.view();
  const auto r = dg::field_range(p);
  const double mid = 0.5 * (r[0] + r[1]), step = 0.003 * (r[1] - r[0]);
  const fleet::value_index index(v);
  contour_options o;
  o.by_value = &index;
  fleet::contour_workspace ws;
  triangle_mesh m;
  o.values = {mid};
  fleet::flying_edges_3d(v, o, m, &ws);

  // The same workspace: a call without the index, on another volume of the same size, and a 2D
  // call; each time the next indexed call must classify in full, and be right.
  dg::field_params q = p;
  q.kind = dg::field_kind::sphere;
  const auto other = dg::make_field(q);
  int round = 0;
  for (auto interfere : {0, 1, 2, 3}) {
    contour_options plain;
    plain.values = {mid + 7 * step};
    triangle_mesh scratch;
    if (interfere == 0) fleet::flying_edges_3d(v, plain, scratch, &ws);
    if (interfere == 1) {
      plain.values = {0.5 * (dg::field_range(q)[0] + dg::field_range(q)[1])};
      fleet::flying_edges_3d(other.view(), plain, scratch, &ws);
    }
    if (interfere == 2) {
      volume_view slice = v;
      slice.dims[2] = 1;
      fleet::contour_2d_options o2;
      o2.values = {mid};
      fleet::flying_edges_2d(slice, o2, scratch, &ws);
    }
    if (interfere == 3) {
      // Cancelled in pass 1, before the flags were whole.
      std::atomic<bool> stop{true};
      contour_options c = o;
      c.values = {mid + 3 * step};
      c.cancel = &stop;
      EXPECT_THROW(fleet::flying_edges_3d(v, c, scratch, &ws), fleet::cancelled);
    }
    o.values = {mid + (++round) * step};
    const fleet::contour_stats st = fleet::flying_edges_3d(v, o, m, &ws);
    EXPECT_EQ(st.values_reclassified, 0) << interfere;
    expect_same(reference(v, o.values), m, "after interference " + std::to_string(interfere));
    o.values = {mid + (++round) * step};
    const fleet::contour_stats again = fleet::flying_edges_3d(v, o, m, &ws);
    EXPECT_EQ(again.values_reclassified, 1) << interfere;
    expect_same(reference(v, o.values), m, "then reclassified " + std::to_string(interfere));
  }
}

TEST(ValueIndex, ARefusedViewAndTheMemoryLimit) {
  dg::field_params p;
  p.dims = {40, 30, 20};
  const auto a = dg::make_field(p);
  const auto b = dg::make_field(p);
  const fleet::value_index index(a.view());
  EXPECT_TRUE(index.matches(a.view()));
  EXPECT_FALSE(index.matches(b.view()));
  contour_options o;
  o.values = {0.5};
  o.by_value = &index;
  triangle_mesh m;
  EXPECT_THROW(fleet::flying_edges_3d(b.view(), o, m), fleet::error);
  EXPECT_EQ(index.bytes(), std::size_t(40 * 30 * 20) * 4 + std::size_t(40 * 30 * 20 / 64 + 1) * 8);
  EXPECT_THROW(fleet::value_index(a.view(), 1000), fleet::error);
}

}  // namespace
