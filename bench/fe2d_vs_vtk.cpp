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
#include <vtkFlyingEdges2D.h>
#include <vtkImageData.h>
#include <vtkMarchingSquares.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "bench_util.h"
#include "bench_vtk.h"
#include "fleet/data_gen.h"
#include "fleet/flying_edges_2d.h"
#include "fleet/smp.h"
#include "fleet/vtk/vtkFleetFlyingEdges2D.h"
#include "vtk_smp_shim.h"

namespace {

using fleet_bench::median;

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
  std::string fleet_backend = "tbb";
  fleet::cli::app app(
      "vtkFleetFlyingEdges2D against vtkFlyingEdges2D and vtkMarchingSquares on the "
      "same images, in one process, interleaved; medians and ratios.",
      "bench_fe2d_vs_vtk");
  fleet_bench::add_volume_options(app, sizes, fields, "per side", "data_gen fields");
  fleet_bench::add_list_option(app, "--threads", threads, "thread counts (default 1,2)");
  app.add_option("--reps", reps, "repetitions per method (default 7)")
      ->check(fleet::cli::integer_in(1, 1000));
  app.add_option("--ms-reps", ms_reps, "repetitions of vtkMarchingSquares, 0 to skip (default 3)")
      ->check(fleet::cli::integer_in(0, 1000));
  fleet_bench::add_table_options(app, csv, markdown);
  fleet_bench::add_fleet_backend_option(app, fleet_backend);
  if (const auto status = fleet_bench::parse(app, argc, argv)) return *status;
  fleet_bench::keep_freed_memory();

  std::vector<row> rows;
  for (const std::string& field : fields)
    for (int n : sizes) {
      // Dense contours for the gyroid: 32 periods.
      const fleet_bench::generated_field g = fleet_bench::generate(field, {n, n, 1}, 32);
      const double iso = g.iso;
      const fleet::volume_view view = g.volume.view();
      const vtkSmartPointer<vtkImageData> image = fleet_bench::image_of(view);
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
          f->SetBackend(fleet_backend.c_str());
          f->SetNumberOfThreads(t);
          return f;
        };
        reused = make_fleet();
        auto timed_update = [](vtkAlgorithm* f) {
          f->Modified();
          return fleet_bench::time_ms([&] { f->Update(); });
        };
        std::vector<method> methods;
        methods.push_back({"Fleet core",
                           [&]() {
                             fleet::smp::scoped_backend scope(fleet::smp::parse_backend(fleet_backend), t);
                             fleet::contour_2d_options o;
                             o.values = {iso};
                             return fleet_bench::time_ms(
                                 [&] { fleet::flying_edges_2d(view, o, core_out, &ws); });
                           },
                           [&]() { return (long long)core_out.cell_count(); },
                           reps,
                           {}});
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
          rows.push_back({name, m.name, t, segs, med, fleet_bench::minimum(m.times), ref / med});
          std::printf("%-14s threads %d  %-20s segments %9lld  median %9.2f ms  min %9.2f ms  x%.2f\n",
                      name.c_str(), t, m.name.c_str(), segs, med, rows.back().min, ref / med);
        }
        std::fflush(stdout);
      }
    }
  std::printf("peak RSS %ld MiB\n", fleet_bench::peak_rss_mib());
  fleet_bench::write_csv(
      csv, "image,threads,method,segments,median_ms,min_ms,speedup_vs_vtkFlyingEdges2D", rows,
      [](std::ostream& f, const row& r) {
        f << r.image << ',' << r.threads << ',' << r.method << ',' << r.segments << ',' << r.med
          << ',' << r.min << ',' << r.ratio;
      });
  fleet_bench::write_markdown(
      markdown,
      "| image | threads | method | segments | median ms | min ms | vs vtkFlyingEdges2D |", rows,
      [](const row& r) {
        return fleet_bench::format("| %s | %d | %s | %lld | %.2f | %.2f | %.2fx |", r.image.c_str(),
                                   r.threads, r.method.c_str(), r.segments, r.med, r.min, r.ratio);
      });
  return 0;
}
