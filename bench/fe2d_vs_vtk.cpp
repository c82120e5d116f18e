// vtkFleetFlyingEdges2D against vtkFlyingEdges2D and vtkMarchingSquares (VTK's TBB backend at the
// same thread count), in one process, on the same images: the table of issue 4.
//
//   bench_fe2d_vs_vtk [--sizes 4096,8192] [--fields sphere,gyroid,wavelet,noise]
//                     [--threads 1,2] [--reps 7] [--ms-reps 3] [--csv FILE] [--markdown FILE]
//
// Each image is a generated field one sample thick (float32, n x n x 1). For every image and
// thread count the methods run interleaved (the order rotates every repetition) after one
// warm-up each; reported are the median and minimum and the ratio of vtkFlyingEdges2D's median
// to each method's. "Fleet core" is flying_edges_2d() into a reused triangle_mesh, "Fleet
// filter" the VTK filter re-executed after Modified() (its arrays reused), "Fleet filter fresh" a
// new filter each run. vtkMarchingSquares (a point locator merges its points) is far slower and
// gets --ms-reps repetitions. Segment counts of Fleet and vtkFlyingEdges2D must agree, or the run
// fails. As in bench_fe3d_vs_vtk, glibc keeps freed memory so VTK's outputs reuse warm pages.
#include <malloc.h>
#include <sys/resource.h>

#include <vtkFlyingEdges2D.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkMarchingSquares.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "fleet/data_gen.h"
#include "fleet/flying_edges_2d.h"
#include "fleet/smp.h"
#include "fleet/vtk/vtkFleetFlyingEdges2D.h"
#include "vtk_smp_shim.h"

namespace {

using clock_type = std::chrono::steady_clock;

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

double ms_since(clock_type::time_point t0) {
  return std::chrono::duration<double, std::milli>(clock_type::now() - t0).count();
}

struct method {
  std::string name;
  std::function<double()> run;  // one execution, its wall time in ms
  std::function<long long()> segments;
  int reps;
  std::vector<double> times;
};

struct row {
  std::string image, method;
  int threads;
  long long segments;
  double med, min, ratio;
};

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes{4096, 8192};
  std::vector<std::string> fields{"sphere", "gyroid", "wavelet", "noise"};
  std::vector<int> threads{1, 2};
  int reps = 7, ms_reps = 3;
  std::string csv, markdown;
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
    else if (a == "--ms-reps") ms_reps = std::stoi(next());
    else if (a == "--csv") csv = next();
    else if (a == "--markdown") markdown = next();
    else if (a == "--help" || a == "-h") {
      std::puts("bench_fe2d_vs_vtk [--sizes 4096,8192] [--fields sphere,gyroid,wavelet,noise] "
                "[--threads 1,2] [--reps 7] [--ms-reps 3] [--csv FILE] [--markdown FILE]");
      return 0;
    } else {
      std::fprintf(stderr, "unknown argument %s (try --help)\n", a.c_str());
      return 2;
    }
  }
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, -1);

  std::vector<row> rows;
  for (const std::string& field : fields)
    for (int n : sizes) {
      fleet::data_gen::field_params p;
      p.kind = fleet::data_gen::parse_field_kind(field);
      p.dims = {n, n, 1};
      p.periods = 32;  // dense contours for the gyroid
      const fleet::data_gen::volume vol = fleet::data_gen::make_field(p);
      const double iso = fleet::data_gen::suggested_iso_value(p);
      const fleet::volume_view view = vol.view();
      auto image = vtkSmartPointer<vtkImageData>::New();
      image->SetExtent(int(view.extent_begin[0]), int(view.extent_begin[0] + n - 1),
                       int(view.extent_begin[1]), int(view.extent_begin[1] + n - 1),
                       int(view.extent_begin[2]), int(view.extent_begin[2]));
      vtkNew<vtkFloatArray> a;
      a->SetName("scalars");
      a->SetArray(static_cast<float*>(const_cast<void*>(view.data)), view.sample_count(), 1);
      image->GetPointData()->SetScalars(a);
      const std::string name = field + " " + std::to_string(n) + "^2";

      for (int t : threads) {
        if (!fleet_bench::vtk_smp_use("TBB", t)) {
          std::fprintf(stderr, "VTK has no TBB backend\n");
          return 1;
        }
        fleet::triangle_mesh core_out;
        fleet::contour_workspace ws;
        vtkSmartPointer<vtkFleetFlyingEdges2D> reused, fresh;
        vtkNew<vtkFlyingEdges2D> vtk_fe;
        vtk_fe->SetInputData(image);
        vtk_fe->SetValue(0, iso);
        // vtkMarchingSquares 9.1 misplaces contours of (and can crash on) an image whose extent
        // does not start at 0: it gets the same image re-based to extent 0, its origin moved so
        // that every sample stays where it was.
        vtkNew<vtkImageData> based;
        based->ShallowCopy(image);
        based->SetExtent(0, n - 1, 0, n - 1, 0, 0);
        based->SetOrigin(view.origin[0] + view.extent_begin[0] * view.spacing[0],
                         view.origin[1] + view.extent_begin[1] * view.spacing[1],
                         view.origin[2] + view.extent_begin[2] * view.spacing[2]);
        vtkNew<vtkMarchingSquares> vtk_ms;
        vtk_ms->SetInputData(based);
        vtk_ms->SetValue(0, iso);
        auto make_fleet = [&]() {
          auto f = vtkSmartPointer<vtkFleetFlyingEdges2D>::New();
          f->SetInputData(image);
          f->SetValue(0, iso);
          f->SetBackend("tbb");
          f->SetNumberOfThreads(t);
          return f;
        };
        reused = make_fleet();
        auto timed_update = [](vtkAlgorithm* f) {
          f->Modified();
          const auto t0 = clock_type::now();
          f->Update();
          return ms_since(t0);
        };
        std::vector<method> methods;
        methods.push_back({"Fleet core",
                           [&]() {
                             fleet::smp::scoped_backend scope(fleet::smp::Backend::tbb, t);
                             fleet::contour_2d_options o;
                             o.values = {iso};
                             const auto t0 = clock_type::now();
                             fleet::flying_edges_2d(view, o, core_out, &ws);
                             return ms_since(t0);
                           },
                           [&]() { return (long long)core_out.cell_count(); }, reps, {}});
        methods.push_back({"Fleet filter", [&]() { return timed_update(reused); },
                           [&]() { return (long long)reused->GetOutput()->GetNumberOfLines(); },
                           reps, {}});
        methods.push_back({"Fleet filter fresh",
                           [&]() {
                             fresh = make_fleet();
                             return timed_update(fresh);
                           },
                           [&]() { return (long long)fresh->GetOutput()->GetNumberOfLines(); },
                           reps, {}});
        methods.push_back({"vtkFlyingEdges2D", [&]() { return timed_update(vtk_fe); },
                           [&]() { return (long long)vtk_fe->GetOutput()->GetNumberOfLines(); },
                           reps, {}});
        if (ms_reps > 0)
          methods.push_back({"vtkMarchingSquares", [&]() { return timed_update(vtk_ms); },
                             [&]() { return (long long)vtk_ms->GetOutput()->GetNumberOfLines(); },
                             ms_reps, {}});
        for (method& m : methods) m.run();  // warm-up
        for (int r = 0; r < reps; ++r)
          for (std::size_t k = 0; k < methods.size(); ++k) {
            method& m = methods[(k + r) % methods.size()];
            if (static_cast<int>(m.times.size()) < m.reps) m.times.push_back(m.run());
          }
        const long long ref_segments = methods[3].segments();
        const double ref = median(methods[3].times);
        for (method& m : methods) {
          const long long segs = m.segments();
          if (m.name.rfind("Fleet", 0) == 0 && segs != ref_segments) {
            std::fprintf(stderr, "%s: segment counts differ: %s %lld, vtkFlyingEdges2D %lld\n",
                         name.c_str(), m.name.c_str(), segs, ref_segments);
            return 1;
          }
          const double med = median(m.times);
          rows.push_back({name, m.name, t, segs, med,
                          *std::min_element(m.times.begin(), m.times.end()), ref / med});
          std::printf("%-14s threads %d  %-20s segments %9lld  median %9.2f ms  min %9.2f ms  x%.2f\n",
                      name.c_str(), t, m.name.c_str(), segs, med, rows.back().min, ref / med);
        }
        std::fflush(stdout);
      }
    }
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  std::printf("peak RSS %ld MiB\n", u.ru_maxrss / 1024);
  if (!csv.empty()) {
    std::ofstream f(csv);
    f << "image,threads,method,segments,median_ms,min_ms,speedup_vs_vtkFlyingEdges2D\n";
    for (const row& r : rows)
      f << r.image << ',' << r.threads << ',' << r.method << ',' << r.segments << ',' << r.med
        << ',' << r.min << ',' << r.ratio << '\n';
  }
  if (!markdown.empty()) {
    std::ofstream f(markdown);
    f << "| image | threads | method | segments | median ms | min ms | vs vtkFlyingEdges2D |\n"
      << "|---|---|---|---|---|---|---|\n";
    char buf[512];
    for (const row& r : rows) {
      std::snprintf(buf, sizeof buf, "| %s | %d | %s | %lld | %.2f | %.2f | %.2fx |\n",
                    r.image.c_str(), r.threads, r.method.c_str(), r.segments, r.med, r.min,
                    r.ratio);
      f << buf;
    }
  }
  return 0;
}
