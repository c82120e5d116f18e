// fleet::prepare_first_extraction: the backend's threads, a stock of faulted-in memory and the
// extraction's code paged in, made ready while the process reads its volume.
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <cmath>
#include <cstdint>
#include <thread>
#include <vector>

#include "fleet/flying_edges.h"
#include "fleet/mesh.h"
#include "fleet/smp.h"

namespace fleet {
namespace {

/// A few small extractions over the sample types volumes mostly come in, with normals and
/// without, on backend @p b at @p threads (oneTBB's workers are the ones the first real call
/// uses, and smp::warm_up() made their arena; an OpenMP team would be this thread's own, so
/// OpenMP and a single thread run them here alone): the first real call then finds the passes'
/// code, tables and the workers' stacks paged in. Stops between extractions once @p stop is set.
void page_in_code(smp::backend b, int threads, const std::atomic<bool>& stop) noexcept {
  try {
    const bool tbb = b == smp::backend::tbb && threads > 1;
    smp::scoped_backend on(tbb ? b : smp::backend::sequential, tbb ? threads : 1);
    constexpr int n = 24;
    std::vector<double> d(n * n * n);
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          d[(k * n + j) * n + i] =
              std::sqrt(double((i - 11) * (i - 11) + (j - 12) * (j - 12) + (k - 11) * (k - 11)));
    const auto run = [&](auto sample) {
      if (stop.load(std::memory_order_relaxed)) return;
      using T = decltype(sample);
      std::vector<T> s(d.size());
      for (std::size_t i = 0; i < d.size(); ++i) s[i] = static_cast<T>(4 * d[i]);
      volume_view v;
      v.data = s.data();
      v.type = scalar_type_of<T>();
      v.dims = {n, n, n};
      contour_options o;
      o.values = {36.5};
      triangle_mesh m;
      for (bool normals : {false, true}) {
        o.compute_normals = normals;
        flying_edges_3d(v, o, m);
      }
    };
    run(float{});
    run(std::uint8_t{});
    run(std::int16_t{});
    run(std::uint16_t{});
  } catch (...) {  // nothing paged in: the first call pages its code in itself
  }
}

}  // namespace

void prepare_first_extraction(std::size_t bytes) noexcept {
  smp::warm_up();
  static std::atomic<bool> prepared{false};
  if (prepared.exchange(true)) return;
  try {
    const smp::backend b = smp::current_backend();
    const int threads = smp::configured_threads();
    // Joined at exit, before the statics made so far (the backend's arenas among them) are
    // destroyed; never destroyed itself, so that a forked child, which has no such thread,
    // neither joins it nor terminates over it.
    static std::thread* worker = nullptr;
    static pid_t owner = 0;
    // Set at exit: a process done before the stock is (a small volume, a short script) waits
    // for one more huge page of it at most, and for no page-in.
    static std::atomic<bool> exiting{false};
    owner = ::getpid();
    worker = new std::thread([bytes, b, threads] {
      if (bytes > 0) detail::stock_block_cache(bytes, &exiting);
      page_in_code(b, threads, exiting);
    });
    std::atexit([] {
      if (::getpid() != owner || !worker->joinable()) return;
      exiting.store(true, std::memory_order_relaxed);
      worker->join();
    });
  } catch (...) {  // no thread: the first extraction faults its pages in itself
  }
}

}  // namespace fleet
