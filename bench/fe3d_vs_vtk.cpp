// vtkFleetFlyingEdges3D against vtkFlyingEdges3D (VTK's TBB backend at the same thread count),
// in one process, on the same volumes: the table of issue 3.
//
//   bench_fe3d_vs_vtk [--sizes 256,384] [--fields sphere,gyroid,wavelet,tangle,mri]
//                     [--threads 1,2] [--reps 7] [--min-ms 250] [--csv FILE] [--markdown FILE]
//
// For each volume, thread count, normals off/on and buffer mode, the two filters run
// interleaved (Fleet, VTK, Fleet, VTK, ...) after one warm-up each; the median and minimum of the
// repetitions are reported with the ratio of medians. A cell whose runs are short repeats more
// (up to 51 times, an odd count) so that each filter's repetitions span about --min-ms: a few
// runs of 1 to 4 ms (the MRI volume) moved by 10% and more from one run of the table to the
// next. "reused" re-executes one filter object after Modified(); "fresh" builds a new filter (and
// so new output memory) for every run.
// Triangle counts of the two filters must agree, or the run fails.
//
// Memory: by default glibc is told to keep freed memory (no mmap for large blocks, no trimming),
// so vtkFlyingEdges3D's fresh output arrays come from warm heap pages: VTK at its best. With
// --glibc-default it runs as a plain process does, where every large VTK array is a fresh mmap
// and pays its page faults (3 to 5 times slower on these machines). Fleet's large blocks come from
// its own cache either way.
#include <malloc.h>
#include <sys/resource.h>

#include <vtkFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNIFTIImageReader.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "fleet/data_gen.h"
#include "fleet/smp.h"
#include "fleet/version.h"
#include "fleet/vtk/vtkFleetFlyingEdges3D.h"
#include "vtk_smp_shim.h"

namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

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
  fleet::data_gen::field_params p;
  p.kind = fleet::data_gen::parse_field_kind(field);
  p.dims = {n, n, n};
  p.periods = 8;
  c.storage = fleet::data_gen::make_field(p);
  c.iso = fleet::data_gen::suggested_iso_value(p);
  const fleet::volume_view v = c.storage.view();
  c.image = vtkSmartPointer<vtkImageData>::New();
  c.image->SetExtent(int(v.extent_begin[0]), int(v.extent_begin[0] + n - 1), int(v.extent_begin[1]),
                     int(v.extent_begin[1] + n - 1), int(v.extent_begin[2]), int(v.extent_begin[2] + n - 1));
  vtkNew<vtkFloatArray> a;
  a->SetName("scalars");
  a->SetArray(static_cast<float*>(const_cast<void*>(v.data)), v.sample_count(), 1);  // no copy
  c.image->GetPointData()->SetScalars(a);
  c.name = field + " " + std::to_string(n) + "^3";
  return c;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

long peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024;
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
  bool glibc_default = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error("missing value after " + a);
      return argv[++i];
    };
    if (a == "--sizes") { sizes.clear(); for (auto& s : split(next())) sizes.push_back(std::stoi(s)); }
    else if (a == "--fields") fields = split(next());
    else if (a == "--threads") { threads.clear(); for (auto& s : split(next())) threads.push_back(std::stoi(s)); }
    else if (a == "--reps") reps = std::stoi(next());
    else if (a == "--min-ms") min_ms = std::stod(next());
    else if (a == "--csv") csv = next();
    else if (a == "--markdown") markdown = next();
    else if (a == "--glibc-default") glibc_default = true;
    else if (a == "--help" || a == "-h") {
      std::puts("bench_fe3d_vs_vtk [--sizes 256,384] [--fields sphere,gyroid,wavelet,tangle,mri] "
                "[--threads 1,2] [--reps 7] [--min-ms 250] [--csv FILE] [--markdown FILE] "
                "[--glibc-default]");
      return 0;
    } else {
      std::fprintf(stderr, "unknown argument %s (try --help)\n", a.c_str());
      return 2;
    }
  }
  if (!glibc_default) {
    mallopt(M_MMAP_MAX, 0);  // every block from the heap, which is never trimmed
    mallopt(M_TRIM_THRESHOLD, -1);
  }
  std::vector<row> rows;
  using clock = std::chrono::steady_clock;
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
                keep_f->SetBackend("tbb");
                keep_f->SetNumberOfThreads(t);
              }
              keep_f->Modified();
              const auto t0 = clock::now();
              keep_f->Update();
              return std::chrono::duration<double, std::milli>(clock::now() - t0).count();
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
              const auto t0 = clock::now();
              keep_v->Update();
              return std::chrono::duration<double, std::milli>(clock::now() - t0).count();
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
            row rw{vc.name, t, normals, fresh, tris_f, median(tf), *std::min_element(tf.begin(), tf.end()),
                   median(tv), *std::min_element(tv.begin(), tv.end())};
            rows.push_back(rw);
            std::printf("%-18s threads %d normals %-3s %-6s tris %9lld  fleet %8.2f ms  vtk %8.2f ms  x%.2f\n",
                        rw.volume.c_str(), t, normals ? "on" : "off", fresh ? "fresh" : "reused",
                        rw.triangles, rw.fleet_med, rw.vtk_med, rw.vtk_med / rw.fleet_med);
            std::fflush(stdout);
          }
      }
    }
  }
  std::printf("core copy %s; peak RSS %ld MiB\n", fleet::instruction_set_name(), peak_rss_mib());
  if (!csv.empty()) {
    std::ofstream f(csv);
    f << "volume,threads,normals,buffers,triangles,fleet_median_ms,fleet_min_ms,vtk_median_ms,vtk_min_ms,speedup\n";
    for (const row& r : rows)
      f << r.volume << ',' << r.threads << ',' << (r.normals ? "on" : "off") << ','
        << (r.fresh ? "fresh" : "reused") << ',' << r.triangles << ',' << r.fleet_med << ','
        << r.fleet_min << ',' << r.vtk_med << ',' << r.vtk_min << ',' << r.vtk_med / r.fleet_med << '\n';
  }
  if (!markdown.empty()) {
    std::ofstream f(markdown);
    f << "| volume | threads | normals | buffers | triangles | Fleet ms (median) | vtkFlyingEdges3D ms (median) | speed-up |\n"
      << "|---|---|---|---|---|---|---|---|\n";
    char buf[512];
    for (const row& r : rows) {
      std::snprintf(buf, sizeof buf, "| %s | %d | %s | %s | %lld | %.2f | %.2f | %.2fx |\n",
                    r.volume.c_str(), r.threads, r.normals ? "on" : "off", r.fresh ? "fresh" : "reused",
                    r.triangles, r.fleet_med, r.vtk_med, r.vtk_med / r.fleet_med);
      f << buf;
    }
  }
  return 0;
}
