// slice_session (fleet/slice_session.h), checked against direct calls: the full cut a session
// hands over equals fleet::cut_plane on the whole volume bit for bit (cut_plane itself is checked
// against vtkFlyingEdgesPlaneCutter in tests/slice), its coarse cut equals cut_plane on an
// explicitly copied every-k-th-sample volume (plain loops), on every backend and thread count.
// Ordering (never a plane older than one handed over, the newest request's cut last after a
// burst), cancellation of the full cut, the frame budget's choice, and bad input. This file runs
// in the thread-sanitizer build.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "fleet/data_gen.h"
#include "fleet/plane_cut.h"
#include "fleet/slice_session.h"
#include "fleet/smp.h"

namespace {

using fleet::sample_rate;
using fleet::scalar_type;
using fleet::triangle_mesh;
using fleet::volume_view;
namespace dg = fleet::data_gen;
using vec3 = std::array<double, 3>;

dg::volume field(dg::field_kind kind, std::array<std::int64_t, 3> dims) {
  dg::field_params p;
  p.kind = kind;
  p.dims = dims;
  p.type = scalar_type::float32;
  p.periods = 3;
  p.spacing = {0.5, 0.75, 1.25};
  p.origin = {-3.0, 2.0, 0.5};
  return dg::make_field(p);
}

/// The world centre of @p v (no direction matrix in these tests; the wavelet's extent starts
/// at -(dims / 2)).
vec3 centre(const dg::volume& v) {
  vec3 c{};
  for (int a = 0; a < 3; ++a)
    c[a] = v.origin()[a] +
           (double(v.extent_begin()[a]) + 0.5 * double(v.dims()[a] - 1)) * v.spacing()[a];
  return c;
}

/// Every array of two meshes equal, bit for bit (points, scalars, triangles).
void expect_same_mesh(const triangle_mesh& a, const triangle_mesh& b, const std::string& what) {
  ASSERT_EQ(a.point_count(), b.point_count()) << what;
  ASSERT_EQ(a.cell_count(), b.cell_count()) << what;
  ASSERT_EQ(a.layout.scalars, b.layout.scalars) << what;
  const std::size_t np = static_cast<std::size_t>(3 * a.point_count());
  if (np == 0) return;
  EXPECT_EQ(0, std::memcmp(a.points.data(), b.points.data(), np * sizeof(float))) << what;
  if (a.layout.scalars) {
    EXPECT_EQ(0, std::memcmp(a.scalars.data(), b.scalars.data(),
                             std::size_t(a.point_count()) * fleet::scalar_type_size(a.layout.scalars_type)))
        << what;
  }
  for (std::int64_t c = 0; c < a.cell_count(); ++c)
    for (int v = 0; v < 3; ++v)
      ASSERT_EQ(a.cell_vertex(c, v), b.cell_vertex(c, v)) << what << " cell " << c;
}

triangle_mesh direct_cut(const volume_view& v, const vec3& origin, const vec3& normal) {
  fleet::plane_cut_options o;
  o.origin = origin;
  o.normal = normal;
  triangle_mesh m;
  fleet::cut_plane(v, o, m);
  return m;
}

/// A contiguous copy of samples 0, k, 2k, ... of a float volume (plain loops, no Fleet code).
struct copied_volume {
  std::vector<float> samples;
  volume_view view;
};

copied_volume copy_every_kth(const dg::volume& v, int k) {
  copied_volume out;
  const auto d = v.dims();
  std::array<std::int64_t, 3> n{};
  for (int a = 0; a < 3; ++a) n[a] = (d[a] - 1) / k + 1;
  const float* s = v.data_as<float>();
  for (std::int64_t z = 0; z < n[2]; ++z)
    for (std::int64_t y = 0; y < n[1]; ++y)
      for (std::int64_t x = 0; x < n[0]; ++x) out.samples.push_back(s[v.index(x * k, y * k, z * k)]);
  out.view.data = out.samples.data();
  out.view.type = scalar_type::float32;
  out.view.dims = n;
  for (int a = 0; a < 3; ++a) {
    out.view.spacing[a] = v.spacing()[a] * k;
    out.view.origin[a] = v.origin()[a] + v.spacing()[a] * double(v.extent_begin()[a]);
  }
  return out;
}

fleet::slice_options preview(sample_rate r) {
  fleet::slice_options o;
  o.preview_rate = r;
  return o;
}

TEST(SliceSession, CoarseThenFullEqualDirectCuts) {
  const dg::volume v = field(dg::field_kind::wavelet, {61, 57, 53});
  const copied_volume sub = copy_every_kth(v, 4);
  const vec3 o = centre(v), n{0.3, -0.5, 0.8};
  const triangle_mesh ref_low = direct_cut(sub.view, o, n), ref_full = direct_cut(v.view(), o, n);
  ASSERT_GT(ref_full.cell_count(), 100);
  for (auto b : fleet::smp::available_backends())
    for (int threads : {1, 2, 3}) {
      const std::string what = std::string(fleet::smp::backend_name(b)) + " x" + std::to_string(threads);
      fleet::smp::scoped_backend scope(b, threads);
      fleet::slice_session s(v.view(), preview({4, 4, 4}));
      EXPECT_EQ(0u, s.requested());
      EXPECT_EQ(1u, s.request(o, n));
      // The coarse cut comes first (latest() may miss it if the full one is already done).
      std::optional<fleet::slice_result> low;
      for (int i = 0; i < 2000 && !low; ++i) {
        low = s.latest();
        if (!low) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      ASSERT_TRUE(low.has_value()) << what;
      EXPECT_EQ(1u, low->generation);
      if (!low->full_resolution()) {
        EXPECT_EQ((sample_rate{4, 4, 4}), low->rate);
        expect_same_mesh(ref_low, *low->mesh, what + " coarse");
        const auto full = s.wait(30.0);
        ASSERT_TRUE(full.has_value()) << what;
        low = full;
      }
      ASSERT_TRUE(low->full_resolution());
      EXPECT_EQ(o, low->origin);
      EXPECT_EQ(n, low->normal);
      EXPECT_EQ(ref_full.cell_count(), low->stats.cells);
      expect_same_mesh(ref_full, *low->mesh, what + " full");
      EXPECT_FALSE(s.latest().has_value()) << what;  // handed over once
      EXPECT_FALSE(s.wait(0.01).has_value()) << what;
    }
}

TEST(SliceSession, FullResolutionAtOnceHasNothingToRefine) {
  const dg::volume v = field(dg::field_kind::sphere, {30, 31, 32});
  fleet::slice_session s(v.view(), preview({1, 1, 1}));
  s.request(centre(v), {0, 0, 1});
  const auto r = s.wait(30.0);
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(r->full_resolution());
  expect_same_mesh(direct_cut(v.view(), centre(v), {0, 0, 1}), *r->mesh, "full");
  EXPECT_FALSE(s.wait(0.05).has_value());
}

TEST(SliceSession, NoStalePlaneAfterABurst) {
  const dg::volume v = field(dg::field_kind::gyroid, {160, 150, 140});
  fleet::slice_session s(v.view(), preview({4, 4, 4}));
  const vec3 c = centre(v);
  std::uint64_t newest_seen = 0, last = 0;
  vec3 last_origin{};
  const vec3 n{0.2, 0.3, 0.93};
  // A hand moving: a new plane every iteration, results taken as they come.
  for (int step = 0; step < 60; ++step) {
    last_origin = {c[0], c[1], c[2] - 20.0 + 0.7 * step};
    last = s.request(last_origin, n);
    EXPECT_EQ(std::uint64_t(step + 1), last);
    if (auto r = s.latest()) {
      EXPECT_GE(r->generation, newest_seen);  // never behind what was shown
      EXPECT_LE(r->generation, last);
      EXPECT_DOUBLE_EQ(c[2] - 20.0 + 0.7 * double(r->generation - 1), r->origin[2]);
      newest_seen = r->generation;
    }
    if (step % 3 == 0) std::this_thread::sleep_for(std::chrono::microseconds(300));
  }
  // The newest request's full cut arrives last, and nothing older after it.
  std::optional<fleet::slice_result> final_cut;
  for (int i = 0; i < 10 && !(final_cut && final_cut->full_resolution() && final_cut->generation == last); ++i) {
    auto r = s.wait(30.0);
    if (!r) continue;
    EXPECT_GE(r->generation, newest_seen);
    newest_seen = r->generation;
    final_cut = r;
  }
  ASSERT_TRUE(final_cut.has_value());
  EXPECT_EQ(last, final_cut->generation);
  ASSERT_TRUE(final_cut->full_resolution());
  expect_same_mesh(direct_cut(v.view(), last_origin, n), *final_cut->mesh, "final");
  EXPECT_FALSE(s.latest().has_value());
  EXPECT_GE(s.cancelled_count(), 1u);  // sixty requests back to back: older work dropped
}

TEST(SliceSession, ANewerRequestCancelsOlderWork) {
  // A large volume and a plane nearly along x (every row visited): the full cut takes long
  // enough that a second request finds it running.
  const dg::volume v = field(dg::field_kind::wavelet, {256, 256, 200});
  fleet::slice_session s(v.view(), preview({8, 8, 8}));
  const vec3 c = centre(v);
  double full = 1e300;
  for (int rep = 0; rep < 2; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    s.request(c, {1, 0.01, 0.02});
    ASSERT_TRUE(s.wait(60.0).has_value());
    full = std::min(full, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  bool cancelled = false;
  for (int attempt = 1; attempt <= 8 && !cancelled; ++attempt) {
    const std::uint64_t before = s.cancelled_count();
    s.request(c, {1, 0.02, 0.01});
    std::this_thread::sleep_for(std::chrono::duration<double>(0.1 * attempt * full));
    const vec3 o2{c[0] + 3.0, c[1], c[2]};
    const std::uint64_t g = s.request(o2, {1, 0.0, 0.03});
    std::optional<fleet::slice_result> r;
    do r = s.wait(60.0);
    while (r && !(r->generation == g && r->full_resolution()));
    ASSERT_TRUE(r.has_value());
    expect_same_mesh(direct_cut(v.view(), o2, {1, 0.0, 0.03}), *r->mesh, "after cancel");
    cancelled = s.cancelled_count() > before;
  }
  EXPECT_TRUE(cancelled) << "no request ever found the full cut running";
}

TEST(SliceSession, FrameBudgetPicksALevelAndTheFullCutFollows) {
  const dg::volume v = field(dg::field_kind::gyroid, {129, 129, 129});
  fleet::slice_options o;
  o.frame_budget = 0.0111;
  fleet::slice_session s(v.view(), o);
  const vec3 c = centre(v), n{0.36, 0.48, 0.8};
  // A tiny budget: the coarsest level (k = 8); a huge one: full resolution.
  EXPECT_EQ((sample_rate{8, 8, 8}), s.choose_rate(1e-9).first);
  EXPECT_EQ((sample_rate{1, 1, 1}), s.choose_rate(10.0).first);
  const auto [rate, predicted] = s.choose_rate(0.0111);
  EXPECT_GT(predicted, 0.0);
  EXPECT_TRUE(rate[0] == 1 || rate[0] == 2 || rate[0] == 4 || rate[0] == 8);
  for (int step = 0; step < 5; ++step) {
    const vec3 org{c[0], c[1], c[2] + step};
    const std::uint64_t g = s.request(org, n);
    std::optional<fleet::slice_result> r;
    do r = s.wait(30.0);
    while (r && !(r->generation == g && r->full_resolution()));
    ASSERT_TRUE(r.has_value());
    expect_same_mesh(direct_cut(v.view(), org, n), *r->mesh, "budget full");
  }
  EXPECT_THROW(s.choose_rate(-1.0), fleet::error);
}

TEST(SliceSession, CutsStayRightWhileResultsAreHeld) {
  // Held results keep their meshes; later cuts go to other meshes, never over a held one.
  const dg::volume v = field(dg::field_kind::sphere, {64, 64, 64});
  fleet::slice_session s(v.view(), preview({2, 2, 2}));
  std::vector<fleet::slice_result> held;
  std::vector<vec3> origins;
  const vec3 c = centre(v), n{0, 0.6, 0.8};
  for (int step = 0; step < 4; ++step) {
    origins.push_back({c[0], c[1] + step, c[2]});
    const std::uint64_t g = s.request(origins.back(), n);
    std::optional<fleet::slice_result> r;
    do r = s.wait(30.0);
    while (r && !(r->generation == g && r->full_resolution()));
    ASSERT_TRUE(r.has_value());
    held.push_back(*r);
  }
  for (std::size_t i = 0; i < held.size(); ++i)
    expect_same_mesh(direct_cut(v.view(), origins[i], n), *held[i].mesh, "held " + std::to_string(i));
}

TEST(SliceSession, RejectsBadInput) {
  const dg::volume v = field(dg::field_kind::sphere, {20, 20, 20});
  fleet::slice_session s(v.view());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(s.request({0, 0, 0}, {0, 0, 0}), fleet::error);
  EXPECT_THROW(s.request({nan, 0, 0}, {0, 0, 1}), fleet::error);
  EXPECT_THROW(s.request({0, 0, 0}, {0, std::numeric_limits<double>::infinity(), 1}), fleet::error);
  EXPECT_EQ(0u, s.requested());
  fleet::slice_options bad;
  bad.frame_budget = -1;
  EXPECT_THROW(fleet::slice_session(v.view(), bad), fleet::error);
  EXPECT_THROW(fleet::slice_session(v.view(), preview({0, 1, 1})), fleet::error);
  EXPECT_THROW(fleet::slice_session(v.view(), preview({20, 1, 1})), fleet::error);
  const dg::volume flat = field(dg::field_kind::sphere, {20, 20, 1});
  EXPECT_THROW(fleet::slice_session(flat.view()), fleet::error);
  // A plane that misses the volume: an empty cut, delivered.
  s.request({1e6, 1e6, 1e6}, {0, 0, 1});
  const auto r = s.wait(30.0);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(0, r->mesh->cell_count());
}

TEST(SliceSession, DestroyedWhileCutting) {
  const dg::volume v = field(dg::field_kind::wavelet, {200, 200, 200});
  // The destructor stops the cut (within a slice of rows) and joins: never a hang nor a wait for
  // queued work. The slack is for a loaded machine (ctest -j), where a woken worker may wait
  // tens of milliseconds for a core; the slice bound itself is Cancellation.FlagStopsWithinASlice's.
  double direct = 1e300;
  for (int rep = 0; rep < 2; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    direct_cut(v.view(), centre(v), {1, 0.01, 0.02});
    direct = std::min(direct, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  for (int i = 0; i < 3; ++i) {
    auto s = std::make_unique<fleet::slice_session>(v.view(), preview({2, 2, 2}));
    s->request(centre(v), {1, 0.01, 0.02});
    std::this_thread::sleep_for(std::chrono::milliseconds(2 * i));
    const auto t0 = std::chrono::steady_clock::now();
    s.reset();
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LT(took, 2.0 * direct + 0.25) << "full cut " << direct << " s";
  }
}

}  // namespace
