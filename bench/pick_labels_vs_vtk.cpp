// Picking a label map: fleet::pick_labels (a walk through the cells the ray crosses, nothing
// built) against vtkCellPicker on vtkDiscreteFlyingEdges3D's surfaces of every label, with a
// vtkStaticCellLocator, on the same Voronoi label map in the same process at the same thread
// count. Reported as medians over rounds:
//  - one pick (VTK with its locator built), and how often each hits and names the same label;
//  - VTK's locator build and its extraction of every label's surface (once per label map: every
//    new segmentation or time step), against Fleet's pick on a new map (nothing to build).
//
//   bench_pick_labels_vs_vtk [--size 256] [--labels 10,100] [--rays 2000] [--rounds 3]
#include <vtkActor.h>
#include <vtkCellPicker.h>
#include <vtkDataArray.h>
#include <vtkDiscreteFlyingEdges3D.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkStaticCellLocator.h>

#include <cstdio>
#include <string>
#include <vector>

#include "bench_util.h"
#include "bench_vtk.h"
#include "fleet/data_gen.h"
#include "fleet/pick.h"
#include "fleet/smp.h"
#include "pick_rays.h"
#include "vtk_smp_shim.h"

namespace {

using fleet_bench::make_rays;
using fleet_bench::median;
using fleet_bench::ray3;
using fleet_bench::time_ms;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Label-map picking: fleet::pick_labels against vtkCellPicker (medians)"};
  int size = 256, rays_n = 2000, threads = 1, rounds = 3;
  std::vector<int> label_counts{10, 100};
  app.add_option("--size", size, "samples per axis (default 256)")->check(CLI::Range(8, 2048));
  fleet_bench::add_list_option(app, "--labels", label_counts, "Voronoi cells (default 10,100)");
  fleet_bench::add_pick_options(app, rays_n, rounds, threads,
                                "threads for VTK's extraction and locator");
  if (const auto rc = fleet_bench::parse(app, argc, argv)) return *rc;
  fleet_bench::use_pick_threads(threads);

  std::printf(
      "| size | labels | triangles | Fleet pick (us) | VTK pick (us) | VTK extraction "
      "(ms) | VTK locator build (ms) | new map: VTK extraction + build + pick (ms) | "
      "ratio to a Fleet pick | hits: Fleet, VTK | same label |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (int nl : label_counts) {
    const std::int64_t n = size;
    const auto vol =
        fleet::data_gen::make_voronoi_labels({n, n, n}, nl, 42, fleet::scalar_type::int16);
    const fleet::volume_view v = vol.view();
    const std::vector<ray3> rays = make_rays(v, rays_n, 7);

    std::vector<fleet::pick_ray> fleet_rays(rays.size());
    for (std::size_t i = 0; i < rays.size(); ++i) {
      fleet_rays[i].origin = {rays[i].o[0], rays[i].o[1], rays[i].o[2]};
      fleet_rays[i].direction = {rays[i].d[0], rays[i].d[1], rays[i].d[2]};
    }
    std::vector<double> f_pick;
    std::vector<double> fleet_label(rays.size(), -1.0);
    int fhits = 0;
    for (int r = 0; r < rounds; ++r) {
      fhits = 0;
      f_pick.push_back(time_ms([&] {
                         for (std::size_t i = 0; i < rays.size(); ++i)
                           if (const auto h = fleet::pick_labels(v, fleet_rays[i])) {
                             ++fhits;
                             fleet_label[i] = h->label;
                           }
                       }) *
                       1000.0 / double(rays.size()));
    }

    // VTK: every label's surface, a renderer for vtkCellPicker (never rendered), a locator.
    auto image = fleet_bench::image_of(v);
    vtkNew<vtkDiscreteFlyingEdges3D> discrete;
    discrete->SetInputData(image);
    discrete->GenerateValues(nl, 1, nl);
    discrete->ComputeNormalsOff();
    discrete->ComputeScalarsOn();
    std::vector<double> v_extract, v_build, v_pick;
    vtkNew<vtkPolyData> mesh;
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(mesh);
    vtkNew<vtkActor> actor;
    actor->SetMapper(mapper);
    vtkNew<vtkRenderer> ren;
    ren->AddActor(actor);
    vtkNew<vtkRenderWindow> win;
    win->SetOffScreenRendering(1);
    win->AddRenderer(ren);
    vtkNew<vtkStaticCellLocator> loc;
    vtkNew<vtkCellPicker> picker;
    picker->AddLocator(loc);
    picker->SetTolerance(1e-9);
    int vhits = 0, same = 0;
    for (int r = 0; r < rounds; ++r) {
      discrete->Modified();
      v_extract.push_back(time_ms([&] { discrete->Update(); }));
      mesh->ShallowCopy(discrete->GetOutput());
      if (r == 0) ren->ResetCamera();  // vtkCellPicker sizes its tolerance through the camera
      loc->SetDataSet(mesh);
      loc->Modified();
      v_build.push_back(time_ms([&] { loc->BuildLocator(); }));
      vhits = 0;
      same = 0;
      vtkDataArray* labels = mesh->GetPointData()->GetScalars();
      vtkNew<vtkIdList> ids;
      v_pick.push_back(time_ms([&] {
                         for (std::size_t i = 0; i < rays.size(); ++i) {
                           double p1[3], p2[3];
                           for (int a = 0; a < 3; ++a) {
                             p1[a] = rays[i].o[a];
                             p2[a] = rays[i].o[a] + 3.0 * rays[i].d[a];
                           }
                           if (!picker->Pick3DPoint(p1, p2, ren)) continue;
                           ++vhits;
                           mesh->GetCellPoints(picker->GetCellId(), ids);
                           same += labels->GetTuple1(ids->GetId(0)) == fleet_label[i];
                         }
                       }) *
                       1000.0 / double(rays.size()));
    }
    const double fp = median(f_pick), vp = median(v_pick);
    const double rebuild = median(v_extract) + median(v_build) + vp / 1000.0;
    std::printf(
        "| %d^3 | %d | %lld | %.1f | %.1f | %.0f | %.0f | %.0f | %.0fx | %d, %d | %.0f%% |\n", size,
        nl, static_cast<long long>(mesh->GetNumberOfCells()), fp, vp, median(v_extract),
        median(v_build), rebuild, rebuild * 1000.0 / fp, fhits, vhits,
        vhits ? 100.0 * same / vhits : 0.0);
    std::fflush(stdout);
  }
  return 0;
}
