// A series of volumes played through Fleet and through a VTK pipeline (issue 33), in one process:
// a moving-phase gyroid (or with --field sphere a beating sphere) of --steps steps of --size^3
// float32 samples,
//   - from memory: flying_edges_3d on each step's samples (what a playback_session does with the
//     steps it holds), and a playback_session whose loader copies the step from memory;
//   - from files in the page cache (written first, read once to warm the cache): numbered .vti
//     (uncompressed appended raw), or with --format nii one 4D .nii: Fleet's series reader then
//     the core, one step after the other (read + contour), reading alone (into one buffer, as
//     the session's loader), contouring alone, and a playback_session that loads step t+1 on
//     its prefetch thread while step t is contoured;
//   - VTK (.vti only): vtkXMLImageDataReader + vtkFlyingEdges3D per step (VTK's TBB backend),
//     the pipeline a VTK or ParaView user runs.
// Normals on, scalars off, both libraries; the same thread count (Fleet's TBB backend). Per-step
// medians over the steps of each run, the median run of --reps.
// Memory: glibc keeps freed memory in one arena (bench_util.h), so both libraries' per-step
// arrays come from warm heap pages; --glibc-default runs as a plain process does (each large
// array a fresh mmap, for VTK's reader and filter and for Fleet's reading through VTK's reader).
#include <vtkFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLImageDataWriter.h>

#include <malloc.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "bench_util.h"
#include "fleet/flying_edges.h"
#include "fleet/playback.h"
#include "fleet/smp.h"
#include "io/nifti4d_header.h"
#include "io/series.h"
#include "vtk_smp_shim.h"

namespace {

namespace fs = std::filesystem;
using fleet_bench::median;
using fleet_bench::time_ms;

std::vector<float> gyroid_step(std::int64_t n, int t, int steps) {
  std::vector<float> v(std::size_t(n * n * n));
  const double w = 2 * 3.14159265358979 * 6 / double(n - 1), ph = 2 * 3.14159265358979 * t / steps;
  std::vector<double> s(n), c(n), sp(n), cp(n);
  for (std::int64_t i = 0; i < n; ++i) {
    s[i] = std::sin(w * i), c[i] = std::cos(w * i);
    sp[i] = std::sin(w * i + ph), cp[i] = std::cos(w * i + ph);
  }
  fleet::smp::parallel_for(0, n, 1, [&](std::int64_t kb, std::int64_t ke) {
    for (std::int64_t k = kb; k < ke; ++k)
      for (std::int64_t j = 0; j < n; ++j)
        for (std::int64_t i = 0; i < n; ++i)
          v[std::size_t(i + n * (j + n * k))] = float(sp[i] * c[j] + s[j] * c[k] + s[k] * cp[i]);
  });
  return v;
}

/// Step @p t of a beating sphere: the distance to the volume's centre less a radius that
/// swings between 0.25 and 0.4 of the side over the series (iso 0), a surface far sparser than
/// the gyroid's.
std::vector<float> sphere_step(std::int64_t n, int t, int steps) {
  std::vector<float> v(std::size_t(n * n * n));
  const double c = 0.5 * double(n - 1);
  const double r = (0.325 + 0.075 * std::sin(2 * 3.14159265358979 * t / steps)) * double(n - 1);
  fleet::smp::parallel_for(0, n, 1, [&](std::int64_t kb, std::int64_t ke) {
    for (std::int64_t k = kb; k < ke; ++k)
      for (std::int64_t j = 0; j < n; ++j)
        for (std::int64_t i = 0; i < n; ++i) {
          const double x = double(i) - c, y = double(j) - c, z = double(k) - c;
          v[std::size_t(i + n * (j + n * k))] = float(std::sqrt(x * x + y * y + z * z) - r);
        }
  });
  return v;
}

struct timings {
  std::vector<double> per_step;  // ms
  double total = 0;              // ms
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Fleet series playback against a VTK per-step pipeline", "bench_series");
  int size = 256, steps = 30, reps = 3;
  std::vector<int> threads{1, 2};
  std::string dir = (fs::temp_directory_path() / "fleet_bench_series").string();
  app.add_option("--size", size, "samples per axis (default 256)");
  app.add_option("--steps", steps, "steps (default 30)");
  app.add_option("--reps", reps, "runs of the whole series per method (default 3)");
  fleet_bench::add_list_option(app, "--threads", threads, "thread counts (default 1,2)");
  app.add_option("--dir", dir, "where the series' files go");
  std::string format = "vti";
  app.add_option("--format", format, "the files: vti (a numbered .vti a step, default) or nii (one 4D .nii)")
      ->check(CLI::IsMember({"vti", "nii"}));
  int prefetch = 2;
  bool verbose = false;
  app.add_option("--prefetch", prefetch, "the playback session's prefetch (default 2)");
  app.add_flag("--verbose", verbose, "each load's time, on stderr");
  bool copy_loader = false;
  app.add_flag("--copy-loader", copy_loader,
               "the session's loader reads each step into a volume of its own and copies it "
               "(read_step + memcpy) instead of read_step_into: the comparison");
  std::string field = "gyroid";
  app.add_option("--field", field, "the series: gyroid (a moving phase, a dense surface; default) or sphere (beating)")
      ->check(CLI::IsMember({"gyroid", "sphere"}));
  bool glibc_default = false;
  fleet_bench::add_glibc_default_option(app, glibc_default);
  if (const auto status = fleet_bench::parse(app, argc, argv)) return *status;
  if (!glibc_default) {
    fleet_bench::keep_freed_memory();
    // One malloc arena for every thread: the prefetch thread's reads then reuse the memory the
    // last step freed, as the main thread's do, instead of faulting in a fresh 2 x 64 MiB each
    // step from a thread arena (measured: 420 ms instead of 17 ms per 256^3 step on this VM).
    mallopt(M_ARENA_MAX, 1);
  }
  const bool sphere = field == "sphere";
  const double iso = sphere ? 0.0 : 0.3;

  std::printf("# bench_series: %d steps of %d^3 float32 (%s), iso %g, normals on\n", steps, size,
              sphere ? "beating sphere" : "moving gyroid", iso);
  std::vector<std::vector<float>> mem;
  for (int t = 0; t < steps; ++t) mem.push_back(sphere ? sphere_step(size, t, steps) : gyroid_step(size, t, steps));
  fs::create_directories(dir);
  const std::string pattern =
      (fs::path(dir) / (format == "nii" ? "steps.nii" : "step_%03d.vti")).string();
  if (format == "nii") {
    fleet::volume_view layout;
    layout.dims = {size, size, size};
    layout.type = fleet::scalar_type::float32;
    const std::string h = fleet::io::nifti4d_header(layout, steps, 1.0);
    std::ofstream f(pattern, std::ios::binary);
    f.write(h.data(), std::streamsize(h.size()));
    for (const auto& step : mem)
      f.write(reinterpret_cast<const char*>(step.data()), std::streamsize(step.size() * sizeof(float)));
    if (!f) {
      std::fprintf(stderr, "cannot write %s\n", pattern.c_str());
      return 1;
    }
  }
  for (int t = 0; format == "vti" && t < steps; ++t) {
    char name[64];
    std::snprintf(name, sizeof name, "step_%03d.vti", t);
    vtkNew<vtkImageData> img;
    img->SetDimensions(size, size, size);
    vtkNew<vtkFloatArray> a;
    a->SetName("g");
    a->SetArray(mem[std::size_t(t)].data(), vtkIdType(mem[std::size_t(t)].size()), 1);
    img->GetPointData()->SetScalars(a);
    vtkNew<vtkXMLImageDataWriter> w;
    w->SetInputData(img);
    w->SetCompressorTypeToNone();
    w->SetDataModeToAppended();
    w->EncodeAppendedDataOff();
    w->SetFileName((fs::path(dir) / name).string().c_str());
    w->Write();
  }
  const fleet::io::series series = fleet::io::open_series(pattern);
  for (int t = 0; t < steps; ++t) (void)fleet::io::read_step(series, t);  // warm the page cache

  fleet::volume_view lay = series.layout;
  std::printf("| threads | method | per-step median ms | series total ms |\n|---|---|---|---|\n");
  for (int th : threads) {
    fleet::smp::scoped_backend scope(fleet::smp::backend::tbb, th);
    if (!fleet_bench::vtk_smp_use("TBB", th)) return 1;
    fleet::contour_options o;
    o.values = {iso};
    o.compute_scalars = false;
    auto run = [&](const char* name, auto&& one_series) {
      std::vector<timings> runs;
      for (int r = 0; r < reps; ++r) runs.push_back(one_series());
      std::sort(runs.begin(), runs.end(), [](const timings& a, const timings& b) { return a.total < b.total; });
      const timings& m = runs[runs.size() / 2];
      std::printf("| %d | %s | %.2f | %.1f |\n", th, name, m.per_step.empty() ? 0.0 : median(m.per_step), m.total);
      std::fflush(stdout);
      return m;
    };
    fleet::triangle_mesh mesh;
    fleet::contour_workspace ws;
    const timings memory = run("Fleet core, steps in memory", [&] {
      timings tm;
      const auto t0 = fleet_bench::clock_type::now();
      for (int t = 0; t < steps; ++t) {
        fleet::volume_view v = lay;
        v.data = mem[std::size_t(t)].data();
        tm.per_step.push_back(time_ms([&] { fleet::flying_edges_3d(v, o, mesh, &ws); }));
      }
      tm.total = fleet_bench::ms_since(t0);
      return tm;
    });
    run("Fleet playback_session, loader copies from memory", [&] {
      fleet::playback_options po;
      po.compute_scalars = false;
      fleet::playback_session s(lay, steps, [&](std::int64_t t, void* out, std::size_t b) {
        std::memcpy(out, mem[std::size_t(t)].data(), b);
      }, po);
      timings tm;
      const auto t0 = fleet_bench::clock_type::now();
      for (int t = 0; t < steps; ++t) tm.per_step.push_back(time_ms([&] { s.request(t, iso); }));
      tm.total = fleet_bench::ms_since(t0);
      return tm;
    });
    // The loader's own work: each step into one buffer (a 4D NIfTI straight from the file, a
    // .vti through its reader and a copy).
    std::vector<std::byte> step_buffer(std::size_t(series.step_bytes()));
    const timings reading = run(format == "nii" ? "Fleet reader alone (4D .nii, page cache, into one buffer)"
                                                : "Fleet reader alone (.vti, page cache, into one buffer)", [&] {
      timings tm;
      const auto t0 = fleet_bench::clock_type::now();
      for (int t = 0; t < steps; ++t)
        tm.per_step.push_back(time_ms([&] {
          fleet::io::read_step_into(series, t, step_buffer.data(), step_buffer.size());
        }));
      tm.total = fleet_bench::ms_since(t0);
      return tm;
    });
    run("Fleet read + contour, one after the other", [&] {
      timings tm;
      const auto t0 = fleet_bench::clock_type::now();
      for (int t = 0; t < steps; ++t)
        tm.per_step.push_back(time_ms([&] {
          const auto v = fleet::io::read_step(series, t);
          fleet::flying_edges_3d(v.view, o, mesh, &ws);
        }));
      tm.total = fleet_bench::ms_since(t0);
      return tm;
    });
    const timings overlapped = run(format == "nii" ? "Fleet playback_session from 4D .nii (read t+1 during t)"
                                                   : "Fleet playback_session from .vti (read t+1 during t)", [&] {
      fleet::playback_options po;
      po.compute_scalars = false;
      po.prefetch = prefetch;
      fleet::playback_session s(lay, steps, [&](std::int64_t t, void* out, std::size_t b) {
        const auto t0 = fleet_bench::clock_type::now();
        if (copy_loader) {
          const auto v = fleet::io::read_step(series, t);
          std::memcpy(out, v.view.data, b);
        } else {
          fleet::io::read_step_into(series, t, out, b);
        }
        if (verbose) std::fprintf(stderr, "load %lld: %.1f ms\n", (long long)t, fleet_bench::ms_since(t0));
      }, po);
      timings tm;
      const auto t0 = fleet_bench::clock_type::now();
      for (int t = 0; t < steps; ++t) tm.per_step.push_back(time_ms([&] { s.request(t, iso); }));
      tm.total = fleet_bench::ms_since(t0);
      return tm;
    });
    if (format == "nii") {
      // VTK's NIfTI reader reads every time point of a 4D file at once: no per-step pipeline.
      std::printf("| %d | ratios | overlapped total / max(read, contour): %.2f; memory per-step median %.2f ms |\n",
                  th, overlapped.total / std::max(reading.total, memory.total), median(memory.per_step));
      continue;
    }
    const timings vtk = run("VTK vtkXMLImageDataReader + vtkFlyingEdges3D", [&] {
      timings tm;
      const auto t0 = fleet_bench::clock_type::now();
      for (int t = 0; t < steps; ++t)
        tm.per_step.push_back(time_ms([&] {
          vtkNew<vtkXMLImageDataReader> r;
          r->SetFileName(series.files[std::size_t(t)].c_str());
          vtkNew<vtkFlyingEdges3D> fe;
          fe->SetInputConnection(r->GetOutputPort());
          fe->SetValue(0, iso);
          fe->SetComputeNormals(true);
          fe->SetComputeScalars(false);
          fe->Update();
        }));
      tm.total = fleet_bench::ms_since(t0);
      return tm;
    });
    std::printf("| %d | ratios | VTK / Fleet from files (overlapped): %.1fx; overlapped total / max(read, contour): %.2f; memory per-step median %.2f ms |\n",
                th, vtk.total / overlapped.total,
                overlapped.total / std::max(reading.total, memory.total), median(memory.per_step));
  }
  fs::remove_all(dir);
  return 0;
}
