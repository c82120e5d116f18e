// fleet demo: the quick-start job. Generates a built-in volume (by default the classic 256^3
// "tangle" field), extracts an isosurface with Flying Edges, prints what it did (sizes, time per
// pass, throughput) and writes the mesh as binary PLY.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "commands.h"
#include "fleet/data_gen.h"
#include "fleet/flying_edges.h"
#include "fleet/smp.h"
#include "io/mesh_writer.h"

namespace fleet::cli {
namespace {

/// What fleet demo's command line sets.
struct demo_args {
  data_gen::field_params p;
  long size = 256;
  std::optional<double> value;
  std::string output = "fleet-demo.ply";
  std::string backend;
  int threads = 0;
  bool no_normals = false;
};

int run_demo(demo_args& a) {
  data_gen::field_params& p = a.p;
  const long size = a.size;
  const std::optional<double>& value = a.value;
  const std::string& output = a.output;
  const std::string& backend = a.backend;
  const int threads = a.threads;
  const bool normals = !a.no_normals;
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

}  // namespace

command_run setup_demo(CLI::App& sub) {
  auto a = std::make_shared<demo_args>();
  a->p.kind = data_gen::field_kind::tangle;
  add_field_kind_option(sub, "--field", a->p.kind, std::string(kFieldKinds) + " (default: tangle)");
  sub.add_option("--size", a->size, "samples per axis (default 256)")
      ->check(integer_in(2, 2048))
      ->type_name("N");
  sub.add_option("--value", a->value, "iso value (default: the field's suggested value)")
      ->check(finite_number())
      ->type_name("V");
  add_smp_options(sub, a->backend, a->threads);
  sub.add_flag("--no-normals", a->no_normals, "skip the normals");
  sub.add_option("-o,--output", a->output, "output mesh (default fleet-demo.ply)")
      ->type_name("FILE");
  return [a] { return run_demo(*a); };
}

}  // namespace fleet::cli
