// Timing the steps of an interactive session, for the benchmarks (a header of theirs, not of
// Fleet; Linux only).
// - time_step(): a step's wall time, and how long this process's threads were ready to run but
//   waited for a CPU that another process (or kernel thread) held meanwhile: the sum over
//   /proc/self/task/*/schedstat of its second field, the scheduler's run-queue delay. A step that
//   took long because Fleet's threads were preempted can so be told from one slow by itself.
// - paced(): steps run as a frame loop, one per frame, as a slider drag in a headset asks for
//   them, rather than back to back.
#pragma once

#include <dirent.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

namespace fleet_bench {

/// Whether thread @p tid of this process runs at the idle policy (SCHED_IDLE: it waits whenever
/// another thread wants the CPU, its own process's included, so its waits say nothing of other
/// processes): field 41 of /proc/self/task/TID/stat.
inline bool idle_policy(const char* tid) {
  const std::string path = std::string("/proc/self/task/") + tid + "/stat";
  FILE* f = std::fopen(path.c_str(), "r");
  if (!f) return false;
  char buf[1024];
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  std::fclose(f);
  buf[n] = '\0';
  const char* p = std::strrchr(buf, ')');  // the command name may hold spaces
  if (!p) return false;
  int field = 2;
  for (; *p && field < 41; ++p)
    if (*p == ' ') ++field;
  return field == 41 && std::atoi(p) == 5;  // SCHED_IDLE
}

/// The run-queue delay of every thread of this process but those at the idle policy (Fleet's
/// mesh grower), summed, in ms; -1 where /proc/self/task is not readable (not Linux, or no
/// scheduler statistics). A thread that exited since the last call takes its delay with it, so
/// read this around steps, not across thread creation.
inline double run_queue_wait_ms() {
  DIR* d = opendir("/proc/self/task");
  if (!d) return -1.0;
  std::int64_t total = 0;
  bool any = false;
  while (const dirent* e = readdir(d)) {
    if (e->d_name[0] == '.' || idle_policy(e->d_name)) continue;
    const std::string path = std::string("/proc/self/task/") + e->d_name + "/schedstat";
    if (FILE* f = std::fopen(path.c_str(), "r")) {
      long long run = 0, wait = 0;
      if (std::fscanf(f, "%lld %lld", &run, &wait) == 2) {
        total += wait;
        any = true;
      }
      std::fclose(f);
    }
  }
  closedir(d);
  return any ? static_cast<double>(total) * 1e-6 : -1.0;
}

/// A timed step: its wall time and how long this process's threads waited for a CPU during it
/// (-1 when unknown), both in ms.
struct step_time {
  double ms = 0;
  double wait_ms = -1;
};

/// Times @p f, with the run-queue delay its threads suffered meanwhile.
template <class F>
step_time time_step(F&& f) {
  using clock = std::chrono::steady_clock;
  const double w0 = run_queue_wait_ms();
  const auto t0 = clock::now();
  f();
  const double ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
  const double w1 = run_queue_wait_ms();
  return {ms, w0 < 0 || w1 < 0 ? -1.0 : w1 - w0};
}

/// The steps over @p budget ms, each as "time (waited W)", and how many of them would still be
/// over it with every millisecond waited for a CPU taken off: e.g. "2 over 11.1 ms (13.83 ms,
/// waited 7.90; 11.69, waited 3.10), 0 of them over with the waits taken off". With no step
/// over: "0 over 11.1 ms".
inline std::string over_budget(const std::vector<step_time>& steps, double budget = 11.1) {
  std::string list;
  int over = 0, still = 0;
  bool known = true;
  char buf[96];
  for (const step_time& s : steps) {
    if (s.ms <= budget) continue;
    ++over;
    if (s.wait_ms < 0) {
      known = false;
      std::snprintf(buf, sizeof buf, "%s%.2f ms", list.empty() ? "" : "; ", s.ms);
    } else {
      if (s.ms - s.wait_ms > budget) ++still;
      std::snprintf(buf, sizeof buf, "%s%.2f ms, waited %.2f", list.empty() ? "" : "; ", s.ms,
                    s.wait_ms);
    }
    list += buf;
  }
  std::snprintf(buf, sizeof buf, "%d over %.1f ms", over, budget);
  std::string out = buf;
  if (over == 0) return out;
  out += " (" + list + ")";
  if (known) {
    std::snprintf(buf, sizeof buf, ", %d of them over with the waits taken off", still);
    out += buf;
  }
  return out;
}

/// Step @p s of a sweep back and forth over @p values values (0, 1, ..., values - 1,
/// values - 2, ..., 1, then again), as a slider dragged to and fro: the value index.
/// @pre values >= 2, s >= 0.
constexpr int back_and_forth(int s, int values) {
  const int period = 2 * (values - 1);
  const int i = s % period;
  return i < values ? i : period - i;
}

/// Runs @p step(s) for s in [0, n) as a frame loop of @p frame_ms: each step starts at a frame
/// boundary, the first one after the previous step ended (a step that overruns its frame makes
/// the next wait for the following boundary, as a renderer waiting on vsync would), and is timed
/// with time_step(). @pre n >= 0, frame_ms > 0.
template <class F>
std::vector<step_time> paced(int n, double frame_ms, F&& step) {
  using clock = std::chrono::steady_clock;
  const auto frame = std::chrono::duration_cast<clock::duration>(
      std::chrono::duration<double, std::milli>(frame_ms));
  std::vector<step_time> out;
  out.reserve(static_cast<std::size_t>(n));
  auto next = clock::now();
  for (int s = 0; s < n; ++s) {
    std::this_thread::sleep_until(next);
    out.push_back(time_step([&] { step(s); }));
    const auto now = clock::now();
    do next += frame; while (next < now);
  }
  return out;
}

static_assert(back_and_forth(19, 20) == 19 && back_and_forth(20, 20) == 18 &&
              back_and_forth(37, 20) == 1 && back_and_forth(38, 20) == 0);

/// The wall times of @p steps.
inline std::vector<double> times_of(const std::vector<step_time>& steps) {
  std::vector<double> t;
  t.reserve(steps.size());
  for (const step_time& s : steps) t.push_back(s.ms);
  return t;
}

}  // namespace fleet_bench
