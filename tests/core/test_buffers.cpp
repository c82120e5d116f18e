// fleet::buffer and the large-block cache behind it (src/core/mesh.cpp). Page faults are counted
// with getrusage (this thread's minor faults): a page that was written before, and moved rather
// than copied, faults nothing; a fresh one faults at least once (a huge page) or 512 times.
// Tests that count the cache's bytes empty it first (fleet::detail::trim_block_cache).
#include <gtest/gtest.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "fleet/mesh.h"

namespace {

constexpr std::size_t MiB = std::size_t{1} << 20;

long thread_minor_faults() {
  rusage ru{};
  getrusage(RUSAGE_THREAD, &ru);
  return ru.ru_minflt;
}

/// Faults taken while writing every byte of @p b's capacity.
long faults_writing(fleet::buffer<std::byte>& b, int value) {
  const long before = thread_minor_faults();
  std::memset(b.data(), value, b.capacity());
  return thread_minor_faults() - before;
}

/// The process's memory mappings, in /proc/self/maps.
int mapping_count() {
  std::ifstream maps("/proc/self/maps");
  int n = 0;
  for (std::string line; std::getline(maps, line);) ++n;
  return n;
}

/// Tests of what the cache keeps need its default size (1/8 of memory, at most 2 GiB).
#define SKIP_UNLESS_DEFAULT_CACHE()                                                        \
  if (std::getenv("FLEET_BUFFER_CACHE_MB")) GTEST_SKIP() << "FLEET_BUFFER_CACHE_MB is set"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
// The sanitizers' shadow memory of a block's new addresses faults in as it is written.
#define SKIP_UNDER_SANITIZERS() GTEST_SKIP() << "page faults are the sanitizer's shadow memory's here"
#else
#define SKIP_UNDER_SANITIZERS() (void)0
#endif

}  // namespace

TEST(MeshBuffer, GrowingAgainLeavesRoomAndLargeBlocksAreWholeHugePages) {
  fleet::buffer<float> b;
  b.resize(1000);
  const std::size_t first = b.capacity();
  EXPECT_GE(first, 1000u);
  b.resize(first + 1);  // a buffer that grows again gets a quarter more than it needs
  EXPECT_GE(b.capacity(), (first + 1) + (first + 1) / 4);
  const float* p = b.data();
  b.resize(b.capacity());  // within capacity: the same block
  EXPECT_EQ(b.data(), p);
  fleet::buffer<float> big;
  big.resize((12 * MiB) / sizeof(float) + 1);  // just over 12 MiB
  EXPECT_EQ(big.capacity() * sizeof(float), 14 * MiB);  // seven 2 MiB pages
}

TEST(MeshBuffer, ALargeBufferThatGrowsKeepsThePagesItHad) {
  SKIP_UNDER_SANITIZERS();
  fleet::buffer<std::byte> b;
  const std::size_t old_bytes = 16 * MiB;
  b.resize(old_bytes);
  std::memset(b.data(), 1, old_bytes);  // faults every page in
  const std::byte* p = b.data();
  b.resize(old_bytes + 4 * MiB);
  ASSERT_GE(b.capacity(), old_bytes + 4 * MiB);
  EXPECT_EQ(b.data(), p);  // grown in place, in the address space reserved after it
  // The first 16 MiB are the pages written above: writing them again faults nothing, where a
  // new block would fault all of them (8 huge pages, or 4096 small).
  const long before = thread_minor_faults();
  std::memset(b.data(), 2, old_bytes);
  EXPECT_EQ(thread_minor_faults() - before, 0);
  // The new part is there and writable.
  std::memset(b.data() + old_bytes, 3, b.capacity() - old_bytes);
  EXPECT_EQ(b.data()[b.capacity() - 1], std::byte{3});
}

TEST(MeshBuffer, AGrowingBufferTakesTheFreedPagesOfAnotherBlock) {
  SKIP_UNLESS_DEFAULT_CACHE();
  SKIP_UNDER_SANITIZERS();
  fleet::detail::trim_block_cache();
  fleet::buffer<std::byte> a;
  a.resize(16 * MiB);
  std::memset(a.data(), 1, a.capacity());
  {
    fleet::buffer<std::byte> b;
    b.resize(12 * MiB);
    std::memset(b.data(), 2, b.capacity());
  }  // its 12 MiB, written, go to the cache
  ASSERT_EQ(fleet::detail::block_cache_bytes(), 12 * MiB);
  // 20 MiB, with a quarter more room: 25 MiB, 26 in whole huge pages. The 10 MiB past the 16
  // it had are b's pages, moved; 2 MiB of b stay in the cache.
  a.resize(20 * MiB);
  ASSERT_EQ(a.capacity(), 26 * MiB);
  EXPECT_EQ(fleet::detail::block_cache_bytes(), 2 * MiB);
  EXPECT_EQ(faults_writing(a, 3), 0);
  EXPECT_EQ(a.data()[a.capacity() - 1], std::byte{3});
}

TEST(MeshBuffer, TheStockIsFaultedInUnlessItsStopFlagIsSet) {
  SKIP_UNLESS_DEFAULT_CACHE();
  SKIP_UNDER_SANITIZERS();
  const long page = ::sysconf(_SC_PAGESIZE);
  for (const bool stop_first : {false, true}) {
    SCOPED_TRACE(stop_first ? "stop set" : "no stop");
    fleet::detail::trim_block_cache();
    const std::atomic<bool> stop{stop_first};
    fleet::detail::stock_block_cache(16 * MiB, &stop);
    // The block is cached either way; a block of its size is it, as it is (allocate_bytes
    // faults nothing in, unlike a buffer's resize).
    ASSERT_EQ(fleet::detail::block_cache_bytes(), 16 * MiB);
    std::size_t usable = 0;
    void* p = fleet::detail::allocate_bytes(16 * MiB, &usable);
    ASSERT_EQ(usable, 16 * MiB);
    EXPECT_EQ(fleet::detail::block_cache_bytes(), 0u);
    // Its pages in memory: every one when the stock faulted them in, none when it was stopped
    // before its first huge page.
    std::vector<unsigned char> in(16 * MiB / std::size_t(page));
    ASSERT_EQ(::mincore(p, 16 * MiB, in.data()), 0);
    std::size_t resident = 0;
    for (unsigned char r : in) resident += r & 1u;
    EXPECT_EQ(resident, stop_first ? 0u : in.size());
    fleet::detail::free_bytes(p, usable);
  }
}

TEST(MeshBuffer, ANewBufferIsMadeOfCachedBlocksThatAreEachTooSmall) {
  SKIP_UNLESS_DEFAULT_CACHE();
  SKIP_UNDER_SANITIZERS();
  fleet::detail::trim_block_cache();
  {
    fleet::buffer<std::byte> b, c;
    b.resize(6 * MiB);
    c.resize(6 * MiB);
    std::memset(b.data(), 1, b.capacity());
    std::memset(c.data(), 2, c.capacity());
  }
  ASSERT_EQ(fleet::detail::block_cache_bytes(), 12 * MiB);
  fleet::buffer<std::byte> a;
  a.resize(12 * MiB);
  ASSERT_EQ(a.capacity(), 12 * MiB);
  EXPECT_EQ(fleet::detail::block_cache_bytes(), 0u);
  EXPECT_EQ(faults_writing(a, 3), 0);
  // Freed again, the block of two mappings is one cached block, and serves a block like it.
  const std::byte* p = a.data();
  a.release();
  EXPECT_EQ(fleet::detail::block_cache_bytes(), 12 * MiB);
  a.resize(11 * MiB);
  EXPECT_EQ(a.data(), p);
  EXPECT_EQ(faults_writing(a, 4), 0);
}

TEST(MeshBuffer, ABufferThatOutgrowsItsReservedAddressSpaceMovesToANewBlock) {
  SKIP_UNLESS_DEFAULT_CACHE();
  fleet::detail::trim_block_cache();
  fleet::buffer<std::byte> a;
  a.resize(2 * MiB);  // 2 MiB, with 32 MiB of address space reserved after it
  std::memset(a.data(), 1, a.capacity());
  a.resize(48 * MiB);
  ASSERT_GE(a.capacity(), 48 * MiB);
  std::memset(a.data(), 2, a.capacity());
  EXPECT_EQ(a.data()[0], std::byte{2});
  EXPECT_EQ(a.data()[a.capacity() - 1], std::byte{2});
  const std::size_t cap = a.capacity();
  EXPECT_EQ(cap, 60 * MiB);  // 48 MiB and a quarter more
  a.release();
  // Both blocks, the first and the one that replaced it, are in the cache now.
  EXPECT_EQ(fleet::detail::block_cache_bytes(), 2 * MiB + cap);
}

TEST(MeshBuffer, BuffersKeepTheirContentsWhileOthersGrowAndFree) {
  // Random growth, shrinking and freeing of a few buffers, large and small, which move pages
  // between blocks: the buffers an operation does not touch keep every byte.
  {
    // A large block's populate runs on the SMP layer's threads: they (and their stacks) start
    // here, not in the count below.
    fleet::buffer<std::byte> first;
    first.resize(16 * MiB);
  }
  fleet::detail::trim_block_cache();
  const int mappings_before = mapping_count();
  constexpr int kSlots = 6;
  fleet::buffer<std::byte> slot[kSlots];
  int fill[kSlots] = {};
  std::mt19937 rng(7);
  auto check = [&](int s) {
    const fleet::buffer<std::byte>& b = slot[s];
    for (std::size_t at = 0; at < b.size(); at += 4096)
      if (b[at] != std::byte(fill[s])) return false;
    return b.empty() || b[b.size() - 1] == std::byte(fill[s]);
  };
  for (int op = 0; op < 300; ++op) {
    const int s = static_cast<int>(rng() % kSlots);
    if (rng() % 4 == 0) {
      slot[s].release();
    } else {
      const std::size_t sizes[] = {512 * 1024, 1 * MiB, 3 * MiB, 5 * MiB, 9 * MiB, 14 * MiB};
      const std::size_t n = sizes[rng() % 6] + rng() % MiB;
      slot[s].resize(n);
      fill[s] = 1 + op % 250;
      std::memset(slot[s].data(), fill[s], slot[s].size());
    }
    for (int t = 0; t < kSlots; ++t) ASSERT_TRUE(check(t)) << "slot " << t << " after op " << op;
    // Pages moved between blocks leave blocks of a few mappings each, never many.
    EXPECT_LT(mapping_count(), mappings_before + 400);
  }
  for (auto& b : slot) b.release();
  fleet::detail::trim_block_cache();
  EXPECT_EQ(fleet::detail::block_cache_bytes(), 0u);
  // Every block and its reserved address space are unmapped: a leak would leave one or two
  // mappings per block, hundreds here (a few of malloc's, or of the address sanitizer's, may be
  // new). Not under the thread sanitizer, which maps shadow memory of its own for the addresses
  // the blocks used.
#if !defined(__SANITIZE_THREAD__)
  EXPECT_LE(mapping_count(), mappings_before + 16);
#endif
}

namespace {

/// Whether address @p a lies in one of the process's mappings (/proc/self/maps).
bool is_mapped(const void* a) {
  const auto x = reinterpret_cast<std::uintptr_t>(a);
  std::ifstream maps("/proc/self/maps");
  for (std::string line; std::getline(maps, line);) {
    unsigned long long lo = 0, hi = 0;
    if (std::sscanf(line.c_str(), "%llx-%llx", &lo, &hi) == 2 && x >= lo && x < hi) return true;
  }
  return false;
}

}  // namespace

TEST(MeshBuffer, MidSizeBlocksShareHugePageChunksAndAreHandedOutAgainWithTheirPages) {
  SKIP_UNDER_SANITIZERS();  // the address sanitizer's build leaves them to malloc
  fleet::detail::trim_block_cache();
  constexpr std::size_t KiB = 1024;
  fleet::buffer<std::byte> a, b;
  a.resize(300 * KiB);  // a power of two: 512 KiB
  b.resize(257 * KiB);
  ASSERT_EQ(a.capacity(), 512 * KiB);
  ASSERT_EQ(b.capacity(), 512 * KiB);
  const auto chunk = [](const void* p) { return reinterpret_cast<std::uintptr_t>(p) >> 21; };
  EXPECT_EQ(chunk(a.data()), chunk(b.data()));  // one 2 MiB chunk
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(a.data()) % (512 * KiB), 0u);
  std::memset(a.data(), 1, a.capacity());
  std::memset(b.data(), 2, b.capacity());
  const std::byte* pa = a.data();
  a.release();
  // A block of the same size takes a's block back, pages and all.
  fleet::buffer<std::byte> c;
  c.resize(400 * KiB);
  EXPECT_EQ(c.data(), pa);
  EXPECT_EQ(faults_writing(c, 3), 0);
  EXPECT_EQ(b.data()[b.capacity() - 1], std::byte{2});  // its neighbour untouched
  // The largest size below the large blocks: the rest of that chunk (sizes share chunks).
  fleet::buffer<std::byte> d, e;
  d.resize(1024 * KiB - 1);
  EXPECT_EQ(d.capacity(), 1024 * KiB);
  EXPECT_EQ(chunk(d.data()), chunk(b.data()));
  // A 64 KiB block, from a new chunk (the first is full).
  e.resize(64 * KiB);
  EXPECT_EQ(e.capacity(), 64 * KiB);
  EXPECT_NE(chunk(e.data()), chunk(b.data()));
  // The smallest the pool takes, 16 KiB (a workspace's row arrays on a small volume), from e's
  // chunk; below it, malloc's.
  {
    fleet::buffer<std::byte> f, g;
    f.resize(9 * KiB + 1);  // below the pool: exactly what was asked for
    EXPECT_EQ(f.capacity(), 9 * KiB + 1);
    g.resize(16 * KiB);
    EXPECT_EQ(g.capacity(), 16 * KiB);
    EXPECT_EQ(chunk(g.data()), chunk(e.data()));
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(g.data()) % (16 * KiB), 0u);
  }
  std::memset(d.data(), 4, d.capacity());
  std::memset(e.data(), 5, e.capacity());
  EXPECT_EQ(c.data()[0], std::byte{3});
  // A chunk with a block in use stays; one with none goes back to the system at trim.
  const std::byte* pe = e.data();
  e.release();
  fleet::detail::trim_block_cache();
  EXPECT_FALSE(is_mapped(pe));
  EXPECT_TRUE(is_mapped(b.data()));
  EXPECT_EQ(b.data()[0], std::byte{2});
  EXPECT_EQ(c.data()[c.capacity() - 1], std::byte{3});
  EXPECT_EQ(d.data()[0], std::byte{4});
  const std::byte* pb = b.data();
  b.release();
  c.release();
  d.release();
  fleet::detail::trim_block_cache();
  EXPECT_FALSE(is_mapped(pb));
}

TEST(MeshBuffer, AForkWhileAnotherThreadAllocatesLeavesTheChildAbleToAllocate) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  // Their own allocators' locks are not Fleet's: under ASan (no pool there) one child of 40
  // hung once here, where the pool's and the cache's locks were released.
  GTEST_SKIP() << "the sanitizer's allocator takes locks of its own";
#endif
  // Another thread takes and gives back pooled and large blocks without pause; each child,
  // forked meanwhile, allocates both kinds and exits. A lock held by that thread at the fork
  // would hang the child, which its alarm then kills.
  std::atomic<bool> stop{false};
  std::thread churn([&] {
    while (!stop.load()) {
      fleet::buffer<std::byte> a, b;
      a.resize(200 * 1024);
      b.resize(3 * MiB);
    }
  });
  int failures = 0;
  for (int i = 0; i < 40; ++i) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      ::alarm(10);
      // Under 4 MiB: a larger block is populated on the backend's threads, and oneTBB is not
      // for forked children.
      fleet::buffer<std::byte> a, b;
      a.resize(300 * 1024);
      b.resize(3 * MiB + 1);
      a[0] = b[0] = std::byte{1};
      ::_exit(0);
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) ++failures;
  }
  stop = true;
  churn.join();
  EXPECT_EQ(failures, 0);
}

namespace {

/// A triangle-mesh layout of @p cells triangles and half as many points, with normals.
fleet::mesh_layout surface(std::int64_t cells) {
  fleet::mesh_layout l;
  l.cells = cells;
  l.points = cells / 2;
  l.normals = true;
  return l;
}

}  // namespace

TEST(TriangleMesh, MissingBytesIsWhatItsBuffersLackForALayout) {
  fleet::triangle_mesh m;
  // Empty: everything. Points and normals 3 floats each per point, 3 int32 ids per triangle.
  const fleet::mesh_layout l = surface(100000);
  EXPECT_EQ(m.missing_bytes(l), 50000u * 12 * 2 + 100000u * 12);
  EXPECT_EQ(m.capacity_bytes(), 0u);
  m.allocate(l);
  EXPECT_EQ(m.missing_bytes(l), 0u);
  EXPECT_EQ(m.capacity_bytes(), (m.points.capacity() + m.normals.capacity()) * sizeof(float) +
                                    m.cells.capacity() * sizeof(std::int32_t));
  EXPECT_EQ(m.missing_bytes(surface(50000)), 0u);  // a smaller one fits
  // A larger one lacks what each buffer lacks, beyond its capacity (whole huge pages here).
  const fleet::mesh_layout big = surface(400000);
  const std::size_t expected = (600000 - m.points.capacity()) * sizeof(float) +
                               (600000 - m.normals.capacity()) * sizeof(float) +
                               (1200000 - m.cells.capacity()) * sizeof(std::int32_t);
  EXPECT_EQ(m.missing_bytes(big), expected);
  // Arrays the layout does not ask for need nothing.
  fleet::mesh_layout no_normals = big;
  no_normals.normals = false;
  EXPECT_LT(m.missing_bytes(no_normals), expected);
}

TEST(TriangleMesh, ReserveLeavesItEmptyWithRoomSoThatTheOutputFaultsNothing) {
  fleet::triangle_mesh m;
  m.allocate(surface(1000));
  const fleet::mesh_layout l = surface(600000);  // about 14 MiB
  m.reserve(l);
  EXPECT_EQ(m.point_count(), 0);
  EXPECT_EQ(m.cell_count(), 0);
  EXPECT_EQ(m.points.size(), 0u);
  EXPECT_EQ(m.cells.size(), 0u);
  EXPECT_EQ(m.missing_bytes(l), 0u);
  const float* points = m.points.data();
  const std::int32_t* cells = m.cells.data();
  // Writing an output of that layout: the same blocks, and (outside the sanitizers, whose
  // shadow memory faults in as it is written) not one page fault.
  const long before = thread_minor_faults();
  const fleet::mesh_buffers b = m.allocate(l);
  EXPECT_EQ(b.points, points);
  EXPECT_EQ(b.cells32, cells);
  std::memset(b.points, 1, m.points.size() * sizeof(float));
  std::memset(b.normals, 2, m.normals.size() * sizeof(float));
  std::memset(b.cells32, 3, m.cells.size() * sizeof(std::int32_t));
  const long faults = thread_minor_faults() - before;
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
  EXPECT_EQ(faults, 0);
#else
  (void)faults;
#endif
  EXPECT_EQ(m.cells[m.cells.size() - 1], 0x03030303);
}

TEST(TriangleMesh, ReserveOfWhatFitsKeepsTheBlocks) {
  fleet::triangle_mesh m;
  m.allocate(surface(600000));
  const float* points = m.points.data();
  m.reserve(surface(300000));
  EXPECT_EQ(m.points.data(), points);
  EXPECT_EQ(m.missing_bytes(surface(600000)), 0u);
}

TEST(TriangleMesh, ReserveCallsItsPauseBeforeEachHalfMebibyteOfPages) {
  // The grower thread of a frame-budget session waits in the pause while a request runs, so
  // the pause must come often: before the first page of each buffer and every 512 KiB after.
  fleet::triangle_mesh m;
  const fleet::mesh_layout l = surface(600000);  // points and normals 3.6 MB each, ids 7.2 MB
  int pauses = 0;
  m.reserve(l, [&] { ++pauses; });
  EXPECT_EQ(m.missing_bytes(l), 0u);
  const auto chunks = [](std::size_t bytes) { return int((bytes + (512 << 10) - 1) / (512 << 10)); };
  const int expected = chunks(300000 * 12) * 2 + chunks(600000 * 12);
  EXPECT_EQ(pauses, expected);
  // What the pause throws leaves the reserve, and the mesh empty.
  fleet::triangle_mesh n;
  int left = 3;
  EXPECT_THROW(n.reserve(l, [&] {
                 if (--left == 0) throw std::runtime_error("stop");
               }),
               std::runtime_error);
  EXPECT_EQ(n.points.size(), 0u);
  EXPECT_EQ(n.point_count(), 0);
}
