// Interactive mode, checked against independent references: the strided surface against the
// surface of an explicitly copied every-k-th-sample volume, the averaged one against an
// explicitly averaged volume (both built here with plain loops), row skipping against the same
// call without metadata (which reads every sample), and the progressive session's results
// against direct calls. Cancellation, ordering and backends are tested here too; this file runs
// in the thread-sanitizer build.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "fleet/data_gen.h"
#include "fleet/flying_edges.h"
#include "fleet/interactive.h"
#include "fleet/smp.h"

namespace {

using fleet::contour_options;
using fleet::sample_rate;
using fleet::scalar_type;
using fleet::triangle_mesh;
using fleet::volume_view;
namespace dg = fleet::data_gen;

dg::volume field(dg::field_kind kind, std::array<std::int64_t, 3> dims,
                 scalar_type type = scalar_type::float32) {
  dg::field_params p;
  p.kind = kind;
  p.dims = dims;
  p.type = type;
  p.periods = 3;
  p.spacing = {0.5, 0.75, 1.25};
  p.origin = {-3.0, 2.0, 0.5};
  return dg::make_field(p);
}

double iso_of(dg::field_kind kind, const dg::volume& v) {
  dg::field_params p;
  p.kind = kind;
  p.dims = v.dims();
  p.type = v.type();
  p.periods = 3;
  p.spacing = v.spacing();
  return dg::suggested_iso_value(p);
}

/// Every array of two meshes equal, bit for bit.
void expect_same_mesh(const triangle_mesh& a, const triangle_mesh& b, const char* what) {
  ASSERT_EQ(a.point_count(), b.point_count()) << what;
  ASSERT_EQ(a.cell_count(), b.cell_count()) << what;
  const std::size_t np = static_cast<std::size_t>(3 * a.point_count());
  if (np == 0) return;  // empty buffers may be null
  EXPECT_EQ(0, std::memcmp(a.points.data(), b.points.data(), np * sizeof(float))) << what;
  if (a.layout.normals && b.layout.normals) {
    EXPECT_EQ(0, std::memcmp(a.normals.data(), b.normals.data(), np * sizeof(float))) << what;
  }
  for (std::int64_t c = 0; c < a.cell_count(); ++c)
    for (int v = 0; v < 3; ++v)
      ASSERT_EQ(a.cell_vertex(c, v), b.cell_vertex(c, v)) << what << " cell " << c;
}

triangle_mesh extract(const volume_view& v, double value, const fleet::row_minmax* ranges = nullptr,
                      fleet::contour_stats* stats = nullptr) {
  contour_options o;
  o.values = {value};
  o.ranges = ranges;
  triangle_mesh m;
  const auto st = fleet::flying_edges_3d(v, o, m);
  if (stats) *stats = st;
  return m;
}

/// A contiguous copy of samples 0, k, 2k, ... of a float volume (plain loops, no Fleet code).
struct copied_volume {
  std::vector<float> samples;
  volume_view view;
};

copied_volume copy_every_kth(const dg::volume& v, sample_rate r) {
  copied_volume out;
  const auto d = v.dims();
  std::array<std::int64_t, 3> n{};
  for (int a = 0; a < 3; ++a) {
    n[a] = 0;
    for (std::int64_t i = 0; i < d[a]; i += r[a]) ++n[a];
  }
  const float* s = v.data_as<float>();
  for (std::int64_t k = 0; k < n[2]; ++k)
    for (std::int64_t j = 0; j < n[1]; ++j)
      for (std::int64_t i = 0; i < n[0]; ++i)
        out.samples.push_back(s[v.index(i * r[0], j * r[1], k * r[2])]);
  out.view.data = out.samples.data();
  out.view.type = scalar_type::float32;
  out.view.dims = n;
  for (int a = 0; a < 3; ++a) {
    out.view.spacing[a] = v.spacing()[a] * r[a];
    out.view.origin[a] = v.origin()[a] + v.spacing()[a] * double(v.extent_begin()[a]);
  }
  return out;
}

/// A view of float volume @p v as component 1 of two interleaved components (component 0 all
/// @p other), stored in @p storage.
volume_view second_of_two_components(const dg::volume& v, float other,
                                     std::vector<float>& storage) {
  storage.assign(2 * static_cast<std::size_t>(v.sample_count()), other);
  for (std::int64_t n = 0; n < v.sample_count(); ++n) storage[2 * n + 1] = v.data_as<float>()[n];
  volume_view vv = v.view();
  vv.data = storage.data();
  vv.components = 2;
  vv.component = 1;
  return vv;
}

TEST(StridedView, DimsAndGeometry) {
  EXPECT_EQ((std::array<std::int64_t, 3>{128, 64, 33}),
            fleet::strided_dims({255, 255, 257}, {2, 4, 8}));
  EXPECT_EQ((std::array<std::int64_t, 3>{127, 63, 32}),
            fleet::averaged_dims({255, 255, 257}, {2, 4, 8}));
  EXPECT_THROW(fleet::strided_dims({10, 10, 10}, {0, 1, 1}), fleet::error);
  const dg::volume v = field(dg::field_kind::sphere, {21, 22, 23});
  const volume_view s = fleet::strided_view(v.view(), {2, 3, 4});
  EXPECT_EQ(s.data, v.view().data);  // no copy
  EXPECT_EQ((std::array<std::int64_t, 3>{11, 8, 6}), s.dims);
  EXPECT_EQ((std::array<std::int64_t, 3>{2, 3 * 21, 4 * 21 * 22}), s.increments);
  EXPECT_DOUBLE_EQ(1.0, s.spacing[0]);
  EXPECT_DOUBLE_EQ(2.25, s.spacing[1]);
  EXPECT_DOUBLE_EQ(5.0, s.spacing[2]);
  EXPECT_EQ(v.view().origin, s.origin);
}

TEST(StridedView, EqualsExtractionOfCopiedSubsample) {
  // Sizes that k does not divide (the last partial cell) and per-axis factors.
  const sample_rate rates[] = {{2, 2, 2}, {4, 4, 4}, {8, 8, 8}, {3, 1, 2}, {1, 5, 2}};
  for (auto kind : {dg::field_kind::sphere, dg::field_kind::gyroid, dg::field_kind::tangle,
                    dg::field_kind::noise}) {
    const dg::volume v = field(kind, {45, 38, 41});
    const double iso = iso_of(kind, v);
    const triangle_mesh full = extract(v.view(), iso);
    for (const sample_rate& r : rates) {
      SCOPED_TRACE(std::string(dg::field_kind_name(kind)) + " rate " + std::to_string(r[0]) +
                   "," + std::to_string(r[1]) + "," + std::to_string(r[2]));
      const copied_volume ref = copy_every_kth(v, r);
      const triangle_mesh expected = extract(ref.view, iso);
      const triangle_mesh got = extract(fleet::strided_view(v.view(), r), iso);
      expect_same_mesh(expected, got, "strided vs copied");
      // The low-resolution bounds lie within one coarse cell of the full ones.
      if (got.point_count() == 0 || full.point_count() == 0) continue;
      for (int a = 0; a < 3; ++a) {
        double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
        for (int m = 0; m < 2; ++m) {
          const triangle_mesh& mm = m ? got : full;
          for (std::int64_t p = 0; p < mm.point_count(); ++p) {
            lo[m] = std::min(lo[m], double(mm.points[3 * p + a]));
            hi[m] = std::max(hi[m], double(mm.points[3 * p + a]));
          }
        }
        const double cell = v.spacing()[a] * r[a];
        EXPECT_LE(std::abs(lo[0] - lo[1]), cell + 1e-4) << "axis " << a;
        EXPECT_LE(std::abs(hi[0] - hi[1]), cell + 1e-4) << "axis " << a;
      }
    }
  }
}

TEST(StridedView, StridedInputAndExtentStart) {
  // A two-component volume whose extent starts at (-3, 5, 2): the strided view of component 1
  // equals the copied subsample placed at the first sample.
  dg::field_params p;
  p.kind = dg::field_kind::tangle;
  p.dims = {30, 31, 29};
  p.extent_begin = std::array<std::int64_t, 3>{-3, 5, 2};
  const dg::volume v = dg::make_field(p);
  std::vector<float> two;
  const volume_view vv = second_of_two_components(v, 1e6f, two);
  const sample_rate r{3, 2, 4};
  const copied_volume ref = copy_every_kth(v, r);
  expect_same_mesh(extract(ref.view, 0.0), extract(fleet::strided_view(vv, r), 0.0),
                   "two-component strided");
}

// compact_copy() of a strided view: the same surface, bitwise (points, normals, gradients,
// scalars, triangles), for every type, a second component, an extent not starting at 0 and a
// rotated direction; the copy is contiguous and single-component.
TEST(StridedView, CompactCopyGivesTheSameSurface) {
  const sample_rate rates[] = {{2, 2, 2}, {4, 4, 4}, {3, 1, 2}};
  for (scalar_type t : {scalar_type::uint8, scalar_type::int16, scalar_type::float32,
                        scalar_type::float64}) {
    dg::field_params p;
    p.kind = dg::field_kind::gyroid;
    p.dims = {37, 33, 30};
    p.type = t;
    p.periods = 2;
    p.spacing = {0.5, 0.75, 1.25};
    p.extent_begin = std::array<std::int64_t, 3>{-3, 5, 2};
    const dg::volume v = dg::make_field(p);
    double lo = 1e300, hi = -1e300;
    for (std::int64_t k = 0; k < p.dims[2]; ++k)
      for (std::int64_t j = 0; j < p.dims[1]; ++j)
        for (std::int64_t i = 0; i < p.dims[0]; ++i) {
          lo = std::min(lo, v.value(i, j, k));
          hi = std::max(hi, v.value(i, j, k));
        }
    const double iso = 0.5 * (lo + hi) + 0.25;  // between integer samples too
    volume_view view = v.view();
    const double c = std::cos(0.3), s = std::sin(0.3);
    view.direction = {c, -s, 0, s, c, 0, 0, 0, 1};
    for (const sample_rate& r : rates) {
      SCOPED_TRACE(std::string(fleet::scalar_type_name(t)) + " rate " + std::to_string(r[0]) +
                   "," + std::to_string(r[1]) + "," + std::to_string(r[2]));
      const volume_view strided = fleet::strided_view(view, r);
      fleet::buffer<std::byte> copy;
      const volume_view compact = fleet::compact_copy(strided, copy);
      EXPECT_NE(compact.data, strided.data);
      EXPECT_EQ(copy.size(), std::size_t(strided.sample_count()) * fleet::scalar_type_size(t));
      EXPECT_EQ(compact.effective_increments(),
                (std::array<std::int64_t, 3>{1, strided.dims[0], strided.dims[0] * strided.dims[1]}));
      EXPECT_EQ(compact.dims, strided.dims);
      contour_options o;
      o.values = {iso};
      o.compute_normals = o.compute_gradients = o.compute_scalars = true;
      triangle_mesh a, b;
      fleet::flying_edges_3d(strided, o, a);
      fleet::flying_edges_3d(compact, o, b);
      ASSERT_GT(a.cell_count(), 0);
      expect_same_mesh(a, b, "compact copy vs strided view");
      const std::size_t np = static_cast<std::size_t>(3 * a.point_count());
      EXPECT_EQ(0, std::memcmp(a.gradients.data(), b.gradients.data(), np * sizeof(float)));
      EXPECT_EQ(0, std::memcmp(a.scalars.data(), b.scalars.data(),
                               std::size_t(a.point_count()) * fleet::scalar_type_size(t)));
    }
  }
  // The second of two interleaved components: only that component is copied.
  const dg::volume v = field(dg::field_kind::tangle, {30, 31, 29});
  std::vector<float> two;
  const volume_view strided = fleet::strided_view(second_of_two_components(v, 1e6f, two), {2, 3, 2});
  fleet::buffer<std::byte> copy;
  const volume_view compact = fleet::compact_copy(strided, copy);
  EXPECT_EQ(1, compact.components);
  EXPECT_EQ(0, compact.component);
  expect_same_mesh(extract(strided, 0.0), extract(compact, 0.0), "second component");
  // Beyond the memory limit: refused before the buffer grows.
  fleet::buffer<std::byte> none;
  EXPECT_THROW(fleet::compact_copy(strided, none, 64), fleet::error);
  EXPECT_EQ(0u, none.capacity());
}

/// The block means, summed in double in x-fastest order (dz, dy, dx), as float; centred.
copied_volume average_blocks(const dg::volume& v, sample_rate r) {
  copied_volume out;
  const auto d = v.dims();
  const std::array<std::int64_t, 3> n{d[0] / r[0], d[1] / r[1], d[2] / r[2]};
  for (std::int64_t K = 0; K < n[2]; ++K)
    for (std::int64_t J = 0; J < n[1]; ++J)
      for (std::int64_t I = 0; I < n[0]; ++I) {
        double sum = 0;
        for (int dz = 0; dz < r[2]; ++dz)
          for (int dy = 0; dy < r[1]; ++dy)
            for (int dx = 0; dx < r[0]; ++dx)
              sum += v.value(I * r[0] + dx, J * r[1] + dy, K * r[2] + dz);
        out.samples.push_back(static_cast<float>(sum * (1.0 / (double(r[0]) * r[1] * r[2]))));
      }
  out.view.data = out.samples.data();
  out.view.type = scalar_type::float32;
  out.view.dims = n;
  for (int a = 0; a < 3; ++a) {
    out.view.spacing[a] = v.spacing()[a] * r[a];
    out.view.origin[a] =
        v.origin()[a] + v.spacing()[a] * (double(v.extent_begin()[a]) + 0.5 * (r[a] - 1));
  }
  return out;
}

TEST(VolumePyramid, EqualsExtractionOfAveragedVolume) {
  for (auto type : {scalar_type::float32, scalar_type::int16, scalar_type::uint8}) {
    const dg::volume v = field(dg::field_kind::gyroid, {43, 40, 37}, type);
    fleet::volume_pyramid pyr(v.view());
    for (const sample_rate& r : {sample_rate{2, 2, 2}, sample_rate{4, 4, 4}, sample_rate{3, 2, 1}}) {
      SCOPED_TRACE(std::string(fleet::scalar_type_name(type)) + " rate " + std::to_string(r[0]));
      const copied_volume ref = average_blocks(v, r);
      const volume_view lv = pyr.level(r);
      EXPECT_EQ(ref.view.dims, lv.dims);
      for (int a = 0; a < 3; ++a) {
        EXPECT_DOUBLE_EQ(ref.view.origin[a], lv.origin[a]);
        EXPECT_DOUBLE_EQ(ref.view.spacing[a], lv.spacing[a]);
      }
      ASSERT_EQ(0, std::memcmp(ref.samples.data(), lv.data, ref.samples.size() * sizeof(float)));
      const double iso = type == scalar_type::float32 ? 0.1 : 0.5 * (ref.samples[0] + ref.samples[7]);
      expect_same_mesh(extract(ref.view, iso), extract(lv, iso), "averaged vs explicit");
      EXPECT_EQ(lv.data, pyr.level(r).data);  // built once, kept
    }
    EXPECT_GT(pyr.bytes(), 0u);
    EXPECT_THROW(pyr.level({64, 1, 1}), fleet::error);  // fewer than 2 samples left
  }
}

/// Runs @p f, which must throw a fleet::error whose message holds @p a and @p b.
template <class F>
void expect_error_mentioning(F f, const char* a, const char* b) {
  try {
    f();
    ADD_FAILURE() << "no error";
  } catch (const fleet::error& e) {
    EXPECT_NE(std::string(e.what()).find(a), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(b), std::string::npos) << e.what();
  }
}

/// A view of 2^50 float samples whose rows all alias @p one sample's row: never read, since the
/// memory checks come first (a read past the one float is what AddressSanitizer would report).
volume_view huge_view(const float* one) {
  volume_view v;
  v.data = one;
  v.dims = {std::int64_t(1) << 20, std::int64_t(1) << 20, std::int64_t(1) << 10};
  v.increments = {1, 0, 0};
  return v;
}

TEST(VolumePyramid, LevelBeyondTheMemoryLimitIsRefusedBeforeAllocating) {
  for (auto type : {scalar_type::float32, scalar_type::float64, scalar_type::int16}) {
    SCOPED_TRACE(fleet::scalar_type_name(type));
    const dg::volume v = field(dg::field_kind::gyroid, {43, 40, 37}, type);
    // The documented size, counted here: floor(n / k) samples per axis, one float32 each
    // (float64 for a float64 volume).
    const std::uint64_t bytes = std::uint64_t(43 / 2) * (40 / 2) * (37 / 2) *
                                (type == scalar_type::float64 ? 8 : 4);
    fleet::volume_pyramid refused(v.view(), bytes - 1);
    expect_error_mentioning([&] { refused.level({2, 2, 2}); }, "memory limit", "pyramid level");
    EXPECT_EQ(0u, refused.bytes());
    fleet::volume_pyramid exact(v.view(), bytes);
    const volume_view lv = exact.level({2, 2, 2});
    EXPECT_EQ(bytes, exact.bytes());
    // The same level as without a limit.
    fleet::volume_pyramid unlimited(v.view());
    const volume_view uv = unlimited.level({2, 2, 2});
    EXPECT_EQ(0, std::memcmp(uv.data, lv.data, bytes));
  }
  // Limit 0: what the machine has, which 2^47 averaged samples exceed.
  const float one = 0.0f;
  fleet::volume_pyramid huge(huge_view(&one));
  expect_error_mentioning([&] { huge.level({2, 2, 2}); }, "pyramid level", "available");
}

TEST(RowMinmax, BeyondTheMemoryLimitIsRefusedBeforeAllocating) {
  for (auto type : {scalar_type::float32, scalar_type::int16}) {
    SCOPED_TRACE(fleet::scalar_type_name(type));
    const dg::volume v = field(dg::field_kind::sphere, {130, 7, 5}, type);
    // The documented size, counted here: per row 2 values plus 2 per 64-sample segment (3 of
    // them for 130 samples), 35 rows, of the volume's type.
    const std::uint64_t bytes = 35 * (2 + 2 * 3) * (type == scalar_type::int16 ? 2 : 4);
    expect_error_mentioning([&] { fleet::row_minmax r(v.view(), bytes - 1); }, "memory limit",
                            "row min/max");
    const fleet::row_minmax exact(v.view(), bytes);
    EXPECT_EQ(bytes, exact.bytes());
    EXPECT_TRUE(exact.matches(v.view()));
  }
  const float one = 0.0f;
  expect_error_mentioning([&] { fleet::row_minmax r(huge_view(&one)); }, "row min/max", "available");
}

TEST(RowMinmax, SkippingGivesIdenticalOutput) {
  for (auto type : {scalar_type::float32, scalar_type::float64, scalar_type::int16,
                    scalar_type::uint8}) {
    for (auto kind : {dg::field_kind::sphere, dg::field_kind::tangle, dg::field_kind::wavelet}) {
      const dg::volume v = field(kind, {40, 36, 33}, type);
      const fleet::row_minmax ranges(v.view());
      EXPECT_TRUE(ranges.matches(v.view()));
      EXPECT_EQ(36 * 33, ranges.rows());
      double lo = 1e300, hi = -1e300;
      for (std::int64_t n = 0; n < v.sample_count(); ++n) {
        const double x = v.value(n % 40, (n / 40) % 36, n / (40 * 36));
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
      std::int64_t skipped = 0;
      for (int step = 0; step <= 20; ++step) {  // a scrub over the whole range, ends included
        const double iso = lo + (hi - lo) * (step / 20.0) + (type == scalar_type::float32 ? 0 : 0.5);
        fleet::contour_stats st;
        const triangle_mesh with = extract(v.view(), iso, &ranges, &st);
        skipped += st.rows_skipped;
        expect_same_mesh(extract(v.view(), iso), with, "with row ranges");
      }
      EXPECT_GT(skipped, 0) << fleet::scalar_type_name(type);
    }
  }
}

TEST(RowMinmax, SegmentsOfLongRows) {
  // Rows of 200 samples: four 64-sample segments, the last partial; NaNs in some segments.
  for (auto type : {scalar_type::float32, scalar_type::int16}) {
    for (auto kind : {dg::field_kind::sphere, dg::field_kind::tangle, dg::field_kind::noise}) {
      dg::volume v = field(kind, {200, 24, 22}, type);
      if (type == scalar_type::float32) {
        float* s = v.data_as<float>();
        for (std::int64_t n = 0; n < v.sample_count(); n += 997)
          s[n] = std::numeric_limits<float>::quiet_NaN();
      }
      const fleet::row_minmax ranges(v.view());
      double lo = 1e300, hi = -1e300;
      for (std::int64_t k = 0; k < 22; ++k)
        for (std::int64_t j = 0; j < 24; ++j)
          for (std::int64_t i = 0; i < 200; ++i) {
            const double x = v.value(i, j, k);
            if (x == x) lo = std::min(lo, x), hi = std::max(hi, x);
          }
      for (int step = 0; step <= 20; ++step) {
        const double iso = lo + (hi - lo) * (step / 20.0);
        SCOPED_TRACE(std::string(dg::field_kind_name(kind)) + " " +
                     fleet::scalar_type_name(type) + " iso " + std::to_string(iso));
        expect_same_mesh(extract(v.view(), iso), extract(v.view(), iso, &ranges), "segments");
      }
    }
  }
}

TEST(RowMinmax, NaNRowsAndMismatch) {
  // A row that is all above the value except one NaN must not be classified all inside.
  const std::array<std::int64_t, 3> d{20, 6, 5};
  std::vector<float> s(static_cast<std::size_t>(d[0] * d[1] * d[2]), 10.0f);
  for (std::int64_t i = 0; i < d[0]; ++i) s[static_cast<std::size_t>(i + d[0] * (1 + d[1] * 0))] = -1.0f;
  s[static_cast<std::size_t>(7 + d[0] * (3 + d[1] * 2))] = std::numeric_limits<float>::quiet_NaN();
  for (std::int64_t i = 0; i < d[0]; ++i)  // an all-NaN row
    s[static_cast<std::size_t>(i + d[0] * (4 + d[1] * 3))] = std::numeric_limits<float>::quiet_NaN();
  volume_view v;
  v.data = s.data();
  v.dims = d;
  const fleet::row_minmax r(v);
  for (double iso : {0.0, 5.0, 10.0, 11.0}) {
    fleet::contour_stats st;
    const triangle_mesh with = extract(v, iso, &r, &st);
    expect_same_mesh(extract(v, iso), with, "NaN rows");
    EXPECT_GT(with.cell_count() + st.rows_skipped, 0);
  }
  std::vector<float> other = s;
  volume_view w = v;
  w.data = other.data();
  EXPECT_FALSE(r.matches(w));
  contour_options o;
  o.values = {1.0};
  o.ranges = &r;
  triangle_mesh m;
  EXPECT_THROW(fleet::flying_edges_3d(w, o, m), fleet::error);
}

/// Row ranges against plain loops over the samples (@p at(i, j, k): the contoured component),
/// in row_minmax::data()'s layout: per row {min, max}, then each 64-sample segment's; a NaN
/// makes a minimum -infinity, and the maximum is that of the other samples.
template <class T, class At>
void expect_ranges_of_samples(const fleet::row_minmax& r, const std::array<std::int64_t, 3>& d,
                              At at) {
  ASSERT_EQ(d[1] * d[2], r.rows());
  const std::int64_t words = (d[0] + 63) / 64, stride = 2 + 2 * words;
  const T* got = static_cast<const T*>(r.data());
  const double inf = std::numeric_limits<double>::infinity();
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j) {
      const T* row = got + (k * d[1] + j) * stride;
      double row_lo = inf, row_hi = -inf;
      bool row_nan = false;
      for (std::int64_t w = 0; w < words; ++w) {
        double lo = inf, hi = -inf;
        bool nan = false;
        for (std::int64_t i = 64 * w; i < std::min(d[0], 64 * w + 64); ++i) {
          const double x = at(i, j, k);
          if (x != x) {
            nan = true;
            continue;
          }
          lo = std::min(lo, x);
          hi = std::max(hi, x);
        }
        row_nan |= nan;
        row_lo = std::min(row_lo, lo);
        row_hi = std::max(row_hi, hi);
        const std::string where =
            "segment " + std::to_string(w) + " of row " + std::to_string(j) + "," + std::to_string(k);
        ASSERT_EQ(nan ? -inf : lo, double(row[2 + 2 * w])) << where;
        ASSERT_EQ(hi, double(row[3 + 2 * w])) << where;
      }
      ASSERT_EQ(row_nan ? -inf : row_lo, double(row[0])) << "row " << j << "," << k;
      ASSERT_EQ(row_hi, double(row[1])) << "row " << j << "," << k;
    }
}

/// A call with contour_options::build_ranges: the same surface as without, the ranges right
/// (plain loops) and bitwise those of row_minmax's own constructor; later values skip rows.
template <class T>
void expect_fused_build(const volume_view& v, std::vector<double> values, bool expect_skips) {
  contour_options o;
  o.values = values;
  triangle_mesh plain;
  fleet::flying_edges_3d(v, o, plain);
  fleet::row_minmax built(v);  // filled for this view already: the call must replace it
  o.build_ranges = &built;
  triangle_mesh with;
  const fleet::contour_stats st = fleet::flying_edges_3d(v, o, with);
  expect_same_mesh(plain, with, "with build_ranges");
  ASSERT_TRUE(built.matches(v));
  const fleet::row_minmax reference(v);
  ASSERT_EQ(reference.bytes(), built.bytes());
  EXPECT_EQ(0, std::memcmp(reference.data(), built.data(), built.bytes()));
  const std::int64_t inc0 = v.effective_increments()[0], inc1 = v.effective_increments()[1],
                     inc2 = v.effective_increments()[2];
  const T* s = static_cast<const T*>(v.data) + v.component;
  expect_ranges_of_samples<T>(built, v.dims, [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    return double(s[i * inc0 + j * inc1 + k * inc2]);
  });
  if (expect_skips) {
    EXPECT_GT(st.rows_skipped, 0);
  }
}

TEST(RowMinmax, BuiltByPassOneEqualsPlainLoopsAndTheConstructor) {
  // Rows of 200 samples (four segments, the last partial) and of 40; NaNs in some segments and
  // an all-NaN segment; three values, so the second and third skip rows with the new ranges.
  for (auto kind : {dg::field_kind::sphere, dg::field_kind::tangle}) {
    for (const std::array<std::int64_t, 3> d : {std::array<std::int64_t, 3>{200, 24, 22},
                                                std::array<std::int64_t, 3>{40, 36, 33}}) {
      dg::volume f = field(kind, d, scalar_type::float32);
      float* s = f.data_as<float>();
      for (std::int64_t n = 0; n < f.sample_count(); n += 997)
        s[n] = std::numeric_limits<float>::quiet_NaN();
      for (std::int64_t i = 0; i < std::min<std::int64_t>(64, d[0]); ++i)
        s[f.index(i, 3, 2)] = std::numeric_limits<float>::quiet_NaN();
      const double iso = iso_of(kind, f);
      SCOPED_TRACE(std::string(dg::field_kind_name(kind)) + " nx " + std::to_string(d[0]));
      expect_fused_build<float>(f.view(), {iso, 0.5 * iso, 2.0 * iso},
                                kind == dg::field_kind::sphere);
      const dg::volume g = field(kind, d, scalar_type::float64);
      expect_fused_build<double>(g.view(), {iso_of(kind, g)}, false);
      const dg::volume h = field(kind, d, scalar_type::int16);
      expect_fused_build<std::int16_t>(h.view(), {iso_of(kind, h), iso_of(kind, h) + 100.5}, false);
      const dg::volume u = field(kind, d, scalar_type::uint8);
      expect_fused_build<std::uint8_t>(u.view(), {iso_of(kind, u)}, false);
      // No uint8 sample reaches 300: pass 1 reads the rows for the ranges alone.
      expect_fused_build<std::uint8_t>(u.view(), {300.0, iso_of(kind, u)}, false);
    }
  }
  // Strided along x: component 1 of two interleaved components.
  const dg::volume f = field(dg::field_kind::tangle, {70, 20, 18});
  std::vector<float> two;
  expect_fused_build<float>(second_of_two_components(f, 1000.0f, two),
                            {iso_of(dg::field_kind::tangle, f)}, false);
}

TEST(RowMinmax, ABuildStoppedBeforePassOneEndsLeavesItEmpty) {
  const dg::volume v = field(dg::field_kind::sphere, {40, 36, 33});
  fleet::row_minmax built(v.view());
  contour_options o;
  o.values = {iso_of(dg::field_kind::sphere, v)};
  o.build_ranges = &built;
  std::atomic<bool> stop{true};
  o.cancel = &stop;
  triangle_mesh m;
  EXPECT_THROW(fleet::flying_edges_3d(v.view(), o, m), fleet::cancelled);
  EXPECT_EQ(0, built.rows());
  EXPECT_FALSE(built.matches(v.view()));
  // Room for the scratch (about 5 KB) but not for the ranges (8.4 KB): refused before they are
  // allocated, with a clear error.
  const dg::volume wide = field(dg::field_kind::sphere, {2000, 4, 4}, scalar_type::float64);
  o.values = {iso_of(dg::field_kind::sphere, wide)};
  o.cancel = nullptr;
  o.memory_limit = 7000;
  expect_error_mentioning([&] { fleet::flying_edges_3d(wide.view(), o, m); }, "row min/max",
                          "contour_options::memory_limit");
  EXPECT_EQ(0, built.rows());
}

TEST(Cancellation, FlagStopsWithinASlice) {
  // Large and dense enough that the generation pass outlasts the scheduler's time slices on a
  // loaded machine by far.
  dg::field_params p;
  p.kind = dg::field_kind::gyroid;
  p.dims = {224, 224, 224};
  p.periods = 6;
  const dg::volume v = dg::make_field(p);
  contour_options o;
  o.values = {0.0};  // one value: a pass is a third or more of the call
  triangle_mesh m;
  // Set before the call: nothing runs.
  std::atomic<bool> flag{true};
  o.cancel = &flag;
  EXPECT_THROW(fleet::flying_edges_3d(v.view(), o, m), fleet::cancelled);
  // Uncancelled time, then a cancellation from another thread once counting is done (the second
  // progress report says so): stopping only between passes would take the whole generation pass
  // (most of the call on this dense surface); a slice is a tiny part of it.
  // Timing noise on a shared machine only adds (a worker descheduled in the middle of its slice
  // under ctest -j holds the end up by a time slice of the scheduler's): the fastest of each is
  // compared, over up to nine tries, until one is within the bound. A flag read only between
  // passes misses it in every try.
  double whole = 1e300, latency = 1e300;
  using clock = std::chrono::steady_clock;
  for (int rep = 0; rep < 9 && !(rep >= 3 && latency < 0.1 * whole); ++rep) {
    flag = false;
    o.progress = nullptr;
    const auto t0 = clock::now();
    fleet::flying_edges_3d(v.view(), o, m);
    whole = std::min(whole, std::chrono::duration<double>(clock::now() - t0).count());
    std::mutex mu;
    std::condition_variable cv;
    bool started = false;
    int reports = 0;
    o.progress = [&](double) {
      if (++reports == 2) {  // counting done: generation, the longest pass, comes next
        std::lock_guard lock(mu);
        started = true;
        cv.notify_one();
      }
      return true;
    };
    std::atomic<clock::rep> set_at{0};
    std::thread canceller([&] {  // blocked (not spinning, not taking a core) until then
      std::unique_lock lock(mu);
      cv.wait(lock, [&] { return started; });
      set_at = clock::now().time_since_epoch().count();
      flag = true;
    });
    bool threw = false;
    try {
      fleet::flying_edges_3d(v.view(), o, m);
    } catch (const fleet::cancelled&) {
      threw = true;
    }
    const auto end = clock::now();
    canceller.join();
    ASSERT_TRUE(threw) << "the call finished before the flag was set";
    latency = std::min(latency, std::chrono::duration<double>(
                                    end - clock::time_point(clock::duration(set_at.load())))
                                    .count());
  }
  // Far sooner than the end of the pass (a slice is ~16 K samples of an 11 M-sample volume).
  EXPECT_LT(latency, 0.1 * whole) << "whole " << whole << " s";
}

fleet::interactive_options preview(sample_rate r) {
  fleet::interactive_options o;
  o.preview_rate = r;
  return o;
}

TEST(Progressive, ImmediateThenFullResolution) {
  const dg::volume v = field(dg::field_kind::tangle, {70, 66, 61});
  fleet::progressive_contour s(v.view(), preview({4, 4, 4}));
  const fleet::interactive_result low = s.request(0.0);
  EXPECT_EQ(1u, low.generation);
  EXPECT_EQ((sample_rate{4, 4, 4}), low.rate);
  expect_same_mesh(extract(fleet::strided_view(v.view(), {4, 4, 4}), 0.0), *low.mesh, "preview");
  const auto full = s.wait(30.0);
  ASSERT_TRUE(full.has_value());
  EXPECT_TRUE(full->full_resolution());
  EXPECT_EQ(1u, full->generation);
  expect_same_mesh(extract(v.view(), 0.0), *full->mesh, "full");
  EXPECT_FALSE(s.poll().has_value());  // handed over once
  EXPECT_FALSE(s.wait(0.01).has_value());
  EXPECT_THROW(s.request(std::numeric_limits<double>::quiet_NaN()), fleet::error);
}

// Strided levels read from compact copies (the default) or in place: the same surfaces, bitwise,
// with and without a frame budget.
TEST(Progressive, StridedCopyOrInPlaceGiveTheSameSurfaces) {
  const dg::volume v = field(dg::field_kind::gyroid, {66, 61, 58});
  for (double budget : {0.0, 0.0111}) {
    fleet::interactive_options o = preview({2, 2, 2});
    o.frame_budget = budget;
    o.refine = false;
    fleet::interactive_options in_place = o;
    in_place.strided_copy = false;
    fleet::progressive_contour a(v.view(), o), b(v.view(), in_place);
    for (double value : {0.0, 0.4, -0.7}) {
      const fleet::interactive_result ra = a.request(value);
      // The same level in both, whichever the budget picked for the first.
      const auto expected = extract(fleet::strided_view(v.view(), ra.rate), value);
      expect_same_mesh(expected, *ra.mesh, "compact copy");
      if (budget == 0.0) expect_same_mesh(expected, *b.request(value).mesh, "in place");
    }
  }
}

TEST(Progressive, NeverAStaleResultAndCancelsOlderWork) {
  const dg::volume v = field(dg::field_kind::gyroid, {150, 150, 150});
  fleet::interactive_options o = preview({8, 8, 8});
  fleet::progressive_contour s(v.view(), o);
  std::uint64_t last = 0;
  for (int step = 0; step < 12; ++step) {
    const double iso = -0.3 + 0.05 * step;
    const auto low = s.request(iso);
    EXPECT_EQ(last + 1, low.generation);
    last = low.generation;
    if (auto r = s.poll()) {  // only ever the newest request's surface
      EXPECT_EQ(last, r->generation);
      EXPECT_DOUBLE_EQ(iso, r->value);
    }
  }
  const auto final_result = s.wait(60.0);
  ASSERT_TRUE(final_result.has_value());
  EXPECT_EQ(last, final_result->generation);
  expect_same_mesh(extract(v.view(), -0.3 + 0.05 * 11), *final_result->mesh, "final");
  EXPECT_GE(s.cancelled_count(), 1u);  // twelve requests, back to back: older work dropped

  // A request while the background extraction runs stops it within a slice of work. The
  // background time is the fastest of three (memory warm); the second request comes after a
  // growing fraction of it, until one finds the worker running. On a loaded machine (ctest -j)
  // the woken worker may wait tens of milliseconds for a core, so the bound is checked on the
  // quickest of several such cancellations, each in a fresh session (its own largest latency):
  // a flag read only between passes would miss it every time, scheduling noise only sometimes.
  double full = 1e300;
  for (int rep = 0; rep < 3; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    s.request(0.05 * rep);
    ASSERT_TRUE(s.wait(60.0).has_value());
    full = std::min(full, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  const double bound = 0.5 * full + 0.005;
  int cancelled_running = 0;
  double best_latency = 1e300;
  for (int session = 0; session < 5 && best_latency >= bound; ++session) {
    fleet::progressive_contour fresh(v.view(), o);
    bool found_running = false;
    for (int attempt = 1; attempt <= 8 && !found_running; ++attempt) {
      const std::uint64_t before = fresh.cancelled_count();
      fresh.request(0.1);
      std::this_thread::sleep_for(std::chrono::duration<double>(0.08 * attempt * full));
      fresh.request(0.2);
      ASSERT_TRUE(fresh.wait(60.0).has_value());
      found_running = fresh.cancelled_count() > before && fresh.max_cancel_latency() > 0.0;
    }
    if (!found_running) continue;
    ++cancelled_running;
    best_latency = std::min(best_latency, fresh.max_cancel_latency());
  }
  ASSERT_GT(cancelled_running, 0) << "no request ever found the worker running";
  // Bounded well below a whole extraction (the slice bound itself is checked, without thread
  // wake-up noise, by Cancellation.FlagStopsWithinASlice).
  EXPECT_LT(best_latency, bound) << "full extraction " << full << " s, " << cancelled_running
                                 << " running extractions cancelled";
}

TEST(Progressive, SameOutputOnEveryBackend) {
  const dg::volume v = field(dg::field_kind::wavelet, {60, 57, 55});
  const double iso = 150.0;
  triangle_mesh ref_low, ref_full;
  {
    fleet::smp::scoped_backend seq(fleet::smp::backend::sequential, 1);
    ref_low = extract(fleet::strided_view(v.view(), {2, 2, 2}), iso);
    ref_full = extract(v.view(), iso);
  }
  for (auto b : fleet::smp::available_backends())
    for (int threads : {1, 2, 4}) {
      SCOPED_TRACE(std::string(fleet::smp::backend_name(b)) + " x" + std::to_string(threads));
      fleet::smp::scoped_backend scope(b, threads);
      for (auto mode : {fleet::downsample_mode::strided, fleet::downsample_mode::averaged}) {
        fleet::interactive_options o = preview({2, 2, 2});
        o.mode = mode;
        fleet::progressive_contour s(v.view(), o);
        const auto low = s.request(iso);
        if (mode == fleet::downsample_mode::strided) expect_same_mesh(ref_low, *low.mesh, "low");
        const auto full = s.wait(30.0);
        ASSERT_TRUE(full.has_value());
        expect_same_mesh(ref_full, *full->mesh, "full");
      }
    }
}

TEST(Progressive, MeshMemoryIsReused) {
  const dg::volume v = field(dg::field_kind::sphere, {48, 48, 48});
  fleet::progressive_contour s(v.view(), preview({2, 2, 2}));
  const float* first = nullptr;
  {
    const auto a = s.request(5.5);
    first = a.mesh->points.data();
    s.wait(30.0);
  }  // every copy dropped: the mesh goes back to the session
  const auto b = s.request(5.0);  // a smaller surface: fits in the same memory
  EXPECT_EQ(first, b.mesh->points.data());
}

TEST(Progressive, ALargeSurfaceGetsTheSpareMeshWithTheMostRoom) {
  const dg::volume v = field(dg::field_kind::sphere, {48, 48, 48});
  fleet::interactive_options o = preview({2, 2, 2});
  o.refine = false;
  fleet::progressive_contour s(v.view(), o);
  const triangle_mesh* big = nullptr;
  std::size_t big_cells = 0;
  {
    auto a = s.request(20.0);  // a large sphere
    auto b = s.request(4.0);   // a small one, in a second mesh while the first is held
    big = a.mesh.get();
    big_cells = a.mesh->cells.capacity();
    ASSERT_NE(big, b.mesh.get());
    ASSERT_LT(b.mesh->cells.capacity(), big_cells);
    a.mesh.reset();  // both go back to the session: the large one first, the small one last
    b.mesh.reset();
  }
  // The large surface again: it gets the mesh it fits in (not the last one returned, which
  // would have to grow and fault in new pages).
  const auto c = s.request(20.0);
  EXPECT_EQ(c.mesh.get(), big);
  EXPECT_EQ(c.mesh->cells.capacity(), big_cells);
}

TEST(FrameBudget, PicksTheFinestFactorThatFits) {
  const dg::volume v = field(dg::field_kind::tangle, {129, 129, 129});
  fleet::interactive_options o;
  o.frame_budget = 1000.0;  // everything fits: full resolution, nothing left to refine
  {
    fleet::progressive_contour s(v.view(), o);
    const auto r = s.request(0.0);
    EXPECT_TRUE(r.full_resolution());
    EXPECT_GT(r.predicted_seconds, 0.0);
    EXPECT_FALSE(s.wait(0.01).has_value());
    expect_same_mesh(extract(v.view(), 0.0), *r.mesh, "budget: full");
  }
  o.frame_budget = 1e-12;  // nothing fits: the coarsest level
  {
    fleet::progressive_contour s(v.view(), o);
    const auto r = s.request(0.0);
    EXPECT_EQ((sample_rate{8, 8, 8}), r.rate);
    expect_same_mesh(extract(fleet::strided_view(v.view(), {8, 8, 8}), 0.0), *r.mesh,
                     "budget: coarsest");
    EXPECT_TRUE(s.wait(30.0).has_value());
  }
  {
    // The predicted time rises as the factor falls; a budget between two predictions picks the
    // finer one that fits.
    o.frame_budget = 1.0;
    fleet::progressive_contour s(v.view(), o);
    // A first request grows a mesh for the value's full surface (the constructor's were grown
    // at the middle of the data's values), so that the predictions below are the extractions'
    // alone, without the growth of the mesh they would write into.
    EXPECT_TRUE(s.request(0.0).full_resolution());
    const auto [r8, t8] = s.choose_rate(1e-12, 0.0);
    const auto [r1, t1] = s.choose_rate(1000.0, 0.0);
    EXPECT_EQ((sample_rate{8, 8, 8}), r8);
    EXPECT_EQ((sample_rate{1, 1, 1}), r1);
    EXPECT_LT(t8, t1);
    const auto [rm, tm] = s.choose_rate(0.5 * (t8 + t1), 0.0);
    EXPECT_NE((sample_rate{1, 1, 1}), rm);
    // With the margin (1.2 before any request was timed): the finest whose time, times the
    // margin, fits.
    EXPECT_EQ(s.budget_margin(), 1.2);
    if (rm != (sample_rate{8, 8, 8})) {
      EXPECT_LE(1.2 * tm, 0.5 * (t8 + t1));
    }
    const auto [rf, tf] = s.choose_rate(1.2 * t1, 0.0);  // the full level just fits
    EXPECT_EQ((sample_rate{1, 1, 1}), rf);
    const auto [rn, tn] = s.choose_rate(1.19 * t1, 0.0);  // it fits only without the margin
    EXPECT_NE((sample_rate{1, 1, 1}), rn);
  }
}

long minor_faults() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_minflt;
}

TEST(FrameBudget, TheConstructorFaultsInTheLevelsTheBudgetMayPick) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "page faults are the sanitizer's shadow memory's here";
#endif
  // A session without a budget faults in its level's scratch and a mesh on the first request;
  // with a budget the constructor has done that for every level it may pick (each extracted at
  // a value in the middle of the data), and the first request, which also calibrates, faults in
  // far less. Both sessions stay alive, so that neither gets the other's freed pages.
  const dg::volume v = field(dg::field_kind::sphere, {160, 160, 160});
  const double iso = iso_of(dg::field_kind::sphere, v);
  fleet::interactive_options cold;
  cold.preview_rate = {1, 1, 1};
  cold.refine = false;
  fleet::progressive_contour plain(v.view(), cold);
  long f0 = minor_faults();
  const auto r0 = plain.request(iso);
  const long plain_faults = minor_faults() - f0;
  if (plain_faults < 16) GTEST_SKIP() << "the first request faulted in only " << plain_faults
                                      << " pages without a budget: nothing to compare";
  fleet::interactive_options warm;
  warm.frame_budget = 1000.0;  // every level fits, the full one included
  warm.refine = false;
  fleet::progressive_contour budgeted(v.view(), warm);
  f0 = minor_faults();
  const auto r1 = budgeted.request(iso);
  const long budget_faults = minor_faults() - f0;
  ASSERT_TRUE(r1.full_resolution());
  EXPECT_LT(budget_faults * 4, plain_faults) << budget_faults << " against " << plain_faults;
  expect_same_mesh(*r0.mesh, *r1.mesh, "warm against cold");
}

TEST(FrameBudget, TheMarginComesFromTheSessionsOwnRequests) {
  const dg::volume v = field(dg::field_kind::tangle, {97, 97, 97});
  fleet::interactive_options o;
  o.frame_budget = 0.0111;
  o.refine = false;
  fleet::progressive_contour s(v.view(), o);
  std::vector<double> slowdowns;
  for (int n = 0; n < 12; ++n) {
    if (n < 8) {
      EXPECT_EQ(s.budget_margin(), 1.2);  // until 8 requests were timed
    }
    const auto r = s.request(0.01 * n);
    ASSERT_GT(r.predicted_seconds, 0.0);
    slowdowns.push_back(r.stats.seconds_total / r.predicted_seconds);
  }
  // Twelve requests timed: the 90th percentile of their measured over predicted times (the
  // 11th smallest of 12), within [1, 2].
  std::sort(slowdowns.begin(), slowdowns.end());
  EXPECT_DOUBLE_EQ(s.budget_margin(), std::clamp(slowdowns[10], 1.0, 2.0));
}

TEST(Progressive, HonoursTheMemoryLimit) {
  const dg::volume v = field(dg::field_kind::sphere, {32, 32, 32});
  const double iso = iso_of(dg::field_kind::sphere, v);
  for (auto mode : {fleet::downsample_mode::strided, fleet::downsample_mode::averaged}) {
    fleet::interactive_options o = preview({4, 4, 4});
    o.mode = mode;
    // The full level's row metadata alone: 32 * 32 rows of (2 + 2) floats = 16 KiB.
    o.memory_limit = 32 * 32 * 4 * 4 - 1;
    expect_error_mentioning([&] { fleet::progressive_contour s(v.view(), o); }, "memory limit",
                            "row min/max");
    // Room for the metadata and levels but not for the full surface: the preview comes, the
    // full-resolution extraction is refused (its output or scratch), rethrown by wait().
    o.memory_limit = 32 * 32 * 4 * 4;
    fleet::progressive_contour s(v.view(), o);
    ASSERT_TRUE(s.request(iso).mesh);
    expect_error_mentioning([&] { s.wait(60.0); }, "memory limit", "would need");
    // The control: without a limit the same request gives its full surface.
    o.memory_limit = 0;
    fleet::progressive_contour unlimited(v.view(), o);
    unlimited.request(iso);
    const auto full = unlimited.wait(60.0);
    ASSERT_TRUE(full.has_value());
    EXPECT_GT(full->mesh->cell_count(), 0);
  }
}

TEST(Progressive, RejectsBadOptions) {
  const dg::volume v = field(dg::field_kind::sphere, {16, 16, 16});
  EXPECT_THROW(fleet::progressive_contour(v.view(), preview({0, 1, 1})), fleet::error);
  EXPECT_THROW(fleet::progressive_contour(v.view(), preview({16, 1, 1})), fleet::error);
  fleet::interactive_options o;
  o.frame_budget = -1;
  EXPECT_THROW(fleet::progressive_contour(v.view(), o), fleet::error);
}

}  // namespace

TEST(FrameBudget, SurfacesStayRightWhileResultsAreHeldAndSpareMeshesGrow) {
  // A frame loop's way: values drift from the middle of the data toward the iso value (the
  // surface grows, so the session's meshes lack room now and then and its grower thread grows
  // spares in the background), and the caller holds the last two results while asking for the
  // next. Every surface must be the extraction of its level's samples (a plain copy of every
  // k-th sample, contoured), whichever level the budget picked and whichever mesh it went to.
  const dg::volume v = field(dg::field_kind::tangle, {97, 97, 97});
  const double iso = iso_of(dg::field_kind::tangle, v);
  fleet::interactive_options o;
  o.frame_budget = 0.0111;
  o.refine = false;
  std::map<int, copied_volume> copies;
  std::deque<fleet::interactive_result> held;
  {
    fleet::progressive_contour s(v.view(), o);
    for (int step = 0; step < 40; ++step) {
      const double value = iso + 0.4 * (1.0 - step / 39.0);
      fleet::interactive_result r = s.request(value);
      ASSERT_EQ(r.rate[0], r.rate[1]);
      ASSERT_EQ(r.rate[0], r.rate[2]);
      EXPECT_GT(r.predicted_seconds, 0.0);
      const int k = r.rate[0];
      if (!copies.count(k)) copies.emplace(k, copy_every_kth(v, r.rate));
      const std::string what = "step " + std::to_string(step) + " k=" + std::to_string(k);
      expect_same_mesh(extract(copies.at(k).view, value), *r.mesh, what.c_str());
      held.push_back(std::move(r));
      if (held.size() > 2) held.pop_front();
    }
  }  // the session ends with results still held, and the grower perhaps busy
  for (const auto& r : held) EXPECT_GT(r.mesh->cell_count(), 0);
}

TEST(FrameBudget, AMeshWithoutRoomTakesACoarserLevelUntilTheGrowerMadeRoom) {
  // With fresh memory made to cost a second a byte, no request may grow its mesh within any
  // budget: a level whose surface the mesh has no room for is out, the request takes a coarser
  // one, and the grower thread grows a spare, after which the finer level is picked.
  fleet::detail::set_fresh_memory_seconds_per_byte(1.0);
  const dg::volume v = field(dg::field_kind::tangle, {97, 97, 97});
  const double iso = iso_of(dg::field_kind::tangle, v);
  // The constructor gives its meshes room for the surfaces at the middle of the data's values;
  // at the iso value the full surface is larger (this test's premise, checked here).
  const auto* s0 = v.data_as<float>();
  const auto [lo, hi] = std::minmax_element(s0, s0 + v.view().sample_count());
  const triangle_mesh at_middle = extract(v.view(), 0.5 * (double(*lo) + double(*hi)));
  const triangle_mesh at_iso = extract(v.view(), iso);
  ASSERT_GT(at_iso.cell_count(), at_middle.cell_count() + at_middle.cell_count() / 2);

  fleet::interactive_options o;
  o.frame_budget = 10.0;  // every extraction fits: only the growth can keep a level out
  o.refine = false;
  {
    fleet::progressive_contour s(v.view(), o);
    auto r = s.request(iso);
    EXPECT_FALSE(r.full_resolution());
    expect_same_mesh(extract(copy_every_kth(v, r.rate).view, iso), *r.mesh, "before growth");
    r = {};
    bool full = false;
    for (int attempt = 0; attempt < 400 && !full; ++attempt) {
      std::this_thread::sleep_for(std::chrono::milliseconds(25));
      r = s.request(iso);
      full = r.full_resolution();
      expect_same_mesh(extract(copy_every_kth(v, r.rate).view, iso), *r.mesh, "after growth");
      r = {};
    }
    EXPECT_TRUE(full) << "no request picked full resolution within 10 s";
  }
  fleet::detail::set_fresh_memory_seconds_per_byte(0.0);
}
