// Internal interface between the SMP dispatcher (dispatch.cpp) and the backends, one file each.
// Not installed.
#pragma once

#include <atomic>
#include <cstdint>
#include <exception>
#include <mutex>

#include "fleet/smp.h"

namespace fleet::smp::detail {

/// Shared by all bodies of one parallel call: the first exception wins, later chunks are skipped.
class failure_slot {
public:
  bool failed() const noexcept { return failed_.load(std::memory_order_relaxed); }
  void capture() noexcept {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error_) error_ = std::current_exception();
    failed_.store(true, std::memory_order_relaxed);
  }
  void rethrow_if_failed() {
    if (error_) std::rethrow_exception(error_);
  }

private:
  std::atomic<bool> failed_{false};
  std::mutex mutex_;
  std::exception_ptr error_;
};

/// One parallel call as the backends see it.
struct job {
  std::int64_t begin;
  std::int64_t end;
  std::int64_t grain;
  range_fn fn;
  void* ctx;
  int threads;
  failure_slot* failure;
};

/// Runs fn on [b, e) as a parallel body: marks the thread as inside a parallel region (so nested
/// calls run inline) and turns an exception into a captured failure. Never throws.
void run_body(const job& j, std::int64_t b, std::int64_t e) noexcept;

/// Chunk size a parallel backend uses: at least the grain, and large enough that the task count
/// stays a small multiple of the thread count (so a 2^32-long range with grain 1 is not 2^32 tasks).
std::int64_t task_size(const job& j) noexcept;

void run_sequential(const job& j);
#if FLEET_HAVE_OPENMP
void run_openmp(const job& j);
int openmp_default_threads();
#endif
#if FLEET_HAVE_TBB
void run_tbb(const job& j);
/// Queues a no-op task in the arena of @p threads (warm_up()).
void warm_up_tbb(int threads) noexcept;
#endif

}  // namespace fleet::smp::detail
