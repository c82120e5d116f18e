// label_surfaces against vtkDiscreteFlyingEdges3D and vtkDiscreteMarchingCubes, in one process,
// on the same seeded Voronoi label maps, at the same thread counts; medians of interleaved runs,
// Fleet's time per pass, the peak resident set and the load average when the row was measured.
//
//   bench_labels_vs_vtk [--size N] [--labels 10,100,1000,10000] [--threads 1,2] [--repeats R]
//                       [--vtk-labels K] [--mode plain|fixed|both] [--fixed-cells C] [--no-mc]
//                       [--settle-ms MS] [--input LABELS.nii.gz] [--glibc-default]
//
// Two tables:
//   plain: a Voronoi partition with N cells, labels 1..N (more labels: more, smaller cells, so
//          more surface);
//   fixed: one Voronoi partition with C cells (default 10000) whose cell c gets label
//          (c mod N) + 1, so the geometry stays (nearly: neighbours with the same label merge)
//          and only the number of labels changes; the test of "time does not grow with labels".
// VTK makes one pass over the volume per label, so its time grows with the label count: with
// more than K labels (default 100) VTK is run on the first K labels only and its time scaled to
// all of them (marked "scaled"), which is what one pass per label costs.
// Memory: glibc keeps freed memory (bench_util.h), so VTK's arrays come from warm heap pages:
// VTK at its best; --glibc-default runs as a plain process does (each large VTK array a fresh
// mmap). Fleet's large blocks come from its own cache either way.
#include <vtkDiscreteFlyingEdges3D.h>
#include <vtkDiscreteMarchingCubes.h>
#include <vtkImageData.h>
#include <vtkNIFTIImageReader.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench_util.h"
#include "fleet/data_gen.h"
#include "fleet/label_surfaces.h"
#include "fleet/smp.h"
#include "support/vtk_image.h"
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

/// Idle time before each timed call: a library's worker threads keep spinning for a while after
/// its parallel loops end, and would take the cores from the next call, whichever library made
/// it; so every call, Fleet's and VTK's alike, starts on idle cores.
int settle_ms = 50;
void settle() { std::this_thread::sleep_for(std::chrono::milliseconds(settle_ms)); }

template <class Filter>
double vtk_ms(vtkImageData* img, const std::vector<double>& values) {
  vtkNew<Filter> f;
  f->SetInputData(img);
  for (std::size_t n = 0; n < values.size(); ++n) f->SetValue(int(n), values[n]);
  settle();
  return time_ms([&] { f->Update(); });
}

double load_average() {
  double l = 0;
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &l) != 1) l = 0;
    std::fclose(f);
  }
  return l;
}

struct settings {
  std::vector<int> threads;
  int repeats = 3, vtk_labels = 100;
  bool mc = true;
};

void header(const char* title) {
  std::printf("\n%s\n\n| labels | threads | Fleet ms | classify | count+scan | alloc | generate | "
              "peak RSS MiB | vtkDiscreteFlyingEdges3D ms | ratio | vtkDiscreteMarchingCubes ms | "
              "ratio | triangles | load |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
              title);
}

/// Fleet (every label but the background 0) and VTK (the first vtk_labels of @p values, its time
/// scaled to all of them) on the same samples: @p view and @p img.
void measure(const fleet::volume_view& view, vtkImageData* img, const std::vector<double>& values,
             const settings& s) {
  const int nl = int(values.size());
  for (int t : s.threads) {
    fleet::smp::scoped_backend scope(fleet::smp::current_backend(), t);
    fleet_bench::vtk_smp_use("TBB", t);
    fleet::label_options opt;  // VTK's defaults: normals and scalars
    fleet::triangle_mesh mesh;
    fleet::label_workspace ws;
    std::vector<double> ours, fe, mc, p1, p2, pa, p4;
    const int vl = std::min(nl, s.vtk_labels);
    const std::vector<double> vtk_values(values.begin(), values.begin() + vl);
    const double load = load_average();
    for (int r = 0; r < s.repeats; ++r) {
      fleet::label_surfaces_result res;
      settle();
      ours.push_back(time_ms([&] { res = fleet::label_surfaces(view, opt, mesh, &ws); }));
      p1.push_back(1e3 * res.stats.seconds_classify);
      p2.push_back(1e3 * res.stats.seconds_count);
      pa.push_back(1e3 * res.stats.seconds_allocate);
      p4.push_back(1e3 * res.stats.seconds_generate);
      fe.push_back(vtk_ms<vtkDiscreteFlyingEdges3D>(img, vtk_values) * double(nl) / double(vl));
      if (s.mc)
        mc.push_back(vtk_ms<vtkDiscreteMarchingCubes>(img, vtk_values) * double(nl) / double(vl));
    }
    const double o = median(ours), f = median(fe), m = median(mc);
    const char* scaled = vl < nl ? " (scaled)" : "";
    std::string mcs = "-", mcr = "-";
    if (s.mc) {
      mcs = format("%.0f%s", m, scaled);
      mcr = format("%.1fx", m / o);
    }
    std::printf("| %d | %d | %.1f | %.1f | %.1f | %.1f | %.1f | %ld | %.0f%s | %.1fx | %s | %s | "
                "%.2f M | %.1f-%.1f |\n",
                nl, t, o, median(p1), median(p2), median(pa), median(p4), peak_rss_mib(), f,
                scaled, f / o, mcs.c_str(), mcr.c_str(), double(mesh.cell_count()) * 1e-6, load,
                load_average());
    std::fflush(stdout);
  }
}

/// 1..n, the labels of the synthetic maps.
std::vector<double> one_to(int n) {
  std::vector<double> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) v[std::size_t(i)] = i + 1;
  return v;
}

void measure(const fleet::data_gen::volume& vol, int nl, const settings& s) {
  measure(vol.view(), fleet::test::to_image(vol), one_to(nl), s);
}

/// A label map from a NIfTI file (read by VTK's reader, as the tests read it; placed by
/// fleet::test::view_of), its labels those Fleet finds.
int measure_file(const std::string& path, const settings& s) {
  vtkNew<vtkNIFTIImageReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkImageData* img = reader->GetOutput();
  const std::optional<fleet::volume_view> view = fleet::test::view_of(img);
  if (!view) {
    std::fprintf(stderr, "%s: not a one-component label map of a type Fleet reads\n", path.c_str());
    return 1;
  }
  const fleet::volume_view& v = *view;
  fleet::triangle_mesh probe;
  const auto labels = fleet::label_surfaces(v, fleet::label_options{}, probe).labels;
  std::printf("\n%s: %lld x %lld x %lld, %zu labels\n", path.c_str(), (long long)v.dims[0],
              (long long)v.dims[1], (long long)v.dims[2], labels.size());
  header("a label map from a file, every label but 0");
  measure(v, img, labels, s);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int size = 256, fixed_cells = 10000;
  std::string mode = "both", input;
  settings s;
  s.threads = {1, 2};
  std::vector<int> label_counts{10, 100, 1000, 10000};
  bool glibc_default = false;
  for (int a = 1; a < argc; ++a) {
    const std::string k = argv[a];
    if (k == "--no-mc") {
      s.mc = false;
      continue;
    }
    if (k == "--glibc-default") {
      glibc_default = true;
      continue;
    }
    if (a + 1 >= argc) {
      std::fprintf(stderr, "option %s needs a value\n", argv[a]);
      return 2;
    }
    const char* v = argv[++a];
    if (k == "--size") size = std::atoi(v);
    else if (k == "--labels") label_counts = parse_list(v);
    else if (k == "--threads") s.threads = parse_list(v);
    else if (k == "--repeats") s.repeats = std::atoi(v);
    else if (k == "--vtk-labels") s.vtk_labels = std::atoi(v);
    else if (k == "--mode") mode = v;
    else if (k == "--fixed-cells") fixed_cells = std::atoi(v);
    else if (k == "--settle-ms") settle_ms = std::atoi(v);
    else if (k == "--input") input = v;
    else {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      return 2;
    }
  }
  if (mode != "plain" && mode != "fixed" && mode != "both") {
    std::fprintf(stderr, "--mode is plain, fixed or both\n");
    return 2;
  }
  if (!glibc_default) keep_freed_memory();
  if (!input.empty()) return measure_file(input, s);
  std::printf("%d^3 uint16 Voronoi label maps, normals and scalars on; Fleet passes in ms "
              "(medians); load = load average before-after the row\n", size);
  if (mode != "fixed") {
    header("plain: N Voronoi cells, labels 1..N");
    for (int nl : label_counts)
      measure(fleet::data_gen::make_voronoi_labels({size, size, size}, nl, 42), nl, s);
  }
  if (mode != "plain") {
    header(format("fixed: %d Voronoi cells, cell c labelled (c mod N) + 1", fixed_cells).c_str());
    const auto base = fleet::data_gen::make_voronoi_labels({size, size, size}, fixed_cells, 42);
    for (int nl : label_counts) {
      fleet::data_gen::volume vol(base.dims(), base.type());
      const auto* src = base.data_as<std::uint16_t>();
      auto* dst = vol.data_as<std::uint16_t>();
      for (std::int64_t n = 0; n < base.sample_count(); ++n)
        dst[n] = static_cast<std::uint16_t>((src[n] - 1) % nl + 1);
      measure(vol, nl, s);
    }
  }
  return 0;
}
