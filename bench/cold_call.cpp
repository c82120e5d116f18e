// The first extraction in a fresh process against the warm, re-executed one (issue 35): every
// sample is a new process (this program run again with --child), which generates or reads the
// volume (not timed), then times one cold flying_edges_3d (its scratch, its output and the SMP
// backend's threads all new) and --warm-reps more into the same mesh and workspace. Reports, per
// volume, the medians over the processes of the cold and the warm call, their ratio, the page
// faults the cold call took beyond the warm one and what each cost.
//
//   bench_cold_call [--sizes 256] [--fields sphere,gyroid,wavelet,tangle,mri] [--threads 2]
//                   [--processes 9] [--warm-reps 5] [--normals on|off] [--prewarm]
//                   [--backends tbb,openmp] [--warm-up] [--prepare MB]
// FLEET_COLD_PASSES=1 also prints, from each process, the cold and the last warm call's passes.
// "extra faults" counts the cold call's page faults beyond a warm call's, the pages populated in
// one call (fleet::detail::prefault_bytes) included; "us per fault" divides the cold call's extra
// time by them.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "bench_util.h"
#include "fleet/data_gen.h"
#include "fleet/flying_edges.h"
#include "fleet/smp.h"
#include "io/volume_reader.h"

namespace {

long minor_faults() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}

struct sample {
  double cold_ms = 0, warm_ms = 0;
  long cold_faults = 0, warm_faults = 0;
  long long triangles = 0;
};

// One process's measurement, printed as one line for the driver.
int child(const std::string& field, int n, bool normals, int warm_reps, bool prewarm,
          bool warm_up, int prepare_mb) {
  // As the fleet command, `import fleet` and the VTK filters do: the backend's threads start
  // (and, prepared, memory is faulted in and the code paged in) while the volume is made.
  if (prepare_mb > 0)
    fleet::prepare_first_extraction(std::size_t(prepare_mb) << 20);
  else if (warm_up)
    fleet::smp::warm_up();
  fleet::data_gen::volume generated;
  fleet::io::volume read;
  fleet::volume_view view;
  double iso = 0;
  if (field == "mri") {
    const std::string path = fleet::data_gen::find_mri_volume();
    if (path.empty()) throw std::runtime_error("no MRI volume found (insighttoolkit5-examples)");
    read = fleet::io::read_volume(path);
    view = read.view;
    iso = 30.0;
  } else {
    fleet_bench::generated_field g = fleet_bench::generate(field, {n, n, n}, 8);
    generated = std::move(g.volume);
    view = generated.view();
    iso = g.iso;
  }
  fleet::contour_options o;
  o.values = {iso};
  o.compute_normals = normals;
  o.compute_scalars = false;
  if (prewarm) {
    // The process's one-time costs (the SMP backend's threads, the core's code paged in) paid
    // on a small volume first: what is left of the cold call is its fresh memory.
    const auto small = fleet_bench::generate("sphere", {24, 24, 24}, 8);
    fleet::contour_options so = o;
    so.values = {small.iso};
    fleet::triangle_mesh m;
    fleet::flying_edges_3d(small.volume.view(), so, m);
  }
  fleet::triangle_mesh mesh;
  fleet::contour_workspace ws;
  sample s;
  using clock = std::chrono::steady_clock;
  long f0 = minor_faults();
  auto t0 = clock::now();
  const fleet::contour_stats st = fleet::flying_edges_3d(view, o, mesh, &ws);
  s.cold_ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
  s.cold_faults = minor_faults() - f0;
  s.triangles = st.cells;
  if (std::getenv("FLEET_COLD_PASSES"))
    std::fprintf(stderr, "cold passes: classify %.3f count %.3f allocate %.3f generate %.3f ms\n",
                 1e3 * st.seconds_classify, 1e3 * st.seconds_count, 1e3 * st.seconds_allocate,
                 1e3 * st.seconds_generate);
  std::vector<double> warm;
  std::vector<long> faults;
  for (int r = 0; r < warm_reps; ++r) {
    f0 = minor_faults();
    t0 = clock::now();
    const fleet::contour_stats ws_st = fleet::flying_edges_3d(view, o, mesh, &ws);
    if (std::getenv("FLEET_COLD_PASSES") && r + 1 == warm_reps)
      std::fprintf(stderr, "warm passes: total %.3f classify %.3f count %.3f allocate %.3f generate %.3f ms\n", 1e3 * ws_st.seconds_total,
                   1e3 * ws_st.seconds_classify, 1e3 * ws_st.seconds_count,
                   1e3 * ws_st.seconds_allocate, 1e3 * ws_st.seconds_generate);
    warm.push_back(std::chrono::duration<double, std::milli>(clock::now() - t0).count());
    faults.push_back(minor_faults() - f0);
  }
  std::printf("%.4f %.4f %ld %ld %lld\n", s.cold_ms, fleet_bench::median(warm), s.cold_faults,
              *std::max_element(faults.begin(), faults.end()), s.triangles);
  return 0;
}

sample run_child(const std::string& self, const std::string& backend, const std::string& field,
                 int n, int threads, bool normals, int warm_reps, bool prewarm, bool warm_up,
                 int prepare_mb) {
  const std::string cmd = "FLEET_BACKEND=" + backend + " FLEET_NUM_THREADS=" +
                          std::to_string(threads) + " '" + self +
                          "' --child --fields " + field + " --sizes " + std::to_string(n) +
                          " --normals " + (normals ? "on" : "off") + " --warm-reps " +
                          std::to_string(warm_reps) + (prewarm ? " --prewarm" : "") +
                          (warm_up ? " --warm-up" : "") + " --prepare " +
                          std::to_string(prepare_mb);
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
  sample s;
  if (!p || std::fscanf(p.get(), "%lf %lf %ld %ld %lld", &s.cold_ms, &s.warm_ms, &s.cold_faults,
                        &s.warm_faults, &s.triangles) != 5)
    throw std::runtime_error("the child process failed: " + cmd);
  return s;
}

}  // namespace

int main(int argc, char** argv) try {
  CLI::App app("The first extraction in a fresh process against the warm one; medians over processes.",
               "bench_cold_call");
  std::vector<int> sizes{256};
  std::vector<std::string> fields{"sphere", "gyroid", "wavelet", "tangle", "mri"};
  int threads = 2, processes = 9, warm_reps = 5;
  std::string normals = "on";
  std::vector<std::string> backends{fleet::smp::backend_name(fleet::smp::current_backend())};
  bool is_child = false, prewarm = false, warm_up = false;
  int prepare_mb = 0;
  fleet_bench::add_volume_options(app, sizes, fields, "per axis", "data_gen fields, or mri (the MRI head)");
  app.add_option("--threads", threads, "threads (default 2)")->check(fleet::cli::integer_in(1, 1024));
  app.add_option("--processes", processes, "fresh processes per volume (default 9)")
      ->check(fleet::cli::integer_in(1, 1000));
  app.add_option("--warm-reps", warm_reps, "warm calls after the cold one (default 5)")
      ->check(fleet::cli::integer_in(1, 1000));
  app.add_option("--normals", normals, "on or off (default on)")->check(CLI::IsMember({"on", "off"}));
  fleet_bench::add_list_option(app, "--backends", backends,
                               "SMP backends, interleaved process by process (default: $FLEET_BACKEND's)");
  app.add_flag("--prewarm", prewarm,
               "run a small extraction before the cold one (the process's one-time costs paid)");
  app.add_flag("--warm-up", warm_up,
               "call fleet::smp::warm_up() before making the volume, as the 2D and plane-cut "
               "VTK filters do");
  app.add_option("--prepare", prepare_mb,
                 "call fleet::prepare_first_extraction(MB MiB) before making the volume, as the "
                 "fleet command, the Python module and the 3D VTK filters do (0: not; default 0)")
      ->check(fleet::cli::integer_in(0, 4096));
  app.add_flag("--child", is_child, "(internal) measure once and print one line");
  if (const auto status = fleet_bench::parse(app, argc, argv)) return *status;
  if (is_child) return child(fields.front(), sizes.front(), normals == "on", warm_reps, prewarm, warm_up,
                             prepare_mb);

  const std::string self = "/proc/" + std::to_string(getpid()) + "/exe";
  char path[4096] = {};
  const ssize_t len = readlink(self.c_str(), path, sizeof path - 1);
  if (len <= 0) throw std::runtime_error("cannot find this program's path");
  std::string first;
  if (prewarm)
    first = " (each prewarmed on a 24^3 sphere)";
  else if (prepare_mb > 0)
    first = " (prepare_first_extraction(" + std::to_string(prepare_mb) + " MiB) first)";
  else if (warm_up)
    first = " (smp::warm_up() first)";
  std::printf("threads %d, normals %s, %d fresh processes per volume and backend%s, medians\n",
              threads, normals.c_str(), processes, first.c_str());
  std::printf("%-16s %-10s %10s %9s %9s %6s %12s %12s\n", "volume", "backend", "triangles",
              "cold ms", "warm ms", "ratio", "extra faults", "us per fault");
  for (const std::string& field : fields)
    for (int n : sizes) {
      if (field == "mri" && n != sizes.front()) continue;
      const std::size_t nb = backends.size();
      std::vector<std::vector<double>> cold(nb), warm(nb), ratio(nb);
      std::vector<std::vector<long>> extra(nb);
      long long triangles = 0;
      // Backends take turns, process by process, so that the machine's drift hits them alike.
      for (int p = 0; p < processes; ++p)
        for (std::size_t b = 0; b < nb; ++b) {
          const sample s = run_child(path, backends[b], field, n, threads, normals == "on",
                                     warm_reps, prewarm, warm_up, prepare_mb);
          cold[b].push_back(s.cold_ms);
          warm[b].push_back(s.warm_ms);
          ratio[b].push_back(s.cold_ms / s.warm_ms);
          extra[b].push_back(s.cold_faults - s.warm_faults);
          triangles = s.triangles;
        }
      const std::string name = field == "mri" ? "mri" : field + " " + std::to_string(n) + "^3";
      for (std::size_t b = 0; b < nb; ++b) {
        std::sort(extra[b].begin(), extra[b].end());
        const long faults = extra[b][extra[b].size() / 2];
        const double c = fleet_bench::median(cold[b]), w = fleet_bench::median(warm[b]);
        std::printf("%-16s %-10s %10lld %9.2f %9.2f %6.2f %12ld %12.2f\n", name.c_str(),
                    backends[b].c_str(), triangles, c, w, fleet_bench::median(ratio[b]), faults,
                    faults > 0 ? 1e3 * (c - w) / double(faults) : 0.0);
      }
      for (std::size_t b = 1; b < nb; ++b)
        std::printf("%-16s %s / %s: warm %.3f, cold %.3f\n", name.c_str(), backends[b].c_str(),
                    backends[0].c_str(), fleet_bench::median(warm[b]) / fleet_bench::median(warm[0]),
                    fleet_bench::median(cold[b]) / fleet_bench::median(cold[0]));
    }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "bench_cold_call: %s\n", e.what());
  return 1;
}
