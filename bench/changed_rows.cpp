// The changed-rows path (issue 33) against full extractions, in one process: a --size^3 float32
// series of --steps steps of one of two fields (--fields), normals on:
//   - band: a still gyroid (6 periods, iso 0.3: a dense surface everywhere) through which a band
//     of rows moves (the band's rows hold the gyroid at another phase each step; it advances by
//     its own length, so that between two steps exactly --fractions percent of the rows change);
//   - front: fleet gen's front kind (a still gyroid, a third as strong, plus a ramp from -1 to 1
//     that moves along z; iso 0: the surface is the front alone), the ramp's width and step set so
//     that the slices between its old and new place are --fractions percent of the volume.
// Per step:
//   - full: flying_edges_3d on the step (workspace and meshes reused, as a player does);
//   - marks: find_changed_rows between the step and the one before (what a playback_session's
//     prefetch thread does on loading, off the request's path);
//   - changed rows: flying_edges_3d_changed_rows from the step before's surface (with --verbose,
//     its parts and a plain copy of the step before's output: the floor of any path that copies);
//   - playback_session requests (loader copies from memory; each request after wait_prefetch, so
//     the step is held and marked, as in steady play), with changed_rows on and off.
// Per-step medians over the steps of each run, the median run of --reps.
#include <malloc.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "bench_util.h"
#include "fleet/changed_rows.h"
#include "fleet/flying_edges.h"
#include "fleet/playback.h"
#include "fleet/smp.h"

namespace {

using fleet_bench::median;
using fleet_bench::time_ms;

/// The gyroid at phase @p ph, rows [r0, r0 + n) of an n^3 volume (row r = k n + j), into @p v.
void gyroid_rows(std::int64_t n, double ph, std::int64_t r0, std::int64_t count, float* v) {
  const double w = 2 * 3.14159265358979 * 6 / double(n - 1);
  const std::size_t len = static_cast<std::size_t>(n);
  std::vector<double> s(len), c(len), sp(len), cp(len);
  for (std::int64_t i = 0; i < n; ++i) {
    s[std::size_t(i)] = std::sin(w * double(i)), c[std::size_t(i)] = std::cos(w * double(i));
    sp[std::size_t(i)] = std::sin(w * double(i) + ph), cp[std::size_t(i)] = std::cos(w * double(i) + ph);
  }
  fleet::smp::parallel_for(r0, r0 + count, 64, [&](std::int64_t b, std::int64_t e) {
    for (std::int64_t r = b; r < e; ++r) {
      const std::size_t j = std::size_t(r % n), k = std::size_t(r / n);
      float* row = v + std::size_t(r) * std::size_t(n);
      for (std::size_t i = 0; i < std::size_t(n); ++i)
        row[i] = float(sp[i] * c[j] + s[j] * c[k] + s[k] * cp[i]);
    }
  });
}

/// Step @p t of the front field: g / 3 + clamp((z - front) / w, -1, 1), the front at
/// 0.2 + t f / 2 (wrapping within [0.2, 0.8]) and w = f / 4 for a fraction f of slices changing.
void front_step(std::int64_t n, int t, double f, const std::vector<float>& gyroid, float* v) {
  const double w = f / 4, span = 0.6;
  const double front = 0.2 + std::fmod(double(t) * f / 2, span);
  fleet::smp::parallel_for(0, n * n, 64, [&](std::int64_t b, std::int64_t e) {
    for (std::int64_t r = b; r < e; ++r) {
      const double z = double(r / n) / double(n - 1);
      const float ramp = float(std::clamp((z - front) / w, -1.0, 1.0));
      const std::size_t o = std::size_t(r) * std::size_t(n);
      for (std::size_t i = 0; i < std::size_t(n); ++i) v[o + i] = gyroid[o + i] / 3.0f + ramp;
    }
  });
}

struct run_times {
  std::vector<double> full, marks, changed, play_on, play_off;
  std::vector<double> classify, count, allocate, generate;  // the changed-rows path's parts, ms
  double reused = 0;  // rows of cells copied, per step
  double changing = 0;  // rows marked, per step
  double mesh_mib = 0;  // the output's bytes (points, normals, triangles), per step
  std::vector<double> copy;  // a plain copy of the previous output's bytes, ms
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Fleet's changed-rows path against full extractions", "bench_changed_rows");
  int size = 256, steps = 30, reps = 3;
  std::vector<int> threads{1, 2}, fractions{1, 10, 50};
  std::vector<std::string> fields{"band", "front"};
  app.add_option("--size", size, "samples per axis (default 256)");
  app.add_option("--steps", steps, "steps (default 30)");
  app.add_option("--reps", reps, "runs of the whole series per method (default 3)");
  fleet_bench::add_list_option(app, "--threads", threads, "thread counts (default 1,2)");
  fleet_bench::add_list_option(app, "--fractions", fractions, "percent of rows changing per step (default 1,10,50)");
  fleet_bench::add_list_option(app, "--fields", fields, "band, front (default both)");
  bool verbose = false;
  app.add_flag("--verbose", verbose, "the changed-rows path's parts (medians), on stderr");
  if (const auto status = fleet_bench::parse(app, argc, argv)) return *status;
  fleet_bench::keep_freed_memory();
  mallopt(M_ARENA_MAX, 1);  // the prefetch thread reuses freed steps' memory (bench/series.cpp)
  const std::int64_t n = size, rows = n * n;
  const std::size_t samples = std::size_t(n * n * n);

  std::printf("# bench_changed_rows: %d steps of %d^3 float32, normals on, scalars off\n", steps, size);
  std::vector<float> still(samples);
  gyroid_rows(n, 0.0, 0, rows, still.data());
  std::printf("| field | threads | rows changing | full ms | marks ms | changed rows ms | changed / full | "
              "rows of cells reused | output MiB | playback on ms | playback off ms |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& field : fields)
  for (const int pct : fractions) {
    const bool band = field == "band";
    if (!band && field != "front") {
      std::fprintf(stderr, "bench_changed_rows: unknown field %s\n", field.c_str());
      return 2;
    }
    const double iso = band ? 0.3 : 0.0;
    // The band: m rows from t m (mod rows); steps t - 1 and t differ in 2 m rows.
    const std::int64_t m = std::max<std::int64_t>(1, rows * pct / 200);
    std::vector<std::vector<float>> mem(static_cast<std::size_t>(steps));
    for (int t = 0; t < steps; ++t) {
      if (!band) {
        mem[std::size_t(t)].resize(samples);
        front_step(n, t, pct / 100.0, still, mem[std::size_t(t)].data());
        continue;
      }
      mem[std::size_t(t)] = still;
      const std::int64_t b = (std::int64_t(t) * m) % rows;
      const std::int64_t first = std::min(m, rows - b);
      const double ph = 0.5 + 0.37 * t;
      gyroid_rows(n, ph, b, first, mem[std::size_t(t)].data());
      if (first < m) gyroid_rows(n, ph, 0, m - first, mem[std::size_t(t)].data());
    }
    fleet::volume_view lay;
    lay.type = fleet::scalar_type::float32;
    lay.dims = {n, n, n};
    for (const int th : threads) {
      fleet::smp::scoped_backend scope(fleet::smp::backend::tbb, th);
      fleet::contour_options o;
      o.values = {iso};
      o.compute_scalars = false;
      std::vector<run_times> runs;
      for (int rep = 0; rep < reps; ++rep) {
        run_times rt;
        fleet::contour_workspace full_ws, ws;
        fleet::triangle_mesh full_mesh, meshes[2];
        std::vector<std::uint8_t> marks(static_cast<std::size_t>(rows));
        fleet::buffer<std::byte> copy_to;
        auto view = [&](int t) {
          fleet::volume_view v = lay;
          v.data = mem[std::size_t(t)].data();
          return v;
        };
        fleet::flying_edges_3d(view(0), o, meshes[0], &ws);
        fleet::flying_edges_3d(view(0), o, full_mesh, &full_ws);
        for (int t = 1; t < steps; ++t) {
          rt.full.push_back(time_ms([&] { fleet::flying_edges_3d(view(t), o, full_mesh, &full_ws); }));
          rt.marks.push_back(time_ms([&] { fleet::find_changed_rows(view(t - 1), view(t), marks.data()); }));
          rt.changing += double(std::count(marks.begin(), marks.end(), 1)) / double(rows) / double(steps - 1);
          fleet::contour_stats st;
          rt.changed.push_back(time_ms([&] {
            st = fleet::flying_edges_3d_changed_rows(view(t), o, marks.data(), meshes[(t + 1) % 2],
                                                     meshes[t % 2], ws);
          }));
          rt.reused += double(st.rows_reused) / double(steps - 1);
          const fleet::triangle_mesh& pm = meshes[(t + 1) % 2];
          const std::size_t pb = std::size_t(pm.point_count()) * 24, cb = std::size_t(pm.cell_count()) * 12;
          rt.mesh_mib += double(pb + cb) / double(1 << 20) / double(steps - 1);
          // The floor of a copy (--verbose): the previous output's bytes copied whole, on the
          // same threads.
          if (verbose) {
            copy_to.resize(pb + cb);
            rt.copy.push_back(time_ms([&] {
              fleet::smp::parallel_for(0, 64, 1, [&](std::int64_t b, std::int64_t e) {
                for (std::int64_t q = b; q < e; ++q) {
                  const std::size_t p0 = pb * std::size_t(q) / 64, p1 = pb * std::size_t(q + 1) / 64;
                  const std::size_t c0 = cb * std::size_t(q) / 64, c1 = cb * std::size_t(q + 1) / 64;
                  const auto* pts = reinterpret_cast<const std::byte*>(pm.points.data());
                  const auto* nrm = reinterpret_cast<const std::byte*>(pm.normals.data());
                  const auto* ids = reinterpret_cast<const std::byte*>(pm.cells.data());
                  std::memcpy(copy_to.data() + p0 / 2, pts + p0 / 2, p1 / 2 - p0 / 2);
                  std::memcpy(copy_to.data() + pb / 2 + p0 / 2, nrm + p0 / 2, p1 / 2 - p0 / 2);
                  std::memcpy(copy_to.data() + pb + c0, ids + c0, c1 - c0);
                }
              });
            }));
          }
          rt.classify.push_back(1e3 * st.seconds_classify);
          rt.count.push_back(1e3 * st.seconds_count);
          rt.allocate.push_back(1e3 * st.seconds_allocate);
          rt.generate.push_back(1e3 * st.seconds_generate);
        }
        for (const bool on : {true, false}) {
          fleet::playback_options po;
          po.compute_scalars = false;
          po.changed_rows = on;
          fleet::playback_session s(lay, steps, [&](std::int64_t t, void* out, std::size_t b) {
            std::memcpy(out, mem[std::size_t(t)].data(), b);
          }, po);
          for (int t = 0; t < steps; ++t) {
            s.wait_prefetch(10.0);
            const double ms = time_ms([&] { s.request(t, iso); });
            if (t > 0) (on ? rt.play_on : rt.play_off).push_back(ms);
          }
        }
        runs.push_back(std::move(rt));
      }
      std::sort(runs.begin(), runs.end(), [](const run_times& a, const run_times& b) {
        return median(a.changed) < median(b.changed);
      });
      const run_times& r = runs[runs.size() / 2];
      const double cells = double((n - 1) * (n - 1));
      std::printf("| %s | %d | %.1f%% | %.2f | %.2f | %.2f | %.3f | %.1f%% | %.1f | %.2f | %.2f |\n", field.c_str(), th,
                  100.0 * r.changing, median(r.full), median(r.marks), median(r.changed),
                  median(r.changed) / median(r.full), 100.0 * r.reused / cells, r.mesh_mib,
                  median(r.play_on), median(r.play_off));
      if (verbose)
        std::fprintf(stderr, "changed rows, %s, %d threads, %d%%: classify %.2f, count %.2f, allocate %.2f, generate and copy %.2f ms; "
                     "output %.1f MiB, a plain copy of it %.2f ms\n",
                     field.c_str(), th, pct, median(r.classify), median(r.count), median(r.allocate), median(r.generate),
                     r.mesh_mib, median(r.copy));
      std::fflush(stdout);
    }
  }
  std::printf("# peak RSS %ld MiB\n", fleet_bench::peak_rss_mib());
  return 0;
}
