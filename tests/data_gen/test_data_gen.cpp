// Tests of fleet::data_gen: names, parameter checks, analytic values, integer mapping, the cube
// cases, noise seeding, and bitwise determinism on every SMP backend and thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "fleet/data_gen.h"
#include "fleet/smp.h"

namespace dg = fleet::data_gen;
using fleet::scalar_type;

namespace {

constexpr scalar_type all_types[] = {scalar_type::int8,   scalar_type::uint8,  scalar_type::int16,
                                     scalar_type::uint16, scalar_type::int32,  scalar_type::uint32,
                                     scalar_type::int64,  scalar_type::uint64, scalar_type::float32,
                                     scalar_type::float64};

bool is_float(scalar_type t) { return t == scalar_type::float32 || t == scalar_type::float64; }

dg::field_params params(dg::field_kind kind, std::array<std::int64_t, 3> dims,
                        scalar_type type = scalar_type::float32) {
  dg::field_params p;
  p.kind = kind;
  p.dims = dims;
  p.type = type;
  return p;
}

bool same_bytes(const dg::volume& a, const dg::volume& b) {
  return a.size_bytes() == b.size_bytes() && a.type() == b.type() && a.dims() == b.dims() &&
         std::memcmp(a.data(), b.data(), a.size_bytes()) == 0;
}

}  // namespace

TEST(DataGenNames, RoundTripAndErrors) {
  for (dg::field_kind k : dg::all_field_kinds)
    EXPECT_EQ(dg::parse_field_kind(dg::field_kind_name(k)), k);
  EXPECT_EQ(dg::parse_field_kind("Marschner-Lobb"), dg::field_kind::marschner_lobb);
  EXPECT_EQ(dg::parse_field_kind("SHEPP_LOGAN"), dg::field_kind::shepp_logan);
  try {
    dg::parse_field_kind("torus");
    FAIL() << "no exception";
  } catch (const fleet::error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("torus"), std::string::npos);
    for (dg::field_kind k : dg::all_field_kinds)
      EXPECT_NE(msg.find(dg::field_kind_name(k)), std::string::npos) << msg;
  }
}

TEST(DataGenParams, Validation) {
  auto p = params(dg::field_kind::sphere, {4, 4, 4});
  EXPECT_NO_THROW(p.validate());
  auto bad = p;
  bad.dims = {4, 0, 4};
  EXPECT_THROW(dg::make_field(bad), fleet::error);
  bad = p;
  bad.spacing = {1.0, 0.0, 1.0};
  EXPECT_THROW(dg::make_field(bad), fleet::error);
  bad = p;
  bad.spacing = {1.0, std::numeric_limits<double>::quiet_NaN(), 1.0};
  EXPECT_THROW(dg::make_field(bad), fleet::error);
  bad = p;
  bad.origin = {std::numeric_limits<double>::infinity(), 0.0, 0.0};
  EXPECT_THROW(dg::make_field(bad), fleet::error);
  bad = p;
  bad.dims = {std::int64_t{1} << 40, std::int64_t{1} << 40, 4};
  EXPECT_THROW(dg::make_field(bad), fleet::error);
  bad = params(dg::field_kind::gyroid, {4, 4, 4});
  bad.periods = 0.0;
  EXPECT_THROW(dg::make_field(bad), fleet::error);
  bad = params(dg::field_kind::noise, {4, 4, 4});
  bad.octaves = 0;
  EXPECT_THROW(dg::make_field(bad), fleet::error);
  bad.octaves = 4;
  bad.frequency = -1.0;
  EXPECT_THROW(dg::make_field(bad), fleet::error);
  EXPECT_THROW(dg::evaluate_field(p, 4, 0, 0), fleet::error);
  EXPECT_THROW(dg::evaluate_field(p, 0, -1, 0), fleet::error);
  EXPECT_THROW(dg::vtk_wavelet_params({0, -1, 0, 0, 0, 0}), fleet::error);
}

TEST(DataGenVolume, ViewDescribesTheSamples) {
  auto p = params(dg::field_kind::sphere, {5, 7, 11}, scalar_type::int16);
  p.spacing = {0.5, 2.0, -1.0};
  p.origin = {1.0, -2.0, 3.0};
  p.extent_begin = std::array<std::int64_t, 3>{-2, 3, 0};
  const dg::volume v = dg::make_field(p);
  const fleet::volume_view view = v.view();
  EXPECT_NO_THROW(view.validate());
  EXPECT_EQ(view.data, v.data());
  EXPECT_EQ(view.type, scalar_type::int16);
  EXPECT_EQ(view.components, 1);
  EXPECT_EQ(view.dims, p.dims);
  EXPECT_EQ(view.effective_increments(), (std::array<std::int64_t, 3>{1, 5, 35}));
  EXPECT_EQ(view.extent_begin, (std::array<std::int64_t, 3>{-2, 3, 0}));
  EXPECT_EQ(view.spacing, p.spacing);
  EXPECT_EQ(view.origin, p.origin);
  EXPECT_TRUE(view.axis_aligned());
  EXPECT_EQ(v.size_bytes(), 5u * 7u * 11u * 2u);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.data()) % 64, 0u);
  EXPECT_NO_THROW(v.data_as<std::int16_t>());
  EXPECT_THROW(v.data_as<float>(), fleet::error);

  dg::volume moved = dg::make_field(p);
  dg::volume w = std::move(moved);
  EXPECT_TRUE(same_bytes(v, w));
  EXPECT_TRUE(moved.empty());  // NOLINT(bugprone-use-after-move): documented state
  EXPECT_EQ(moved.sample_count(), 0);
}

TEST(DataGenVolume, DefaultExtentBegin) {
  EXPECT_EQ(params(dg::field_kind::sphere, {21, 21, 21}).effective_extent_begin(),
            (std::array<std::int64_t, 3>{0, 0, 0}));
  EXPECT_EQ(params(dg::field_kind::wavelet, {21, 20, 1}).effective_extent_begin(),
            (std::array<std::int64_t, 3>{-10, -10, 0}));
  const auto p = dg::vtk_wavelet_params({-5, 7, -3, 2, 0, 4});
  EXPECT_EQ(p.dims, (std::array<std::int64_t, 3>{13, 6, 5}));
  EXPECT_EQ(p.effective_extent_begin(), (std::array<std::int64_t, 3>{-5, -3, 0}));
}

// Sphere values are the Euclidean distance of each sample's world position from the centre of
// the bounds, on a non-cubic grid with anisotropic, negative spacing and a non-zero extent.
TEST(DataGenFields, SphereIsTheAnalyticDistance) {
  for (scalar_type t : {scalar_type::float64, scalar_type::float32}) {
    auto p = params(dg::field_kind::sphere, {9, 6, 13}, t);
    p.spacing = {0.25, 1.5, -0.75};
    p.origin = {10.0, -3.0, 0.5};
    p.extent_begin = std::array<std::int64_t, 3>{-4, 2, 7};
    const dg::volume v = dg::make_field(p);
    const auto eb = p.effective_extent_begin();
    double centre[3], corner_max = 0.0;
    for (int a = 0; a < 3; ++a) {
      const double first = p.origin[a] + static_cast<double>(eb[a]) * p.spacing[a];
      const double last = p.origin[a] + static_cast<double>(eb[a] + p.dims[a] - 1) * p.spacing[a];
      centre[a] = 0.5 * (first + last);
    }
    for (std::int64_t k = 0; k < p.dims[2]; ++k)
      for (std::int64_t j = 0; j < p.dims[1]; ++j)
        for (std::int64_t i = 0; i < p.dims[0]; ++i) {
          const std::int64_t idx[3] = {i, j, k};
          double d2 = 0.0;
          for (int a = 0; a < 3; ++a) {
            const double w = p.origin[a] + static_cast<double>(eb[a] + idx[a]) * p.spacing[a];
            d2 += (w - centre[a]) * (w - centre[a]);
          }
          const double expect = std::sqrt(d2);
          corner_max = std::max(corner_max, expect);
          const double tol = t == scalar_type::float64 ? 1e-12 : 1e-6 * (1.0 + expect);
          ASSERT_NEAR(v.value(i, j, k), expect, tol) << i << " " << j << " " << k;
        }
    EXPECT_NEAR(dg::field_range(p)[1], corner_max, 1e-12);
    EXPECT_DOUBLE_EQ(dg::field_range(p)[0], 0.0);
  }
  // Odd dims: the middle sample is exactly at the centre; the suggested iso value is a
  // radius_fraction of the half shortest side.
  auto p = params(dg::field_kind::sphere, {11, 21, 31}, scalar_type::float64);
  p.radius_fraction = 0.5;
  EXPECT_EQ(dg::evaluate_field(p, 5, 10, 15), 0.0);
  EXPECT_DOUBLE_EQ(dg::suggested_iso_value(p), 2.5);
}

TEST(DataGenFields, KnownValues) {
  // gyroid: 0 at the origin; sin(x)cos(y) + ... at a quarter period along x only.
  auto g = params(dg::field_kind::gyroid, {17, 17, 17}, scalar_type::float64);
  g.periods = 1.0;
  EXPECT_NEAR(dg::evaluate_field(g, 0, 0, 0), 0.0, 1e-15);
  // x = pi/2, y = z = 0: sin x cos y + sin y cos z + sin z cos x = 1.
  EXPECT_NEAR(dg::evaluate_field(g, 4, 0, 0), 1.0, 1e-15);
  // tangle: 11.8 at the centre, 3 * (81 - 45) + 11.8 at a corner.
  auto t = params(dg::field_kind::tangle, {9, 5, 7}, scalar_type::float64);
  EXPECT_DOUBLE_EQ(dg::evaluate_field(t, 4, 2, 3), 11.8);
  EXPECT_NEAR(dg::evaluate_field(t, 8, 4, 6), 119.8, 1e-12);
  EXPECT_NEAR(dg::evaluate_field(t, 0, 0, 0), 119.8, 1e-12);
  // marschner_lobb at the origin: (1 - 0 + 0.25 (1 + cos(12 pi))) / 2.5 = 0.6; at z = 1 with
  // r = 1: (1 - 1 + 0.25 (1 + cos(0))) / 2.5 = 0.2.
  auto m = params(dg::field_kind::marschner_lobb, {5, 5, 5}, scalar_type::float64);
  EXPECT_NEAR(dg::evaluate_field(m, 2, 2, 2), 0.6, 1e-12);
  EXPECT_NEAR(dg::evaluate_field(m, 4, 2, 4), 0.2, 1e-12);
  // shepp_logan: brain (1 - 0.8) at the centre, nothing at a corner, skull at y = 0.9.
  auto s = params(dg::field_kind::shepp_logan, {3, 21, 3}, scalar_type::float64);
  EXPECT_NEAR(dg::evaluate_field(s, 1, 10, 1), 0.2, 1e-12);
  EXPECT_EQ(dg::evaluate_field(s, 0, 0, 0), 0.0);
  EXPECT_NEAR(dg::evaluate_field(s, 1, 19, 1), 1.0, 1e-12);
  // wavelet: values printed by vtkRTAnalyticSource (VTK 9.1) for the default extent -10..10.
  auto w = params(dg::field_kind::wavelet, {21, 21, 21});
  const dg::volume wv = dg::make_field(w);
  const float* f = wv.data_as<float>();
  EXPECT_NEAR(f[0], 60.7634659, 1e-4);
  EXPECT_NEAR(f[1], 85.8779526, 1e-4);
  EXPECT_NEAR(f[21], 69.1968155, 1e-4);
  EXPECT_NEAR(f[441], 67.6950455, 1e-4);
  EXPECT_NEAR(f[4630], 260.0, 1e-4);  // the centre: 255 + 0 + 0 + 5 cos(0)
  EXPECT_NEAR(f[9260], 57.1137352, 1e-4);
}

// Every field stays within its nominal range, on a non-cubic grid.
TEST(DataGenFields, ValuesWithinFieldRange) {
  for (dg::field_kind k : dg::all_field_kinds) {
    const auto p = params(k, {23, 17, 9}, scalar_type::float64);
    const auto r = dg::field_range(p);
    const dg::volume v = dg::make_field(p);
    const double* d = v.data_as<double>();
    double lo = d[0], hi = d[0];
    for (std::int64_t n = 0; n < v.sample_count(); ++n) {
      ASSERT_TRUE(std::isfinite(d[n])) << dg::field_kind_name(k);
      lo = std::min(lo, d[n]);
      hi = std::max(hi, d[n]);
    }
    EXPECT_GE(lo, r[0]) << dg::field_kind_name(k);
    EXPECT_LE(hi, r[1]) << dg::field_kind_name(k);
    EXPECT_LT(lo, hi) << dg::field_kind_name(k) << " is constant";
  }
}

// make_field's samples, x fastest, equal evaluate_field() converted to the stored type.
TEST(DataGenFields, NonCubicLayoutMatchesEvaluate) {
  for (dg::field_kind k : dg::all_field_kinds) {
    for (scalar_type t : {scalar_type::float64, scalar_type::float32, scalar_type::uint8}) {
      const auto p = params(k, {7, 4, 3}, t);
      const dg::volume v = dg::make_field(p);
      ASSERT_EQ(v.sample_count(), 7 * 4 * 3);
      const auto m = [&](double x) {
        if (t == scalar_type::float64) return x;
        if (t == scalar_type::float32) return static_cast<double>(static_cast<float>(x));
        return std::clamp(std::round(dg::to_stored_value(p, x)), 0.0, 255.0);
      };
      for (std::int64_t kk = 0; kk < 3; ++kk)
        for (std::int64_t j = 0; j < 4; ++j)
          for (std::int64_t i = 0; i < 7; ++i)
            ASSERT_EQ(v.value(i, j, kk), m(dg::evaluate_field(p, i, j, kk)))
                << dg::field_kind_name(k) << " " << fleet::scalar_type_name(t);
    }
  }
}

// Integer volumes map field_range() linearly onto stored_range(), rounded and clamped.
TEST(DataGenTypes, IntegerMapping) {
  EXPECT_EQ(dg::stored_range(scalar_type::uint8), (std::array<double, 2>{0.0, 255.0}));
  EXPECT_EQ(dg::stored_range(scalar_type::int16), (std::array<double, 2>{-30000.0, 30000.0}));
  EXPECT_TRUE(std::isinf(dg::stored_range(scalar_type::float32)[1]));
  for (scalar_type t : all_types) {
    if (is_float(t)) continue;
    const auto sr = dg::stored_range(t);
    // The sphere attains both ends of its range: 0 at the centre (odd dims), the maximum at the
    // corners.
    const auto p = params(dg::field_kind::sphere, {9, 5, 7}, t);
    const auto fr = dg::field_range(p);
    EXPECT_EQ(dg::to_stored_value(p, fr[0]), sr[0]) << fleet::scalar_type_name(t);
    EXPECT_NEAR(dg::to_stored_value(p, fr[1]), sr[1], 1e-6 * std::abs(sr[1]));
    const dg::volume v = dg::make_field(p);
    EXPECT_EQ(v.value(4, 2, 3), sr[0]) << fleet::scalar_type_name(t);
    EXPECT_EQ(v.value(0, 0, 0), sr[1]) << fleet::scalar_type_name(t);
    EXPECT_EQ(v.value(8, 4, 6), sr[1]) << fleet::scalar_type_name(t);
    for (std::int64_t k = 0; k < 7; ++k)
      for (std::int64_t j = 0; j < 5; ++j)
        for (std::int64_t i = 0; i < 9; ++i) {
          const double s = v.value(i, j, k);
          ASSERT_GE(s, sr[0]);
          ASSERT_LE(s, sr[1]);
          ASSERT_EQ(s, std::round(dg::to_stored_value(p, dg::evaluate_field(p, i, j, k))));
        }
  }
  // A known value: gyroid 0 maps to the middle of uint8's 0..255, 127.5, rounded to 128.
  auto g = params(dg::field_kind::gyroid, {3, 3, 3}, scalar_type::uint8);
  EXPECT_DOUBLE_EQ(dg::to_stored_value(g, 0.0), 127.5);
  EXPECT_EQ(dg::make_field(g).value(0, 0, 0), 128.0);
  // Float types store the field itself.
  auto f = params(dg::field_kind::tangle, {3, 3, 3}, scalar_type::float32);
  EXPECT_EQ(dg::to_stored_value(f, 11.8), 11.8);
  EXPECT_EQ(dg::make_field(f).value(1, 1, 1), static_cast<double>(11.8f));
}

TEST(DataGenNoise, SeedsAndRange) {
  auto p = params(dg::field_kind::noise, {32, 24, 16}, scalar_type::float64);
  const dg::volume a = dg::make_field(p);
  const dg::volume a2 = dg::make_field(p);
  EXPECT_TRUE(same_bytes(a, a2));
  p.seed = 2;
  const dg::volume b = dg::make_field(p);
  EXPECT_FALSE(same_bytes(a, b));
  p.seed = 0xffffffffffffffffull;
  const dg::volume c = dg::make_field(p);
  EXPECT_FALSE(same_bytes(a, c));
  // Not degenerate: samples differ across seeds almost everywhere, and the field has spread.
  std::int64_t differ = 0;
  double sum = 0.0, sum2 = 0.0;
  const double* da = a.data_as<double>();
  const double* db = b.data_as<double>();
  const std::int64_t n = a.sample_count();
  for (std::int64_t i = 0; i < n; ++i) {
    differ += da[i] != db[i];
    sum += da[i];
    sum2 += da[i] * da[i];
    ASSERT_GE(da[i], -1.0);
    ASSERT_LE(da[i], 1.0);
  }
  EXPECT_GT(differ, n * 9 / 10);
  const double mean = sum / static_cast<double>(n);
  EXPECT_GT(std::sqrt(sum2 / static_cast<double>(n) - mean * mean), 0.05);
  // Octaves and frequency change the field.
  auto q = params(dg::field_kind::noise, {32, 24, 16}, scalar_type::float64);
  q.octaves = 1;
  EXPECT_FALSE(same_bytes(a, dg::make_field(q)));
  q.octaves = 4;
  q.frequency = 3.0;
  EXPECT_FALSE(same_bytes(a, dg::make_field(q)));
}

// Over many seeds and a fine lattice, single-octave noise stays inside [-1, 1] (the documented
// range the integer types are mapped from).
TEST(DataGenNoise, StaysWithinRange) {
  auto p = params(dg::field_kind::noise, {64, 64, 64}, scalar_type::float64);
  p.octaves = 1;
  p.frequency = 8.0;
  double lo = 0.0, hi = 0.0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    p.seed = seed;
    const dg::volume v = dg::make_field(p);
    const double* d = v.data_as<double>();
    for (std::int64_t i = 0; i < v.sample_count(); ++i) {
      lo = std::min(lo, d[i]);
      hi = std::max(hi, d[i]);
    }
  }
  EXPECT_GE(lo, -1.0);
  EXPECT_LE(hi, 1.0);
  EXPECT_LT(lo, -0.5);
  EXPECT_GT(hi, 0.5);
}

// The same bytes on every backend and thread count, for every field and for an integer and a
// float type, on a grid whose rows split unevenly.
TEST(DataGenDeterminism, EveryBackendAndThreadCount) {
  for (dg::field_kind k : dg::all_field_kinds) {
    for (scalar_type t : {scalar_type::float32, scalar_type::int16}) {
      const auto p = params(k, {37, 23, 19}, t);
      dg::volume reference;
      {
        fleet::smp::scoped_backend seq(fleet::smp::backend::sequential);
        reference = dg::make_field(p);
      }
      for (fleet::smp::backend b : fleet::smp::available_backends()) {
        for (int threads : {1, 2, 3, 4, 7, 16}) {
          fleet::smp::scoped_backend scope(b, threads);
          const dg::volume v = dg::make_field(p);
          ASSERT_TRUE(same_bytes(reference, v))
              << dg::field_kind_name(k) << " " << fleet::scalar_type_name(t) << " on "
              << fleet::smp::backend_name(b) << " with " << threads << " threads";
        }
      }
    }
  }
}

// A thin volume (one slice) also splits across threads and stays deterministic.
TEST(DataGenDeterminism, SingleSlice) {
  const auto p = params(dg::field_kind::noise, {300, 257, 1}, scalar_type::float32);
  dg::volume reference;
  {
    fleet::smp::scoped_backend seq(fleet::smp::backend::sequential);
    reference = dg::make_field(p);
  }
  for (fleet::smp::backend b : fleet::smp::available_backends()) {
    fleet::smp::scoped_backend scope(b, 4);
    EXPECT_TRUE(same_bytes(reference, dg::make_field(p))) << fleet::smp::backend_name(b);
  }
}

TEST(DataGenCubeCases, All256) {
  for (scalar_type t : all_types) {
    for (int c = 0; c < 256; ++c) {
      const dg::volume v = dg::make_cube_case(c, t);
      ASSERT_EQ(v.dims(), (std::array<std::int64_t, 3>{2, 2, 2}));
      ASSERT_EQ(v.type(), t);
      for (int z = 0; z < 2; ++z)
        for (int y = 0; y < 2; ++y)
          for (int x = 0; x < 2; ++x) {
            const int corner = x + 2 * y + 4 * z;
            const double s = v.value(x, y, z);
            ASSERT_EQ(s, (c >> corner) & 1 ? 1.0 : 0.0) << "case " << c << " corner " << corner;
            ASSERT_EQ((s > 0.5), bool((c >> corner) & 1));
          }
    }
  }
  EXPECT_THROW(dg::make_cube_case(-1), fleet::error);
  EXPECT_THROW(dg::make_cube_case(256), fleet::error);
}

TEST(DataGenMri, FinderReturnsAnExistingFileOrNothing) {
  const std::string path = dg::find_mri_volume();
  if (path.empty()) GTEST_SKIP() << "no MRI volume here (apt-get install insighttoolkit5-examples)";
  std::FILE* f = std::fopen(path.c_str(), "rb");
  ASSERT_NE(f, nullptr) << path;
  std::fclose(f);
  std::printf("MRI volume: %s\n", path.c_str());
}

// Timing is reported, not asserted.
TEST(DataGenTiming, Report) {
  for (dg::field_kind k : dg::all_field_kinds) {
    const auto p = params(k, {128, 128, 128}, scalar_type::float32);
    const auto t0 = std::chrono::steady_clock::now();
    const dg::volume v = dg::make_field(p);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%-15s 128^3 float32: %7.1f ms  (%.0f Msamples/s, %s, %d threads)\n",
                dg::field_kind_name(k), s * 1e3, static_cast<double>(v.sample_count()) / s / 1e6,
                fleet::smp::backend_name(fleet::smp::current_backend()), fleet::smp::max_threads());
  }
}
