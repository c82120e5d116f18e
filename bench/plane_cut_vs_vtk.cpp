// fleet::cut_plane against vtkFlyingEdgesPlaneCutter and vtkCutter (with a vtkPlane), in one
// process, on the same float32 wavelet volumes, at the same thread counts (Fleet's TBB backend,
// VTK's TBB backend): the table of issue 32.
//
//   bench_plane_cut_vs_vtk [--sizes 256,512] [--threads 1,2] [--reps 9] [--cutter-reps 3]
//                          [--sweep 100] [--vtk-sweep 10] [--sweep-trace] [--glibc-default]
//
// Per volume and thread count: oblique planes facing z and x and axis-aligned ones along z and x
// through the centre, each filter's median (Fleet: the core call re-cutting into the same mesh
// and workspace, as a session does; VTK: its filter re-executed after the plane changes), and
// Fleet's time per cut cell. Then a sweep of --sweep planes as a hand moves them (the origin
// drifting across the middle of the volume while the normal tilts): Fleet's median and maximum
// over the sweep, and VTK's flying-edges cutter on every (sweep / vtk-sweep)-th plane. Triangle
// counts of Fleet and vtkFlyingEdgesPlaneCutter must agree, or the run fails.
//
// Memory: glibc is told to keep freed memory (bench_util.h), so VTK's scratch and output arrays
// come from warm heap pages: VTK at its best. With --glibc-default it runs as a plain process
// (a Python script, ParaView) does, where each large VTK array is a fresh mmap that pays its
// page faults. Fleet's large blocks come from its own cache either way.
#include <vtkCutter.h>
#include <vtkFlyingEdgesPlaneCutter.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPlane.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bench_util.h"
#include "bench_vtk.h"
#include "fleet/data_gen.h"
#include "fleet/plane_cut.h"
#include "fleet/smp.h"
#include "vtk_smp_shim.h"

namespace {

using V3 = std::array<double, 3>;

struct cutter {
  vtkImageData* image;
  fleet::volume_view view;
  fleet::triangle_mesh mesh;
  fleet::plane_cut_workspace ws;
  vtkNew<vtkPlane> plane;
  vtkNew<vtkFlyingEdgesPlaneCutter> fe;
  vtkNew<vtkCutter> cut;

  explicit cutter(vtkImageData* img, const fleet::volume_view& v) : image(img), view(v) {
    fe->SetInputData(img);
    fe->SetPlane(plane);
    cut->SetInputData(img);
    cut->SetCutFunction(plane);
  }
  fleet::plane_cut_stats fleet_cut(const V3& o, const V3& n) {
    fleet::plane_cut_options opt;
    opt.origin = o;
    opt.normal = n;
    return fleet::cut_plane(view, opt, mesh, &ws);
  }
  long long vtk_fe(const V3& o, const V3& n) {
    plane->SetOrigin(o.data());
    plane->SetNormal(n.data());
    fe->Modified();
    fe->Update();
    return fe->GetOutput()->GetNumberOfCells();
  }
  long long vtk_cutter(const V3& o, const V3& n) {
    plane->SetOrigin(o.data());
    plane->SetNormal(n.data());
    cut->Modified();
    cut->Update();
    return cut->GetOutput()->GetNumberOfCells();
  }
};

V3 unit(V3 n) {
  const double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  return {n[0] / l, n[1] / l, n[2] / l};
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes{256, 512};
  std::vector<int> threads{1, 2};
  int reps = 9, cutter_reps = 3, sweep = 100, vtk_sweep = 10;
  fleet::cli::app app(
      "fleet::cut_plane against vtkFlyingEdgesPlaneCutter and vtkCutter on float32 wavelets, in "
      "one process, at the same thread counts; medians, the sweep's maximum, time per cut cell.",
      "bench_plane_cut_vs_vtk");
  fleet_bench::add_list_option(app, "--sizes", sizes, "samples per axis (default 256,512)");
  fleet_bench::add_list_option(app, "--threads", threads, "thread counts (default 1,2)");
  app.add_option("--reps", reps, "repetitions per cut (default 9)")->check(fleet::cli::integer_in(1, 1000));
  app.add_option("--cutter-reps", cutter_reps, "repetitions of vtkCutter (default 3; 0 skips it)")
      ->check(fleet::cli::integer_in(0, 1000));
  app.add_option("--sweep", sweep, "planes in the sweep (default 100)")->check(fleet::cli::integer_in(2, 100000));
  bool trace = false;
  app.add_flag("--sweep-trace", trace, "each sweep plane's time and passes, on stderr");
  app.add_option("--vtk-sweep", vtk_sweep, "sweep planes VTK's cutter also cuts (default 10)")
      ->check(fleet::cli::integer_in(0, 100000));
  bool glibc_default = false;
  fleet_bench::add_glibc_default_option(app, glibc_default);
  if (const auto status = fleet_bench::parse(app, argc, argv)) return *status;
  if (!glibc_default) fleet_bench::keep_freed_memory();

  std::printf("| volume | plane | threads | triangles | cut cells | Fleet ms | ns / cut cell | "
              "vtkFlyingEdgesPlaneCutter ms | ratio | vtkCutter ms | ratio |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (int n : sizes) {
    fleet_bench::generated_field g = fleet_bench::generate("wavelet", {n, n, n}, 8);
    const fleet::volume_view v = g.volume.view();
    vtkSmartPointer<vtkImageData> img = fleet_bench::image_of(v);
    // World centre of the volume (wavelet: extent -n/2 .., spacing 1, origin 0).
    const V3 c{v.extent_begin[0] + (n - 1) / 2.0, v.extent_begin[1] + (n - 1) / 2.0,
               v.extent_begin[2] + (n - 1) / 2.0};
    const struct {
      const char* name;
      V3 origin, normal;
    } planes[] = {{"oblique", {c[0] + 0.3, c[1] - 0.2, c[2] + 0.1}, unit({0.3, 0.5, 0.81})},
                  {"axis z", {c[0], c[1], c[2] + 0.5}, {0, 0, 1}},
                  // Facing x: Fleet's rows run along y (fleet/plane_cut.h), VTK's along x.
                  {"oblique facing x", {c[0] + 0.3, c[1] - 0.2, c[2] + 0.1},
                   unit({0.81, 0.5, 0.3})},
                  {"axis x", {c[0] + 0.5, c[1], c[2]}, {1, 0, 0}}};
    cutter cu(img, v);
    for (int t : threads) {
      fleet::smp::scoped_backend sb(fleet::smp::backend::tbb, t);
      if (!fleet_bench::vtk_smp_use("TBB", t)) {
        std::fprintf(stderr, "VTK has no TBB backend\n");
        return 1;
      }
      for (const auto& p : planes) {
        std::vector<double> tf, tv, tc;
        fleet::plane_cut_stats st = cu.fleet_cut(p.origin, p.normal);  // warm-up
        const long long vtk_tris = cu.vtk_fe(p.origin, p.normal);
        if (vtk_tris != st.cells) {
          std::fprintf(stderr, "triangle counts differ: Fleet %lld, VTK %lld\n", (long long)st.cells, vtk_tris);
          return 1;
        }
        for (int r = 0; r < reps; ++r) {
          tf.push_back(fleet_bench::time_ms([&] { st = cu.fleet_cut(p.origin, p.normal); }));
          tv.push_back(fleet_bench::time_ms([&] { cu.vtk_fe(p.origin, p.normal); }));
        }
        for (int r = 0; r < cutter_reps; ++r)
          tc.push_back(fleet_bench::time_ms([&] { cu.vtk_cutter(p.origin, p.normal); }));
        const double mf = fleet_bench::median(tf), mv = fleet_bench::median(tv);
        const double mc = tc.empty() ? 0.0 : fleet_bench::median(tc);
        std::printf("| wavelet %d^3 | %s | %d | %lld | %lld | %.2f | %.2f | %.1f | %.0fx | ", n,
                    p.name, t, (long long)st.cells, (long long)st.cut_cells, mf,
                    1e6 * mf / double(std::max<std::int64_t>(1, st.cut_cells)), mv, mv / mf);
        if (tc.empty())
          std::printf("- | - |\n");
        else
          std::printf("%.0f | %.0fx |\n", mc, mc / mf);
        std::fflush(stdout);
      }
      // The sweep: origin drifting from 35% to 65% along the diagonal, normal tilting from +z
      // towards (0.6, 0.4, 1) and back towards (-0.4, 0.5, 1).
      std::vector<double> ts, ns, tvs;
      double max_ms = 0, max_cells = 0;
      for (int s = 0; s < sweep; ++s) {
        const double u = double(s) / double(sweep - 1);
        const double f = 0.35 + 0.3 * u;
        const V3 o{v.extent_begin[0] + f * (n - 1), v.extent_begin[1] + (1 - f) * (n - 1),
                   v.extent_begin[2] + (0.4 + 0.2 * u) * (n - 1)};
        const double a = std::sin(3.14159265358979 * u);
        const V3 nn = unit({0.6 * a - 0.4 * u, 0.4 * a + 0.5 * u * u, 1.0});
        fleet::plane_cut_stats st;
        const double ms = fleet_bench::time_ms([&] { st = cu.fleet_cut(o, nn); });
        if (trace)
          std::fprintf(stderr, "sweep %d: %.2f ms, %lld cut cells, classify %.2f count %.2f alloc %.2f generate %.2f\n", s, ms,
                       (long long)st.cut_cells, 1e3 * st.seconds_classify, 1e3 * st.seconds_count,
                       1e3 * st.seconds_allocate, 1e3 * st.seconds_generate);
        ts.push_back(ms);
        ns.push_back(1e6 * ms / double(std::max<std::int64_t>(1, st.cut_cells)));
        if (ms > max_ms) {
          max_ms = ms;
          max_cells = double(st.cut_cells);
        }
        if (vtk_sweep > 0 && s % std::max(1, sweep / vtk_sweep) == 0)
          tvs.push_back(fleet_bench::time_ms([&] { cu.vtk_fe(o, nn); }));
      }
      std::printf("| wavelet %d^3 | sweep of %d (median / max) | %d | | %.0f at max | %.2f / %.2f | "
                  "%.2f median | %s | | | |\n",
                  n, sweep, t, max_cells, fleet_bench::median(ts), max_ms, fleet_bench::median(ns),
                  tvs.empty() ? "-" : (std::to_string(fleet_bench::median(tvs)).substr(0, 6) + " median").c_str());
      std::fflush(stdout);
    }
  }
  return 0;
}
