// Conformance suite for fleet::smp. One body of tests, run on every backend compiled into this
// build and at 1, 2 and 4 threads (4 is more threads than the 2-core CI machine has, on purpose).
// The references are independent: plain serial loops, and for floating point the sequential
// backend, since the header promises bitwise-identical reductions and scans everywhere.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <type_traits>
#include <functional>
#include <mutex>
#include <optional>
#include <ostream>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <tuple>
#include <vector>

#include "fleet/smp.h"

#if !defined(FLEET_HAVE_OPENMP) || !defined(FLEET_HAVE_TBB) || !defined(FLEET_SMP_ENV_PROBE)
#error "tests/smp/CMakeLists.txt must define FLEET_HAVE_OPENMP, FLEET_HAVE_TBB, FLEET_SMP_ENV_PROBE"
#endif
#if FLEET_HAVE_OPENMP
#include <omp.h>
#endif
#if FLEET_HAVE_TBB
#include <tbb/task_arena.h>
#endif

namespace fleet::smp {

// Lets GoogleTest print a parameter as "(tbb, 2)" rather than as raw bytes.
void PrintTo(backend b, std::ostream* os) { *os << backend_name(b); }

namespace {

using std::int64_t;

// ---------------------------------------------------------------------------------------------
// Helpers

// A deterministic sequence of doubles whose magnitudes span 16 decades, so that a floating-point
// sum depends on the order of its additions: a reduction that split or combined differently on
// another backend would give different bits.
std::vector<double> order_sensitive_doubles(int64_t n) {
  std::vector<double> v(static_cast<std::size_t>(n));
  std::uint64_t state = 0x9e3779b97f4a7c15ull;
  for (auto& x : v) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    const double unit = static_cast<double>(state >> 11) * 0x1.0p-53;  // [0, 1)
    const int decade = static_cast<int>((state >> 3) % 17) - 8;        // 1e-8 .. 1e8
    x = (unit - 0.5) * std::pow(10.0, decade);
  }
  return v;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// A spin-wait with a deadline, shared by all bodies of one call: each body registers its thread
// and waits (up to the deadline) until `want` distinct threads have shown up. If the deadline
// passes once, nobody waits any more, so a failing run costs one timeout, not one per body.
class thread_census {
public:
  explicit thread_census(std::size_t want, std::chrono::seconds timeout = std::chrono::seconds(10))
      : want_(want), deadline_(std::chrono::steady_clock::now() + timeout) {}

  void arrive() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ids_.insert(std::this_thread::get_id());
      if (ids_.size() >= want_) done_.store(true, std::memory_order_relaxed);
    }
    while (!done_.load(std::memory_order_relaxed)) {
      if (std::chrono::steady_clock::now() > deadline_) {
        done_.store(true, std::memory_order_relaxed);
        break;
      }
      std::this_thread::yield();
    }
  }

  std::set<std::thread::id> ids() {
    std::lock_guard<std::mutex> lock(mutex_);
    return ids_;
  }

private:
  std::size_t want_;
  std::chrono::steady_clock::time_point deadline_;
  std::mutex mutex_;
  std::set<std::thread::id> ids_;
  std::atomic<bool> done_{false};
};

struct custom_failure {
  int code;
};

// ---------------------------------------------------------------------------------------------
// The parameterized suite: (backend, threads)

using smp_param = std::tuple<fleet::smp::backend, int>;

class SmpConformance : public ::testing::TestWithParam<smp_param> {
protected:
  void SetUp() override { scope_.emplace(backend_param(), threads()); }
  void TearDown() override { scope_.reset(); }

  fleet::smp::backend backend_param() const { return std::get<0>(GetParam()); }
  int threads() const { return std::get<1>(GetParam()); }
  // True when a call with enough work really goes to a multi-threaded runtime.
  bool runs_parallel() const { return backend_param() != fleet::smp::backend::sequential && threads() >= 2; }

  // Calls parallel_for over [begin, end) and checks that the sub-ranges are well-formed and cover
  // every index exactly once.
  void expect_visits_once(int64_t begin, int64_t end, int64_t grain) {
    SCOPED_TRACE(::testing::Message() << "range [" << begin << ", " << end << ") grain " << grain);
    const int64_t n = std::max<int64_t>(end - begin, 0);
    const int64_t g = std::max<int64_t>(grain, 1);
    std::vector<std::atomic<int>> hits(static_cast<std::size_t>(n));
    std::atomic<int64_t> calls{0}, short_calls{0}, malformed{0}, off_thread{0};
    const auto caller = std::this_thread::get_id();
    parallel_for(begin, end, grain, [&](int64_t b, int64_t e) {
      calls.fetch_add(1, std::memory_order_relaxed);
      if (std::this_thread::get_id() != caller) off_thread.fetch_add(1, std::memory_order_relaxed);
      if (b < begin || e > end || e <= b) {
        malformed.fetch_add(1, std::memory_order_relaxed);
        return;
      }
      if (e - b < g) short_calls.fetch_add(1, std::memory_order_relaxed);
      for (int64_t i = b; i < e; ++i)
        hits[static_cast<std::size_t>(i - begin)].fetch_add(1, std::memory_order_relaxed);
    });
    EXPECT_EQ(malformed.load(), 0) << "a body got an empty or out-of-range sub-range";
    int64_t wrong = 0, first_wrong = -1;
    for (int64_t i = 0; i < n; ++i) {
      if (hits[static_cast<std::size_t>(i)].load() != 1) {
        if (wrong++ == 0) first_wrong = i;
      }
    }
    EXPECT_EQ(wrong, 0) << "first index not visited exactly once: " << begin + first_wrong
                        << " (visited " << hits[static_cast<std::size_t>(first_wrong)].load()
                        << " times)";
    EXPECT_LE(short_calls.load(), 1) << "only the last sub-range may be shorter than the grain";
    if (n == 0) {
      EXPECT_EQ(calls.load(), 0) << "an empty range must not call the body";
    }
    if (n > 0 && n <= g) {
      EXPECT_EQ(calls.load(), 1) << "a range of at most grain items runs as one body";
      EXPECT_EQ(off_thread.load(), 0) << "a range of at most grain items runs on the caller";
    }
    if (!runs_parallel()) {
      EXPECT_EQ(off_thread.load(), 0) << "ran off the calling thread";
    }
  }

private:
  std::optional<scoped_backend> scope_;
};

TEST_P(SmpConformance, ScopeSelectsBackendAndThreads) {
  EXPECT_EQ(current_backend(), backend_param());
  EXPECT_EQ(configured_threads(), threads());
  EXPECT_EQ(max_threads(), backend_param() == fleet::smp::backend::sequential ? 1 : threads());
  EXPECT_FALSE(in_parallel());
}

TEST_P(SmpConformance, VisitsEveryIndexExactlyOnce) {
  // Empty, reversed, one element, grain larger than the range, range not divisible by the grain,
  // grains below 1 (taken as 1), negative bounds, and enough items for many tasks.
  const int64_t grains[] = {-3, 0, 1, 2, 3, 7, 64, 1000, 4096, 1 << 20};
  const std::pair<int64_t, int64_t> ranges[] = {
      {0, 0},  {5, 5},  {10, 3},      {0, 1},       {41, 42},        {0, 2},      {0, 63},
      {0, 64}, {0, 65}, {-500, 1237}, {17, 10'017}, {-1'000'003, 0}, {0, 250'007}};
  for (int64_t grain : grains)
    for (auto [b, e] : ranges) expect_visits_once(b, e, grain);
}

// warm_up() starts the backend's workers without waiting; called again, from inside a parallel
// body, or right before a call, it changes nothing that the calls do.
TEST_P(SmpConformance, WarmUpLeavesCallsAsTheyWere) {
  for (int i = 0; i < 3; ++i) fleet::smp::warm_up();
  expect_visits_once(0, 250'007, 1);
  std::atomic<int64_t> inner{0};
  parallel_for(0, 64, 1, [&](int64_t b, int64_t e) {
    fleet::smp::warm_up();
    inner += e - b;
  });
  EXPECT_EQ(inner.load(), 64);
  EXPECT_EQ(current_backend(), backend_param());
  EXPECT_EQ(configured_threads(), threads());
  fleet::smp::warm_up();
  expect_visits_once(-500, 1237, 7);
}

TEST_P(SmpConformance, SmallRangeRunsInlineOnCaller) {
  const auto caller = std::this_thread::get_id();
  int calls = 0;  // a plain int: the body must run on this thread
  bool on_caller = true;
  parallel_for(100, 200, 100, [&](int64_t b, int64_t e) {
    ++calls;
    on_caller = on_caller && std::this_thread::get_id() == caller;
    EXPECT_EQ(b, 100);
    EXPECT_EQ(e, 200);
  });
  EXPECT_EQ(calls, 1);
  EXPECT_TRUE(on_caller);
}

TEST_P(SmpConformance, ReduceIntsMatchesSerial) {
  auto f = [](int64_t i) { return (i * 7919) % 1009 - 300; };
  for (int64_t grain : {int64_t{1}, int64_t{5}, int64_t{1024}, int64_t{1} << 30}) {
    for (auto [begin, end] : {std::pair<int64_t, int64_t>{0, 0},
                              {3, 4},
                              {0, 1000},
                              {-77'777, 123'457},
                              {0, 1'000'003}}) {
      int64_t expect = 0;
      for (int64_t i = begin; i < end; ++i) expect += f(i);
      const int64_t got = parallel_reduce(
          begin, end, grain, int64_t{0},
          [&](int64_t b, int64_t e, int64_t acc) {
            for (int64_t i = b; i < e; ++i) acc += f(i);
            return acc;
          },
          std::plus<>{});
      EXPECT_EQ(got, expect) << "[" << begin << ", " << end << ") grain " << grain;
    }
  }
}

TEST_P(SmpConformance, ReduceEmptyRangeReturnsIdentity) {
  int body_calls = 0;
  auto body = [&](int64_t, int64_t, int x) {
    ++body_calls;
    return x;
  };
  EXPECT_EQ(parallel_reduce(7, 7, 1, 42, body, std::plus<>{}), 42);
  EXPECT_EQ(parallel_reduce(9, 2, 1, -5, body, std::plus<>{}), -5);
  EXPECT_EQ(body_calls, 0);
}

TEST_P(SmpConformance, ReduceCombinesChunksInIndexOrder) {
  // A non-commutative combine: concatenating adjacent intervals only works left to right.
  struct interval {
    int64_t b = -1, e = -1;
    bool ok = true;
  };
  for (int64_t grain : {int64_t{1}, int64_t{3}, int64_t{100}}) {
    const interval r = parallel_reduce(
        -10, 100'000, grain, interval{},
        [](int64_t b, int64_t e, interval) {
          return interval{b, e, e > b};
        },
        [](interval acc, interval next) {
          if (acc.b == -1 && acc.e == -1) return next;
          return interval{acc.b, next.e, acc.ok && next.ok && acc.e == next.b};
        });
    EXPECT_TRUE(r.ok) << "grain " << grain;
    EXPECT_EQ(r.b, -10);
    EXPECT_EQ(r.e, 100'000);
  }
}

TEST_P(SmpConformance, ReduceDoublesBitwiseIdenticalToSequential) {
  const std::vector<double> v = order_sensitive_doubles(300'007);
  const double* p = v.data();
  auto sum = [&](int64_t begin, int64_t end, int64_t grain) {
    return parallel_reduce(
        begin, end, grain, 0.0,
        [p](int64_t b, int64_t e, double acc) {
          for (int64_t i = b; i < e; ++i) acc += p[i];
          return acc;
        },
        std::plus<>{});
  };
  for (int64_t grain : {int64_t{1}, int64_t{77}, int64_t{4096}, int64_t{1} << 20}) {
    for (auto [begin, end] : {std::pair<int64_t, int64_t>{0, 300'007}, {13, 200'000}, {5, 6}}) {
      const double got = sum(begin, end, grain);
      double expect = 0.0;
      {
        scoped_backend serial(fleet::smp::backend::sequential, 1);
        expect = sum(begin, end, grain);
      }
      EXPECT_TRUE(same_bits(got, expect))
          << "[" << begin << ", " << end << ") grain " << grain << ": " << std::hexfloat << got
          << " vs sequential " << expect;
      double plain = 0.0;
      for (int64_t i = begin; i < end; ++i) plain += p[i];
      EXPECT_NEAR(got, plain, 1e-6 * (1.0 + std::fabs(plain)));
    }
  }
}

template <class T>
void expect_scan_matches_serial(int64_t n, int64_t grain, T (*value)(int64_t)) {
  SCOPED_TRACE(::testing::Message() << "n " << n << " grain " << grain);
  std::vector<T> data(static_cast<std::size_t>(n));
  for (int64_t i = 0; i < n; ++i) data[static_cast<std::size_t>(i)] = value(i);
  std::vector<T> expect(data.size());
  T run{};
  for (std::size_t i = 0; i < data.size(); ++i) {
    expect[i] = run;
    run += data[i];
  }
  const T total = exclusive_scan(data.data(), n, grain);
  EXPECT_EQ(total, run);
  EXPECT_EQ(data, expect);
}

TEST_P(SmpConformance, ExclusiveScanIntsMatchesSerial) {
  for (int64_t n : {int64_t{0}, int64_t{1}, int64_t{2}, int64_t{3}, int64_t{17}, int64_t{1000},
                    int64_t{65'537}, (int64_t{1} << 20) + 3}) {
    for (int64_t grain : {int64_t{1}, int64_t{7}, int64_t{16'384}, int64_t{1} << 30}) {
      expect_scan_matches_serial<int64_t>(n, grain,
                                          [](int64_t i) { return (i * 31) % 1000 - 400; });
      expect_scan_matches_serial<int>(n, grain, [](int64_t i) { return static_cast<int>(i % 5); });
    }
  }
}

TEST_P(SmpConformance, ExclusiveScanDefaultGrainAndEmpty) {
  std::vector<std::int64_t> data(100'000, 3);
  EXPECT_EQ(exclusive_scan(data.data(), static_cast<int64_t>(data.size())), 300'000);
  EXPECT_EQ(data.front(), 0);
  EXPECT_EQ(data.back(), 299'997);
  EXPECT_EQ(exclusive_scan(static_cast<int*>(nullptr), 0), 0) << "n = 0 must not touch data";
  EXPECT_EQ(exclusive_scan(static_cast<int*>(nullptr), -4), 0) << "n < 0 must not touch data";
}

TEST_P(SmpConformance, ExclusiveScanDoublesBitwiseIdenticalToSequential) {
  const std::vector<double> input = order_sensitive_doubles(250'001);
  for (int64_t grain : {int64_t{1}, int64_t{100}, int64_t{16'384}}) {
    std::vector<double> got = input, expect = input;
    const double got_total = exclusive_scan(got.data(), static_cast<int64_t>(got.size()), grain);
    double expect_total = 0.0;
    {
      scoped_backend serial(fleet::smp::backend::sequential, 1);
      expect_total = exclusive_scan(expect.data(), static_cast<int64_t>(expect.size()), grain);
    }
    EXPECT_TRUE(same_bits(got_total, expect_total)) << "grain " << grain;
    EXPECT_EQ(std::memcmp(got.data(), expect.data(), got.size() * sizeof(double)), 0)
        << "grain " << grain << ": prefix sums differ from the sequential backend's";
  }
}

TEST_P(SmpConformance, RangeLongerThan2To31) {
  constexpr int64_t kEnd = (int64_t{1} << 32) + 7;
  for (int64_t grain : {int64_t{1}, int64_t{1} << 26, int64_t{1} << 33}) {
    SCOPED_TRACE(::testing::Message() << "grain " << grain);
    std::atomic<int64_t> covered{0}, calls{0}, malformed{0};
    parallel_for(0, kEnd, grain, [&](int64_t b, int64_t e) {
      if (b < 0 || e > kEnd || e <= b) malformed.fetch_add(1, std::memory_order_relaxed);
      covered.fetch_add(e - b, std::memory_order_relaxed);
      calls.fetch_add(1, std::memory_order_relaxed);
    });
    EXPECT_EQ(malformed.load(), 0);
    EXPECT_EQ(covered.load(), kEnd);
    // Grain 1 over 2^32 items must not become 2^32 tasks.
    EXPECT_LE(calls.load(), int64_t{1} << 16);

    const int64_t reduced = parallel_reduce(
        0, kEnd, grain, int64_t{0}, [](int64_t b, int64_t e, int64_t acc) { return acc + (e - b); },
        std::plus<>{});
    EXPECT_EQ(reduced, kEnd);
  }
  // Negative bounds far from zero, and a range so long that n * chunk overflows 64 bits.
  const int64_t lo = -(int64_t{1} << 32) - 3, hi = int64_t{1} << 33;
  EXPECT_EQ(parallel_reduce(
                lo, hi, 1 << 20, int64_t{0},
                [](int64_t b, int64_t e, int64_t acc) { return acc + (e - b); }, std::plus<>{}),
            hi - lo);
  constexpr int64_t kHuge = int64_t{1} << 62;
  EXPECT_EQ(parallel_reduce(
                0, kHuge, 1, int64_t{0},
                [](int64_t b, int64_t e, int64_t acc) { return acc + (e - b); }, std::plus<>{}),
            kHuge);
}

TEST_P(SmpConformance, NestedCallsRunInlineOnTheSameThread) {
  EXPECT_FALSE(in_parallel());
  std::atomic<int> outer_calls{0}, failures{0};
  parallel_for(0, 64, 1, [&](int64_t, int64_t) {
    outer_calls.fetch_add(1, std::memory_order_relaxed);
    const auto self = std::this_thread::get_id();
    bool ok = in_parallel() && max_threads() == 1;
    int inner_calls = 0;  // plain int: nested bodies run inline on this thread
    parallel_for(0, 1000, 1, [&](int64_t b, int64_t e) {
      ++inner_calls;
      ok = ok && std::this_thread::get_id() == self && in_parallel() && b == 0 && e == 1000;
    });
    ok = ok && inner_calls == 1;
    const int64_t s = parallel_reduce(
        0, 1000, 1, int64_t{0},
        [&](int64_t b, int64_t e, int64_t acc) {
          ok = ok && std::this_thread::get_id() == self;
          for (int64_t i = b; i < e; ++i) acc += i;
          return acc;
        },
        std::plus<>{});
    ok = ok && s == 499'500;
    std::vector<int> buf(5000, 1);
    ok = ok && exclusive_scan(buf.data(), 5000, 7) == 5000 && buf[4999] == 4999;
    ok = ok && in_parallel();
    if (!ok) failures.fetch_add(1, std::memory_order_relaxed);
  });
  EXPECT_GE(outer_calls.load(), 1);
  EXPECT_EQ(failures.load(), 0);
  EXPECT_FALSE(in_parallel()) << "in_parallel() must be reset when the call returns";
}

TEST_P(SmpConformance, RuntimeErrorReachesCaller) {
  try {
    parallel_for(0, 100'000, 16, [](int64_t b, int64_t e) {
      if (b <= 4242 && 4242 < e) throw std::runtime_error("bad item 4242");
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "bad item 4242");
  }
  EXPECT_FALSE(in_parallel());
}

TEST_P(SmpConformance, CustomExceptionTypeReachesCaller) {
  try {
    parallel_for(0, 100'000, 16, [](int64_t, int64_t e) {
      if (e > 50'000) throw custom_failure{42};
    });
    FAIL() << "no exception";
  } catch (const custom_failure& f) {
    EXPECT_EQ(f.code, 42);
  }
}

TEST_P(SmpConformance, ExceptionFromEveryBodyGivesOne) {
  EXPECT_THROW(parallel_for(0, 100'000, 1,
                            [](int64_t, int64_t) { throw std::logic_error("every body fails"); }),
               std::logic_error);
  // The small, inline path too.
  EXPECT_THROW(parallel_for(0, 5, 10, [](int64_t, int64_t) { throw custom_failure{1}; }),
               custom_failure);
}

TEST_P(SmpConformance, ExceptionInReduceAndNestedBody) {
  EXPECT_THROW(parallel_reduce(
                   0, 100'000, 10, 0,
                   [](int64_t b, int64_t, int acc) {
                     if (b > 90'000) throw std::out_of_range("reduce body");
                     return acc;
                   },
                   std::plus<>{}),
               std::out_of_range);
  EXPECT_THROW(parallel_for(0, 1000, 1,
                            [](int64_t, int64_t) {
                              parallel_for(0, 10, 1, [](int64_t b, int64_t) {
                                if (b == 0) throw custom_failure{7};
                              });
                            }),
               custom_failure);
}

TEST_P(SmpConformance, UsableAfterException) {
  EXPECT_THROW(parallel_for(0, 10'000, 1, [](int64_t, int64_t) { throw custom_failure{0}; }),
               custom_failure);
  std::atomic<int64_t> covered{0};
  parallel_for(0, 10'000, 1, [&](int64_t b, int64_t e) { covered.fetch_add(e - b); });
  EXPECT_EQ(covered.load(), 10'000);
  EXPECT_FALSE(in_parallel());
}

TEST_P(SmpConformance, HonoursThreadCount) {
  // Each body waits (briefly) until a second thread has joined, so on a parallel backend both
  // threads take part even when one alone could finish the work.
  thread_census census(runs_parallel() ? 2 : 1);
  parallel_for(0, 1 << 16, 1, [&](int64_t, int64_t) { census.arrive(); });
  const auto ids = census.ids();
  EXPECT_GE(ids.size(), 1u);
  EXPECT_LE(ids.size(), static_cast<std::size_t>(threads()))
      << "more distinct threads ran bodies than were asked for";
  if (!runs_parallel()) {
    EXPECT_EQ(ids, std::set<std::thread::id>{std::this_thread::get_id()})
        << "a sequential run must stay on the calling thread";
  } else {
    EXPECT_GE(ids.size(), 2u) << backend_name(backend_param()) << " at " << threads()
                              << " threads ran every body on one thread";
  }
}

TEST_P(SmpConformance, RunsOnItsOwnRuntime) {
  // Proves that the openmp and tbb backends really hand the work to libgomp and oneTBB (and with
  // the requested team size), rather than quietly running it on the caller.
  const backend b = backend_param();
  const int n = threads();
  std::atomic<int> wrong{0};
  parallel_for(0, 10'000, 1, [&](int64_t, int64_t) {
    bool ok = true;
#if FLEET_HAVE_OPENMP
    if (b == fleet::smp::backend::openmp && n >= 2)
      ok = ok && omp_in_parallel() && omp_get_num_threads() == n;
    else
      ok = ok && !omp_in_parallel();
#endif
#if FLEET_HAVE_TBB
    if (b == fleet::smp::backend::tbb && n >= 2) ok = ok && tbb::this_task_arena::max_concurrency() == n;
#endif
    if (!ok) wrong.fetch_add(1, std::memory_order_relaxed);
  });
  EXPECT_EQ(wrong.load(), 0);
}

std::string param_name(const ::testing::TestParamInfo<smp_param>& info) {
  return std::string(backend_name(std::get<0>(info.param))) + "_" +
         std::to_string(std::get<1>(info.param)) + "threads";
}

INSTANTIATE_TEST_SUITE_P(AllBackends, SmpConformance,
                         ::testing::Combine(::testing::ValuesIn(available_backends()),
                                            ::testing::Values(1, 2, 4)),
                         param_name);

// ---------------------------------------------------------------------------------------------
// Build configuration

TEST(SmpBuild, CompiledBackendsMatchCMake) {
  EXPECT_TRUE(backend_available(fleet::smp::backend::sequential));
  EXPECT_EQ(backend_available(fleet::smp::backend::openmp), FLEET_HAVE_OPENMP == 1)
      << "CMake set FLEET_HAVE_OPENMP=" << FLEET_HAVE_OPENMP
      << " but the library disagrees: the openmp backend was not compiled in as configured";
  EXPECT_EQ(backend_available(fleet::smp::backend::tbb), FLEET_HAVE_TBB == 1)
      << "CMake set FLEET_HAVE_TBB=" << FLEET_HAVE_TBB
      << " but the library disagrees: the tbb backend was not compiled in as configured";
  std::vector<backend> expect{fleet::smp::backend::sequential};
  if (FLEET_HAVE_OPENMP) expect.push_back(fleet::smp::backend::openmp);
  if (FLEET_HAVE_TBB) expect.push_back(fleet::smp::backend::tbb);
  EXPECT_EQ(available_backends(), expect);
}

// ---------------------------------------------------------------------------------------------
// fleet::smp::backend selection API (process-wide state is restored by each test)

class SmpSelection : public ::testing::Test {
protected:
  void SetUp() override { saved_ = current_backend(); }
  void TearDown() override {
    set_backend(saved_);
    set_num_threads(0);
  }
  fleet::smp::backend saved_ = fleet::smp::backend::sequential;
};

TEST_F(SmpSelection, BackendNames) {
  EXPECT_STREQ(backend_name(fleet::smp::backend::sequential), "sequential");
  EXPECT_STREQ(backend_name(fleet::smp::backend::openmp), "openmp");
  EXPECT_STREQ(backend_name(fleet::smp::backend::tbb), "tbb");
}

TEST_F(SmpSelection, DefaultIsBestCompiledBackend) {
  const char* env = std::getenv("FLEET_BACKEND");
  if (env && *env) GTEST_SKIP() << "FLEET_BACKEND is set in this environment";
  const backend best = FLEET_HAVE_TBB      ? fleet::smp::backend::tbb
                       : FLEET_HAVE_OPENMP ? fleet::smp::backend::openmp
                                           : fleet::smp::backend::sequential;
  EXPECT_EQ(current_backend(), best);
}

TEST_F(SmpSelection, ParseAcceptsCompiledNamesCaseInsensitively) {
  for (backend b : available_backends()) {
    std::string name = backend_name(b);
    EXPECT_EQ(parse_backend(name), b);
    std::string upper = name;
    for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    EXPECT_EQ(parse_backend(upper), b) << upper;
    name[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(name[0])));
    EXPECT_EQ(parse_backend(name), b) << name;
  }
}

TEST_F(SmpSelection, ParseRejectsUnknownNamesListingAvailable) {
  for (const char* bad :
       {"", "seq", "omp", "stdthread", "STDThread", "tbb ", " openmp", "cuda", "sequential2"}) {
    SCOPED_TRACE(::testing::Message() << "name '" << bad << "'");
    try {
      (void)parse_backend(bad);
      ADD_FAILURE() << "accepted";
    } catch (const std::invalid_argument& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(std::string("'") + bad + "'"), std::string::npos) << msg;
      for (backend b : available_backends())
        EXPECT_NE(msg.find(backend_name(b)), std::string::npos)
            << "message does not list " << backend_name(b) << ": " << msg;
    }
  }
}

TEST_F(SmpSelection, BackendsNotCompiledInAreRejected) {
  bool any = false;
  for (backend b : {fleet::smp::backend::openmp, fleet::smp::backend::tbb}) {
    if (backend_available(b)) continue;
    any = true;
    EXPECT_THROW(parse_backend(backend_name(b)), std::invalid_argument);
    EXPECT_THROW(set_backend(b), std::invalid_argument);
    EXPECT_THROW(scoped_backend s(b), std::invalid_argument);
  }
  if (!any) GTEST_SKIP() << "every backend is compiled into this build";
}

TEST_F(SmpSelection, SetBackendIsProcessWide) {
  for (backend b : available_backends()) {
    set_backend(b);
    EXPECT_EQ(current_backend(), b);
    fleet::smp::backend seen_elsewhere = fleet::smp::backend::sequential;
    std::thread([&] { seen_elsewhere = current_backend(); }).join();
    EXPECT_EQ(seen_elsewhere, b);
    set_backend(std::string_view(backend_name(b)));
    EXPECT_EQ(current_backend(), b);
  }
  const backend before = current_backend();
  EXPECT_THROW(set_backend("no-such-backend"), std::invalid_argument);
  EXPECT_EQ(current_backend(), before) << "a failed set_backend must not change the backend";
}

TEST_F(SmpSelection, ScopedBackendNestsAndRestores) {
  set_backend(fleet::smp::backend::sequential);
  set_num_threads(3);
  const backend last = available_backends().back();
  {
    scoped_backend outer(last, 2);
    EXPECT_EQ(current_backend(), last);
    EXPECT_EQ(configured_threads(), 2);
    {
      scoped_backend inner("SEQUENTIAL");  // 0 threads: keeps 2
      EXPECT_EQ(current_backend(), fleet::smp::backend::sequential);
      EXPECT_EQ(configured_threads(), 2);
      EXPECT_EQ(max_threads(), 1);
    }
    EXPECT_EQ(current_backend(), last);
    EXPECT_EQ(configured_threads(), 2);
    // The override belongs to this thread only.
    fleet::smp::backend other = last;
    int other_threads = 0;
    std::thread([&] {
      other = current_backend();
      other_threads = configured_threads();
    }).join();
    EXPECT_EQ(other, fleet::smp::backend::sequential);
    EXPECT_EQ(other_threads, 3);
  }
  EXPECT_EQ(current_backend(), fleet::smp::backend::sequential);
  EXPECT_EQ(configured_threads(), 3);
}

TEST_F(SmpSelection, ScopedBackendRejectsBadArgumentsWithoutEffect) {
  set_backend(fleet::smp::backend::sequential);
  EXPECT_THROW(scoped_backend s(fleet::smp::backend::sequential, -1), std::invalid_argument);
  EXPECT_THROW(scoped_backend s("bogus"), std::invalid_argument);
  EXPECT_EQ(current_backend(), fleet::smp::backend::sequential);
  {
    scoped_backend big(fleet::smp::backend::sequential, 100'000);
    EXPECT_EQ(configured_threads(), 1024) << "thread counts clamp to 1024";
  }
}

TEST_F(SmpSelection, SetNumThreads) {
  EXPECT_THROW(set_num_threads(-1), std::invalid_argument);
  set_num_threads(0);
  const int def = configured_threads();
  const char* env = std::getenv("FLEET_NUM_THREADS");
  if (!env || !*env) {
    EXPECT_EQ(def, static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  }
  set_num_threads(3);
  EXPECT_EQ(configured_threads(), 3);
  set_backend(available_backends().back());
  EXPECT_EQ(max_threads(), current_backend() == fleet::smp::backend::sequential ? 1 : 3);
  set_backend(fleet::smp::backend::sequential);
  EXPECT_EQ(max_threads(), 1);
  set_num_threads(5000);
  EXPECT_EQ(configured_threads(), 1024);
  set_num_threads(0);
  EXPECT_EQ(configured_threads(), def);
}

// ---------------------------------------------------------------------------------------------
// Environment: FLEET_BACKEND and FLEET_NUM_THREADS, read by a fresh child process

struct probe_result {
  int status = -1;     // exit status, or -1 if it did not exit normally
  std::string output;  // stdout and stderr together
};

// Runs smp_env_probe with FLEET_BACKEND / FLEET_NUM_THREADS removed from its environment, then
// set to @p assignments (a shell fragment such as "FLEET_BACKEND='tbb'").
probe_result run_probe(const std::string& assignments) {
  const std::string cmd = "env -u FLEET_BACKEND -u FLEET_NUM_THREADS " + assignments + " '" +
                          FLEET_SMP_ENV_PROBE + "' 2>&1";
  probe_result r;
  std::FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  char buf[512];
  while (std::fgets(buf, sizeof buf, pipe)) r.output += buf;
  const int st = pclose(pipe);
  r.status = (st != -1 && WIFEXITED(st)) ? WEXITSTATUS(st) : -1;
  return r;
}

std::string expect_line(const char* backend, int threads) {
  return std::string("backend=") + backend + " threads=" + std::to_string(threads) + "\n";
}

const int kHardwareThreads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
const char* kBestName = FLEET_HAVE_TBB ? "tbb" : FLEET_HAVE_OPENMP ? "openmp" : "sequential";

TEST(SmpEnvironment, DefaultsWithoutVariables) {
  const probe_result r = run_probe("");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output, expect_line(kBestName, kHardwareThreads));
}

TEST(SmpEnvironment, EmptyVariablesMeanDefaults) {
  const probe_result r = run_probe("FLEET_BACKEND= FLEET_NUM_THREADS=");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output, expect_line(kBestName, kHardwareThreads));
}

TEST(SmpEnvironment, BackendVariableSelectsEachBackend) {
  for (backend b : available_backends()) {
    const probe_result r = run_probe(std::string("FLEET_BACKEND='") + backend_name(b) + "'");
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(r.output, expect_line(backend_name(b), kHardwareThreads));
  }
  const probe_result mixed = run_probe("FLEET_BACKEND='Sequential'");
  EXPECT_EQ(mixed.output, expect_line("sequential", kHardwareThreads));
}

TEST(SmpEnvironment, NumThreadsVariable) {
  EXPECT_EQ(run_probe("FLEET_NUM_THREADS=3").output, expect_line(kBestName, 3));
  EXPECT_EQ(run_probe("FLEET_NUM_THREADS=1 FLEET_BACKEND=sequential").output,
            expect_line("sequential", 1));
  EXPECT_EQ(run_probe("FLEET_NUM_THREADS=5000").output, expect_line(kBestName, 1024));
  // Not a positive integer: ignored, the default applies.
  for (const char* bad : {"0", "-2", "abc", "3x", "''"}) {
    EXPECT_EQ(run_probe(std::string("FLEET_NUM_THREADS=") + bad).output,
              expect_line(kBestName, kHardwareThreads))
        << "FLEET_NUM_THREADS=" << bad;
  }
}

TEST(SmpEnvironment, InvalidBackendFailsWithMessage) {
  const probe_result r = run_probe("FLEET_BACKEND=bogus");
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("unknown SMP backend 'bogus'"), std::string::npos) << r.output;
  for (backend b : available_backends())
    EXPECT_NE(r.output.find(backend_name(b)), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("backend="), std::string::npos) << "the probe must not have run";
}

// The old name of the backend enum still names the same type for one release: code written
// against it keeps compiling (with a deprecation warning, silenced here) and interoperates.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
TEST(SmpNames, DeprecatedBackendAliasIsTheSameType) {
  static_assert(std::is_same_v<fleet::smp::Backend, fleet::smp::backend>);
  const fleet::smp::Backend old_name = fleet::smp::Backend::sequential;
  scoped_backend scope(old_name, 1);
  EXPECT_EQ(current_backend(), fleet::smp::backend::sequential);
}
#pragma GCC diagnostic pop

}  // namespace
}  // namespace fleet::smp
