// fleet contour: reads a volume, extracts the iso-surfaces at the given values with Flying Edges
// (fleet::flying_edges_3d on a view of the samples), or a label map's surfaces (--labels:
// fleet::label_surfaces), and writes the mesh in the format its name asks for (with --labels and
// a name holding {label}, one file per label). A progress bar goes to stderr when stderr is a terminal; --verbose prints the time of
// each phase; nothing is left at the output path when anything fails.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "commands.h"
#include "fleet/flying_edges.h"
#include "fleet/flying_edges_2d.h"
#include "fleet/smp.h"
#include "input_options.h"
#include "fleet/label_surfaces.h"
#include "io/mesh_writer.h"
#include "label_maps.h"
#include "io/volume_reader.h"
#include "io/series.h"
#include "series_commands.h"

namespace fleet::cli {
namespace {

/// Memory to fault in for the first extraction while @p input is read: half the file's size
/// (its scratch and a surface of a few percent of its cells), within 16 to 256 MiB.
std::size_t first_call_stock(const std::string& input) {
  constexpr std::size_t least = std::size_t{16} << 20, most = std::size_t{256} << 20;
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(input, ec);
  return ec ? least : std::clamp<std::size_t>(bytes / 2, least, most);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// A one-line bar on stderr, redrawn in place; only used when stderr is a terminal.
class progress_bar {
public:
  explicit progress_bar(bool on) : on_(on) {}
  ~progress_bar() { finish(); }
  void update(const char* phase, double fraction) {
    if (!on_) return;
    const int percent = static_cast<int>(std::lround(std::clamp(fraction, 0.0, 1.0) * 100));
    if (percent == last_ && phase == phase_) return;
    last_ = percent;
    phase_ = phase;
    constexpr int width = 30;
    char bar[width + 1];
    for (int n = 0; n < width; ++n) bar[n] = n < percent * width / 100 ? '#' : '.';
    bar[width] = '\0';
    std::fprintf(stderr, "\r%-10s [%s] %3d%%", phase, bar, percent);
    std::fflush(stderr);
    drawn_ = true;
  }
  void finish() {
    if (on_ && drawn_) std::fputs("\r\033[K", stderr);  // clear the line
    drawn_ = false;
  }

private:
  bool on_;
  bool drawn_ = false;
  int last_ = -1;
  const char* phase_ = nullptr;
};

/// One warning line on stderr naming the requested labels whose surface is empty (a label no
/// voxel holds, a typing slip in --labels, or one whose voxels meet no other value), as for an
/// iso value outside the data range. The shared form has no per-label surfaces to tell.
void warn_empty_labels(const label_surfaces_result& res, progress_bar& bar) {
  if (res.cell_offsets.size() != res.labels.size() + 1) return;
  std::vector<double> empty;
  for (std::size_t n = 0; n < res.labels.size(); ++n)
    if (res.cell_offsets[n + 1] == res.cell_offsets[n]) empty.push_back(res.labels[n]);
  if (empty.empty()) return;
  std::string list;
  constexpr std::size_t shown = 10;
  for (std::size_t n = 0; n < std::min(empty.size(), shown); ++n) {
    char text[32];
    std::snprintf(text, sizeof text, "%s%g", n ? ", " : "", empty[n]);
    list += text;
  }
  if (empty.size() > shown) list += " and " + std::to_string(empty.size() - shown) + " more";
  bar.finish();
  std::fprintf(stderr,
               "fleet contour: warning: %s %s %s an empty surface (no voxel holds %s, or %s "
               "voxels meet no other value)\n",
               empty.size() == 1 ? "label" : "labels", list.c_str(),
               empty.size() == 1 ? "has" : "have", empty.size() == 1 ? "it" : "them",
               empty.size() == 1 ? "its" : "their");
}

/// What fleet contour's command line sets.
struct contour_args {
  io::read_options read;
  std::string input, output, backend, labels;
  std::vector<double> values;
  double background = 0;
  std::optional<io::mesh_format> format;
  bool normals = false, gradients = false, scalars = false, quiet = false, verbose = false;
  bool shared = false;  // --shared-boundaries
  int component = 0, threads = 0, sample_rate = 1;
};

int run_contour(const contour_args& args) {
  const io::read_options& ropt = args.read;
  const std::string& input = args.input;
  const std::string& output = args.output;
  const std::string& backend = args.backend;
  const std::vector<double>& values = args.values;
  std::optional<io::mesh_format> format = args.format;
  const bool normals = args.normals, gradients = args.gradients, scalars = args.scalars,
             quiet = args.quiet, verbose = args.verbose;
  const int component = args.component, threads = args.threads, sample_rate = args.sample_rate;
  if (input.empty()) throw usage_error("which volume? (fleet contour INPUT -v VALUE -o OUTPUT)");
  // A series (a .pvd, a file pattern, a 4D NIfTI, a raw series): one mesh per step and a .pvd.
  if (io::is_series_path(input, ropt)) {
    if (!args.labels.empty()) throw usage_error("--labels reads one label map, not a series");
    return run_contour_series({ropt, input, output, backend, values, normals, gradients, scalars,
                               quiet, verbose, component, threads, sample_rate});
  }
  const bool label_mode = !args.labels.empty();
  if (values.empty() && !label_mode)
    throw usage_error("no iso value (-v VALUE), or --labels for a label map");
  if (!values.empty() && label_mode)
    throw usage_error("give iso values (-v) or --labels, not both");
  label_options lopt;
  if (label_mode) lopt = usage_checked([&] {
    label_options o;
    parse_label_selection(args.labels, o);
    return o;
  });
  const bool per_label_files = output.find("{label}") != std::string::npos;
  if (per_label_files && !label_mode)
    throw usage_error("an output name with {label} needs --labels");
  if (args.shared && !label_mode) throw usage_error("--shared-boundaries needs --labels");
  if (args.shared && per_label_files)
    throw usage_error("--shared-boundaries writes every boundary once: one file, not {label}");
  if (output.empty()) throw usage_error("no output file (-o OUTPUT)");
  // Everything about the output is checked before the (possibly long) read.
  if (!format) format = usage_checked([&] {
    return io::mesh_format_for_path(per_label_files ? label_file_name(output, 0) : output);
  });
  if (!io::can_write_mesh_format(*format))
    throw error(std::string("this build cannot write .") + io::mesh_format_name(*format) + " (no VTK)");
  {
    const std::filesystem::path p(per_label_files ? label_file_name(output, 0) : output);
    const auto dir = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec))
      throw error("output folder '" + dir.string() + "' does not exist");
  }
  std::optional<smp::scoped_backend> scope;
  if (!backend.empty() || threads > 0)
    scope.emplace(backend.empty() ? smp::current_backend() : smp::parse_backend(backend), threads);
  // The backend's threads start, and the first extraction's memory is faulted in, while the
  // input is read.
  prepare_first_extraction(first_call_stock(input));

  const bool bar_on = !quiet && ::isatty(STDERR_FILENO);
  progress_bar bar(bar_on);
  auto t0 = std::chrono::steady_clock::now();
  bar.update("reading", 0.0);
  const io::volume vol = io::read_volume(input, ropt);
  const double read_s = seconds_since(t0);

  volume_view v = vol.view;
  if (component >= v.components)
    throw error("--component " + std::to_string(component) + " is out of range: '" + input +
                "' has " + std::to_string(v.components) + " component(s)");
  v.component = component;
  // An image one sample thick along one axis gets its contour lines (flying_edges_2d).
  const bool image = image_normal_axis(v) >= 0;
  int thick_axes = 0;
  for (int a = 0; a < 3; ++a) thick_axes += v.dims[a] >= 2;
  if (thick_axes < 2)
    throw error("'" + input + "' is " + std::to_string(v.dims[0]) + "x" +
                std::to_string(v.dims[1]) + "x" + std::to_string(v.dims[2]) +
                ": fewer than two axes of two samples or more, nothing to contour");
  v = strided_view(v, sample_rate);
  for (int a = 0; a < 3; ++a)
    if (v.dims[a] < 2 && !(image && a == image_normal_axis(vol.view)))
      throw error("--sample-rate " + std::to_string(sample_rate) + " leaves fewer than 2 samples along an axis of '" +
                  input + "'");

  if (label_mode) {
    // A label image one sample thick gets every label's contour lines (label_contours_2d).
    if (image && args.shared)
      throw error("'" + input + "' is one sample thick: --shared-boundaries needs a 3D label map");
    if (image && (normals || gradients))
      std::fprintf(stderr, "fleet contour: note: contour lines of an image have no normals or "
                           "gradients; --normals and --gradients are ignored\n");
    lopt.background = args.background;
    lopt.compute_normals = normals && !image;
    lopt.compute_gradients = gradients && !image;
    // The label of each point tells the surfaces apart; the shared form has label pairs per
    // triangle instead, and no per-label files.
    lopt.shared_boundaries = args.shared;
    lopt.compute_scalars = !args.shared;

    if (bar_on)
      lopt.progress = [&bar](double f) {
        bar.update("contouring", f);
        return true;
      };
    triangle_mesh mesh;
    const label_surfaces_result res =
        image ? label_contours_2d(v, lopt, mesh) : label_surfaces(v, lopt, mesh);
    warn_empty_labels(res, bar);
    t0 = std::chrono::steady_clock::now();
    bar.update("writing", 1.0);
    io::mesh_write_options wopt;
    if (!vol.array_name.empty()) wopt.scalars_name = vol.array_name;
    std::size_t files = 0;
    if (!per_label_files) {
      wopt.cell_groups = res.cell_offsets;
      wopt.group_labels = res.labels;
      io::write_mesh(output, mesh, format, wopt);
      files = 1;
    } else {
      // One file per label; a failure removes the files this run wrote, so that nothing is
      // left half-done.
      std::vector<std::string> written;
      try {
        triangle_mesh one;
        for (std::size_t n = 0; n < res.labels.size(); ++n) {
          copy_label_surface(mesh, res, n, one);
          const std::string name = label_file_name(output, res.labels[n]);
          io::write_mesh(name, one, format, wopt);
          written.push_back(name);
        }
      } catch (...) {
        for (const auto& w : written) std::filesystem::remove(w);
        throw;
      }
      files = written.size();
    }
    const double write_s = seconds_since(t0);
    bar.finish();
    if (verbose)
      std::fprintf(stderr,
                   "fleet contour: read %.2f ms, label %s %.2f ms (classify %.2f, count "
                   "%.2f, allocate %.2f, generate %.2f), write %.2f ms; backend %s, %d thread(s)\n",
                   read_s * 1e3, image ? "contours" : "surfaces", res.stats.seconds_total * 1e3, res.stats.seconds_classify * 1e3,
                   res.stats.seconds_count * 1e3, res.stats.seconds_allocate * 1e3,
                   res.stats.seconds_generate * 1e3, write_s * 1e3,
                   smp::backend_name(smp::current_backend()), smp::max_threads());
    if (!quiet)
      std::printf("fleet contour: %s %lldx%lldx%lld %s -> %zu labels, %lld %s, %lld points, "
                  "wrote %s%s (%s)\n",
                  input.c_str(), static_cast<long long>(v.dims[0]),
                  static_cast<long long>(v.dims[1]), static_cast<long long>(v.dims[2]),
                  scalar_type_name(v.type), res.labels.size(),
                  static_cast<long long>(res.stats.cells), image ? "line segments" : "triangles", static_cast<long long>(res.stats.points),
                  per_label_files ? (std::to_string(files) + " files ").c_str() : "",
                  output.c_str(), io::mesh_format_name(*format));
    return 0;
  }

  contour_options opt;
  opt.values = values;
  opt.compute_normals = normals;
  opt.compute_gradients = gradients;
  opt.compute_scalars = scalars;
  if (bar_on)
    opt.progress = [&bar](double f) {
      bar.update("contouring", f);
      return true;
    };
  triangle_mesh mesh;
  contour_stats st;
  if (image) {
    if (normals || gradients)
      std::fprintf(stderr, "fleet contour: note: contour lines of an image have no normals or "
                           "gradients; --normals and --gradients are ignored\n");
    contour_2d_options lines;
    lines.values = opt.values;
    lines.compute_scalars = opt.compute_scalars;
    lines.progress = opt.progress;
    st = flying_edges_2d(v, lines, mesh);
  } else {
    st = flying_edges_3d(v, opt, mesh);
  }

  // The range only serves the warning for a value with no surface: a single value whose surface
  // has triangles lies inside it, so the scan of every sample is skipped then.
  double range_s = 0;
  if (values.size() > 1 || st.cells == 0) {
    t0 = std::chrono::steady_clock::now();
    const auto range = io::value_range(v);
    range_s = seconds_since(t0);
    for (double iso : values)
      if (std::isnan(range[0]) || iso < range[0] || iso > range[1]) {
        bar.finish();
        std::fprintf(stderr,
                     "fleet contour: warning: iso value %g is outside the data range [%g, %g]: "
                     "its surface is empty\n",
                     iso, range[0], range[1]);
      }
  }

  t0 = std::chrono::steady_clock::now();
  bar.update("writing", 1.0);
  io::mesh_write_options wopt;
  if (!vol.array_name.empty()) wopt.scalars_name = vol.array_name;
  io::write_mesh(output, mesh, format, wopt);
  const double write_s = seconds_since(t0);
  bar.finish();

  if (verbose) {
    std::fprintf(stderr,
                 "fleet contour: read %.2f ms, range %.2f ms, contour %.2f ms (classify %.2f, "
                 "count %.2f, allocate %.2f, generate %.2f), write %.2f ms; backend %s, %d "
                 "thread(s)\n",
                 read_s * 1e3, range_s * 1e3, st.seconds_total * 1e3, st.seconds_classify * 1e3,
                 st.seconds_count * 1e3, st.seconds_allocate * 1e3, st.seconds_generate * 1e3,
                 write_s * 1e3, smp::backend_name(smp::current_backend()), smp::max_threads());
    for (const auto& n : vol.notes) std::fprintf(stderr, "fleet contour: note: %s\n", n.c_str());
  }
  if (!quiet)
    std::printf("fleet contour: %s %lldx%lldx%lld %s%s -> %lld %s, %lld points, wrote %s (%s)\n",
                input.c_str(), static_cast<long long>(v.dims[0]), static_cast<long long>(v.dims[1]),
                static_cast<long long>(v.dims[2]), scalar_type_name(v.type),
                sample_rate > 1 ? (" (every " + std::to_string(sample_rate) + "th sample)").c_str() : "",
                static_cast<long long>(st.cells), image ? "line segments" : "triangles",
                static_cast<long long>(st.points), output.c_str(),
                io::mesh_format_name(*format));
  return 0;
}

}  // namespace

command_run setup_contour(CLI::App& sub) {
  auto a = std::make_shared<contour_args>();
  sub.add_option("INPUT", a->input, "the volume file (or DICOM directory)");
  sub.add_option("-v,--value", a->values, "an iso value (repeat for several surfaces)")
      ->check(finite_number())
      ->allow_extra_args(false)
      ->type_name("V");
  sub.add_option("--labels", a->labels,
                 "a label map's surfaces instead of iso values: all (but the background), a "
                 "list 3,5,9, or a range 1:20")
      ->type_name("L");
  sub.add_flag("--shared-boundaries", a->shared,
               "with --labels: every boundary between two labels once, its label pair per "
               "triangle (BoundaryLabels in .vtp .vtk)");
  sub.add_option("--background", a->background,
                 "the label --labels all leaves out (default 0)")
      ->check(finite_number())
      ->type_name("B");
  sub.add_option("-o,--output", a->output,
                 "the mesh: .vtp .ply .stl .obj .vtk .gltf .glb (by extension); with --labels, "
                 "a name with {label} writes one file per label")
      ->type_name("F");
  add_parsed_option(
      sub, "--format", a->format, [](const std::string& s) { return io::parse_mesh_format(s); },
      "vtp | ply | stl | obj | vtk | gltf | glb (overrides the extension)")
      ->type_name("F");
  sub.add_flag("--normals", a->normals, "per-point normals (in .vtp .vtk .ply .obj .gltf .glb)");
  sub.add_flag("--gradients", a->gradients, "per-point gradients (in .vtp .vtk)");
  sub.add_flag("--scalars", a->scalars, "per-point iso value, of the input's type (in .vtp .vtk)");
  sub.add_option("--component", a->component,
                 "the component of a multi-component array (default 0)")
      ->check(integer_in(0, 1 << 20))
      ->type_name("C");
  sub.add_option("--sample-rate", a->sample_rate,
                 "contour every K-th sample per axis (a quick low-resolution look)")
      ->check(integer_in(1, 1 << 20))
      ->type_name("K");
  add_smp_options(sub, a->backend, a->threads);
  sub.add_flag("-q,--quiet", a->quiet, "no progress bar and no summary");
  sub.add_flag("--verbose", a->verbose, "the time of each phase, on stderr");
  add_input_options(sub, a->read);
  return [a] { return run_contour(*a); };
}

}  // namespace fleet::cli
