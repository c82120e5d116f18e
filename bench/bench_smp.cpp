// Benchmarks of the SMP layer, each Fleet backend beside vtkSMPTools on the same work:
//
//   for_overhead  parallel_for over a tiny range (1024 items, grain 1) with an empty body: the
//                 cost of one call. items = calls.
//   for_touch     parallel_for over 64 Mi floats, a[i] = a[i] * 0.5f + 1.0f: memory-bound
//                 scaling. bytes = 8 per float (one read, one write).
//   scan          exclusive_scan of 32 Mi int64 values. bytes = 24 per value (a read in the sum
//                 pass, a read and a write in the prefix pass). VTK 9.1 has no parallel scan, so
//                 its row runs the same two-pass chunked scan on vtkSMPTools::For.
//
// Names read "<what>/lib:<fleet|vtk>/backend:<name>/threads:<n>". Real time is reported, since the
// work runs on several threads. The threads_used counter is the number of distinct threads seen in
// the untimed warm-up calls before the timed loop: it shows whether the requested threads took
// part.
//
// Run: bench_smp --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "fleet/smp.h"

#if FLEET_HAVE_VTK
#include "vtk_smp_shim.h"  // vtkSMPTools, reached from C++20 through a C++17 shim
#endif

namespace {

using std::int64_t;
namespace smp = fleet::smp;

constexpr int64_t kOverheadItems = 1024;
constexpr int64_t kTouchFloats = int64_t{64} << 20;
constexpr int64_t kTouchGrain = int64_t{1} << 16;
constexpr int64_t kScanValues = int64_t{32} << 20;
constexpr int64_t kScanGrain = 16384;
constexpr int kWarmupCalls = 3;  // untimed calls before the loop, which also count threads_used

std::vector<float>& touch_data() {
  static std::vector<float> data(static_cast<std::size_t>(kTouchFloats), 1.0f);
  return data;
}

std::vector<int64_t>& scan_data() {
  static std::vector<int64_t> data(static_cast<std::size_t>(kScanValues));
  return data;
}

void fill_scan_input(std::vector<int64_t>& v) {
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<int64_t>(i & 7);
}

// The memory-touching body, shared by both libraries so that they run identical code.
inline void touch(float* a, int64_t b, int64_t e) {
  for (int64_t i = b; i < e; ++i) a[i] = a[i] * 0.5f + 1.0f;
}

class thread_set {
public:
  void note() {
    std::lock_guard<std::mutex> lock(mutex_);
    ids_.insert(std::this_thread::get_id());
  }
  double count() const { return static_cast<double>(ids_.size()); }

private:
  std::mutex mutex_;
  std::set<std::thread::id> ids_;
};

// ---------------------------------------------------------------------------------------------
// Fleet

void fleet_for_overhead(benchmark::State& state, smp::backend backend) {
  smp::scoped_backend scope(backend, static_cast<int>(state.range(0)));
  for (auto _ : state) {
    smp::parallel_for(0, kOverheadItems, 1, [](int64_t b, int64_t e) {
      benchmark::DoNotOptimize(b);
      benchmark::DoNotOptimize(e);
    });
  }
  state.SetItemsProcessed(state.iterations());
}

void fleet_for_touch(benchmark::State& state, smp::backend backend) {
  smp::scoped_backend scope(backend, static_cast<int>(state.range(0)));
  float* a = touch_data().data();
  thread_set seen;
  for (int warm = 0; warm < kWarmupCalls; ++warm) {
    smp::parallel_for(0, kTouchFloats, kTouchGrain, [&](int64_t b, int64_t e) {
      seen.note();
      touch(a, b, e);
    });
  }
  for (auto _ : state) {
    smp::parallel_for(0, kTouchFloats, kTouchGrain, [a](int64_t b, int64_t e) { touch(a, b, e); });
    benchmark::ClobberMemory();
  }
  state.counters["threads_used"] = seen.count();
  state.SetItemsProcessed(state.iterations() * kTouchFloats);
  state.SetBytesProcessed(state.iterations() * kTouchFloats * 8);
}

void fleet_scan(benchmark::State& state, smp::backend backend) {
  smp::scoped_backend scope(backend, static_cast<int>(state.range(0)));
  std::vector<int64_t>& v = scan_data();
  for (auto _ : state) {
    state.PauseTiming();
    fill_scan_input(v);
    state.ResumeTiming();
    benchmark::DoNotOptimize(smp::exclusive_scan(v.data(), kScanValues, kScanGrain));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kScanValues);
  state.SetBytesProcessed(state.iterations() * kScanValues * 24);
}

// ---------------------------------------------------------------------------------------------
// VTK

#if FLEET_HAVE_VTK
// Selects VTK's backend and thread count; false (and the benchmark is skipped) if this VTK
// build lacks the backend.
bool use_vtk_backend(benchmark::State& state, const char* backend) {
  if (!fleet_bench::vtk_smp_use(backend, static_cast<int>(state.range(0)))) {
    state.SkipWithError((std::string("VTK lacks SMP backend ") + backend).c_str());
    return false;
  }
  return true;
}

using fleet_bench::vtk_for;
using vtk_id = long long;

void vtk_for_overhead(benchmark::State& state, const char* backend) {
  if (!use_vtk_backend(state, backend)) return;
  auto body = [](vtk_id b, vtk_id e) {
    benchmark::DoNotOptimize(b);
    benchmark::DoNotOptimize(e);
  };
  for (auto _ : state) vtk_for(0, kOverheadItems, 1, body);
  state.SetItemsProcessed(state.iterations());
}

void vtk_for_touch(benchmark::State& state, const char* backend) {
  if (!use_vtk_backend(state, backend)) return;
  float* a = touch_data().data();
  thread_set seen;
  auto warm = [&](vtk_id b, vtk_id e) {
    seen.note();
    touch(a, b, e);
  };
  for (int i = 0; i < kWarmupCalls; ++i) vtk_for(0, kTouchFloats, kTouchGrain, warm);
  auto body = [a](vtk_id b, vtk_id e) { touch(a, b, e); };
  for (auto _ : state) {
    vtk_for(0, kTouchFloats, kTouchGrain, body);
    benchmark::ClobberMemory();
  }
  state.counters["threads_used"] = seen.count();
  state.SetItemsProcessed(state.iterations() * kTouchFloats);
  state.SetBytesProcessed(state.iterations() * kTouchFloats * 8);
}

// The same algorithm as fleet::smp::exclusive_scan (chunk sums, a serial scan of the sums, then
// the chunk prefixes), on vtkSMPTools::For over the same chunks.
int64_t vtk_exclusive_scan(int64_t* data, int64_t n, int64_t grain) {
  const int64_t chunks = smp::detail::chunk_count(n, grain);
  std::vector<int64_t> sums(static_cast<std::size_t>(chunks) + 1, 0);
  auto chunk_begin = [&](int64_t c) { return smp::detail::chunk_begin(n, chunks, c); };
  auto sum_pass = [&](vtk_id cb, vtk_id ce) {
    for (vtk_id c = cb; c < ce; ++c) {
      int64_t s = 0;
      for (int64_t i = chunk_begin(c), e = chunk_begin(c + 1); i < e; ++i) s += data[i];
      sums[static_cast<std::size_t>(c) + 1] = s;
    }
  };
  vtk_for(0, chunks, 1, sum_pass);
  for (int64_t c = 0; c < chunks; ++c)
    sums[static_cast<std::size_t>(c) + 1] += sums[static_cast<std::size_t>(c)];
  auto prefix_pass = [&](vtk_id cb, vtk_id ce) {
    for (vtk_id c = cb; c < ce; ++c) {
      int64_t run = sums[static_cast<std::size_t>(c)];
      for (int64_t i = chunk_begin(c), e = chunk_begin(c + 1); i < e; ++i) {
        const int64_t v = data[i];
        data[i] = run;
        run += v;
      }
    }
  };
  vtk_for(0, chunks, 1, prefix_pass);
  return sums[static_cast<std::size_t>(chunks)];
}

void vtk_scan(benchmark::State& state, const char* backend) {
  if (!use_vtk_backend(state, backend)) return;
  std::vector<int64_t>& v = scan_data();
  for (auto _ : state) {
    state.PauseTiming();
    fill_scan_input(v);
    state.ResumeTiming();
    benchmark::DoNotOptimize(vtk_exclusive_scan(v.data(), kScanValues, kScanGrain));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kScanValues);
  state.SetBytesProcessed(state.iterations() * kScanValues * 24);
}
#endif

// ---------------------------------------------------------------------------------------------

void with_threads(benchmark::internal::Benchmark* b) {
  b->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMicrosecond);
}

void register_all() {
  // Each case runs on every Fleet backend, then on VTK's. VTK keeps its own task_arena (no
  // tbb::global_control), so its thread setting does not cap Fleet's rows, nor the reverse.
  struct fleet_case {
    const char* what;
    void (*fn)(benchmark::State&, smp::backend);
  };
  const fleet_case fleet_cases[] = {
      {"for_overhead", fleet_for_overhead}, {"for_touch", fleet_for_touch}, {"scan", fleet_scan}};
  for (const fleet_case& c : fleet_cases) {
    for (smp::backend b : smp::available_backends()) {
      const std::string name = std::string(c.what) + "/lib:fleet/backend:" + smp::backend_name(b);
      with_threads(benchmark::RegisterBenchmark(name.c_str(), c.fn, b));
    }
#if FLEET_HAVE_VTK
    void (*vtk_fn)(benchmark::State&, const char*) = c.fn == fleet_for_overhead ? vtk_for_overhead
                                                     : c.fn == fleet_for_touch  ? vtk_for_touch
                                                                                : vtk_scan;
    for (const char* vb : {"TBB", "STDThread"}) {
      const std::string name = std::string(c.what) + "/lib:vtk/backend:" + vb;
      with_threads(benchmark::RegisterBenchmark(name.c_str(), vtk_fn, vb));
    }
#endif
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
