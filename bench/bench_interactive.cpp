// Interactive mode (issue 6): latency of the low-resolution surface at k = 2, 4, 8 (strided and
// averaged), of the full-resolution surface, of an iso-value scrub (20 values in small steps,
// with row min/max and reused buffers) against cold extractions, and of VTK's way (vtkExtractVOI
// with the same sample rate, then vtkFlyingEdges3D), all in one process on the same volume at
// the same thread count (VTK's TBB backend set to it).
//
//   bench_interactive [--sizes 256,512,768] [--fields sphere,gyroid,wavelet,tangle,mri]
//                     [--threads 2] [--reps 5] [--vtk-reps 3] [--no-vtk] [--normals on|off]
//                     [--baseline-ms 9] [--paced-rounds 5]
//
// "mri" is the int16 MRI head of insighttoolkit5-examples resampled up (trilinear) to N^3.
// Medians of the repetitions (after one warm-up); the scrub's per-step median and worst step,
// and the same for a first drag from a new mesh (with how many steps reallocated it) and
// through a new vtkFleetFlyingEdges3D. Each step over 11.1 ms is listed with how long the
// process's threads waited meanwhile for a CPU that another process held (the scheduler's
// run-queue delay, step_timing.h), and how many would still be over with those waits taken off.
// Then the scrub as a headset asks for it (--paced-rounds R, 0 to skip): one step a frame, 11.1
// ms apart, back and forth over the same 20 values R times (38 steps a round), warm.
// The 20 scrub values step by 0.25% of the volume's value range from its suggested iso value.
// The frame budget (11.1 ms, strided, no refinement): a first request, then 20 (or 2 x reps)
// requests at values 0.1% of the range apart; the factor of each, the median and worst request,
// and the margin the session learned from them (interactive_options::frame_budget); then, with
// --paced-rounds, the same session in a frame loop (one request a frame, each result held until
// the next replaces it): how many requests picked each factor, their median and worst.
// At the end, the machine's own baseline (--baseline-ms, 0 to skip): a fixed amount of arithmetic
// (no memory traffic) taking that long, run 500 times through the same SMP backend and thread
// count: its median, 99th percentile and worst run, and how many runs took 2 ms or more over the
// median, and over 11.1 ms (with their waits for a CPU); then 500 more paced like the scrub, one a
// frame. What it shows is the machine's, not Fleet's: the work never changes.
#include <vtkExtractVOI.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkNIFTIImageReader.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bench_util.h"
#include "bench_vtk.h"
#include "fleet/data_gen.h"
#include "fleet/flying_edges.h"
#include "fleet/interactive.h"
#include "fleet/smp.h"
#include "fleet/version.h"
#include "fleet/vtk/vtkFleetFlyingEdges3D.h"
#include "step_timing.h"
#include "vtk_smp_shim.h"

namespace {

using fleet_bench::median;
using fleet_bench::peak_rss_mib;
using fleet_bench::time_ms;

/// A dependent chain of @p n multiply-adds (no memory traffic); its result, so that it is kept.
double arithmetic(std::int64_t n) {
  double x = 1.0;
  for (std::int64_t i = 0; i < n; ++i) x = x * 1.0000001 + 1e-9;
  return x;
}

/// Median of @p reps timed runs after one warm-up.
template <class F>
double median_ms(int reps, F&& f) {
  f();
  std::vector<double> t;
  for (int r = 0; r < reps; ++r) t.push_back(time_ms(f));
  return median(t);
}

struct volume_case {
  std::string name;
  fleet::data_gen::volume storage;
  double iso = 0, lo = 0, hi = 1;
};

/// The MRI head, resampled up to n^3 by trilinear interpolation (rounded to int16), in parallel.
volume_case make_mri(int n) {
  const std::string path = fleet::data_gen::find_mri_volume();
  if (path.empty()) throw std::runtime_error("no MRI volume found (insighttoolkit5-examples)");
  vtkNew<vtkNIFTIImageReader> r;
  r->SetFileName(path.c_str());
  r->Update();
  vtkImageData* img = r->GetOutput();
  int d[3];
  img->GetDimensions(d);
  vtkDataArray* a = img->GetPointData()->GetScalars();
  std::vector<float> src(static_cast<std::size_t>(a->GetNumberOfTuples()));
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i) src[i] = float(a->GetComponent(i, 0));
  volume_case c;
  c.storage = fleet::data_gen::volume({n, n, n}, fleet::scalar_type::int16);
  std::int16_t* out = c.storage.data_as<std::int16_t>();
  fleet::smp::parallel_for(0, std::int64_t(n) * n, 16, [&](std::int64_t b, std::int64_t e) {
    for (std::int64_t row = b; row < e; ++row) {
      const std::int64_t j = row % n, k = row / n;
      const double y = double(j) * (d[1] - 1) / (n - 1), z = double(k) * (d[2] - 1) / (n - 1);
      const int y0 = std::min(int(y), d[1] - 2), z0 = std::min(int(z), d[2] - 2);
      const double fy = y - y0, fz = z - z0;
      for (std::int64_t i = 0; i < n; ++i) {
        const double x = double(i) * (d[0] - 1) / (n - 1);
        const int x0 = std::min(int(x), d[0] - 2);
        const double fx = x - x0;
        auto at = [&](int xi, int yi, int zi) {
          return double(src[std::size_t(xi + d[0] * (yi + std::int64_t(d[1]) * zi))]);
        };
        const double c00 = at(x0, y0, z0) * (1 - fx) + at(x0 + 1, y0, z0) * fx;
        const double c10 = at(x0, y0 + 1, z0) * (1 - fx) + at(x0 + 1, y0 + 1, z0) * fx;
        const double c01 = at(x0, y0, z0 + 1) * (1 - fx) + at(x0 + 1, y0, z0 + 1) * fx;
        const double c11 = at(x0, y0 + 1, z0 + 1) * (1 - fx) + at(x0 + 1, y0 + 1, z0 + 1) * fx;
        const double v = (c00 * (1 - fy) + c10 * fy) * (1 - fz) + (c01 * (1 - fy) + c11 * fy) * fz;
        out[i + n * row] = static_cast<std::int16_t>(std::lround(v));
      }
    }
  });
  c.name = "mri(up) " + std::to_string(n) + "^3";
  c.iso = 30.0;
  const double* rg = a->GetRange();
  c.lo = rg[0];
  c.hi = rg[1];
  return c;
}

volume_case make_case(const std::string& field, int n) {
  if (field == "mri") return make_mri(n);
  fleet_bench::generated_field g = fleet_bench::generate(field, {n, n, n}, 8);
  volume_case c;
  c.storage = std::move(g.volume);
  c.iso = g.iso;
  const auto r = fleet::data_gen::field_range(g.params);
  c.lo = r[0];
  c.hi = r[1];
  c.name = field + " " + std::to_string(n) + "^3";
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes{512, 768};
  std::vector<std::string> fields{"sphere", "gyroid", "wavelet", "mri"};
  int threads = 2, reps = 5, vtk_reps = 3;
  bool run_vtk = true, normals = true;
  double baseline_ms = 9.0;  // about a 256^3 wavelet scrub step here
  int paced_rounds = 5;
  std::string fleet_backend = "tbb";
  fleet::cli::app app(
      "Interactive mode: low-resolution and full-resolution latency, iso-value scrubs, "
      "the frame budget, beside vtkExtractVOI + vtkFlyingEdges3D; medians in ms.",
      "bench_interactive");
  fleet_bench::add_volume_options(app, sizes, fields, "per axis",
                                  "data_gen fields, or mri (the MRI head, resampled)");
  app.add_option("--threads", threads, "threads (default 2)")
      ->check(fleet::cli::integer_in(1, 1024));
  app.add_option("--reps", reps, "repetitions (default 5)")->check(fleet::cli::integer_in(1, 1000));
  app.add_option("--vtk-reps", vtk_reps, "repetitions of VTK's way (default 3)")
      ->check(fleet::cli::integer_in(0, 1000));
  app.add_flag_callback(
      "--no-vtk", [&] { run_vtk = false; }, "skip VTK's way");
  app.add_option_function<std::string>(
         "--normals", [&](const std::string& v) { normals = v != "off"; },
         "normals on or off (default on)")
      ->check(CLI::IsMember({"on", "off"}).description(""))
      ->type_name("on|off");
  app.add_option("--baseline-ms", baseline_ms,
                 "length of the machine baseline's fixed work, 0 to skip (default 9)")
      ->check(fleet::cli::finite_number());
  app.add_option("--paced-rounds", paced_rounds, "rounds of the paced scrub, 0 to skip (default 5)")
      ->check(fleet::cli::integer_in(0, 1000));
  fleet_bench::add_fleet_backend_option(app, fleet_backend);
  if (const auto status = fleet_bench::parse(app, argc, argv)) return *status;
  fleet_bench::keep_freed_memory();
  fleet::smp::scoped_backend scope(fleet::smp::parse_backend(fleet_backend), threads);
  if (run_vtk && !fleet_bench::vtk_smp_use("TBB", threads)) {
    std::fprintf(stderr, "VTK's TBB backend is not available\n");
    return 1;
  }
  std::printf("threads %d, normals %s, reps %d (VTK %d), core copy %s, Fleet's backend %s, medians in ms\n",
              threads, normals ? "on" : "off", reps, vtk_reps, fleet::instruction_set_name(),
              fleet_backend.c_str());
  try {
    for (int n : sizes)
      for (const std::string& field : fields) {
        volume_case c = make_case(field, n);
        const fleet::volume_view full = c.storage.view();
        fleet::contour_options o;
        o.values = {c.iso};
        o.compute_normals = normals;
        o.compute_scalars = false;
        fleet::triangle_mesh mesh;
        fleet::contour_workspace ws;
        std::printf("\n%s  iso %g\n", c.name.c_str(), c.iso);

        // Full resolution, warm buffers, no metadata.
        fleet::contour_stats st;
        const double t_full = median_ms(reps, [&] { st = fleet::flying_edges_3d(full, o, mesh, &ws); });
        std::printf("  %-34s %9.2f ms  %10lld tris\n", "full resolution (k=1)", t_full,
                    (long long)st.cells);

        // Low resolution, strided and averaged, with the level's row metadata (as a session).
        fleet::volume_pyramid pyr(full);
        for (int k : {2, 4, 8}) {
          const fleet::sample_rate r{k, k, k};
          const fleet::volume_view sv = fleet::strided_view(full, r);
          const fleet::row_minmax sr(sv);
          fleet::contour_options ol = o;
          ol.ranges = &sr;
          fleet::triangle_mesh m;
          fleet::contour_workspace w;
          const double t_s = median_ms(reps, [&] { st = fleet::flying_edges_3d(sv, ol, m, &w); });
          const long long tris_s = st.cells;
          // The session's default: the strided samples copied compact once (compact_copy).
          fleet::buffer<std::byte> copy;
          fleet::volume_view cv;
          const double t_copy = time_ms([&] { cv = fleet::compact_copy(sv, copy); });
          const fleet::row_minmax cr(cv);
          ol.ranges = &cr;
          const double t_c = median_ms(reps, [&] { st = fleet::flying_edges_3d(cv, ol, m, &w); });
          std::printf("  k=%d strided, compact copy %8.3f ms (copied once in %.1f ms, %.1f MiB)\n", k,
                      t_c, t_copy, double(copy.size()) / (1 << 20));
          fleet::volume_view av;
          const double t_build = time_ms([&] { av = pyr.level(r); });
          const fleet::row_minmax ar(av);
          ol.ranges = &ar;
          const double t_a = median_ms(reps, [&] { st = fleet::flying_edges_3d(av, ol, m, &w); });
          std::printf("  k=%d strided in place %8.3f ms (%lld tris)   averaged %8.3f ms (%lld tris; level built once in %.0f ms)\n",
                      k, t_s, tris_s, t_a, (long long)st.cells, t_build);
          if (run_vtk) {
            auto img = fleet_bench::image_of(full);
            std::vector<double> tv;
            long long vtk_tris = 0;
            for (int rep = 0; rep <= vtk_reps; ++rep) {
              vtkNew<vtkExtractVOI> voi;
              voi->SetInputData(img);
              voi->SetVOI(img->GetExtent());
              voi->SetSampleRate(k, k, k);
              vtkNew<vtkFlyingEdges3D> fe;
              fe->SetInputConnection(voi->GetOutputPort());
              fe->SetValue(0, c.iso);
              fe->SetComputeNormals(normals);
              fe->SetComputeScalars(false);
              const double t = time_ms([&] { fe->Update(); });
              vtk_tris = fe->GetOutput()->GetNumberOfPolys();
              if (rep > 0) tv.push_back(t);
            }
            std::printf("        vtkExtractVOI + vtkFlyingEdges3D %8.3f ms (%lld tris)  -> Fleet strided %.1fx faster\n",
                        median(tv), vtk_tris, median(tv) / t_s);
          }
        }

        // Scrub: 20 values in small steps, with metadata and reused buffers, against cold calls.
        const fleet::row_minmax ranges(full);
        const double t_meta = time_ms([&] { fleet::row_minmax again(full); });
        std::vector<fleet_bench::step_time> warm_steps;
        std::vector<double> cold;
        fleet::contour_options os = o;
        os.ranges = &ranges;
        for (int rep = 0; rep < std::max(1, reps / 2); ++rep)
          for (int s = 0; s < 20; ++s) {
            os.values = {c.iso + (c.hi - c.lo) * 0.0025 * s};
            warm_steps.push_back(
                fleet_bench::time_step([&] { fleet::flying_edges_3d(full, os, mesh, &ws); }));
            fleet::contour_options oc = os;
            oc.ranges = nullptr;
            cold.push_back(time_ms([&] {
              fleet::triangle_mesh fresh;
              fleet::flying_edges_3d(full, oc, fresh);
            }));
          }
        const std::vector<double> warm = fleet_bench::times_of(warm_steps);
        std::printf("  scrub, 20 values: per step median %.2f ms, worst %.2f ms, of %zu steps %s (row min/max + reused buffers; metadata built once in %.0f ms)\n",
                    median(warm), *std::max_element(warm.begin(), warm.end()), warm.size(),
                    fleet_bench::over_budget(warm_steps).c_str(), t_meta);
        {
          // The same 20 steps once more, from a new mesh and workspace and without cold calls in
          // between: a session's first drag, where a surface that grows at each step makes the
          // mesh take new (not yet faulted-in) memory whenever it outgrows its buffers.
          fleet::triangle_mesh first_mesh;
          fleet::contour_workspace first_ws;
          std::vector<fleet_bench::step_time> first_steps;
          int regrown = 0;
          for (int s = 0; s < 20; ++s) {
            os.values = {c.iso + (c.hi - c.lo) * 0.0025 * s};
            const std::size_t cap = first_mesh.cells.capacity(), pcap = first_mesh.points.capacity();
            first_steps.push_back(fleet_bench::time_step(
                [&] { fleet::flying_edges_3d(full, os, first_mesh, &first_ws); }));
            if (s > 0 && (first_mesh.cells.capacity() != cap || first_mesh.points.capacity() != pcap))
              ++regrown;
          }
          first_steps.erase(first_steps.begin());  // step 0: a cold call
          const std::vector<double> first = fleet_bench::times_of(first_steps);
          std::printf("                    first drag (new mesh; step 0 is a cold call): steps 1-19 median %.2f ms, worst %.2f ms, %s; %d of them reallocated the mesh\n",
                      median(first), *std::max_element(first.begin(), first.end()),
                      fleet_bench::over_budget(first_steps).c_str(), regrown);
        }
        {
          // The same first drag through a new vtkFleetFlyingEdges3D (the filter builds its row
          // min/max on its second execution, and grows its output arrays when they are full).
          auto img = fleet_bench::image_of(full);
          vtkNew<vtkFleetFlyingEdges3D> f;
          f->SetInputData(img);
          f->SetComputeNormals(normals);
          f->SetComputeScalars(false);
          f->SetBackend("tbb");
          f->SetNumberOfThreads(threads);
          std::vector<fleet_bench::step_time> steps;
          for (int s = 0; s < 20; ++s) {
            f->SetValue(0, c.iso + (c.hi - c.lo) * 0.0025 * s);
            steps.push_back(fleet_bench::time_step([&] { f->Update(); }));
          }
          const std::vector<fleet_bench::step_time> later(steps.begin() + 2, steps.end());
          const std::vector<double> t_later = fleet_bench::times_of(later);
          std::printf("                    first drag, vtkFleetFlyingEdges3D: step 0 %.2f ms, step 1 %.2f ms, steps 2-19 median %.2f ms, worst %.2f ms, %s\n",
                      steps[0].ms, steps[1].ms, median(t_later),
                      *std::max_element(t_later.begin(), t_later.end()),
                      fleet_bench::over_budget(later).c_str());
        }
        std::printf("                    cold extractions: median %.2f ms, worst %.2f ms  -> %.2fx\n",
                    median(cold), *std::max_element(cold.begin(), cold.end()),
                    median(cold) / median(warm));
        if (paced_rounds > 0) {
          // The scrub as a headset asks for it: one step a frame, 11.1 ms apart, back and forth
          // over the same 20 values, instead of back to back with cold calls in between.
          const std::vector<fleet_bench::step_time> steps =
              fleet_bench::paced(38 * paced_rounds, 11.1, [&](int s) {
                const int v = fleet_bench::back_and_forth(s, 20);
                os.values = {c.iso + (c.hi - c.lo) * 0.0025 * v};
                fleet::flying_edges_3d(full, os, mesh, &ws);
              });
          const std::vector<double> t = fleet_bench::times_of(steps);
          std::printf("                    paced, one step a frame (11.1 ms): of %zu steps median %.2f ms, worst %.2f ms, %s\n",
                      t.size(), median(t), *std::max_element(t.begin(), t.end()),
                      fleet_bench::over_budget(steps).c_str());
        }

        // The frame budget: what a session picks for 11.1 ms.
        fleet::interactive_options io;
        io.frame_budget = 0.0111;
        io.refine = false;
        io.compute_normals = normals;
        fleet::progressive_contour session(full, io);
        const auto res = session.request(c.iso);
        std::vector<double> tb;
        std::string chosen = std::to_string(res.rate[0]);
        for (int rep = 0; rep < std::max(20, 2 * reps); ++rep)
          tb.push_back(time_ms([&] {
            const auto r = session.request(c.iso + (c.hi - c.lo) * 0.001 * rep);
            chosen += ',';
            chosen += std::to_string(r.rate[0]);
          }));
        std::printf("  frame budget 11.1 ms: first request k=%d (predicted %.2f ms); k per request %s; "
                    "request median %.2f ms, worst %.2f ms; margin at the end %.2f\n",
                    res.rate[0], res.predicted_seconds * 1e3, chosen.c_str(), median(tb),
                    *std::max_element(tb.begin(), tb.end()), session.budget_margin());
        if (paced_rounds > 0) {
          // The same session in a frame loop: one request a frame, back and forth over 20 values
          // 0.1% of the range apart, each result held (as a renderer holds what it shows) until
          // the next one replaces it.
          std::map<int, int> picks;
          std::shared_ptr<const fleet::triangle_mesh> shown;
          const std::vector<fleet_bench::step_time> steps =
              fleet_bench::paced(38 * paced_rounds, 11.1, [&](int s) {
                const int v = fleet_bench::back_and_forth(s, 20);
                auto r = session.request(c.iso + (c.hi - c.lo) * 0.001 * v);
                ++picks[r.rate[0]];
                shown = std::move(r.mesh);
              });
          std::string counts;
          for (const auto& [k, count] : picks)
            counts += (counts.empty() ? "" : ", ") + std::to_string(count) + " at k=" + std::to_string(k);
          const std::vector<double> t = fleet_bench::times_of(steps);
          std::printf("                    paced, one request a frame: %s; request median %.2f ms, worst %.2f ms, %s\n",
                      counts.c_str(), median(t), *std::max_element(t.begin(), t.end()),
                      fleet_bench::over_budget(steps).c_str());
        }
        std::printf("  peak RSS so far %ld MiB\n", peak_rss_mib());
      }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_interactive: %s\n", e.what());
    return 1;
  }
  if (baseline_ms > 0) {
    // 64 equal chunks through the backend: each thread takes its share, as a pass does.
    constexpr int kChunks = 64;
    std::vector<double> sink(kChunks);
    auto once_step = [&](std::int64_t per_chunk) {
      return fleet_bench::time_step([&] {
        fleet::smp::parallel_for(0, kChunks, 1, [&](std::int64_t b, std::int64_t e) {
          for (std::int64_t c = b; c < e; ++c) sink[c] = arithmetic(per_chunk);
        });
      });
    };
    auto once = [&](std::int64_t per_chunk) { return once_step(per_chunk).ms; };
    std::int64_t per_chunk = 1024;
    while (once(per_chunk) < baseline_ms / 4) per_chunk *= 2;
    for (int i = 0; i < 2; ++i) {  // settle on the length, from medians of a few runs
      std::vector<double> t;
      for (int r = 0; r < 9; ++r) t.push_back(once(per_chunk));
      per_chunk = std::max<std::int64_t>(1, std::int64_t(double(per_chunk) * baseline_ms / median(t)));
    }
    std::vector<fleet_bench::step_time> runs;
    for (int r = 0; r < 500; ++r) runs.push_back(once_step(per_chunk));
    const std::vector<double> t = fleet_bench::times_of(runs);
    std::vector<double> sorted = t;
    std::sort(sorted.begin(), sorted.end());
    const double med = median(t);
    const auto over = [&](double limit) {
      return std::count_if(t.begin(), t.end(), [&](double v) { return v > limit; });
    };
    std::printf("\nmachine baseline: fixed arithmetic (no memory traffic) through the same backend, "
                "%d threads, 500 runs: median %.2f ms, p99 %.2f ms, worst %.2f ms; "
                "%ld runs over median + 2 ms; %s\n",
                threads, med, sorted[sorted.size() * 99 / 100], sorted.back(),
                long(over(med + 2.0)), fleet_bench::over_budget(runs).c_str());
    if (paced_rounds > 0) {
      const std::vector<fleet_bench::step_time> p =
          fleet_bench::paced(500, 11.1, [&](int) { once(per_chunk); });
      const std::vector<double> tp = fleet_bench::times_of(p);
      std::vector<double> sp = tp;
      std::sort(sp.begin(), sp.end());
      std::printf("machine baseline, paced (one run a frame, 11.1 ms): 500 runs: median %.2f ms, p99 %.2f ms, worst %.2f ms; %s\n",
                  median(tp), sp[sp.size() * 99 / 100], sp.back(),
                  fleet_bench::over_budget(p).c_str());
    }
  }
  std::printf("\npeak RSS %ld MiB\n", peak_rss_mib());
  return 0;
}
