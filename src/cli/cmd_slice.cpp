// fleet slice: reads a volume, cuts it by a plane (fleet::cut_plane: --origin and --normal in
// world coordinates, or --axis and --index for the plane through one layer of samples) and
// writes the triangles of the cut with the data interpolated on them.
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "commands.h"
#include "fleet/plane_cut.h"
#include "fleet/smp.h"
#include "input_options.h"
#include "io/mesh_writer.h"
#include "io/volume_reader.h"

namespace fleet::cli {
namespace {

/// What fleet slice's command line sets.
struct slice_args {
  io::read_options read;
  std::string input, output, backend, axis;
  std::optional<std::array<double, 3>> origin, normal;
  std::optional<std::int64_t> index;
  std::optional<io::mesh_format> format;
  bool normals = false, quiet = false, verbose = false;
  int component = 0, threads = 0;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// The plane through the layer of samples at structured index @p index along @p axis: its
/// world point and normal (the direction matrix's column for that axis).
void axis_plane(const volume_view& v, int axis, std::int64_t index, std::array<double, 3>& point,
                std::array<double, 3>& normal) {
  const std::int64_t first = v.extent_begin[axis], last = first + v.dims[axis] - 1;
  if (index < first || index > last)
    throw error("--index " + std::to_string(index) + " is outside the volume's extent [" +
                std::to_string(first) + ", " + std::to_string(last) + "] along " +
                std::string(1, char('x' + axis)));
  std::array<double, 3> ijk{double(v.extent_begin[0]), double(v.extent_begin[1]),
                            double(v.extent_begin[2])};
  ijk[axis] = double(index);
  for (int r = 0; r < 3; ++r) {
    point[r] = v.origin[r];
    for (int c = 0; c < 3; ++c) point[r] += v.direction[3 * r + c] * ijk[c] * v.spacing[c];
    normal[r] = v.direction[3 * r + axis];
  }
}

int run_slice(const slice_args& a) {
  if (a.input.empty()) throw usage_error("which volume? (fleet slice INPUT --axis z --index K -o OUTPUT)");
  if (a.output.empty()) throw usage_error("no output file (-o OUTPUT)");
  const bool by_axis = !a.axis.empty() || a.index;
  const bool by_plane = a.origin || a.normal;
  if (by_axis == by_plane)
    throw usage_error("give the plane as --origin X,Y,Z --normal A,B,C, or as --axis x|y|z --index K");
  if (by_axis && (a.axis.empty() || !a.index))
    throw usage_error("--axis and --index go together");
  if (by_plane && (!a.origin || !a.normal))
    throw usage_error("--origin and --normal go together");
  std::optional<io::mesh_format> format = a.format;
  if (!format) format = usage_checked([&] { return io::mesh_format_for_path(a.output); });
  if (!io::can_write_mesh_format(*format))
    throw error(std::string("this build cannot write .") + io::mesh_format_name(*format) + " (no VTK)");
  {
    const std::filesystem::path p(a.output);
    const auto dir = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec))
      throw error("output folder '" + dir.string() + "' does not exist");
  }
  std::optional<smp::scoped_backend> scope;
  if (!a.backend.empty() || a.threads > 0)
    scope.emplace(a.backend.empty() ? smp::current_backend() : smp::parse_backend(a.backend),
                  a.threads);
  smp::warm_up();  // the backend's threads start while the input is read

  auto t0 = std::chrono::steady_clock::now();
  const io::volume vol = io::read_volume(a.input, a.read);
  const double read_s = seconds_since(t0);
  volume_view v = vol.view;
  if (a.component >= v.components)
    throw error("--component " + std::to_string(a.component) + " is out of range: '" + a.input +
                "' has " + std::to_string(v.components) + " component(s)");
  v.component = a.component;
  for (int d = 0; d < 3; ++d)
    if (v.dims[d] < 2)
      throw error("'" + a.input + "' is one sample thick: a slice needs a 3D volume");

  plane_cut_options opt;
  if (by_axis) axis_plane(v, a.axis[0] - 'x', *a.index, opt.origin, opt.normal);
  else {
    opt.origin = *a.origin;
    opt.normal = *a.normal;
  }
  opt.compute_normals = a.normals;
  triangle_mesh mesh;
  const plane_cut_stats st = cut_plane(v, opt, mesh);

  t0 = std::chrono::steady_clock::now();
  io::mesh_write_options wopt;
  if (!vol.array_name.empty()) wopt.scalars_name = vol.array_name;
  io::write_mesh(a.output, mesh, format, wopt);
  const double write_s = seconds_since(t0);
  if (a.verbose)
    std::fprintf(stderr,
                 "fleet slice: read %.2f ms, cut %.2f ms (%lld cut cells), write %.2f ms; "
                 "backend %s, %d thread(s)\n",
                 read_s * 1e3, st.seconds_total * 1e3, static_cast<long long>(st.cut_cells),
                 write_s * 1e3, smp::backend_name(smp::current_backend()), smp::max_threads());
  if (st.cells == 0)
    std::fprintf(stderr, "fleet slice: warning: the plane misses the volume: the cut is empty\n");
  if (!a.quiet)
    std::printf("fleet slice: %s %lldx%lldx%lld %s -> %lld triangles, %lld points, wrote %s (%s)\n",
                a.input.c_str(), static_cast<long long>(v.dims[0]),
                static_cast<long long>(v.dims[1]), static_cast<long long>(v.dims[2]),
                scalar_type_name(v.type), static_cast<long long>(st.cells),
                static_cast<long long>(st.points), a.output.c_str(), io::mesh_format_name(*format));
  return 0;
}

}  // namespace

command_run setup_slice(CLI::App& sub) {
  auto a = std::make_shared<slice_args>();
  sub.add_option("INPUT", a->input, "the volume file (or DICOM directory)");
  add_three_option(
      sub, "--origin", [a](const std::array<double, 3>& p) { a->origin = p; },
      "a point of the plane, world coordinates")
      ->type_name("X,Y,Z");
  add_three_option(
      sub, "--normal", [a](const std::array<double, 3>& n) { a->normal = n; },
      "the plane's normal (any length, not zero)")
      ->type_name("A,B,C");
  sub.add_option("--axis", a->axis, "x | y | z: the plane through one layer of samples")
      ->check(CLI::IsMember({"x", "y", "z"}))
      ->type_name("A");
  sub.add_option("--index", a->index, "the layer's structured index along --axis")
      ->type_name("K");
  sub.add_option("-o,--output", a->output,
                 "the cut: .vtp .ply .stl .obj .vtk .gltf .glb (by extension)")
      ->type_name("F");
  add_parsed_option(
      sub, "--format", a->format, [](const std::string& s) { return io::parse_mesh_format(s); },
      "vtp | ply | stl | obj | vtk | gltf | glb (overrides the extension)")
      ->type_name("F");
  sub.add_flag("--normals", a->normals, "per-point normals (the plane's, negated)");
  sub.add_option("--component", a->component,
                 "the component of a multi-component array (default 0)")
      ->check(integer_in(0, 1 << 20))
      ->type_name("C");
  add_smp_options(sub, a->backend, a->threads);
  sub.add_flag("-q,--quiet", a->quiet, "no summary");
  sub.add_flag("--verbose", a->verbose, "the time of each phase, on stderr");
  add_input_options(sub, a->read, "--input-origin");
  return [a] { return run_slice(*a); };
}

}  // namespace fleet::cli
