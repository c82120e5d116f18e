// playback_session (fleet/playback.h): every result is exactly the surface of the step asked for
// (bitwise against a fresh single extraction of that step's volume, on every backend and thread
// count), whatever the order of requests; the prefetch loads ahead in the direction of play
// within the memory budget; a loader's failure reaches the request that needed the step; a step
// next to the one extracted before it comes from its changed rows alone, with the same output.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>
#include <vector>

#include "fleet/flying_edges.h"
#include "fleet/playback.h"
#include "fleet/smp.h"

namespace {

constexpr std::int64_t N = 24;

fleet::volume_view layout() {
  fleet::volume_view v;
  v.type = fleet::scalar_type::float32;
  v.dims = {N, N - 2, N - 4};
  v.spacing = {0.5, 1.0, 1.5};
  v.origin = {1, -2, 3};
  return v;
}

/// Step t: a sphere whose centre moves along x (an analytic field, independent of Fleet).
void fill_step(std::int64_t t, float* out) {
  const auto d = layout().dims;
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i) {
        const double x = double(i) - 6.0 - 0.5 * double(t), y = double(j) - 10.0, z = double(k) - 9.0;
        out[i + d[0] * (j + d[1] * k)] = float(std::sqrt(x * x + y * y + z * z));
      }
}

/// Step t of a still sphere with a band of slices (k in [2t mod 16, 2t mod 16 + 3)) where a wave
/// is added: a front that moves through a still volume.
void fill_front_step(std::int64_t t, float* out) {
  const auto d = layout().dims;
  const std::int64_t k0 = (2 * t) % 16;
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i) {
        const double x = double(i) - 11.0, y = double(j) - 10.0, z = double(k) - 9.0;
        const double wave = k >= k0 && k < k0 + 3 ? 1.5 * std::sin(0.4 * double(i) + double(t)) : 0.0;
        out[i + d[0] * (j + d[1] * k)] = float(std::sqrt(x * x + y * y + z * z) + wave);
      }
}

using fill_fn = void (*)(std::int64_t, float*);

std::vector<float> step_samples(std::int64_t t, fill_fn fill = fill_step) {
  const auto d = layout().dims;
  std::vector<float> s(std::size_t(d[0] * d[1] * d[2]));
  fill(t, s.data());
  return s;
}

fleet::step_loader loader(std::atomic<int>* calls = nullptr) {
  return [calls](std::int64_t t, void* out, std::size_t bytes) {
    EXPECT_EQ(bytes, step_samples(0).size() * sizeof(float));
    fill_step(t, static_cast<float*>(out));
    if (calls) calls->fetch_add(1);
  };
}

template <class T>
bool same_bytes(const fleet::buffer<T>& a, const fleet::buffer<T>& b, std::size_t n) {
  return n == 0 || std::memcmp(a.data(), b.data(), n * sizeof(T)) == 0;
}

/// @p r equals a fresh extraction of step r.step's samples (strided by its rate) at r.value.
void expect_single_extraction(const fleet::playback_result& r, bool normals = true,
                              fill_fn fill = fill_step) {
  const std::vector<float> s = step_samples(r.step, fill);
  fleet::volume_view v = layout();
  v.data = s.data();
  if (r.rate != fleet::sample_rate{1, 1, 1}) v = fleet::strided_view(v, r.rate);
  fleet::contour_options o;
  o.values = {r.value};
  o.compute_normals = normals;
  o.compute_scalars = false;
  fleet::triangle_mesh ref;
  fleet::flying_edges_3d(v, o, ref);
  const fleet::triangle_mesh& m = *r.mesh;
  ASSERT_EQ(m.point_count(), ref.point_count()) << "step " << r.step;
  ASSERT_EQ(m.cell_count(), ref.cell_count()) << "step " << r.step;
  ASSERT_GT(ref.cell_count(), 0);
  const auto p = std::size_t(ref.point_count()) * 3, c = std::size_t(ref.cell_count()) * 3;
  EXPECT_TRUE(same_bytes(m.points, ref.points, p)) << "step " << r.step;
  if (normals) {
    EXPECT_TRUE(same_bytes(m.normals, ref.normals, p)) << "step " << r.step;
  }
  EXPECT_TRUE(same_bytes(m.cells, ref.cells, c)) << "step " << r.step;
}

fleet::playback_options options() {
  fleet::playback_options o;
  o.compute_scalars = false;
  return o;
}

TEST(Playback, EveryStepEqualsASingleExtractionForwardBackwardAndScrubbed) {
  const std::int64_t T = 12;
  fleet::playback_session s(layout(), T, loader(), options());
  std::uint64_t gen = 0;
  auto check = [&](std::int64_t t, double v) {
    const auto r = s.request(t, v);
    EXPECT_EQ(r.generation, ++gen);
    EXPECT_EQ(r.step, t);
    EXPECT_EQ(r.value, v);
    expect_single_extraction(r);
  };
  for (std::int64_t t = 0; t < T; ++t) check(t, 4.5);  // play
  EXPECT_EQ(s.direction(), 1);
  for (std::int64_t t = T - 1; t >= 0; --t) check(t, 4.5);  // play backwards
  EXPECT_EQ(s.direction(), -1);
  std::mt19937 rng(7);
  for (int n = 0; n < 30; ++n)  // scrub time and value at once
    check(std::int64_t(rng() % T), 3.0 + 0.25 * double(rng() % 12));
  for (double v : {3.0, 5.5, 4.0}) check(5, v);  // the value on one step (its row ranges reused)
}

TEST(Playback, PrefetchLoadsAheadInTheDirectionOfPlayWithinTheBudget) {
  std::atomic<int> calls{0};
  auto o = options();
  o.prefetch = 2;
  const std::size_t step_bytes = step_samples(0).size() * sizeof(float);
  o.memory_budget = 3 * step_bytes;  // the shown step and two ahead
  fleet::playback_session s(layout(), 10, loader(&calls), o);
  EXPECT_FALSE(s.request(0, 4.5).was_held);
  for (std::int64_t t = 1; t < 10; ++t) {
    ASSERT_TRUE(s.wait_prefetch(10.0));
    EXPECT_LE(s.held_steps(), 3u);
    EXPECT_LE(s.held_bytes(), 3 * step_bytes);
    const auto r = s.request(t, 4.5);
    EXPECT_TRUE(r.was_held) << "step " << t << " was not loaded ahead";
  }
  // Looping: after the last step the first one is loaded ahead.
  ASSERT_TRUE(s.wait_prefetch(10.0));
  EXPECT_TRUE(s.request(0, 4.5).was_held);
  // Backwards: the prefetch turns round.
  EXPECT_TRUE(s.wait_prefetch(10.0));
  s.request(9, 4.5);  // 0 -> 9 is one step back on a loop
  EXPECT_EQ(s.direction(), -1);
  ASSERT_TRUE(s.wait_prefetch(10.0));
  EXPECT_TRUE(s.request(8, 4.5).was_held);
  // The count is compared once the prefetch thread is idle (it counts a load as it starts it).
  ASSERT_TRUE(s.wait_prefetch(10.0));
  EXPECT_EQ(std::uint64_t(calls.load()), s.loads());
}

TEST(Playback, ALoadersFailureReachesTheRequestThatNeedsTheStep) {
  std::atomic<bool> fail{true};
  auto load = [&](std::int64_t t, void* out, std::size_t) {
    if (t == 3 && fail.load()) throw std::runtime_error("step 3 is gone");
    fill_step(t, static_cast<float*>(out));
  };
  auto o = options();
  o.prefetch = 0;  // the failing load happens on the requesting thread
  fleet::playback_session s(layout(), 6, load, o);
  expect_single_extraction(s.request(2, 4.5));
  EXPECT_THROW(s.request(3, 4.5), std::runtime_error);
  expect_single_extraction(s.request(4, 4.5));
  fail = false;
  expect_single_extraction(s.request(3, 4.5));
}

TEST(Playback, FrameBudgetPicksAUniformLevelAndItsSurfaceIsThatLevelsExtraction) {
  auto o = options();
  o.frame_budget = 1e-9;  // nothing fits: the coarsest level
  fleet::playback_session s(layout(), 4, loader(), o);
  for (std::int64_t t = 0; t < 4; ++t) {
    const auto r = s.request(t, 4.5);
    EXPECT_EQ(r.rate, (fleet::sample_rate{8, 8, 8}));  // dims 24,22,20: 8 leaves 3,3,3
    expect_single_extraction(r);
  }
  o.frame_budget = 10.0;  // everything fits: full resolution
  fleet::playback_session big(layout(), 4, loader(), o);
  const auto r = big.request(1, 4.5);
  EXPECT_EQ(r.rate, (fleet::sample_rate{1, 1, 1}));
  EXPECT_GT(r.predicted_seconds, 0);
  expect_single_extraction(r);
}

TEST(Playback, SameOutputOnEveryBackendAndThreadCount) {
  for (fleet::smp::backend b : fleet::smp::available_backends())
    for (int threads : {1, 2, 3}) {
      fleet::smp::scoped_backend scope(b, threads);
      fleet::playback_session s(layout(), 5, loader(), options());
      for (std::int64_t t : {0, 1, 2, 4, 3}) expect_single_extraction(s.request(t, 5.0));
    }
}

TEST(Playback, AStepNextToTheLastOneComesFromItsChangedRowsWithTheSameSurface) {
  auto front = [](std::int64_t t, void* out, std::size_t) { fill_front_step(t, static_cast<float*>(out)); };
  const std::int64_t T = 10;
  for (const double budget : {0.0, 1e-9}) {  // full resolution, and the coarsest level
    auto o = options();
    o.frame_budget = budget;
    fleet::playback_session s(layout(), T, front, o);
    std::int64_t from_changed = 0, reused = 0;
    auto check = [&](std::int64_t t, double v) {
      ASSERT_TRUE(s.wait_prefetch(10.0));  // the marks are made on loading ahead
      const auto r = s.request(t, v);
      expect_single_extraction(r, true, fill_front_step);
      from_changed += r.changed_rows_only;
      reused += r.stats.rows_reused;
      if (!r.changed_rows_only) {
        EXPECT_EQ(r.stats.rows_reused, 0);
      }
    };
    for (std::int64_t t = 0; t < T; ++t) check(t, 8.5);       // forwards
    EXPECT_EQ(from_changed, T - 1) << "budget " << budget;    // all but the first
    for (std::int64_t t = T - 2; t >= 0; --t) check(t, 8.5);  // backwards
    EXPECT_EQ(from_changed, 2 * T - 2) << "budget " << budget;
    if (budget == 0.0) {
      EXPECT_GT(reused, 0);
    }
    check(1, 7.5);  // another value: whole
    check(2, 8.5);  // the last request was at 7.5: whole
    check(3, 8.5);
    EXPECT_EQ(from_changed, 2 * T - 1) << "budget " << budget;
  }
  // Off, the same surfaces, every one whole.
  auto o = options();
  o.changed_rows = false;
  fleet::playback_session off(layout(), T, front, o);
  for (std::int64_t t = 0; t < 4; ++t) {
    ASSERT_TRUE(off.wait_prefetch(10.0));
    const auto r = off.request(t, 8.5);
    EXPECT_FALSE(r.changed_rows_only);
    expect_single_extraction(r, true, fill_front_step);
  }
}

TEST(Playback, BadArgumentsAreRefused) {
  EXPECT_THROW(fleet::playback_session(layout(), 0, loader()), fleet::error);
  EXPECT_THROW(fleet::playback_session(layout(), 3, nullptr), fleet::error);
  auto thin = layout();
  thin.dims[2] = 1;
  EXPECT_THROW(fleet::playback_session(thin, 3, loader()), fleet::error);
  fleet::playback_session s(layout(), 3, loader());
  EXPECT_THROW(s.request(3, 1.0), fleet::error);
  EXPECT_THROW(s.request(-1, 1.0), fleet::error);
  EXPECT_THROW(s.request(0, NAN), fleet::error);
}

}  // namespace
