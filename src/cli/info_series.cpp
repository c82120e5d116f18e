// fleet info on a series: what every step shares (dims, placement, type), the time values, and
// each step's value range, read step after step.
#include <cmath>
#include <cstdio>
#include <string>

#include "io/series.h"
#include "series_commands.h"

namespace fleet::cli {

int run_info_series(const std::string& input, const io::read_options& opt) {
  const io::series s = io::open_series(input, opt);
  const volume_view& v = s.layout;
  std::printf("file:        %s\n", input.c_str());
  std::printf("format:      series (%s), %lld steps\n", io::series_format_name(s.format),
              static_cast<long long>(s.steps()));
  if (s.format == io::series_format::pvd || s.format == io::series_format::pattern)
    std::printf("step files:  %s ... %s\n", s.files.front().c_str(), s.files.back().c_str());
  if (!s.array_name.empty()) std::printf("array:       %s\n", s.array_name.c_str());
  std::printf("dims:        %lld x %lld x %lld (%lld samples per step)\n",
              static_cast<long long>(v.dims[0]), static_cast<long long>(v.dims[1]),
              static_cast<long long>(v.dims[2]), static_cast<long long>(v.sample_count()));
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
  std::printf("memory:      %.2f MiB per step, %.2f MiB in all\n",
              double(s.step_bytes()) / (1 << 20), double(s.step_bytes()) * double(s.steps()) / (1 << 20));
  std::printf("time values: %s\n", s.times_from_file ? "from the file" : "none in the file: the step indices");
  double lo = NAN, hi = NAN;
  for (std::int64_t t = 0; t < s.steps(); ++t) {
    const io::volume step = io::read_step(s, t);
    const auto r = io::value_range(step.view);
    if (!std::isnan(r[0])) {
      lo = std::isnan(lo) ? r[0] : std::min(lo, r[0]);
      hi = std::isnan(hi) ? r[1] : std::max(hi, r[1]);
    }
    std::printf("  step %-5lld time %-12.9g range [%.9g, %.9g]\n", static_cast<long long>(t),
                s.times[static_cast<std::size_t>(t)], r[0], r[1]);
  }
  std::printf("range:       [%.9g, %.9g] over every step\n", lo, hi);
  for (const auto& n : s.notes) std::printf("note:        %s\n", n.c_str());
  return 0;
}

}  // namespace fleet::cli
