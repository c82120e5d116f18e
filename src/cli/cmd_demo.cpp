// fleet demo: the quick-start job. Generates a built-in volume (by default the classic 256^3
// "tangle" field), extracts an isosurface with Flying Edges, prints what it did (sizes, time per
// pass, throughput) and writes the mesh as binary PLY.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "commands.h"
#include "fleet/data_gen.h"
#include "fleet/flying_edges.h"
#include "fleet/smp.h"
#include "io/mesh_writer.h"

namespace fleet::cli {
namespace {

void demo_usage(std::FILE* out) {
  std::fputs(
      "usage: fleet demo [--field KIND] [--size N] [--value V] [--backend B] [--threads N]\n"
      "                  [--no-normals] [-o FILE.ply]\n"
      "\n"
      "Generates a volume, extracts an isosurface and writes it as binary PLY.\n"
      "  --field KIND   sphere | gyroid | tangle | wavelet | marschner_lobb | noise |\n"
      "                 shepp_logan (default: tangle)\n"
      "  --size N       samples per axis (default 256)\n"
      "  --value V      iso value (default: the field's suggested value)\n"
      "  --backend B    sequential | openmp | tbb (default: $FLEET_BACKEND or the best)\n"
      "  --threads N    threads (default: $FLEET_NUM_THREADS or all)\n"
      "  --no-normals   skip the normals\n"
      "  -o FILE        output mesh (default fleet-demo.ply)\n",
      out);
}

long parse_long(std::string_view flag, const char* text, long lo, long hi) {
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (!end || *end != '\0' || v < lo || v > hi)
    throw usage_error(std::string(flag) + " needs an integer in [" + std::to_string(lo) + ", " +
                      std::to_string(hi) + "], got '" + text + "'");
  return v;
}

}  // namespace

int cmd_demo(int argc, char** argv) {
  data_gen::field_params p;
  p.kind = data_gen::field_kind::tangle;
  long size = 256;
  std::optional<double> value;
  std::string output = "fleet-demo.ply";
  std::string backend;
  int threads = 0;
  bool normals = true;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    auto next = [&]() -> const char* {
      if (i + 1 >= argc) throw usage_error(std::string(a) + " needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      demo_usage(stdout);
      return 0;
    } else if (a == "--field") {
      p.kind = data_gen::parse_field_kind(next());
    } else if (a == "--size") {
      size = parse_long(a, next(), 2, 2048);
    } else if (a == "--value") {
      const char* t = next();
      char* end = nullptr;
      value = std::strtod(t, &end);
      if (!end || *end != '\0') throw usage_error(std::string("--value needs a number, got '") + t + "'");
    } else if (a == "--backend") {
      backend = next();
    } else if (a == "--threads") {
      threads = static_cast<int>(parse_long(a, next(), 1, 1024));
    } else if (a == "--no-normals") {
      normals = false;
    } else if (a == "-o" || a == "--output") {
      output = next();
    } else {
      throw usage_error("unknown option '" + std::string(a) + "' (see fleet demo --help)");
    }
  }
  std::optional<smp::scoped_backend> scope;
  if (!backend.empty() || threads > 0)
    scope.emplace(backend.empty() ? smp::current_backend() : smp::parse_backend(backend), threads);

  p.dims = {size, size, size};
  p.spacing = {1.0, 1.0, 1.0};
  using clock = std::chrono::steady_clock;
  auto t0 = clock::now();
  const data_gen::volume vol = data_gen::make_field(p);
  const double gen_s = std::chrono::duration<double>(clock::now() - t0).count();
  const double iso = value ? *value : data_gen::suggested_iso_value(p);

  contour_options opt;
  opt.values = {iso};
  opt.compute_normals = normals;
  opt.compute_scalars = false;
  triangle_mesh mesh;
  contour_workspace ws;
  // The first run pays for page faults of fresh memory; the second shows the steady state, as
  // when a user drags the iso-value slider.
  const contour_stats first = flying_edges_3d(vol.view(), opt, mesh, &ws);
  const contour_stats st = flying_edges_3d(vol.view(), opt, mesh, &ws);

  t0 = clock::now();
  io::write_ply(output, mesh);
  const double write_s = std::chrono::duration<double>(clock::now() - t0).count();

  const double voxels = double(size - 1) * double(size - 1) * double(size - 1);
  std::printf("fleet demo: %s %ldx%ldx%ld float32 (%.0f MiB), generated in %.2f s\n",
              data_gen::field_kind_name(p.kind), size, size, size,
              double(vol.size_bytes()) / (1 << 20), gen_s);
  std::printf("  iso value %g, backend %s, %d thread(s)%s\n", iso,
              smp::backend_name(smp::current_backend()), smp::max_threads(),
              normals ? ", normals on" : "");
  std::printf("  %lld triangles, %lld points\n", static_cast<long long>(st.cells),
              static_cast<long long>(st.points));
  std::printf("  first run %.2f ms (fresh memory); re-run %.2f ms: classify %.2f, count %.2f, "
              "allocate %.2f, generate %.2f\n",
              first.seconds_total * 1e3, st.seconds_total * 1e3, st.seconds_classify * 1e3,
              st.seconds_count * 1e3, st.seconds_allocate * 1e3, st.seconds_generate * 1e3);
  std::printf("  throughput %.1f M triangles/s, %.2f G voxels/s\n",
              double(st.cells) / st.seconds_total * 1e-6, voxels / st.seconds_total * 1e-9);
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(output, ec);
  std::printf("  wrote %s (binary PLY, %.1f MiB) in %.2f s\n", output.c_str(),
              ec ? 0.0 : double(bytes) / (1 << 20), write_s);
  return 0;
}

}  // namespace fleet::cli
