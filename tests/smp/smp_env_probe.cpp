// Helper for test_smp_conformance: prints the SMP configuration that the environment
// (FLEET_BACKEND, FLEET_NUM_THREADS) selects, as "backend=<name> threads=<n>", after one parallel
// call on it. An invalid FLEET_BACKEND makes it print
// the library's message to stderr and exit with status 3.
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <exception>

#include "fleet/smp.h"

int main() {
  try {
    const fleet::smp::backend b = fleet::smp::current_backend();
    const int threads = fleet::smp::configured_threads();
    std::atomic<std::int64_t> sum{0};
    fleet::smp::parallel_for(0, 1000, 1, [&](std::int64_t lo, std::int64_t hi) {
      sum.fetch_add(hi - lo, std::memory_order_relaxed);
    });
    if (sum.load() != 1000) {
      std::fprintf(stderr, "smp_env_probe: parallel_for covered %lld of 1000 items\n",
                   static_cast<long long>(sum.load()));
      return 4;
    }
    std::printf("backend=%s threads=%d\n", fleet::smp::backend_name(b), threads);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "smp_env_probe: %s\n", e.what());
    return 3;
  }
}
