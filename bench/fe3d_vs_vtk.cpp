// vtkFleetFlyingEdges3D against vtkFlyingEdges3D (VTK's TBB backend at the same thread count),
// in one process, on the same volumes: the table of issue 3.
//
//   bench_fe3d_vs_vtk [--sizes 256,384] [--fields sphere,gyroid,wavelet,tangle,mri]
//                     [--threads 1,2] [--reps 7] [--min-ms 250] [--csv FILE] [--markdown FILE]
//
// For each volume, thread count, normals off/on and buffer mode, the two filters run
// interleaved (Fleet, VTK, Fleet, VTK, ...) after one warm-up each; the median and minimum of the
// repetitions are reported with the ratio of medians. A cell whose runs are short repeats more
// (up to 51 times, an odd count) so that each filter's repetitions span about --min-ms: a median
// of a few millisecond-long runs is not steady. "reused" re-executes one filter object after
// Modified(); "fresh" builds a new filter (and so new output memory) for every run. Triangle counts
// of the two filters must agree, or the run fails.
//
// Memory: by default glibc is told to keep freed memory (no mmap for large blocks, no trimming),
// so vtkFlyingEdges3D's fresh output arrays come from warm heap pages: VTK at its best. With
// --glibc-default it runs as a plain process does, where every large VTK array is a fresh mmap
// and pays its page faults. Fleet's large blocks come from its own cache either way.
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkNIFTIImageReader.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_util.h"
#include "bench_vtk.h"
#include "fleet/data_gen.h"
#include "fleet/version.h"
#include "fleet/vtk/vtkFleetFlyingEdges3D.h"
#include "vtk_smp_shim.h"

namespace {

struct volume_case {
  std::string name;
  vtkSmartPointer<vtkImageData> image;
  double iso;
  fleet::data_gen::volume storage;  // keeps generated samples alive
};

volume_case make_case(const std::string& field, int n) {
  volume_case c;
  if (field == "mri") {
    const std::string path = fleet::data_gen::find_mri_volume();
    if (path.empty()) throw std::runtime_error("no MRI volume found (insighttoolkit5-examples)");
    vtkNew<vtkNIFTIImageReader> r;
    r->SetFileName(path.c_str());
    r->Update();
    c.image = r->GetOutput();
    c.iso = 30.0;
    int d[3];
    c.image->GetDimensions(d);
    c.name = "mri " + std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]);
    return c;
  }
  fleet_bench::generated_field g = fleet_bench::generate(field, {n, n, n}, 8);
  c.storage = std::move(g.volume);
  c.iso = g.iso;
  c.image = fleet_bench::image_of(c.storage.view());  // no copy
  c.name = field + " " + std::to_string(n) + "^3";
  return c;
}

struct row {
  std::string volume;
  int threads;
  bool normals;
  bool fresh;
  long long triangles;
  double fleet_med, fleet_min, vtk_med, vtk_min;
};

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes{256, 384};
  std::vector<std::string> fields{"sphere", "gyroid", "wavelet", "tangle", "mri"};
  std::vector<int> threads{1, 2};
  int reps = 7;
  double min_ms = 250;
  std::string csv, markdown;
  std::string fleet_backend = "tbb";
  bool glibc_default = false;
  fleet::cli::app app(
      "vtkFleetFlyingEdges3D against vtkFlyingEdges3D on the same volumes, in one "
      "process, interleaved; medians and their ratio.",
      "bench_fe3d_vs_vtk");
  fleet_bench::add_volume_options(app, sizes, fields, "per axis",
                                  "data_gen fields, or mri (the MRI head)");
  fleet_bench::add_list_option(app, "--threads", threads, "thread counts (default 1,2)");
  app.add_option("--reps", reps, "repetitions per cell, at least (default 7)")
      ->check(fleet::cli::integer_in(1, 1000));
  app.add_option("--min-ms", min_ms, "time each filter's repetitions span, about (default 250)")
      ->check(fleet::cli::finite_number());
  fleet_bench::add_table_options(app, csv, markdown);
  fleet_bench::add_fleet_backend_option(app, fleet_backend);
  fleet_bench::add_glibc_default_option(app, glibc_default);
  if (const auto status = fleet_bench::parse(app, argc, argv)) return *status;
  if (!glibc_default) fleet_bench::keep_freed_memory();
  std::vector<row> rows;
  for (const std::string& field : fields) {
    for (int n : sizes) {
      if (field == "mri" && n != sizes.front()) continue;  // one real volume, one size
      volume_case vc = make_case(field, n);
      for (int t : threads) {
        if (!fleet_bench::vtk_smp_use("TBB", t)) {
          std::fprintf(stderr, "VTK has no TBB backend\n");
          return 1;
        }
        for (bool normals : {false, true})
          for (bool fresh : {false, true}) {
            vtkSmartPointer<vtkFleetFlyingEdges3D> keep_f;
            vtkSmartPointer<vtkFlyingEdges3D> keep_v;
            auto run_fleet = [&]() {
              if (fresh || !keep_f) {
                keep_f = vtkSmartPointer<vtkFleetFlyingEdges3D>::New();
                keep_f->SetInputData(vc.image);
                keep_f->SetValue(0, vc.iso);
                keep_f->SetComputeNormals(normals);
                keep_f->SetComputeScalars(false);
                keep_f->SetBackend(fleet_backend.c_str());
                keep_f->SetNumberOfThreads(t);
              }
              keep_f->Modified();
              return fleet_bench::time_ms([&] { keep_f->Update(); });
            };
            auto run_vtk = [&]() {
              if (fresh || !keep_v) {
                keep_v = vtkSmartPointer<vtkFlyingEdges3D>::New();
                keep_v->SetInputData(vc.image);
                keep_v->SetValue(0, vc.iso);
                keep_v->SetComputeNormals(normals);
                keep_v->SetComputeScalars(false);
              }
              keep_v->Modified();
              return fleet_bench::time_ms([&] { keep_v->Update(); });
            };
            const double warm_fleet = run_fleet();
            const double warm = std::max(warm_fleet, run_vtk());
            int cell_reps = reps;
            if (warm > 0 && warm * reps < min_ms)
              cell_reps = std::min(51, std::max(reps, static_cast<int>(std::ceil(min_ms / warm)))) | 1;
            std::vector<double> tf, tv;
            for (int r = 0; r < cell_reps; ++r) {
              if (r % 2 == 0) {
                tf.push_back(run_fleet());
                tv.push_back(run_vtk());
              } else {
                tv.push_back(run_vtk());
                tf.push_back(run_fleet());
              }
            }
            const long long tris_f = keep_f->GetOutput()->GetNumberOfCells();
            const long long tris_v = keep_v->GetOutput()->GetNumberOfCells();
            if (tris_f != tris_v) {
              std::fprintf(stderr, "%s: triangle counts differ: Fleet %lld, VTK %lld\n",
                           vc.name.c_str(), tris_f, tris_v);
              return 1;
            }
            row rw{vc.name,
                   t,
                   normals,
                   fresh,
                   tris_f,
                   fleet_bench::median(tf),
                   fleet_bench::minimum(tf),
                   fleet_bench::median(tv),
                   fleet_bench::minimum(tv)};
            rows.push_back(rw);
            std::printf("%-18s threads %d normals %-3s %-6s tris %9lld  fleet %8.2f ms  vtk %8.2f ms  x%.2f\n",
                        rw.volume.c_str(), t, normals ? "on" : "off", fresh ? "fresh" : "reused",
                        rw.triangles, rw.fleet_med, rw.vtk_med, rw.vtk_med / rw.fleet_med);
            std::fflush(stdout);
          }
      }
    }
  }
  std::printf("core copy %s; peak RSS %ld MiB\n", fleet::instruction_set_name(),
              fleet_bench::peak_rss_mib());
  fleet_bench::write_csv(
      csv,
      "volume,threads,normals,buffers,triangles,fleet_median_ms,fleet_min_ms,vtk_median_ms,"
      "vtk_min_ms,speedup",
      rows, [](std::ostream& f, const row& r) {
        f << r.volume << ',' << r.threads << ',' << (r.normals ? "on" : "off") << ','
          << (r.fresh ? "fresh" : "reused") << ',' << r.triangles << ',' << r.fleet_med << ','
          << r.fleet_min << ',' << r.vtk_med << ',' << r.vtk_min << ',' << r.vtk_med / r.fleet_med;
      });
  fleet_bench::write_markdown(
      markdown,
      "| volume | threads | normals | buffers | triangles | Fleet ms (median) | "
      "vtkFlyingEdges3D ms (median) | speed-up |",
      rows, [](const row& r) {
        return fleet_bench::format("| %s | %d | %s | %s | %lld | %.2f | %.2f | %.2fx |",
                                   r.volume.c_str(), r.threads, r.normals ? "on" : "off",
                                   r.fresh ? "fresh" : "reused", r.triangles, r.fleet_med,
                                   r.vtk_med, r.vtk_med / r.fleet_med);
      });
  return 0;
}
