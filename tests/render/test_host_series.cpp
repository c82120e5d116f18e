// fleet-host's series player (apps/fleet-host/host_series.h) on a numbered series of .vti files
// written by Fleet's writer: each surface it shows is bitwise a fresh flying_edges_3d of that
// step as Fleet's series reader reads it; play advances at the rate, one step a frame at most;
// stepping pauses; looping wraps; without looping play stops at the last step; a bad step is an
// error naming it. No display needed.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>

#include "fleet/data_gen.h"
#include "fleet/flying_edges.h"
#include "host_series.h"
#include "io/series.h"
#include "io/volume_writer.h"

namespace {

namespace fs = std::filesystem;
using clock_type = fleet::host::series_player::clock;

/// Steps of a distance field whose centre moves along x, as step_000.vti ... in a fresh folder.
fs::path write_series(const std::string& name, int steps = 4) {
  const fs::path dir = fs::temp_directory_path() / ("fleet_host_series_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (int t = 0; t < steps; ++t) {
    fleet::data_gen::volume vol({20, 18, 16}, fleet::scalar_type::float32, {1, 1, 1}, {0, 0, 0},
                                {0, 0, 0});
    float* f = vol.data_as<float>();
    for (std::int64_t k = 0; k < 16; ++k)
      for (std::int64_t j = 0; j < 18; ++j)
        for (std::int64_t i = 0; i < 20; ++i) {
          const double x = double(i) - 7.3 - 1.4 * t, y = double(j) - 8.6, z = double(k) - 7.9;
          f[vol.index(i, j, k)] = float(std::sqrt(x * x + y * y + z * z));
        }
    char file[32];
    std::snprintf(file, sizeof file, "step_%03d.vti", t);
    fleet::io::write_volume((dir / file).string(), vol.view());
  }
  return dir;
}

/// The surface flying_edges_3d makes of step @p t as Fleet's series reader reads it (normals on,
/// as the player's session computes them).
fleet::triangle_mesh reference(const std::string& pattern, std::int64_t t, double iso) {
  const auto s = fleet::io::open_series(pattern);
  const auto v = fleet::io::read_step(s, t);
  fleet::contour_options o;
  o.values = {iso};
  o.compute_normals = true;
  fleet::triangle_mesh m;
  fleet::flying_edges_3d(v.view, o, m);
  return m;
}

void expect_same(const fleet::triangle_mesh& got, const fleet::triangle_mesh& ref,
                 const std::string& what) {
  ASSERT_GT(ref.cell_count(), 0) << what;
  ASSERT_EQ(got.cell_count(), ref.cell_count()) << what;
  ASSERT_EQ(got.point_count(), ref.point_count()) << what;
  EXPECT_EQ(0, std::memcmp(got.points.data(), ref.points.data(),
                           sizeof(float) * 3 * std::size_t(ref.point_count())))
      << what;
  EXPECT_EQ(0, std::memcmp(got.normals.data(), ref.normals.data(),
                           sizeof(float) * 3 * std::size_t(ref.point_count())))
      << what;
  for (std::int64_t c = 0; c < ref.cell_count(); ++c)
    for (int q = 0; q < 3; ++q)
      ASSERT_EQ(got.cell_vertex(c, q), ref.cell_vertex(c, q)) << what << " cell " << c;
}

TEST(HostSeries, EverySurfaceShownIsAFreshExtractionOfItsStep) {
  const fs::path dir = write_series("play");
  const std::string pattern = (dir / "step_%03d.vti").string();
  fleet::host::series_player p(pattern, 10.0, 0.0);
  ASSERT_EQ(p.steps(), 4);
  const double iso = 0.5 * (p.lo() + p.hi());
  const auto t0 = clock_type::now();
  auto r = p.update(iso, t0);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->step, 0);
  expect_same(*r->mesh, reference(pattern, 0, iso), "step 0");
  // Nothing new within one period; the next step after it (10 steps a second).
  EXPECT_FALSE(p.update(iso, t0 + std::chrono::milliseconds(50)).has_value());
  r = p.update(iso, t0 + std::chrono::milliseconds(120));
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->step, 1);
  expect_same(*r->mesh, reference(pattern, 1, iso), "step 1");
  // A long frame advances one step, not several.
  r = p.update(iso, t0 + std::chrono::milliseconds(2000));
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->step, 2);
  expect_same(*r->mesh, reference(pattern, 2, iso), "step 2");
  // A new value on the same step.
  const double iso2 = p.lo() + 0.3 * (p.hi() - p.lo());
  p.toggle_play();
  ASSERT_FALSE(p.playing());
  r = p.update(iso2, t0 + std::chrono::milliseconds(5000));
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->step, 2);
  expect_same(*r->mesh, reference(pattern, 2, iso2), "step 2 at the second value");
  // Stepping: forward to the last, wrapping with looping on, and back.
  p.step_by(1);
  r = p.update(iso2, t0 + std::chrono::milliseconds(5001));
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->step, 3);
  expect_same(*r->mesh, reference(pattern, 3, iso2), "step 3");
  p.step_by(1);
  EXPECT_EQ(p.step(), 0);
  p.step_by(-1);
  EXPECT_EQ(p.step(), 3);
  // Without looping: stepping stops at the ends, and play stops at the last step.
  p.toggle_loop();
  p.step_by(1);
  EXPECT_EQ(p.step(), 3);
  p.toggle_play();
  EXPECT_FALSE(p.update(iso2, t0 + std::chrono::milliseconds(9000)).has_value());
  EXPECT_FALSE(p.playing());
  EXPECT_EQ(p.step(), 3);
  // The rate's keys.
  p.faster();
  EXPECT_EQ(p.rate(), 20.0);
  p.slower();
  p.slower();
  EXPECT_EQ(p.rate(), 5.0);
  EXPECT_GE(p.surfaces(), 5);
  EXPECT_GE(p.loads(), 4u);
  fs::remove_all(dir);
}

TEST(HostSeries, BadSeriesAndStepsAreErrorsNamingThem) {
  EXPECT_THROW(fleet::host::series_player("/nonexistent/step_%03d.vti", 10.0, 0.0), fleet::error);
  const fs::path dir = write_series("bad", 3);
  const std::string pattern = (dir / "step_%03d.vti").string();
  EXPECT_THROW(fleet::host::series_player(pattern, 0.0, 0.0), fleet::error);
  fleet::host::series_player p(pattern, 10.0, 0.0);
  // Step 2 replaced by a volume of another size, after the series was opened.
  fleet::data_gen::field_params q;
  q.dims = {12, 12, 12};
  fleet::io::write_volume((dir / "step_002.vti").string(), fleet::data_gen::make_field(q).view());
  p.toggle_play();
  p.step_by(2);
  try {
    (void)p.update(0.5 * (p.lo() + p.hi()), clock_type::now());
    FAIL() << "a step of another size was shown";
  } catch (const fleet::error& e) {
    EXPECT_NE(std::string(e.what()).find("step 2"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
