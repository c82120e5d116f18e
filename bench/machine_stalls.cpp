// What the machine does to threads that only compute: each of N threads reads the clock in a
// tight loop for a while and records every gap between two reads longer than a threshold, the
// time the thread did not run. On a quiet machine the gaps are a few microseconds (interrupts);
// a virtual machine whose host caps its CPU time shows gaps as long as the host's accounting
// period (100 ms under Linux's CFS bandwidth control), each starting at the same offset within
// that period; another process taking a core shows gaps of its own length. With --duty D the
// threads compute for D of every 10 ms and sleep the rest, as a frame loop leaves time between
// steps; the sleeps are not counted as gaps.
//
//   bench_machine_stalls [--threads 2] [--seconds 10] [--duty 1.0] [--min-gap-ms 2]
//
// Prints, per thread, the gaps over --min-gap-ms (when each began, in seconds from the start,
// and how long it lasted), then how many lasted 50 ms or more and how much time all of them
// took. Nothing in it is Fleet's: it measures the machine the benchmarks run on.
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#include "bench_util.h"

namespace {

using fleet_bench::clock_type;

struct gap {
  double at_s;  // when it began, from the start
  double ms;    // how long
};

double ms_between(clock_type::time_point a, clock_type::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

/// One thread's loop: read the clock until @p seconds have passed, computing for duty x 10 ms at
/// a time, and record the gaps between reads over @p min_gap_ms.
std::vector<gap> watch(clock_type::time_point start, double seconds, double duty,
                       double min_gap_ms) {
  std::vector<gap> gaps;
  const double busy_ms = 10.0 * duty;
  const auto idle = std::chrono::microseconds(static_cast<long>(10000.0 * (1.0 - duty)));
  auto last = clock_type::now(), phase = last;
  while (ms_between(start, last) < seconds * 1e3) {
    const auto now = clock_type::now();
    const double d = ms_between(last, now);
    if (d > min_gap_ms) gaps.push_back({ms_between(start, last) * 1e-3, d});
    last = now;
    if (duty < 1.0 && ms_between(phase, now) >= busy_ms) {
      std::this_thread::sleep_for(idle);
      phase = last = clock_type::now();
    }
  }
  return gaps;
}

}  // namespace

int main(int argc, char** argv) {
  int threads = 2;
  double seconds = 10, duty = 1.0, min_gap_ms = 2.0;
  fleet::cli::app app(
      "How long compute-only threads go without running on this machine (a host's CPU "
      "cap, other processes).",
      "bench_machine_stalls");
  app.add_option("--threads", threads, "threads (default 2)")
      ->check(fleet::cli::integer_in(1, 1024));
  app.add_option("--seconds", seconds, "how long to watch (default 10)")
      ->check(fleet::cli::number_above(0, 1e6));
  app.add_option("--duty", duty, "share of each 10 ms spent computing, in (0, 1] (default 1)")
      ->check(fleet::cli::number_above(0, 1));
  app.add_option("--min-gap-ms", min_gap_ms, "the shortest gap reported (default 2)")
      ->check(fleet::cli::number_above(0, 1e6));
  if (const auto status = fleet_bench::parse(app, argc, argv)) return *status;
  std::printf("%d threads, %.1f s, computing %.0f%% of each 10 ms; gaps over %.1f ms\n", threads,
              seconds, duty * 100, min_gap_ms);
  std::vector<std::vector<gap>> found(static_cast<std::size_t>(threads));
  const auto start = clock_type::now();
  {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
      pool.emplace_back([&, t] { found[t] = watch(start, seconds, duty, min_gap_ms); });
    for (auto& th : pool) th.join();
  }
  int long_gaps = 0;
  double total = 0;
  for (int t = 0; t < threads; ++t) {
    std::printf("thread %d: %zu gaps\n", t, found[t].size());
    for (const gap& g : found[t]) {
      std::printf("  at %8.4f s  %8.2f ms\n", g.at_s, g.ms);
      long_gaps += g.ms >= 50;
      total += g.ms;
    }
  }
  std::printf("%d gaps of 50 ms or more; all gaps together %.1f ms of %.1f thread-seconds\n",
              long_gaps, total, threads * seconds);
  return 0;
}
