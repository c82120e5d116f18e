// Series of volumes (io/series.h): what every format shares — telling a series from a volume,
// the first step's layout, the check of each step against it, natural order — and the dispatch
// to each format's own file (read_series_<format>.cpp).
#include "io/series.h"

#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <sstream>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "io/path_suffix.h"
#include "io/series_internal.h"

namespace fleet::io {
namespace {

namespace fs = std::filesystem;

std::string dims_text(const std::array<std::int64_t, 3>& d) {
  return std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]);
}

template <std::size_t N>
std::string numbers_text(const std::array<double, N>& a) {
  std::ostringstream s;
  s.precision(9);
  for (std::size_t n = 0; n < N; ++n) s << (n ? " " : "") << a[n];
  return s.str();
}

/// Placement read back from text formats carries rounding: equal within 1e-6 relative.
template <std::size_t N>
bool near(const std::array<double, N>& a, const std::array<double, N>& b) {
  for (std::size_t n = 0; n < N; ++n) {
    const double m = std::max({1.0, std::abs(a[n]), std::abs(b[n])});
    if (!(std::abs(a[n] - b[n]) <= 1e-6 * m)) return false;
  }
  return true;
}

bool has_pattern_characters(const std::string& path) {
  const std::string name = fs::path(path).filename().string();
  if (name.find('*') != std::string::npos || name.find('?') != std::string::npos) return true;
  for (std::size_t p = name.find('%'); p != std::string::npos; p = name.find('%', p + 1)) {
    std::size_t q = p + 1;
    while (q < name.size() && std::isdigit(static_cast<unsigned char>(name[q]))) ++q;
    if (q < name.size() && name[q] == 'd') return true;
  }
  return false;
}

}  // namespace

const char* series_format_name(series_format f) noexcept {
  switch (f) {
    case series_format::pvd: return "pvd";
    case series_format::pattern: return "pattern";
    case series_format::nifti4d: return "nifti4d";
    case series_format::raw: return "raw";
  }
  return "unknown";
}

std::uint64_t series::step_bytes() const noexcept {
  return std::uint64_t(layout.sample_count()) * std::uint64_t(layout.components) *
         scalar_type_size(layout.type);
}

bool is_series_path(const std::string& path, const read_options& options) {
  using detail::ends_with_ci;
  if (ends_with_ci(path, ".pvd")) return true;
  std::error_code ec;
  if (fs::exists(path, ec)) {
    if (options.format && *options.format != input_format::nifti &&
        *options.format != input_format::raw)
      return false;
    if (ends_with_ci(path, ".nii") || ends_with_ci(path, ".nii.gz") ||
        options.format == input_format::nifti)
      return detail::nifti_has_time(path);
    if ((ends_with_ci(path, ".raw") || ends_with_ci(path, ".bin") ||
         options.format == input_format::raw) &&
        !options.raw_dims)
      return detail::raw_sidecar_steps(path) > 0;
    return false;
  }
  return has_pattern_characters(path);
}

series open_series(const std::string& path, const read_options& options) {
  using detail::ends_with_ci;
  series s;
  s.path = path;
  s.options = options;
  std::error_code ec;
  if (ends_with_ci(path, ".pvd")) {
    s.format = series_format::pvd;
    detail::open_series_pvd(s);
  } else if (!fs::exists(path, ec) && has_pattern_characters(path)) {
    s.format = series_format::pattern;
    detail::open_series_pattern(s);
  } else if (ends_with_ci(path, ".nii") || ends_with_ci(path, ".nii.gz") ||
             options.format == input_format::nifti) {
    s.format = series_format::nifti4d;
    detail::open_series_nifti4d(s);
  } else if (ends_with_ci(path, ".raw") || ends_with_ci(path, ".bin") ||
             options.format == input_format::raw) {
    s.format = series_format::raw;
    detail::open_series_raw(s);
  } else {
    detail::series_fail(path,
                        "not a series: a .pvd, a pattern (ct_%03d.nii.gz, step_*.vti), a 4D "
                        "NIfTI or a raw file whose sidecar names its steps");
  }
  if (s.files.empty()) detail::series_fail(path, "the series has no steps");
  if (s.times.size() != s.files.size()) {
    s.times.clear();
    for (std::int64_t t = 0; t < s.steps(); ++t) s.times.push_back(double(t));
    s.times_from_file = false;
  }
  return s;
}

void check_step_layout(const series& s, std::int64_t step, const volume_view& v) {
  const volume_view& f = s.layout;
  const std::string who = "step " + std::to_string(step) + " ('" +
                          s.files[static_cast<std::size_t>(step)] + "')";
  auto differs = [&](const std::string& what, const std::string& got, const std::string& first) {
    detail::series_fail(s.path, who + ": " + what + " " + got + ", the first step has " + first);
  };
  if (v.dims != f.dims) differs("dims", dims_text(v.dims), dims_text(f.dims));
  if (v.type != f.type) differs("type", scalar_type_name(v.type), scalar_type_name(f.type));
  if (v.components != f.components)
    differs("components", std::to_string(v.components), std::to_string(f.components));
  if (v.extent_begin != f.extent_begin)
    differs("extent start", dims_text(v.extent_begin), dims_text(f.extent_begin));
  if (!near(v.origin, f.origin)) differs("origin", numbers_text(v.origin), numbers_text(f.origin));
  if (!near(v.spacing, f.spacing))
    differs("spacing", numbers_text(v.spacing), numbers_text(f.spacing));
  if (!near(v.direction, f.direction))
    differs("direction", numbers_text(v.direction), numbers_text(f.direction));
}

namespace {

void check_step_index(const series& s, std::int64_t step) {
  if (step < 0 || step >= s.steps())
    detail::series_fail(s.path, "step " + std::to_string(step) + " is out of range (the series has " +
                                    std::to_string(s.steps()) + " steps)");
}

}  // namespace

volume read_step(const series& s, std::int64_t step) {
  check_step_index(s, step);
  volume v;
  if (s.format == series_format::nifti4d) {
    v = detail::read_step_nifti4d(s, step);
  } else if (s.format == series_format::raw) {
    v = detail::read_step_raw(s, step);
  } else {
    const std::string& file = s.files[static_cast<std::size_t>(step)];
    try {
      v = read_volume(file, s.options);
    } catch (const error& e) {
      detail::series_fail(s.path, "step " + std::to_string(step) + ": " + e.what());
    }
    check_step_layout(s, step, v.view);
  }
  return v;
}

void keep_step_memory_warm() noexcept {
#if defined(__GLIBC__)
  mallopt(M_ARENA_MAX, 1);
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
#endif
}

void read_step_into(const series& s, std::int64_t step, void* out, std::size_t bytes) {
  check_step_index(s, step);
  if (bytes != s.step_bytes())
    detail::series_fail(s.path, "step " + std::to_string(step) + ": a step is " +
                                    std::to_string(s.step_bytes()) + " bytes, the buffer " +
                                    std::to_string(bytes));
  if (s.format == series_format::nifti4d) return detail::read_step_nifti4d_into(s, step, out);
  if (s.format == series_format::raw) return detail::read_step_raw_into(s, step, out);
  // A file a step: its reader holds the samples; copied in the first step's layout (x fastest,
  // components interleaved), whatever increments the reader's view has.
  const volume v = read_step(s, step);
  const volume_view& w = v.view;
  const std::size_t value = scalar_type_size(w.type);
  const std::size_t sample = value * std::size_t(w.components);
  const std::array<std::int64_t, 3> inc = w.effective_increments();
  auto* dst = static_cast<std::byte*>(out);
  const auto* src = static_cast<const std::byte*>(w.data);
  if (inc[0] == w.components && inc[1] == inc[0] * w.dims[0] && inc[2] == inc[1] * w.dims[1]) {
    std::memcpy(dst, src, bytes);
    return;
  }
  for (std::int64_t k = 0; k < w.dims[2]; ++k)
    for (std::int64_t j = 0; j < w.dims[1]; ++j)
      for (std::int64_t i = 0; i < w.dims[0]; ++i, dst += sample)
        std::memcpy(dst, src + (i * inc[0] + j * inc[1] + k * inc[2]) * std::int64_t(value), sample);
}

namespace detail {

void series_fail(const std::string& path, const std::string& what) {
  throw error("fleet: cannot read the series '" + path + "': " + what);
}

void first_step_layout(series& s, const std::string& file) {
  try {
    const volume_info info = probe_volume(file, s.options);
    const volume one = read_volume_box(file, s.options, {0, 0, 0}, {1, 1, 1});
    s.layout = one.view;
    s.layout.data = nullptr;
    s.layout.increments = {0, 0, 0};
    s.layout.dims = info.dims;
    s.layout.extent_begin = info.extent_begin;
    s.array_name = one.array_name;
    s.notes = one.notes;
  } catch (const error& e) {
    series_fail(s.path, "step 0: " + std::string(e.what()));
  }
}

bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  auto digit = [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; };
  while (i < a.size() && j < b.size()) {
    if (digit(a[i]) && digit(b[j])) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && digit(a[ie])) ++ie;
      while (je < b.size() && digit(b[je])) ++je;
      // Compare the runs as numbers: strip leading zeros, then by length, then digit by digit.
      std::size_t is = i, js = j;
      while (is + 1 < ie && a[is] == '0') ++is;
      while (js + 1 < je && b[js] == '0') ++js;
      if (ie - is != je - js) return ie - is < je - js;
      const int c = a.compare(is, ie - is, b, js, je - js);
      if (c != 0) return c < 0;
      if (ie - i != je - j) return ie - i < je - j;  // "01" before "001": fewer zeros first
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return static_cast<unsigned char>(a[i]) < static_cast<unsigned char>(b[j]);
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

}  // namespace detail
}  // namespace fleet::io
