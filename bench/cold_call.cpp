// The first extraction in a fresh process against the warm, re-executed one (issue 35): every
// sample is a new process (this program run again with --child), which generates or reads the
// volume (not timed), then times one cold flying_edges_3d (its scratch, its output and the SMP
// backend's threads all new) and --warm-reps more into the same mesh and workspace. Reports, per
// volume, the medians over the processes of the cold and the warm call, their ratio, the page
// faults the cold call took beyond the warm one and what each cost.
//
//   bench_cold_call [--sizes 256] [--fields sphere,gyroid,wavelet,tangle,mri] [--threads 2]
//                   [--processes 9] [--warm-reps 5] [--normals on|off] [--prewarm]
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
int child(const std::string& field, int n, bool normals, int warm_reps, bool prewarm) {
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
    fleet::flying_edges_3d(view, o, mesh, &ws);
    warm.push_back(std::chrono::duration<double, std::milli>(clock::now() - t0).count());
    faults.push_back(minor_faults() - f0);
  }
  std::printf("%.4f %.4f %ld %ld %lld\n", s.cold_ms, fleet_bench::median(warm), s.cold_faults,
              *std::max_element(faults.begin(), faults.end()), s.triangles);
  return 0;
}

sample run_child(const std::string& self, const std::string& field, int n, int threads,
                 bool normals, int warm_reps, bool prewarm) {
  const std::string cmd = "FLEET_NUM_THREADS=" + std::to_string(threads) + " '" + self +
                          "' --child --fields " + field + " --sizes " + std::to_string(n) +
                          " --normals " + (normals ? "on" : "off") + " --warm-reps " +
                          std::to_string(warm_reps) + (prewarm ? " --prewarm" : "");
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
  bool is_child = false, prewarm = false;
  fleet_bench::add_volume_options(app, sizes, fields, "per axis", "data_gen fields, or mri (the MRI head)");
  app.add_option("--threads", threads, "threads (default 2)");
  app.add_option("--processes", processes, "fresh processes per volume (default 9)");
  app.add_option("--warm-reps", warm_reps, "warm calls after the cold one (default 5)");
  app.add_option("--normals", normals, "on or off (default on)")->check(CLI::IsMember({"on", "off"}));
  app.add_flag("--prewarm", prewarm,
               "run a small extraction before the cold one (the process's one-time costs paid)");
  app.add_flag("--child", is_child, "(internal) measure once and print one line");
  if (const auto status = fleet_bench::parse(app, argc, argv)) return *status;
  if (is_child) return child(fields.front(), sizes.front(), normals == "on", warm_reps, prewarm);

  const std::string self = "/proc/" + std::to_string(getpid()) + "/exe";
  char path[4096] = {};
  const ssize_t len = readlink(self.c_str(), path, sizeof path - 1);
  if (len <= 0) throw std::runtime_error("cannot find this program's path");
  std::printf("threads %d, normals %s, backend %s, %d fresh processes per volume%s, medians\n",
              threads, normals.c_str(), fleet::smp::backend_name(fleet::smp::current_backend()),
              processes, prewarm ? " (each prewarmed on a 24^3 sphere)" : "");
  std::printf("%-16s %10s %9s %9s %6s %12s %12s\n", "volume", "triangles", "cold ms", "warm ms",
              "ratio", "extra faults", "us per fault");
  for (const std::string& field : fields)
    for (int n : sizes) {
      if (field == "mri" && n != sizes.front()) continue;
      std::vector<double> cold, warm, ratio;
      std::vector<long> extra;
      long long triangles = 0;
      for (int p = 0; p < processes; ++p) {
        const sample s = run_child(path, field, n, threads, normals == "on", warm_reps, prewarm);
        cold.push_back(s.cold_ms);
        warm.push_back(s.warm_ms);
        ratio.push_back(s.cold_ms / s.warm_ms);
        extra.push_back(s.cold_faults - s.warm_faults);
        triangles = s.triangles;
      }
      std::sort(extra.begin(), extra.end());
      const long faults = extra[extra.size() / 2];
      const double c = fleet_bench::median(cold), w = fleet_bench::median(warm);
      const std::string name = field == "mri" ? "mri" : field + " " + std::to_string(n) + "^3";
      std::printf("%-16s %10lld %9.2f %9.2f %6.2f %12ld %12.2f\n", name.c_str(), triangles, c, w,
                  fleet_bench::median(ratio), faults, faults > 0 ? 1e3 * (c - w) / double(faults) : 0.0);
    }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "bench_cold_call: %s\n", e.what());
  return 1;
}
