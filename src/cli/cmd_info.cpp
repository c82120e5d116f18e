// fleet info: what a volume file holds and where it lies: dims, extent, spacing, origin,
// direction, type, components, the value range of each component, the memory it takes, and
// iso values worth trying; with --labels, a label map's labels and the voxels each holds.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>

#include "commands.h"
#include "input_options.h"
#include "io/volume_reader.h"
#include "label_maps.h"
#include "io/series.h"
#include "series_commands.h"

namespace fleet::cli {
namespace {

int run_info(const std::string& input, const io::read_options& opt, bool labels) {
  if (input.empty()) throw usage_error("which file? (fleet info INPUT)");
  if (io::is_series_path(input, opt)) {
    if (labels) throw usage_error("--labels reads one label map, not a series");
    return run_info_series(input, opt);
  }

  const io::volume vol = io::read_volume(input, opt);
  const volume_view& v = vol.view;
  std::printf("file:        %s\n", input.c_str());
  std::printf("format:      %s\n", io::input_format_name(vol.format));
  if (!vol.array_name.empty() || !vol.available_arrays.empty()) {
    std::string all;
    for (const auto& n : vol.available_arrays) all += (all.empty() ? "" : ", ") + n;
    std::printf("array:       %s%s%s%s\n", vol.array_name.empty() ? "(unnamed)" : vol.array_name.c_str(),
                all.empty() ? "" : " (the file has: ", all.c_str(), all.empty() ? "" : ")");
  }
  std::printf("dims:        %lld x %lld x %lld (%lld samples)\n", static_cast<long long>(v.dims[0]),
              static_cast<long long>(v.dims[1]), static_cast<long long>(v.dims[2]),
              static_cast<long long>(v.sample_count()));
  std::printf("extent:      [%lld, %lld] x [%lld, %lld] x [%lld, %lld]\n",
              static_cast<long long>(v.extent_begin[0]),
              static_cast<long long>(v.extent_begin[0] + v.dims[0] - 1),
              static_cast<long long>(v.extent_begin[1]),
              static_cast<long long>(v.extent_begin[1] + v.dims[1] - 1),
              static_cast<long long>(v.extent_begin[2]),
              static_cast<long long>(v.extent_begin[2] + v.dims[2] - 1));
  std::printf("spacing:     %.9g %.9g %.9g\n", v.spacing[0], v.spacing[1], v.spacing[2]);
  std::printf("origin:      %.9g %.9g %.9g\n", v.origin[0], v.origin[1], v.origin[2]);
  std::printf("direction:   %.9g %.9g %.9g | %.9g %.9g %.9g | %.9g %.9g %.9g%s\n", v.direction[0],
              v.direction[1], v.direction[2], v.direction[3], v.direction[4], v.direction[5],
              v.direction[6], v.direction[7], v.direction[8],
              v.axis_aligned() ? " (axis-aligned)" : "");
  std::printf("type:        %s\n", scalar_type_name(v.type));
  std::printf("components:  %d\n", v.components);
  std::array<double, 2> r0{};
  for (int c = 0; c < v.components; ++c) {
    volume_view vc = v;
    vc.component = c;
    const auto r = io::value_range(vc);
    if (c == 0) r0 = r;
    std::printf("range:       [%.9g, %.9g]%s\n", r[0], r[1],
                v.components > 1 ? (" (component " + std::to_string(c) + ")").c_str() : "");
  }
  std::printf("memory:      %.2f MiB\n", double(vol.size_bytes) / (1 << 20));
  if (std::isnan(r0[0])) {
    std::printf("iso values:  none (no finite sample)\n");
  } else if (r0[0] == r0[1]) {
    std::printf("iso values:  none (the volume is constant, %.9g: no surface)\n", r0[0]);
  } else {
    // Any value strictly between the extremes cuts the volume; the middle of the range is a
    // fair first try, and the ends a few percent in keep away from noise and the background.
    const double w = r0[1] - r0[0];
    std::printf("iso values:  (%.9g, %.9g), e.g. %.9g (the middle); %.9g to %.9g avoids the extremes\n",
                r0[0], r0[1], r0[0] + 0.5 * w, r0[0] + 0.05 * w, r0[1] - 0.05 * w);
  }
  if (v.dims[0] == 1 || v.dims[1] == 1 || v.dims[2] == 1)
    std::printf("note:        one sample thick: a 2D image (fleet contour needs >= 2 per axis)\n");
  for (const auto& n : vol.notes) std::printf("note:        %s\n", n.c_str());
  if (labels) {
    std::int64_t nans = 0;
    const auto counts = label_counts(v, &nans);
    std::printf("labels:      %zu distinct values%s\n", counts.size(),
                nans ? (" and " + std::to_string(nans) + " NaN samples (no label)").c_str() : "");
    for (const auto& [label, n] : counts)
      std::printf("  %-10s %lld voxels (%.3g%%)\n", label_text(label).c_str(),
                  static_cast<long long>(n), 100.0 * double(n) / double(v.sample_count()));
  }
  return 0;
}

}  // namespace

command_run setup_info(CLI::App& sub) {
  struct info_args {
    std::string input;
    io::read_options read;
    bool labels = false;
  };
  auto a = std::make_shared<info_args>();
  sub.add_option("INPUT", a->input, "the volume file (or DICOM directory)");
  sub.add_flag("--labels", a->labels,
               "a label map: list every value and how many voxels hold it");
  add_input_options(sub, a->read);
  return [a] { return run_info(a->input, a->read, a->labels); };
}

}  // namespace fleet::cli
