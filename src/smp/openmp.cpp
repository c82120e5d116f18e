// The OpenMP backend (GCC's libgomp). Bodies never let an exception escape the parallel region:
// run_body() captures it, and the dispatcher rethrows it on the calling thread.
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <memory>

#include "backends.h"

namespace fleet::smp::detail {
namespace {

/// One thread's block of tasks [front, back), packed in one word so that the owner (taking the
/// front) and a thief (taking the back) never both take the last task.
struct alignas(64) task_block {
  std::atomic<std::uint64_t> range{0};

  static std::uint64_t pack(std::uint64_t front, std::uint64_t back) noexcept {
    return front << 32 | back;
  }
  void set(std::int64_t front, std::int64_t back) noexcept {
    range.store(pack(std::uint64_t(front), std::uint64_t(back)), std::memory_order_relaxed);
  }
  /// Takes the task at the front (@p from_front) or at the back into @p task; false when empty.
  bool take(bool from_front, std::int64_t& task) noexcept {
    std::uint64_t r = range.load(std::memory_order_relaxed);
    for (;;) {
      const std::uint64_t front = r >> 32, back = r & 0xffffffffu;
      if (front >= back) return false;
      const std::uint64_t next = from_front ? pack(front + 1, back) : pack(front, back - 1);
      if (range.compare_exchange_weak(r, next, std::memory_order_relaxed)) {
        task = static_cast<std::int64_t>(from_front ? front : back - 1);
        return true;
      }
    }
  }
};

}  // namespace

void run_openmp(const job& j) {
  const std::int64_t size = task_size(j);
  const std::int64_t n = j.end - j.begin;
  const std::int64_t tasks = (n + size - 1) / size;  // a small multiple of the threads
  const int threads = static_cast<int>(std::min<std::int64_t>(j.threads, tasks));
  // Each thread walks a contiguous block of tasks from its front, then takes tasks from the back
  // of the others' blocks until none is left: neighbouring tasks read neighbouring samples (pass
  // 4's tiles share their gradients' rows), which threads taking tasks in turn (schedule(dynamic,
  // 1)) would each read again. TBB's partitioner hands out contiguous ranges in the same way.
  const auto blocks = std::make_unique<task_block[]>(static_cast<std::size_t>(threads));
  for (int t = 0; t < threads; ++t) blocks[t].set(tasks * t / threads, tasks * (t + 1) / threads);
  auto run = [&](std::int64_t task) {
    if (j.failure->failed()) return;
    const std::int64_t b = j.begin + task * size;
    run_body(j, b, std::min(b + size, j.end));
  };
#pragma omp parallel num_threads(threads)
  {
    const int me = omp_get_thread_num();
    std::int64_t task = 0;
    while (blocks[me].take(true, task)) run(task);
    for (int k = 1; k < threads; ++k) {
      task_block& victim = blocks[(me + k) % threads];
      while (victim.take(false, task)) run(task);
    }
  }
}

int openmp_default_threads() { return omp_get_num_procs(); }

}  // namespace fleet::smp::detail
