// Flying Edges 2D and 3D cores (Google Benchmark): each pass alone, and the whole call.
//
// A pass benchmark prepares the state of one volume and contour value once (every pass run once,
// in order: src/flying_edges/fe_pass_bench.h), then repeats only that pass on it, timing the pass
// and nothing else (manual time: what a pass needs put back between repetitions is restored
// outside the timed part, which PauseTiming would blur at these millisecond scales). Passes:
// 1 classify (inside bits and row trims), 2 count (crossings and triangles per row of cells),
// 3 prefix sums and the sink's allocation, 4 generate (points and triangles; 3D with normals off
// and on). The whole call (BM_FlyingEdges3D, BM_FlyingEdges2D) runs on the same volume at the
// same thread count right after its passes, and the summary printed at the end sets the sum of
// the passes beside it: passes run alone must add up to about a whole call.
//
//   bench_flying_edges --benchmark_filter='field:gyroid' --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true      (one command line)
//   bench_flying_edges --sizes=256,384 --image-sizes=4096 --threads=1,2
// (--sizes, --image-sizes and --threads: lists of 3D sizes, 2D sizes and thread counts; by
// default 256, 4096 and 1,2. Google Benchmark's --benchmark_* flags pass through.)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <tuple>
#include <vector>

#include <unistd.h>  // isatty: colour only on a terminal

#include "bench_util.h"
#include "fleet/data_gen.h"
#include "fleet/flying_edges.h"
#include "fleet/flying_edges_2d.h"
#include "fleet/smp.h"
#include "flying_edges/fe_pass_bench.h"

namespace {

const fleet::data_gen::field_kind kFields[] = {
    fleet::data_gen::field_kind::sphere, fleet::data_gen::field_kind::gyroid,
    fleet::data_gen::field_kind::wavelet, fleet::data_gen::field_kind::tangle};

const char* field_name(int field) { return fleet::data_gen::field_kind_name(kFields[field]); }

/// Volumes are generated once per (field, size) and kept for the whole run.
/// (An image, n x n x 1, when @p image.)
const fleet::data_gen::volume& volume_for(int field, int n, double* iso, bool image = false) {
  static std::map<std::tuple<int, int, bool>,
                  std::pair<std::unique_ptr<fleet::data_gen::volume>, double>>
      cache;
  auto& slot = cache[{field, n, image}];
  if (!slot.first) {
    fleet::data_gen::field_params p;
    p.kind = kFields[field];
    p.dims = {n, n, image ? 1 : n};
    p.periods = image ? 32 : 8;
    slot.first = std::make_unique<fleet::data_gen::volume>(fleet::data_gen::make_field(p));
    slot.second = fleet::data_gen::suggested_iso_value(p);
  }
  *iso = slot.second;
  return *slot.first;
}

/// Prepared pass state and the mesh it writes (declared first: it must outlive the passes).
struct prepared {
  fleet::triangle_mesh mesh;
  std::unique_ptr<fleet::detail::fe_passes> passes;
};

/// The prepared state of (image, field, size, normals), built on first use. Benchmarks of one
/// volume run one after another, so only the current volume's states are kept (a 384^3 gyroid's
/// surface with normals takes about 0.4 GiB).
fleet::detail::fe_passes& passes_for(bool image, int field, int n, bool normals) {
  static std::map<std::tuple<bool, int, int, bool>, std::unique_ptr<prepared>> cache;
  const auto key = std::make_tuple(image, field, n, normals);
  for (auto it = cache.begin(); it != cache.end();) {
    const bool same_volume = std::get<0>(it->first) == image && std::get<1>(it->first) == field &&
                             std::get<2>(it->first) == n;
    it = same_volume ? std::next(it) : cache.erase(it);
  }
  auto& slot = cache[key];
  if (!slot) {
    double iso = 0;
    const fleet::data_gen::volume& vol = volume_for(field, n, &iso, image);
    slot = std::make_unique<prepared>();
    if (image) {
      fleet::contour_2d_options opt;
      opt.values = {iso};
      slot->passes = fleet::detail::make_fe2d_passes(vol.view(), opt, slot->mesh);
    } else {
      fleet::contour_options opt;
      opt.values = {iso};
      opt.compute_normals = normals;
      opt.compute_scalars = false;
      slot->passes = fleet::detail::make_fe3d_passes(vol.view(), opt, slot->mesh);
    }
  }
  return *slot->passes;
}

using clock_type = std::chrono::steady_clock;

/// Repeats @p pass, timing it alone (manual time); @p before runs first, untimed, each time.
/// Returns the seconds timed in all.
template <class Before, class Pass>
double timed_loop(benchmark::State& state, Before&& before, Pass&& pass) {
  double total = 0;
  for (auto _ : state) {
    before();
    const auto t0 = clock_type::now();
    pass();
    const double s = std::chrono::duration<double>(clock_type::now() - t0).count();
    state.SetIterationTime(s);
    total += s;
  }
  return total;
}

enum class pass_id { classify = 1, count = 2, scan_allocate = 3, generate = 4 };

struct case_args {
  bool image;
  int field, n, threads;
  pass_id pass;
  bool normals;
};

void bm_pass(benchmark::State& state, case_args a) {
  fleet::smp::scoped_backend scope(fleet::smp::backend::tbb, a.threads);
  fleet::detail::fe_passes& p = passes_for(a.image, a.field, a.n, a.normals);
  double iso = 0;
  const fleet::data_gen::volume& vol = volume_for(a.field, a.n, &iso, a.image);
  const auto nothing = [] {};
  double seconds = 0;
  switch (a.pass) {
    case pass_id::classify:
      seconds = timed_loop(state, nothing, [&] { p.classify(); });
      p.recount();  // pass 1 reset what passes 2 and 3 had written
      state.SetItemsProcessed(state.iterations() * p.samples());
      state.SetBytesProcessed(state.iterations() * std::int64_t(vol.size_bytes()));
      state.counters["Gsamples_per_s"] =
          double(p.samples()) * double(state.iterations()) / seconds / 1e9;
      break;
    case pass_id::count:
      seconds = timed_loop(state, nothing, [&] { p.count(); });
      p.recount();  // pass 2 left some rows' first triangle ids as counts
      state.SetItemsProcessed(state.iterations() * p.samples());
      state.counters["Gsamples_per_s"] =
          double(p.samples()) * double(state.iterations()) / seconds / 1e9;
      break;
    case pass_id::scan_allocate:
      seconds = timed_loop(
          state, [&] { p.restore_counts(); }, [&] { p.prefix_sums_and_allocate(); });
      break;
    case pass_id::generate:
      seconds = timed_loop(state, nothing, [&] { p.generate(); });
      state.counters[a.image ? "Mseg_per_s" : "Mtri_per_s"] =
          double(p.cells()) * double(state.iterations()) / seconds / 1e6;
      state.counters["Mpts_per_s"] =
          double(p.points()) * double(state.iterations()) / seconds / 1e6;
      state.SetItemsProcessed(state.iterations() * p.cells());
      break;
  }
  state.counters[a.image ? "segments" : "triangles"] = double(p.cells());
}

/// Runs @p call (a whole contouring call, returning its contour_stats) once to warm its buffers,
/// then in the benchmark loop, and reports the mean time of its passes as counters.
template <class Call>
void whole_call_loop(benchmark::State& state, Call&& call) {
  call();  // warm: buffers faulted in
  double classify = 0, count = 0, generate = 0;
  for (auto _ : state) {
    const fleet::contour_stats st = call();
    classify += st.seconds_classify;
    count += st.seconds_count;
    generate += st.seconds_generate;
  }
  const double iters = static_cast<double>(state.iterations());
  state.counters["classify_ms"] = classify / iters * 1e3;
  state.counters["count_ms"] = count / iters * 1e3;
  state.counters["generate_ms"] = generate / iters * 1e3;
}

void bm_whole_3d(benchmark::State& state, case_args a) {
  double iso = 0;
  const fleet::data_gen::volume& vol = volume_for(a.field, a.n, &iso);
  fleet::smp::scoped_backend scope(fleet::smp::backend::tbb, a.threads);
  fleet::contour_options opt;
  opt.values = {iso};
  opt.compute_normals = a.normals;
  opt.compute_scalars = false;
  fleet::triangle_mesh mesh;
  fleet::contour_workspace ws;
  whole_call_loop(state, [&] { return fleet::flying_edges_3d(vol.view(), opt, mesh, &ws); });
  state.counters["triangles"] = static_cast<double>(mesh.cell_count());
  state.SetItemsProcessed(state.iterations() * std::int64_t(a.n) * a.n * a.n);
  state.SetBytesProcessed(state.iterations() * std::int64_t(vol.size_bytes()));
}

void bm_whole_2d(benchmark::State& state, case_args a) {
  double iso = 0;
  const fleet::data_gen::volume& img = volume_for(a.field, a.n, &iso, true);
  fleet::smp::scoped_backend scope(fleet::smp::backend::tbb, a.threads);
  fleet::contour_2d_options opt;
  opt.values = {iso};
  fleet::triangle_mesh lines;
  fleet::contour_workspace ws;
  whole_call_loop(state, [&] { return fleet::flying_edges_2d(img.view(), opt, lines, &ws); });
  state.counters["segments"] = static_cast<double>(lines.cell_count());
  state.SetItemsProcessed(state.iterations() * std::int64_t(a.n) * a.n);
  state.SetBytesProcessed(state.iterations() * std::int64_t(img.size_bytes()));
}

const char* pass_name(pass_id p) {
  switch (p) {
    case pass_id::classify: return "Pass1_Classify";
    case pass_id::count: return "Pass2_Count";
    case pass_id::scan_allocate: return "Pass3_ScanAllocate";
    case pass_id::generate: return "Pass4_Generate";
  }
  return "?";
}

std::string args_suffix(const case_args& a) {
  return std::string("/field:") + field_name(a.field) + "/size:" + std::to_string(a.n) +
         "/threads:" + std::to_string(a.threads);
}

/// Registers, per volume and thread count, each pass and then the whole call, so that the
/// passes and the call they are compared with run minutes apart at most, under the same load.
void register_all(const std::vector<int>& sizes, const std::vector<int>& image_sizes,
                  const std::vector<int>& threads) {
  const pass_id passes[] = {pass_id::classify, pass_id::count, pass_id::scan_allocate,
                            pass_id::generate};
  for (int field = 0; field < 4; ++field)
    for (int n : sizes)
      for (int t : threads) {
        for (pass_id p : passes)
          for (int normals = 0; normals < (p == pass_id::generate ? 2 : 1); ++normals) {
            const case_args a{false, field, n, t, p, normals != 0};
            std::string name = std::string("BM_FE3D_") + pass_name(p) + args_suffix(a);
            if (p == pass_id::generate) name += "/normals:" + std::to_string(normals);
            benchmark::RegisterBenchmark(name.c_str(), bm_pass, a)
                ->Unit(benchmark::kMillisecond)
                ->UseManualTime();
          }
        for (int normals = 0; normals < 2; ++normals) {
          const case_args a{false, field, n, t, pass_id::classify, normals != 0};
          const std::string name =
              "BM_FlyingEdges3D" + args_suffix(a) + "/normals:" + std::to_string(normals);
          benchmark::RegisterBenchmark(name.c_str(), bm_whole_3d, a)
              ->Unit(benchmark::kMillisecond)
              ->UseRealTime();
        }
      }
  for (int field = 0; field < 4; ++field)
    for (int n : image_sizes)
      for (int t : threads) {
        for (pass_id p : passes) {
          const case_args a{true, field, n, t, p, false};
          const std::string name = std::string("BM_FE2D_") + pass_name(p) + args_suffix(a);
          benchmark::RegisterBenchmark(name.c_str(), bm_pass, a)
              ->Unit(benchmark::kMillisecond)
              ->UseManualTime();
        }
        const case_args a{true, field, n, t, pass_id::classify, false};
        const std::string name = "BM_FlyingEdges2D" + args_suffix(a);
        benchmark::RegisterBenchmark(name.c_str(), bm_whole_2d, a)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
      }
}

// ---- The summary: the passes' medians beside the whole call's ----

/// "BM_X/field:f/size:n/threads:t[/normals:k]/manual_time" -> family and key:value pairs.
struct parsed_name {
  std::string family;
  std::map<std::string, std::string> args;
};

parsed_name parse(const std::string& s) {
  parsed_name p;
  std::size_t start = 0;
  bool first = true;
  while (start <= s.size()) {
    const std::size_t slash = std::min(s.find('/', start), s.size());
    const std::string tok = s.substr(start, slash - start);
    if (first) {
      p.family = tok;
      first = false;
    } else if (const std::size_t colon = tok.find(':'); colon != std::string::npos) {
      p.args[tok.substr(0, colon)] = tok.substr(colon + 1);
    }
    start = slash + 1;
  }
  return p;
}

/// The console reporter, and after the last benchmark a table of the passes alone against the
/// whole call for each volume, thread count and normals setting: medians when the run has
/// repetitions, the single run's times otherwise.
class summary_reporter : public benchmark::ConsoleReporter {
public:
  summary_reporter() : ConsoleReporter(isatty(fileno(stdout)) ? OO_ColorTabular : OO_Tabular) {}

  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      const bool single = r.run_type == Run::RT_Iteration && r.repetitions <= 1;
      if (!(median || single) || r.error_occurred) continue;
      parsed_name p = parse(r.run_name.str());
      // Times in ms: every benchmark here is registered with kMillisecond.
      const double ms = r.GetAdjustedRealTime();
      const std::string volume = p.args["field"] + " " + p.args["size"];
      const bool image = p.family.rfind("BM_FE2D_", 0) == 0 || p.family == "BM_FlyingEdges2D";
      const bool volume3d = p.family.rfind("BM_FE3D_", 0) == 0 || p.family == "BM_FlyingEdges3D";
      if (!image && !volume3d) continue;
      const std::string key = std::string(image ? "2D|" : "3D|") + volume + "|" + p.args["threads"];
      if (!rows_.count(key)) order_.push_back(key);
      row& rw = rows_[key];
      rw.image = image;
      const bool normals = p.args["normals"] == "1";
      if (p.family == "BM_FlyingEdges3D" || p.family == "BM_FlyingEdges2D") {
        rw.whole[normals] = ms;
        const auto it = r.counters.find(image ? "segments" : "triangles");
        if (it != r.counters.end()) rw.cells = it->second.value;
      } else
        store(rw, p.family.substr(8), normals, ms);
    }
  }

  void Finalize() override {
    ConsoleReporter::Finalize();
    if (order_.empty()) return;
    std::ostream& out = GetOutputStream();
    out << "\nPasses run alone against the whole call (ms; medians where repeated). "
           "sum = pass 1 + 2 + 3 + 4; ratio = sum / whole.\n";
    char line[256];
    std::snprintf(line, sizeof line, "%-4s %-14s %7s %7s %10s | %8s %8s %8s %8s | %8s %8s %6s\n",
                  "core", "volume", "threads", "normals", "cells", "pass 1", "pass 2", "pass 3",
                  "pass 4", "sum", "whole", "ratio");
    out << line;
    for (const std::string& k : order_) {
      const row& rw = rows_.at(k);
      const std::size_t a = k.find('|'), b = k.find('|', a + 1);
      const std::string volume = k.substr(a + 1, b - a - 1), threads = k.substr(b + 1);
      for (int normals = 0; normals < (rw.image ? 1 : 2); ++normals) {
        const double p4 = rw.pass[3 + normals];
        const double sum = rw.pass[0] + rw.pass[1] + rw.pass[2] + p4;
        const double whole = rw.whole[normals];
        std::snprintf(line, sizeof line,
                      "%-4s %-14s %7s %7s %10.0f | %8.3f %8.3f %8.3f %8.3f | %8.3f %8.3f %6.2f\n",
                      rw.image ? "2D" : "3D", volume.c_str(), threads.c_str(),
                      rw.image ? "-" : (normals ? "on" : "off"), rw.cells, rw.pass[0], rw.pass[1],
                      rw.pass[2], p4, sum, whole, whole > 0 ? sum / whole : 0.0);
        out << line;
      }
    }
    out.flush();
  }

private:
  struct row {
    bool image = false;
    double pass[5] = {0, 0, 0, 0, 0};  // passes 1-3, pass 4 normals off, pass 4 normals on
    double whole[2] = {0, 0};          // normals off, on
    double cells = 0;                  // triangles (segments) of the whole call
  };

  static void store(row& rw, const std::string& pass, bool normals, double ms) {
    if (pass == "Pass1_Classify")
      rw.pass[0] = ms;
    else if (pass == "Pass2_Count")
      rw.pass[1] = ms;
    else if (pass == "Pass3_ScanAllocate")
      rw.pass[2] = ms;
    else if (pass == "Pass4_Generate")
      rw.pass[3 + normals] = ms;
  }

  std::map<std::string, row> rows_;
  std::vector<std::string> order_;
};

}  // namespace

int main(int argc, char** argv) {
  // Our own flags first; Google Benchmark's pass through to it.
  std::vector<int> sizes = {256}, image_sizes = {4096}, threads = {1, 2};
  fleet::cli::app app("Flying Edges 2D and 3D cores: each pass alone, and the whole call.",
                      "bench_flying_edges");
  fleet_bench::add_list_option(app, "--sizes", sizes, "3D sizes, samples per axis (default 256)");
  fleet_bench::add_list_option(app, "--image-sizes", image_sizes,
                               "2D sizes, samples per side (default 4096)");
  fleet_bench::add_list_option(app, "--threads", threads, "thread counts (default 1,2)");
  std::vector<std::string> rest;
  if (const auto status = fleet_bench::parse_with_benchmark_flags(app, argc, argv, rest))
    return *status;
  bool console = true;
  for (const std::string& a : rest)
    if (a.rfind("--benchmark_format=", 0) == 0 && a != "--benchmark_format=console")
      console = false;
  std::vector<char*> rest_argv;
  for (std::string& a : rest) rest_argv.push_back(a.data());
  int rest_argc = static_cast<int>(rest_argv.size());
  rest_argv.push_back(nullptr);
  register_all(sizes, image_sizes, threads);
  benchmark::Initialize(&rest_argc, rest_argv.data());
  if (benchmark::ReportUnrecognizedArguments(rest_argc, rest_argv.data())) return 1;
  if (console) {
    // The summary needs the console format (other formats go to scripts, which can sum).
    summary_reporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
  } else {
    benchmark::RunSpecifiedBenchmarks();
  }
  benchmark::Shutdown();
  return 0;
}
