// The SMP dispatcher: run-time backend and thread-count selection (API, scoped override,
// environment), nesting, and exception transport. The backends live one per file beside it.
#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "backends.h"

namespace fleet::smp {
namespace {

constexpr int kUnset = -1;
constexpr int kMaxThreads = 1024;

std::atomic<int> g_backend{kUnset};
std::atomic<int> g_threads{0};  // 0: default
thread_local int t_backend = kUnset;
thread_local int t_threads = 0;
thread_local bool t_in_parallel = false;

std::string available_list() {
  std::string s;
  for (backend b : available_backends()) {
    if (!s.empty()) s += ", ";
    s += backend_name(b);
  }
  return s;
}

backend best_backend() {
#if FLEET_HAVE_TBB
  return backend::tbb;
#elif FLEET_HAVE_OPENMP
  return backend::openmp;
#else
  return backend::sequential;
#endif
}

int default_threads() {
  static const int value = [] {
    if (const char* env = std::getenv("FLEET_NUM_THREADS"); env && *env) {
      char* end = nullptr;
      const long n = std::strtol(env, &end, 10);
      if (end && *end == '\0' && n > 0) return static_cast<int>(std::min<long>(n, kMaxThreads));
    }
    const unsigned hw = std::thread::hardware_concurrency();
    return hw > 0 ? static_cast<int>(hw) : 1;
  }();
  return value;
}

void require_available(backend b) {
  if (!backend_available(b))
    throw std::invalid_argument(std::string("fleet: SMP backend '") + backend_name(b) +
                                "' is not compiled into this build; available: " +
                                available_list());
}

backend global_backend() {
  int v = g_backend.load(std::memory_order_acquire);
  if (v != kUnset) return static_cast<backend>(v);
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  v = g_backend.load(std::memory_order_acquire);
  if (v != kUnset) return static_cast<backend>(v);
  backend b = best_backend();
  if (const char* env = std::getenv("FLEET_BACKEND"); env && *env) b = parse_backend(env);
  g_backend.store(static_cast<int>(b), std::memory_order_release);
  return b;
}

}  // namespace

const char* backend_name(backend b) noexcept {
  switch (b) {
    case backend::sequential: return "sequential";
    case backend::openmp: return "openmp";
    case backend::tbb: return "tbb";
  }
  return "unknown";
}

bool backend_available(backend b) noexcept {
  switch (b) {
    case backend::sequential: return true;
    case backend::openmp: return FLEET_HAVE_OPENMP != 0;
    case backend::tbb: return FLEET_HAVE_TBB != 0;
  }
  return false;
}

std::vector<backend> available_backends() {
  std::vector<backend> out;
  for (backend b : {backend::sequential, backend::openmp, backend::tbb})
    if (backend_available(b)) out.push_back(b);
  return out;
}

backend parse_backend(std::string_view name) {
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (backend b : {backend::sequential, backend::openmp, backend::tbb}) {
    if (lower == backend_name(b)) {
      require_available(b);
      return b;
    }
  }
  throw std::invalid_argument("fleet: unknown SMP backend '" + std::string(name) +
                              "'; available: " + available_list());
}

backend current_backend() {
  if (t_backend != kUnset) return static_cast<backend>(t_backend);
  return global_backend();
}

void set_backend(backend b) {
  require_available(b);
  g_backend.store(static_cast<int>(b), std::memory_order_release);
}

void set_backend(std::string_view name) { set_backend(parse_backend(name)); }

void set_num_threads(int n) {
  if (n < 0) throw std::invalid_argument("fleet: thread count must be >= 0 (0 = default)");
  g_threads.store(std::min(n, kMaxThreads), std::memory_order_relaxed);
}

int configured_threads() {
  if (t_threads > 0) return t_threads;
  const int g = g_threads.load(std::memory_order_relaxed);
  return g > 0 ? g : default_threads();
}

int max_threads() {
  if (t_in_parallel || current_backend() == backend::sequential) return 1;
  return configured_threads();
}

bool in_parallel() noexcept { return t_in_parallel; }

void warm_up() noexcept {
  try {
    if (t_in_parallel) return;
#if FLEET_HAVE_TBB
    if (current_backend() == backend::tbb && configured_threads() > 1)
      detail::warm_up_tbb(configured_threads());
#endif
  } catch (...) {  // an unknown $FLEET_BACKEND: the next parallel call reports it
  }
}

scoped_backend::scoped_backend(backend b, int threads) : prev_backend_(t_backend), prev_threads_(t_threads) {
  require_available(b);
  if (threads < 0) throw std::invalid_argument("fleet: thread count must be >= 0 (0 = keep)");
  t_backend = static_cast<int>(b);
  if (threads > 0) t_threads = std::min(threads, kMaxThreads);
}

scoped_backend::scoped_backend(std::string_view name, int threads)
    : scoped_backend(parse_backend(name), threads) {}

scoped_backend::~scoped_backend() {
  t_backend = prev_backend_;
  t_threads = prev_threads_;
}

namespace detail {

// ThreadSanitizer support. libgomp and libtbb are not built with TSan, so it cannot see how they
// hand a call's bodies to their threads (the fork) and hand control back (the join); it would
// report every access a body makes to the caller's data as a race. The dispatcher states both
// edges itself: the caller releases the fork token before dispatching and acquires the join token
// afterwards; each body acquires the fork token first and releases the join token last. Bodies
// never acquire what other bodies release, so a race between two bodies is still reported. The
// backend glue (openmp.cpp, tbb.cpp) is compiled without TSan, like the runtimes it calls (see
// src/CMakeLists.txt). All of this compiles to nothing without TSan.
#if defined(__SANITIZE_THREAD__)
extern "C" void __tsan_acquire(void* addr);
extern "C" void __tsan_release(void* addr);
namespace {
char tsan_fork_token;
char tsan_join_token;
}  // namespace
#define FLEET_TSAN_ACQUIRE(token) __tsan_acquire(&(token))
#define FLEET_TSAN_RELEASE(token) __tsan_release(&(token))
#else
#define FLEET_TSAN_ACQUIRE(token) ((void)0)
#define FLEET_TSAN_RELEASE(token) ((void)0)
#endif

void run_body(const job& j, std::int64_t b, std::int64_t e) noexcept {
  FLEET_TSAN_ACQUIRE(tsan_fork_token);
  const bool outer = t_in_parallel;
  t_in_parallel = true;
  try {
    j.fn(j.ctx, b, e);
  } catch (...) {
    j.failure->capture();
  }
  t_in_parallel = outer;
  FLEET_TSAN_RELEASE(tsan_join_token);
}

std::int64_t task_size(const job& j) noexcept {
  const std::int64_t n = j.end - j.begin;
  const std::int64_t per_thread_tasks = 16;
  const std::int64_t spread = (n + j.threads * per_thread_tasks - 1) / (j.threads * per_thread_tasks);
  return std::max(j.grain, spread);
}

std::int64_t chunk_count(std::int64_t n, std::int64_t grain) noexcept {
  if (n <= 0) return 0;
  grain = std::max<std::int64_t>(grain, 1);
  // At most 4096 chunks: enough parallel slack for any thread count we run on, and a bounded
  // serial combine step.
  return std::clamp<std::int64_t>(n / grain, 1, 4096);
}

void dispatch_for(std::int64_t begin, std::int64_t end, std::int64_t grain, range_fn fn,
                  void* ctx) {
  if (end <= begin) return;
  grain = std::max<std::int64_t>(grain, 1);
  // Nested or small: inline, and exceptions propagate directly.
  if (t_in_parallel || end - begin <= grain) {
    fn(ctx, begin, end);
    return;
  }
  const backend b = current_backend();
  const int threads = configured_threads();
  failure_slot failure;
  const job j{begin, end, grain, fn, ctx, threads, &failure};
  FLEET_TSAN_RELEASE(tsan_fork_token);
  if (b == backend::sequential || threads == 1) {
    run_sequential(j);
  }
#if FLEET_HAVE_OPENMP
  else if (b == backend::openmp) {
    run_openmp(j);
  }
#endif
#if FLEET_HAVE_TBB
  else if (b == backend::tbb) {
    run_tbb(j);
  }
#endif
  else {
    run_sequential(j);
  }
  FLEET_TSAN_ACQUIRE(tsan_join_token);
  failure.rethrow_if_failed();
}

}  // namespace detail
}  // namespace fleet::smp
