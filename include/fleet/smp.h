// Fleet's symmetric multiprocessing layer: a small, oneTBB-shaped API over run-time selectable
// backends (sequential, OpenMP, oneTBB).
//
// The algorithms are not templated on the backend. A call such as parallel_for() wraps its lambda
// in a type-erased trampoline and hands it to the backend selected at run time, the way
// vtkSMPTools does. This header includes neither TBB nor OpenMP: a user who links only
// fleet::core needs neither of them to compile.
//
// Determinism: parallel_for() bodies see sub-ranges whose boundaries depend on the backend and the
// thread count. parallel_reduce() and exclusive_scan() do not: they split the range into chunks
// whose boundaries depend only on the range and the grain, and combine the partial results in
// index order, so their results are bitwise identical on every backend and thread count (also for
// floating-point sums).
//
// Nesting: a parallel call made from inside a parallel body runs inline, sequentially, on the
// calling thread.
//
// Exceptions: an exception thrown by a body stops the remaining work as soon as practical and the
// first exception caught is rethrown on the calling thread, on every backend (never
// std::terminate, including under OpenMP).
#pragma once

#include <cstdint>
#include <exception>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace fleet::smp {

/// The SMP backends Fleet knows. Which of them are compiled in is a build-time choice
/// (FLEET_ENABLE_OPENMP, FLEET_ENABLE_TBB); sequential is always present.
enum class backend { sequential, openmp, tbb };

/// The old name of fleet::smp::backend, kept for one release.
using Backend [[deprecated("use fleet::smp::backend")]] = backend;

/// The backend's lower-case name: "sequential", "openmp" or "tbb".
const char* backend_name(backend b) noexcept;

/// True when backend @p b was compiled into this build.
bool backend_available(backend b) noexcept;

/// The backends compiled into this build, sequential first.
std::vector<backend> available_backends();

/// Parses "sequential", "openmp" or "tbb" (case-insensitive; "seq", "omp" and "stdthread" are not
/// accepted).
/// @throw std::invalid_argument if @p name is unknown or not compiled in; the message lists the
///        available backends.
backend parse_backend(std::string_view name);

/// The backend used by the calling thread's next parallel call: the innermost scoped_backend on
/// this thread if any, else the process-wide setting, which starts as $FLEET_BACKEND when set and
/// valid, else the best compiled-in backend (tbb, then openmp, then sequential).
/// @throw std::invalid_argument on the first call if $FLEET_BACKEND names an unknown backend.
backend current_backend();

/// Sets the process-wide backend. Not to be called while parallel work is running.
/// @throw std::invalid_argument if @p b is not compiled in.
void set_backend(backend b);
/// Same, by name. @throw std::invalid_argument as parse_backend().
void set_backend(std::string_view name);

/// Sets the process-wide thread count; 0 restores the default ($FLEET_NUM_THREADS when set, else
/// the number of hardware threads). Values above 1024 are clamped to 1024.
/// @throw std::invalid_argument if @p n is negative.
void set_num_threads(int n);

/// The number of threads the current backend will use for the calling thread's next parallel
/// call (1 for the sequential backend and inside a parallel body).
int max_threads();

/// The thread count that max_threads() would report on a parallel backend outside any parallel
/// region: the scoped override, else the process-wide setting, else the default.
int configured_threads();

/// True on a thread that is currently running a parallel body.
bool in_parallel() noexcept;

/// Starts, without waiting for them, the worker threads that the calling thread's next parallel
/// call will use (current_backend() at configured_threads()), so that a program that reads its
/// data first finds them running: the first parallel call of a process otherwise waits for
/// them (about 2.7 ms on the project's 2-core VM). oneTBB: a no-op task is queued in the arena
/// of that thread count, which wakes its workers. OpenMP and sequential: nothing (an OpenMP team
/// belongs to the thread that starts it, and starting one blocks). Never throws: an unknown
/// $FLEET_BACKEND is left for the next parallel call to report.
void warm_up() noexcept;

/// RAII override of the backend and, optionally, the thread count for the calling thread.
/// Overrides nest; the destructor restores what was in force before.
class scoped_backend {
public:
  /// @param threads 0 keeps the thread count in force.
  /// @throw std::invalid_argument if @p b is not compiled in or @p threads is negative.
  explicit scoped_backend(backend b, int threads = 0);
  /// @throw std::invalid_argument as parse_backend().
  explicit scoped_backend(std::string_view name, int threads = 0);
  ~scoped_backend();
  scoped_backend(const scoped_backend&) = delete;
  scoped_backend& operator=(const scoped_backend&) = delete;

private:
  int prev_backend_;
  int prev_threads_;
};

namespace detail {
/// Type-erased body: runs the user's functor on [b, e).
using range_fn = void (*)(void* ctx, std::int64_t b, std::int64_t e);
/// Runs fn over [begin, end) split into sub-ranges of at least @p grain (the last may be
/// shorter) on the current backend; rethrows the first exception of any body.
void dispatch_for(std::int64_t begin, std::int64_t end, std::int64_t grain, range_fn fn,
                  void* ctx);
/// The number of chunks parallel_reduce and exclusive_scan use for n items at a given grain:
/// depends on n and grain only.
std::int64_t chunk_count(std::int64_t n, std::int64_t grain) noexcept;
/// The first item of chunk @p c when n items are cut into @p chunks chunks: floor(n * c / chunks),
/// computed so that it cannot overflow for any n (n * c itself would for n > 2^51).
/// @pre 0 < chunks < 2^31, 0 <= c <= chunks, n >= 0.
constexpr std::int64_t chunk_begin(std::int64_t n, std::int64_t chunks, std::int64_t c) noexcept {
  return (n / chunks) * c + (n % chunks) * c / chunks;
}
}  // namespace detail

/// Calls @p f(b, e) on disjoint sub-ranges that together cover [begin, end) exactly once.
/// @param grain the smallest sub-range worth a task (values < 1 are taken as 1). A range of at
///        most @p grain items runs inline on the calling thread.
/// @pre f is safe to call concurrently on disjoint sub-ranges.
/// @throw whatever f throws (the first exception caught), after all started bodies finish.
template <class F>
void parallel_for(std::int64_t begin, std::int64_t end, std::int64_t grain, F&& f) {
  if (end <= begin) return;
  using Fn = std::remove_reference_t<F>;
  detail::dispatch_for(
      begin, end, grain,
      [](void* ctx, std::int64_t b, std::int64_t e) { (*static_cast<Fn*>(ctx))(b, e); },
      const_cast<void*>(static_cast<const void*>(&f)));
}

/// Deterministic parallel reduction. [begin, end) is cut into chunks that depend only on the
/// range length and @p grain; @p body(b, e, identity) returns the partial result of one chunk, and
/// the partials are folded left to right with @p combine, starting from @p identity.
/// @return identity for an empty range.
/// @throw whatever body or combine throws.
template <class T, class Body, class Combine>
T parallel_reduce(std::int64_t begin, std::int64_t end, std::int64_t grain, T identity,
                  Body&& body, Combine&& combine) {
  if (end <= begin) return identity;
  const std::int64_t n = end - begin;
  const std::int64_t chunks = detail::chunk_count(n, grain);
  std::vector<T> partial(static_cast<std::size_t>(chunks), identity);
  parallel_for(0, chunks, 1, [&](std::int64_t cb, std::int64_t ce) {
    for (std::int64_t c = cb; c < ce; ++c) {
      const std::int64_t b = begin + detail::chunk_begin(n, chunks, c);
      const std::int64_t e = begin + detail::chunk_begin(n, chunks, c + 1);
      partial[static_cast<std::size_t>(c)] = body(b, e, identity);
    }
  });
  T acc = identity;
  for (auto& p : partial) acc = combine(std::move(acc), std::move(p));
  return acc;
}

/// In-place exclusive prefix sum: data[i] becomes data[0] + ... + data[i-1] (data[0] becomes 0).
/// Runs in two parallel passes over chunks that depend only on @p n and @p grain.
/// @return the total of all n input values.
/// @pre data points to n values of an arithmetic type T; n >= 0.
template <class T>
T exclusive_scan(T* data, std::int64_t n, std::int64_t grain = 16384) {
  static_assert(std::is_arithmetic_v<T>, "exclusive_scan needs an arithmetic type");
  if (n <= 0) return T{};
  const std::int64_t chunks = detail::chunk_count(n, grain);
  std::vector<T> sums(static_cast<std::size_t>(chunks) + 1, T{});
  auto chunk_begin = [&](std::int64_t c) { return detail::chunk_begin(n, chunks, c); };
  parallel_for(0, chunks, 1, [&](std::int64_t cb, std::int64_t ce) {
    for (std::int64_t c = cb; c < ce; ++c) {
      T s{};
      for (std::int64_t i = chunk_begin(c), e = chunk_begin(c + 1); i < e; ++i) s += data[i];
      sums[static_cast<std::size_t>(c) + 1] = s;
    }
  });
  for (std::int64_t c = 0; c < chunks; ++c)
    sums[static_cast<std::size_t>(c) + 1] += sums[static_cast<std::size_t>(c)];
  parallel_for(0, chunks, 1, [&](std::int64_t cb, std::int64_t ce) {
    for (std::int64_t c = cb; c < ce; ++c) {
      T run = sums[static_cast<std::size_t>(c)];
      for (std::int64_t i = chunk_begin(c), e = chunk_begin(c + 1); i < e; ++i) {
        const T v = data[i];
        data[i] = run;
        run += v;
      }
    }
  });
  return sums[static_cast<std::size_t>(chunks)];
}

}  // namespace fleet::smp
