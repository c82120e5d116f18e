// The oneTBB backend. Each thread count gets its own task_arena, created once and kept, so that a
// call at 2 threads uses at most 2 threads however many the machine has; a global_control lifts
// TBB's default cap when more threads than cores are asked for (tests run 4 threads on 2 cores).
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <map>
#include <memory>
#include <mutex>

#include "backends.h"

namespace fleet::smp::detail {
namespace {

tbb::task_arena& arena_for(int threads) {
  static std::mutex mutex;
  static std::map<int, std::unique_ptr<tbb::task_arena>> arenas;
  static std::unique_ptr<tbb::global_control> control;
  static int allowed = 0;
  std::lock_guard<std::mutex> lock(mutex);
  if (threads > allowed) {
    const int hw = static_cast<int>(tbb::this_task_arena::max_concurrency());
    allowed = std::max(threads, hw);
    control = std::make_unique<tbb::global_control>(
        tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(allowed));
  }
  auto& slot = arenas[threads];
  if (!slot) slot = std::make_unique<tbb::task_arena>(threads);
  return *slot;
}

}  // namespace

void warm_up_tbb(int threads) noexcept {
  try {
    arena_for(threads).enqueue([] {});
  } catch (...) {  // nothing started: the first parallel call starts the workers itself
  }
}

void run_tbb(const job& j) {
  // Tasks of exactly task_size() items, as on OpenMP, so every backend cuts the range alike.
  const std::int64_t size = task_size(j);
  const std::int64_t tasks = (j.end - j.begin + size - 1) / size;
  arena_for(j.threads).execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::int64_t>(0, tasks, 1),
        [&](const tbb::blocked_range<std::int64_t>& r) {
          for (std::int64_t t = r.begin(); t < r.end(); ++t) {
            if (j.failure->failed()) return;
            const std::int64_t b = j.begin + t * size;
            run_body(j, b, std::min(b + size, j.end));
          }
        });
  });
}

}  // namespace fleet::smp::detail
