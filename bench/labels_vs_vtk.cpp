// label_surfaces against vtkDiscreteFlyingEdges3D and vtkDiscreteMarchingCubes, in one process,
// on the same seeded Voronoi label maps, at the same thread counts; medians of interleaved runs
// and the peak resident set.
//
//   bench_labels_vs_vtk [--size N] [--labels 10,100,1000,10000] [--threads 1,2] [--repeats R]
//                       [--vtk-labels K]
//
// VTK makes one pass over the volume per label, so its time grows with the label count: with
// more than K labels (default 100) VTK is run on the first K labels only and its time scaled to
// all of them (marked "scaled"), which is what one pass per label costs.
#include <vtkDiscreteFlyingEdges3D.h>
#include <vtkDiscreteMarchingCubes.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "bench_util.h"
#include "fleet/data_gen.h"
#include "fleet/label_surfaces.h"
#include "fleet/smp.h"
#include "vtk_smp_shim.h"

using namespace fleet_bench;

namespace {

std::vector<int> parse_list(const char* s) {
  std::vector<int> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(std::atoi(item.c_str()));
  return out;
}

vtkSmartPointer<vtkImageData> image_of(const fleet::data_gen::volume& vol) {
  auto img = vtkSmartPointer<vtkImageData>::New();
  const auto d = vol.dims();
  img->SetDimensions(int(d[0]), int(d[1]), int(d[2]));
  img->AllocateScalars(VTK_UNSIGNED_SHORT, 1);
  std::memcpy(img->GetScalarPointer(), vol.data(), vol.size_bytes());
  img->GetPointData()->GetScalars()->SetName("labels");
  return img;
}

template <class Filter>
double vtk_ms(vtkImageData* img, int labels) {
  vtkNew<Filter> f;
  f->SetInputData(img);
  for (int n = 0; n < labels; ++n) f->SetValue(n, double(n + 1));
  return time_ms([&] { f->Update(); });
}

}  // namespace

int main(int argc, char** argv) {
  int size = 256, repeats = 3, vtk_labels = 100;
  std::vector<int> label_counts{10, 100, 1000, 10000}, threads{1, 2};
  for (int a = 1; a + 1 < argc; a += 2) {
    const std::string k = argv[a];
    if (k == "--size") size = std::atoi(argv[a + 1]);
    else if (k == "--labels") label_counts = parse_list(argv[a + 1]);
    else if (k == "--threads") threads = parse_list(argv[a + 1]);
    else if (k == "--repeats") repeats = std::atoi(argv[a + 1]);
    else if (k == "--vtk-labels") vtk_labels = std::atoi(argv[a + 1]);
    else {
      std::fprintf(stderr, "unknown option %s\n", argv[a]);
      return 2;
    }
  }
  keep_freed_memory();
  std::printf("| labels | threads | Fleet ms | Fleet peak RSS MiB | vtkDiscreteFlyingEdges3D ms | "
              "ratio | vtkDiscreteMarchingCubes ms | ratio | triangles |\n|---|---|---|---|---|---|---|---|---|\n");
  for (int nl : label_counts) {
    const auto vol = fleet::data_gen::make_voronoi_labels({size, size, size}, nl, 42);
    const auto img = image_of(vol);
    for (int t : threads) {
      fleet::smp::scoped_backend scope(fleet::smp::current_backend(), t);
      fleet_bench::vtk_smp_use("TBB", t);
      fleet::label_options opt;  // VTK's defaults: normals and scalars
      fleet::triangle_mesh mesh;
      fleet::label_workspace ws;
      std::vector<double> ours, fe, mc;
      const int vl = std::min(nl, vtk_labels);
      for (int r = 0; r < repeats; ++r) {
        ours.push_back(time_ms([&] { fleet::label_surfaces(vol.view(), opt, mesh, &ws); }));
        fe.push_back(vtk_ms<vtkDiscreteFlyingEdges3D>(img, vl) * double(nl) / double(vl));
        mc.push_back(vtk_ms<vtkDiscreteMarchingCubes>(img, vl) * double(nl) / double(vl));
      }
      const double o = median(ours), f = median(fe), m = median(mc);
      const char* scaled = vl < nl ? " (scaled)" : "";
      std::printf("| %d | %d | %.1f | %ld | %.0f%s | %.1fx | %.0f%s | %.1fx | %lld |\n", nl, t, o,
                  peak_rss_mib(), f, scaled, f / o, m, scaled, m / o,
                  static_cast<long long>(mesh.cell_count()));
      std::fflush(stdout);
    }
  }
  return 0;
}
