// fleet::prepare_first_extraction (src/flying_edges/first_call.cpp): memory faulted in on a
// thread of its own, once a process, into the cache that the first extraction then draws on.
// Each test is a process of its own (gtest_discover_tests), so each sees a first call.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <thread>
#include <vector>

#include "fleet/flying_edges.h"
#include "fleet/mesh.h"

namespace {

constexpr std::size_t MiB = std::size_t{1} << 20;

/// The stock's bytes: the block cache's, and the pool's chunks (which the small extractions that
/// page the code in take from the cache, and keep for the first call's small arrays).
std::size_t stocked() {
  return fleet::detail::block_cache_bytes() + fleet::detail::block_pool_bytes();
}

/// Waits up to 10 s for the stock to hold at least @p bytes; its bytes then.
std::size_t wait_for_stock(std::size_t bytes) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (stocked() < bytes && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  return stocked();
}

#define SKIP_UNLESS_DEFAULT_CACHE()                                                        \
  if (std::getenv("FLEET_BUFFER_CACHE_MB")) GTEST_SKIP() << "FLEET_BUFFER_CACHE_MB is set"

}  // namespace

TEST(PrepareFirstExtraction, StocksTheCacheOnAThreadOfItsOwnOnlyOnce) {
  SKIP_UNLESS_DEFAULT_CACHE();
  fleet::detail::trim_block_cache();
  ASSERT_EQ(stocked(), 0u);
  fleet::prepare_first_extraction(8 * MiB);
  EXPECT_EQ(wait_for_stock(8 * MiB), 8 * MiB);
  // A second call stocks nothing more.
  fleet::prepare_first_extraction(8 * MiB);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(stocked(), 8 * MiB);
}

TEST(PrepareFirstExtraction, NothingIsStockedForZeroBytes) {
  SKIP_UNLESS_DEFAULT_CACHE();
  fleet::detail::trim_block_cache();
  fleet::prepare_first_extraction(0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(fleet::detail::block_cache_bytes(), 0u);
  // The small extractions' arrays took their chunks from the system: at most one.
  EXPECT_LE(fleet::detail::block_pool_bytes(), 2 * MiB);
}

TEST(PrepareFirstExtraction, TheFirstExtractionTakesTheStockedPagesAndGivesTheSameSurface) {
  SKIP_UNLESS_DEFAULT_CACHE();
  // Large enough for the output's triangles to be a large block (the address sanitizer's build
  // leaves smaller blocks to malloc, not the pool).
  constexpr int n = 160;
  std::vector<float> s(std::size_t(n) * n * n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        s[(std::size_t(k) * n + j) * n + i] =
            float(std::sqrt((i - 79.3) * (i - 79.3) + (j - 78.8) * (j - 78.8) + (k - 79.9) * (k - 79.9)));
  fleet::volume_view v;
  v.data = s.data();
  v.type = fleet::scalar_type::float32;
  v.dims = {n, n, n};
  fleet::contour_options o;
  o.values = {70.0};
  o.compute_normals = true;

  fleet::detail::trim_block_cache();
  fleet::prepare_first_extraction(16 * MiB);
  ASSERT_EQ(wait_for_stock(16 * MiB), 16 * MiB);
  fleet::triangle_mesh first;
  fleet::flying_edges_3d(v, o, first);
  // Its large blocks and the pool's chunks came out of the stock (the workspace's went back).
  const std::size_t left = fleet::detail::block_cache_bytes();
  EXPECT_LT(left, 16 * MiB);
  EXPECT_GE(first.cell_count(), 100000);

  // The same surface as from fresh pages.
  fleet::detail::trim_block_cache();
  fleet::triangle_mesh again;
  fleet::flying_edges_3d(v, o, again);
  ASSERT_EQ(again.cell_count(), first.cell_count());
  ASSERT_EQ(again.point_count(), first.point_count());
  for (std::size_t i = 0; i < first.points.size(); ++i) ASSERT_EQ(first.points[i], again.points[i]);
  for (std::size_t i = 0; i < first.normals.size(); ++i) ASSERT_EQ(first.normals[i], again.normals[i]);
}

TEST(PrepareFirstExtraction, AProcessThatExitsAtOnceExitsCleanly) {
  // Its thread is still stocking memory or extracting on the backend's workers when exit()
  // destroys the statics: each child must still exit with its own status.
  for (int i = 0; i < 5; ++i) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      ::alarm(20);
      fleet::prepare_first_extraction(64 * MiB);
      std::exit(3);
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status)) << "signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
    EXPECT_EQ(WEXITSTATUS(status), 3);
  }
}
