// Picking the isosurface: fleet::pick_surface (a walk through the cells the ray crosses, nothing
// built) against vtkCellPicker on the mesh vtkFleetFlyingEdges3D outputs, with a
// vtkStaticCellLocator (the locator vtkCellPicker is meant to be given), on the same volume in
// the same process at the same thread count. Reported as medians over rounds:
//  - one pick (Fleet with and without row min/max; VTK with its locator built);
//  - VTK's locator build (once per surface: every iso value or time step);
//  - a pick after an iso-value change: Fleet's pick at the new value (nothing to rebuild)
//    against VTK's locator rebuild plus one pick (the new surface's extraction, which both need
//    to draw it, is timed apart).
//
//   bench_pick_vs_vtk [--sizes 256,512] [--fields gyroid,sphere] [--rays 2000] [--threads 1]
#include <vtkActor.h>
#include <vtkCellPicker.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkStaticCellLocator.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "bench_util.h"
#include "bench_vtk.h"
#include "fleet/flying_edges.h"
#include "fleet/pick.h"
#include "fleet/smp.h"
#include "fleet/vtk/vtkFleetFlyingEdges3D.h"
#include "pick_rays.h"
#include "vtk_smp_shim.h"

namespace {

using fleet_bench::make_rays;
using fleet_bench::median;
using fleet_bench::ray3;
using fleet_bench::time_ms;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Isosurface picking: fleet::pick_surface against vtkCellPicker (medians)"};
  std::vector<int> sizes{256, 512};
  std::vector<std::string> fields{"gyroid", "sphere"};
  int rays_n = 2000, threads = 1, rounds = 5;
  fleet_bench::add_volume_options(app, sizes, fields, "per axis", "data_gen fields");
  fleet_bench::add_pick_options(app, rays_n, rounds, threads,
                                "threads for extraction and VTK's locator build");
  if (const auto rc = fleet_bench::parse(app, argc, argv)) return *rc;
  fleet_bench::use_pick_threads(threads);

  std::printf(
      "| field | size | triangles | Fleet pick (us) | Fleet pick, row ranges (us) | "
      "row ranges build (ms) | VTK pick (us) | VTK locator build (ms) | "
      "after iso change: Fleet (us) | VTK rebuild+pick (ms) | ratio | hit rate |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& field : fields)
    for (int size : sizes) {
      const std::int64_t n = size;
      fleet_bench::generated_field gf = fleet_bench::generate(field, {n, n, n}, 8.0);
      const fleet::volume_view v = gf.volume.view();
      const double iso = gf.iso, iso2 = field == "sphere" ? iso * 0.9 : iso + 0.3;
      const std::vector<ray3> rays = make_rays(v, rays_n, 7);

      // Fleet: picks at the value, with and without row ranges.
      auto fleet_round = [&](double value, const fleet::row_minmax* ranges, int& hits) {
        fleet::pick_options po;
        po.ranges = ranges;
        hits = 0;
        return time_ms([&] {
                 for (const ray3& r : rays) {
                   fleet::pick_ray pr;
                   pr.origin = {r.o[0], r.o[1], r.o[2]};
                   pr.direction = {r.d[0], r.d[1], r.d[2]};
                   hits += fleet::pick_surface(v, value, pr, po).has_value();
                 }
               }) *
               1000.0 / double(rays.size());
      };
      std::vector<double> f_plain, f_ranges, f_after, rr_build;
      int hits = 0, hits2 = 0;
      fleet::row_minmax ranges;
      for (int r = 0; r < rounds; ++r) {
        rr_build.push_back(time_ms([&] { ranges = fleet::row_minmax(v); }));
        f_plain.push_back(fleet_round(iso, nullptr, hits));
        f_ranges.push_back(fleet_round(iso, &ranges, hits));
        f_after.push_back(fleet_round(iso2, &ranges, hits2));
      }

      // VTK: the mesh, a renderer for vtkCellPicker (never rendered), a static cell locator.
      auto image = fleet_bench::image_of(v);
      vtkNew<vtkFleetFlyingEdges3D> fe;
      fe->SetInputData(image);
      fe->SetValue(0, iso);
      fe->SetNumberOfThreads(threads);
      fe->Update();
      vtkNew<vtkPolyData> mesh;
      mesh->ShallowCopy(fe->GetOutput());
      const vtkIdType triangles = mesh->GetNumberOfCells();
      vtkNew<vtkPolyDataMapper> mapper;
      mapper->SetInputData(mesh);
      vtkNew<vtkActor> actor;
      actor->SetMapper(mapper);
      vtkNew<vtkRenderer> ren;
      ren->AddActor(actor);
      vtkNew<vtkRenderWindow> win;
      win->SetOffScreenRendering(1);
      win->AddRenderer(ren);
      ren->ResetCamera();  // vtkCellPicker sizes its tolerance through the camera
      vtkNew<vtkStaticCellLocator> loc;
      loc->SetDataSet(mesh);
      vtkNew<vtkCellPicker> picker;
      picker->AddLocator(loc);
      picker->SetTolerance(1e-9);
      std::vector<double> v_build, v_pick, v_after, v_extract;
      int vhits = 0;
      for (int r = 0; r < rounds; ++r) {
        loc->Modified();
        v_build.push_back(time_ms([&] { loc->BuildLocator(); }));
        vhits = 0;
        v_pick.push_back(time_ms([&] {
                           for (const ray3& ray : rays) {
                             double p1[3], p2[3];
                             for (int a = 0; a < 3; ++a) {
                               p1[a] = ray.o[a];
                               p2[a] = ray.o[a] + 3.0 * ray.d[a];
                             }
                             vhits += picker->Pick3DPoint(p1, p2, ren);
                           }
                         }) *
                         1000.0 / double(rays.size()));
      }
      // After an iso-value change: the new surface (timed apart), then the locator's rebuild and
      // one pick.
      for (int r = 0; r < rounds; ++r) {
        fe->SetValue(0, r % 2 ? iso : iso2);
        v_extract.push_back(time_ms([&] { fe->Update(); }));
        mesh->ShallowCopy(fe->GetOutput());
        const ray3& ray = rays[static_cast<std::size_t>(r) % rays.size()];
        double p1[3], p2[3];
        for (int a = 0; a < 3; ++a) {
          p1[a] = ray.o[a];
          p2[a] = ray.o[a] + 3.0 * ray.d[a];
        }
        v_after.push_back(time_ms([&] {
          loc->SetDataSet(mesh);
          loc->Modified();
          loc->BuildLocator();
          picker->Pick3DPoint(p1, p2, ren);
        }));
      }
      const double fa = median(f_after), va = median(v_after);
      std::printf(
          "| %s | %d^3 | %lld | %.1f | %.1f | %.0f | %.1f | %.0f | %.1f | %.0f | %.0fx | "
          "%.0f%% (VTK %.0f%%) |\n",
          field.c_str(), size, static_cast<long long>(triangles), median(f_plain), median(f_ranges),
          median(rr_build), median(v_pick), median(v_build), fa, va, va * 1000.0 / fa,
          100.0 * hits / double(rays.size()), 100.0 * vhits / double(rays.size()));
      std::printf(
          "|   | (extraction of the new surface, both need it to draw: %.0f ms) |||||||||||\n",
          median(v_extract));
      std::fflush(stdout);
    }
  return 0;
}
