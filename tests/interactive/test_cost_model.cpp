// The frame budget's cost model alone (src/interactive/cost_model.h): the fit from two timed
// levels, predictions from the model and from a level's own requests, the predicted surface's
// layout, the cost of growing a mesh, and the margins. Every expected number is worked out by
// hand from the timings given here.
#include "interactive/cost_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

using fleet::contour_stats;
using fleet::detail::cost_model;
using fleet::detail::first_margin;
using fleet::detail::level_record;

level_record level(int k, std::int64_t samples) {
  level_record l;
  l.rate = {k, k, k};
  l.samples = samples;
  return l;
}

contour_stats timed(double total, std::int64_t cells, double generate) {
  contour_stats s;
  s.seconds_total = total;
  s.cells = cells;
  s.points = cells / 2;
  s.seconds_generate = generate;
  return s;
}

// k = 8 and k = 4 of a 256^3 volume: 32^3 and 64^3 samples.
struct CostModel : ::testing::Test {
  level_record l8 = level(8, 32768), l4 = level(4, 262144), l2 = level(2, 2097152),
               l1 = level(1, 16777216);
  cost_model m;
  void SetUp() override {
    // b = 1e-3 s / 10000 triangles = 1e-7; the rest: k8 1e-3 - 1e-4 = 9e-4, k4 3e-3 - 1e-3 = 2e-3
    // -> a = (2e-3 - 9e-4) / (262144 - 32768), c = 9e-4 - a * 32768.
    m.fit(l8, timed(1e-3, 1000, 1e-4), &l4, timed_ptr(3e-3, 10000, 1e-3));
  }
  contour_stats s4;
  const contour_stats* timed_ptr(double t, std::int64_t cells, double g) {
    s4 = timed(t, cells, g);
    return &s4;
  }
  static constexpr double b = 1e-7;
  static double a() { return (2e-3 - 9e-4) / (262144.0 - 32768.0); }
  static double c() { return 9e-4 - a() * 32768.0; }
};

TEST_F(CostModel, PredictsFromTheFittedLine) {
  // Triangles scale with the factor squared from the k = 4 level's 10000.
  EXPECT_NEAR(m.predict(l4), c() + a() * 262144 + b * 10000, 1e-12);
  EXPECT_NEAR(m.predict(l2), c() + a() * 2097152 + b * 40000, 1e-12);
  EXPECT_NEAR(m.predict(l1), c() + a() * 16777216 + b * 160000, 1e-12);
}

TEST_F(CostModel, ALevelsOwnFastestRequestWinsWhereLess) {
  const double model = m.predict(l1);
  // A request at k = 1 that took half the model's time, at the triangles predicted now: its time.
  l1.seen[0] = {0.5 * model, 160000};
  l1.seen_count = 1;
  EXPECT_NEAR(m.predict(l1), 0.5 * model, 1e-12);
  // At other triangles it is moved by b per triangle, but never below half its time.
  l1.seen[0] = {0.5 * model, 170000};
  EXPECT_NEAR(m.predict(l1), 0.5 * model - b * 10000, 1e-12);
  l1.seen[0] = {1e-4, 10000000};
  EXPECT_NEAR(m.predict(l1), 0.5e-4, 1e-12);
  // A slower one does not raise the prediction above the model.
  l1.seen[0] = {10 * model, 160000};
  EXPECT_NEAR(m.predict(l1), model, 1e-12);
}

TEST_F(CostModel, TheWarmExtractionCountsUntilThreeRequestsWereTimed) {
  l2.prepared = {1e-4, 40000};
  EXPECT_NEAR(m.predict(l2), 1e-4, 1e-12);
  l2.seen_count = 3;
  for (auto& s : l2.seen) s = {1.0, 40000};  // three slow requests
  EXPECT_NEAR(m.predict(l2), c() + a() * 2097152 + b * 40000, 1e-12);
}

TEST_F(CostModel, LayoutAndGrowthOfThePredictedSurface) {
  fleet::mesh_layout out;
  out.cells = 10000;
  out.points = 5000;
  out.normals = true;
  m.remember_layout(out);
  const fleet::mesh_layout p = m.predicted_layout(l2);
  EXPECT_EQ(p.cells, 40000);
  EXPECT_EQ(p.points, 20000);
  EXPECT_TRUE(p.normals);
  const fleet::mesh_layout roomy = m.roomy_layout(l2);
  EXPECT_EQ(roomy.cells, 50000);
  EXPECT_EQ(roomy.points, 25000);

  m.set_fresh_seconds_per_byte(1e-9);
  fleet::triangle_mesh empty, roomy_mesh;
  roomy_mesh.reserve(p);
  EXPECT_EQ(m.growth_seconds(l2, roomy_mesh, false), 0.0);  // room enough: nothing to grow
  // Twice the whole surface's bytes at the fresh-memory cost.
  EXPECT_NEAR(m.growth_seconds(l2, empty, false), 2.0 * double(empty.missing_bytes(p)) * 1e-9,
              1e-15);
  EXPECT_TRUE(std::isinf(m.growth_seconds(l2, empty, true)));  // the grower is busy
  m.learn_growth(1e6, 5e-3);  // 5 ms beyond the prediction for 1 MB: 5e-9 s a byte
  EXPECT_NEAR(m.growth_seconds(l2, empty, false), 2.0 * double(empty.missing_bytes(p)) * 5e-9,
              1e-15);
  m.learn_growth(1e6, 1e-3);  // cheaper than seen: the cost stays
  EXPECT_NEAR(m.growth_seconds(l2, empty, false), 2.0 * double(empty.missing_bytes(p)) * 5e-9,
              1e-15);
}

TEST_F(CostModel, MarginsFromTheSlowdownsOfTimedRequests) {
  EXPECT_EQ(m.margin(), first_margin);
  EXPECT_EQ(m.margin_for(l2), first_margin);
  const contour_stats st = timed(1.5e-3, 40000, 0);
  // Ten requests at k = 2, predicted at 1 ms, ran 1.5 ms: slowdown 1.5 each.
  for (int i = 0; i < 10; ++i) m.learn(l2, 1e-3, st, {}, false);
  EXPECT_NEAR(m.margin_for(l2), 1.5, 1e-12);
  EXPECT_NEAR(m.margin(), 1.5, 1e-12);
  EXPECT_EQ(m.margin_for(l1), first_margin);  // k = 1 has none of its own
  // Slowdowns are clamped to [1, 2].
  level_record l = level(2, 2097152);
  for (int i = 0; i < 10; ++i) m.learn(l, 1e-3, timed(5e-3, 40000, 0), {}, false);
  EXPECT_NEAR(m.margin_for(l), 2.0, 1e-12);
  // Unpicked for 32 requests and 32 more, its excess over first_margin halves once.
  for (int i = 0; i < 64; ++i) m.learn(l4, 1e-3, timed(1e-3, 10000, 0), {}, false);
  EXPECT_NEAR(m.margin_for(l), first_margin + 0.5 * (2.0 - first_margin), 1e-12);
}

}  // namespace
