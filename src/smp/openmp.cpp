// The OpenMP backend (GCC's libgomp). Bodies never let an exception escape the parallel region:
// run_body() captures it, and the dispatcher rethrows it on the calling thread.
#include <omp.h>

#include "backends.h"

namespace fleet::smp::detail {

void run_openmp(const job& j) {
  const std::int64_t size = task_size(j);
  const std::int64_t n = j.end - j.begin;
  const std::int64_t tasks = (n + size - 1) / size;
  const int threads = static_cast<int>(std::min<std::int64_t>(j.threads, tasks));
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::int64_t t = 0; t < tasks; ++t) {
    if (j.failure->failed()) continue;
    const std::int64_t b = j.begin + t * size;
    const std::int64_t e = std::min(b + size, j.end);
    run_body(j, b, e);
  }
}

int openmp_default_threads() { return omp_get_num_procs(); }

}  // namespace fleet::smp::detail
