// fleet::prepare_first_extraction: the backend's threads and a stock of faulted-in memory, made
// ready while the process reads its volume.
#include <atomic>
#include <thread>

#include "fleet/flying_edges.h"
#include "fleet/mesh.h"
#include "fleet/smp.h"

namespace fleet {

void prepare_first_extraction(std::size_t bytes) noexcept {
  smp::warm_up();
  static std::atomic<bool> stocked{false};
  if (bytes == 0 || stocked.exchange(true)) return;
  try {
    // Detached: the cache it fills is never destroyed, so the thread may outlive main().
    std::thread([bytes] { detail::stock_block_cache(bytes); }).detach();
  } catch (...) {  // no thread: the first extraction faults its pages in itself
  }
}

}  // namespace fleet
