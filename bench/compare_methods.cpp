// Every isosurface method a VTK user could reach for, on one volume at one thread count, in one
// process: Fleet's core and its VTK filter, vtkFlyingEdges3D (TBB and STDThread backends),
// vtkMarchingCubes, vtkSynchronizedTemplates3D, vtkContourFilter and OpenVDB's volumeToMesh
// (its dense-to-grid conversion timed apart; quads counted as two triangles), with two floors:
// one parallel read of the whole volume, and the first touch of fresh memory the size of Fleet's
// output.
//
//   bench_compare_methods [--field KIND] [--size N] [--threads T] [--reps R] [--value V]
//                         [--input FILE [--array NAME]] [--csv FILE] [--json FILE]
//
// --input reads the volume from a file instead (any format `fleet contour` reads: .vti, .vtk,
// .mha, .nrrd, .nii/.nii.gz, DICOM, raw with its sidecar, .vdb); it is converted to float32, the
// type every method here is given, and contoured at --value (default: the middle of its range).
// Its origin and spacing are kept; a direction matrix is dropped (it changes no method's work).
//
// Repetitions are interleaved across methods after one warm-up run of each. Reported per method:
// median and minimum ms, million triangles per second, voxels per second, triangles, and the
// ratio of vtkFlyingEdges3D (TBB)'s median to the method's. glibc keeps freed memory (as in
// bench_fe3d_vs_vtk) so VTK's filters run on warm pages.
#include <sys/mman.h>

#include <vtkContourFilter.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkMarchingCubes.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkSynchronizedTemplates3D.h>

#include <openvdb/openvdb.h>
#include <openvdb/tools/Dense.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <cstdio>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_util.h"
#include "bench_vtk.h"
#include "core/scalar_dispatch.h"
#include "fleet/data_gen.h"
#include "fleet/flying_edges.h"
#include "fleet/smp.h"
#include "fleet/vtk/vtkFleetFlyingEdges3D.h"
#include "io/volume_reader.h"
#include "vtk_smp_shim.h"

namespace {

using fleet_bench::median;

struct method {
  method(std::string n, std::function<long long()> f) : name(std::move(n)), run(std::move(f)) {}
  std::string name;
  std::function<long long()> run;  // returns triangles
  std::vector<double> ms;
  long long triangles = 0;
};

template <class Filter>
long long run_vtk(vtkSmartPointer<Filter>& f, vtkImageData* img, double iso) {
  if (!f) {
    f = vtkSmartPointer<Filter>::New();
    f->SetInputData(img);
    f->SetValue(0, iso);
    f->SetComputeNormals(true);
    f->SetComputeScalars(false);
  }
  f->Modified();
  f->Update();
  return f->GetOutput()->GetNumberOfCells();
}

}  // namespace

int main(int argc, char** argv) {
  fleet::data_gen::field_params p;
  p.kind = fleet::data_gen::field_kind::gyroid;
  long n = 256;
  int threads = 2, reps = 5;
  double iso = 0;
  std::string csv, json, input, array;
  fleet::cli::app app(
      "Every isosurface method on one volume at one thread count, in one process: "
      "Fleet, VTK's contouring filters, OpenVDB, and two memory floors.",
      "bench_compare_methods");
  fleet::cli::add_field_kind_option(app, "--field", p.kind,
                                    std::string(fleet::cli::kFieldKinds) + " (default gyroid)");
  app.add_option("--size", n, "samples per axis (default 256)")
      ->check(fleet::cli::integer_in(2, 1 << 20))
      ->type_name("N");
  app.add_option("--threads", threads, "threads (default 2)")
      ->check(fleet::cli::integer_in(1, 1024))
      ->type_name("T");
  app.add_option("--reps", reps, "repetitions (default 5)")
      ->check(fleet::cli::integer_in(1, 1000))
      ->type_name("R");
  const CLI::Option* value = app.add_option("--value", iso,
                                            "iso value (default: the field's "
                                            "suggested one, or the middle of the file's range)")
                                 ->check(fleet::cli::finite_number())
                                 ->type_name("V");
  app.add_option("--input", input, "read the volume from a file (any format fleet contour reads)")
      ->type_name("FILE");
  app.add_option("--array", array, "with --input: the array (or grid) to read")->type_name("NAME");
  app.add_option("--csv", csv, "write the table as CSV")->type_name("FILE");
  app.add_option("--json", json, "write the results as JSON")->type_name("FILE");
  if (const auto status = fleet_bench::parse(app, argc, argv)) return *status;
  const bool iso_set = value->count() > 0;
  fleet_bench::keep_freed_memory();
  p.dims = {n, n, n};
  p.periods = 8;
  fleet::data_gen::volume vol;
  std::string volume_name;
  double background = 0;  // OpenVDB's background: below every sample
  if (input.empty()) {
    vol = fleet::data_gen::make_field(p);
    if (!iso_set) iso = fleet::data_gen::suggested_iso_value(p);
    volume_name = fleet::data_gen::field_kind_name(p.kind);
    background = fleet::data_gen::field_range(p)[0] - 1.0;
  } else {
    fleet::io::read_options ro;
    if (!array.empty()) ro.array = array;
    const fleet::io::volume file = fleet::io::read_volume(input, ro);
    const fleet::volume_view fv = file.view;
    vol = fleet::data_gen::volume(fv.dims, fleet::scalar_type::float32, fv.spacing, fv.origin);
    float* out = vol.data_as<float>();
    const auto inc = fv.effective_increments();
    fleet::detail::visit_scalar_type(fv.type, [&](auto tag) {
      using T = typename decltype(tag)::type;
      const T* in = static_cast<const T*>(fv.data) + fv.component;
      for (std::int64_t k = 0; k < fv.dims[2]; ++k)
        for (std::int64_t j = 0; j < fv.dims[1]; ++j)
          for (std::int64_t i = 0; i < fv.dims[0]; ++i)
            out[vol.index(i, j, k)] = static_cast<float>(in[i * inc[0] + j * inc[1] + k * inc[2]]);
    });
    const auto range = fleet::io::value_range(vol.view());
    if (!iso_set) iso = 0.5 * (range[0] + range[1]);
    background = range[0] - 1.0;
    volume_name = input;
  }
  const fleet::volume_view view = vol.view();
  const long nx = long(view.dims[0]), ny = long(view.dims[1]), nz = long(view.dims[2]);
  const vtkSmartPointer<vtkImageData> img = fleet_bench::image_of(view);

  fleet::smp::set_backend(fleet::smp::backend::tbb);
  fleet::smp::set_num_threads(threads);

  // OpenVDB: the conversion from the dense volume, then the meshing, timed apart.
  openvdb::initialize();
  const auto t_conv = fleet_bench::clock_type::now();
  auto grid = openvdb::FloatGrid::create(float(background));
  {
    const openvdb::CoordBBox box(openvdb::Coord(0, 0, 0), openvdb::Coord(int(nx - 1), int(ny - 1), int(nz - 1)));
    openvdb::tools::Dense<float, openvdb::tools::LayoutXYZ> dense(
        box, static_cast<float*>(const_cast<void*>(view.data)));
    openvdb::tools::copyFromDense(dense, *grid, 0.0f);
  }
  const double conversion_ms = fleet_bench::ms_since(t_conv);

  fleet::triangle_mesh core_mesh;
  fleet::contour_workspace ws;
  fleet::contour_options opt;
  opt.values = {iso};
  opt.compute_scalars = false;
  vtkSmartPointer<vtkFleetFlyingEdges3D> fleet_filter;
  vtkSmartPointer<vtkFlyingEdges3D> fe_tbb, fe_std;
  vtkSmartPointer<vtkMarchingCubes> mc;
  vtkSmartPointer<vtkSynchronizedTemplates3D> st;
  vtkSmartPointer<vtkContourFilter> cf;
  std::vector<char> touch;

  std::vector<method> methods;
  methods.emplace_back("fleet core", [&] {
                       fleet::flying_edges_3d(view, opt, core_mesh, &ws);
                       return (long long)core_mesh.cell_count();
                     });
  methods.emplace_back("vtkFleetFlyingEdges3D", [&] {
                       if (!fleet_filter) {
                         fleet_filter = vtkSmartPointer<vtkFleetFlyingEdges3D>::New();
                         fleet_filter->SetInputData(img);
                         fleet_filter->SetValue(0, iso);
                         fleet_filter->SetComputeScalars(false);
                         fleet_filter->SetBackend("tbb");
                         fleet_filter->SetNumberOfThreads(threads);
                       }
                       fleet_filter->Modified();
                       fleet_filter->Update();
                       return (long long)fleet_filter->GetOutput()->GetNumberOfCells();
                     });
  methods.emplace_back("vtkFlyingEdges3D (TBB)", [&] {
                       fleet_bench::vtk_smp_use("TBB", threads);
                       return run_vtk(fe_tbb, img, iso);
                     });
  methods.emplace_back("vtkFlyingEdges3D (STDThread)", [&] {
                       fleet_bench::vtk_smp_use("STDThread", threads);
                       const long long t = run_vtk(fe_std, img, iso);
                       fleet_bench::vtk_smp_use("TBB", threads);
                       return t;
                     });
  methods.emplace_back("vtkMarchingCubes", [&] { return run_vtk(mc, img, iso); });
  methods.emplace_back("vtkSynchronizedTemplates3D", [&] { return run_vtk(st, img, iso); });
  methods.emplace_back("vtkContourFilter", [&] { return run_vtk(cf, img, iso); });
  methods.emplace_back("OpenVDB volumeToMesh", [&] {
                       std::vector<openvdb::Vec3s> pts;
                       std::vector<openvdb::Vec3I> tris;
                       std::vector<openvdb::Vec4I> quads;
                       openvdb::tools::volumeToMesh(*grid, pts, tris, quads, double(iso));
                       return (long long)(tris.size() + 2 * quads.size());
                     });
  methods.emplace_back("floor: parallel read", [&] {
                       // XOR of the raw words: vectorizes, so memory is the limit, not the ALU.
                       const auto* s = static_cast<const std::uint32_t*>(view.data);
                       const std::uint32_t x = fleet::smp::parallel_reduce(
                           0, view.sample_count(), 1 << 16, std::uint32_t{0},
                           [&](std::int64_t b, std::int64_t e, std::uint32_t acc) {
                             for (std::int64_t i = b; i < e; ++i) acc ^= s[i];
                             return acc;
                           },
                           [](std::uint32_t a, std::uint32_t b) { return a ^ b; });
                       return (long long)(x == 0x12345678u);  // keeps the read; 0 triangles
                     });
  methods.emplace_back("floor: first touch of output-sized memory", [&] {
                       // Bytes of Fleet's output with normals: 24 per point, 12 per triangle.
                       const std::size_t bytes = std::size_t(core_mesh.point_count()) * 24 +
                                                 std::size_t(core_mesh.cell_count()) * 12;
                       void* m = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE,
                                        MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
                       if (m == MAP_FAILED) return 0LL;
                       char* c = static_cast<char*>(m);
                       fleet::smp::parallel_for(0, std::int64_t(bytes / 4096), 64,
                                                [&](std::int64_t b, std::int64_t e) {
                                                  for (std::int64_t q = b; q < e; ++q) c[q * 4096] = 1;
                                                });
                       ::munmap(m, bytes);
                       return 0LL;
                     });

  fleet_bench::vtk_smp_use("TBB", threads);
  for (auto& m : methods) m.triangles = m.run();  // warm-up
  for (int r = 0; r < reps; ++r)
    for (std::size_t q = 0; q < methods.size(); ++q) {
      method& m = methods[(q + std::size_t(r)) % methods.size()];  // rotate the order
      m.ms.push_back(fleet_bench::time_ms([&] { m.triangles = m.run(); }));
    }
  double ref = 0;
  for (auto& m : methods)
    if (m.name == "vtkFlyingEdges3D (TBB)") ref = median(m.ms);
  const double voxels = double(nx - 1) * double(ny - 1) * double(nz - 1);
  const long peak_rss = fleet_bench::peak_rss_mib();
  std::printf("%s %ldx%ldx%ld float32, iso %g, %d thread(s), %d reps; OpenVDB dense-to-grid %.1f ms\n",
              volume_name.c_str(), nx, ny, nz, iso, threads, reps, conversion_ms);
  std::printf("%-42s %10s %10s %10s %10s %12s %9s\n", "method", "median ms", "min ms", "Mtri/s",
              "Gvox/s", "triangles", "vs FE3D");
  for (auto& m : methods) {
    const double med = median(m.ms), mn = fleet_bench::minimum(m.ms);
    std::printf("%-42s %10.2f %10.2f %10.1f %10.2f %12lld %8.2fx\n", m.name.c_str(), med, mn,
                double(m.triangles) / med * 1e-3, voxels / med * 1e-6, m.triangles, ref / med);
  }
  std::printf("peak RSS %ld MiB\n", peak_rss);
  fleet_bench::write_csv(
      csv, "method,median_ms,min_ms,mtri_per_s,gvox_per_s,triangles,ratio_to_vtkFlyingEdges3D",
      methods, [&](std::ostream& f, const method& m) {
        const double med = median(m.ms);
        f << '"' << m.name << "\"," << med << ',' << fleet_bench::minimum(m.ms) << ','
          << double(m.triangles) / med * 1e-3 << ',' << voxels / med * 1e-6 << ',' << m.triangles
          << ',' << ref / med;
      });
  if (!json.empty()) {
    nlohmann::ordered_json doc = {{"field", volume_name},
                                  {"dims", {nx, ny, nz}},
                                  {"size", n},
                                  {"threads", threads},
                                  {"reps", reps},
                                  {"iso", iso},
                                  {"openvdb_conversion_ms", conversion_ms},
                                  {"peak_rss_mib", peak_rss},
                                  {"methods", nlohmann::ordered_json::array()}};
    for (const method& m : methods)
      doc["methods"].push_back(
          {{"name", m.name}, {"median_ms", median(m.ms)}, {"triangles", m.triangles}});
    std::ofstream(json) << doc.dump(2) << '\n';
  }
  return 0;
}
