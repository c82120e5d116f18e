// The public reader API over the table of formats (reader_table.h): a format by name or by path,
// the checks every format shares (the file exists; a directory only for DICOM), then the format's
// own reader.
#include "io/volume_reader.h"

#include <filesystem>

#include "core/value_range.h"
#include "io/format_table.h"
#include "io/path_suffix.h"
#include "io/reader_common.h"
#include "io/reader_table.h"

namespace fleet::io {
namespace {

namespace fs = std::filesystem;

/// ".a, .b, .c" of every suffix.
std::string format_suffixes() {
  std::string s;
  for (const detail::format_reader* r : detail::format_readers())
    for (const char* suffix : r->suffixes)
      if (suffix) s += (s.empty() ? "" : ", ") + std::string(suffix);
  return s;
}

input_format format_of(const std::string& path, const read_options& opt) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw error("fleet: '" + path + "' does not exist");
  return opt.format ? *opt.format : input_format_for_path(path);
}

}  // namespace

const char* input_format_name(input_format f) noexcept {
  return detail::name_in(detail::format_readers(), f);
}

input_format parse_input_format(std::string_view name) {
  return detail::parse_format<input_format>(detail::format_readers(), name, "input");
}

input_format input_format_for_path(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return input_format::dicom;
  for (const detail::format_reader* r : detail::format_readers())
    for (const char* suffix : r->suffixes)
      if (suffix && detail::ends_with_ci(path, suffix)) return r->format;
  throw error("fleet: cannot tell the format of '" + path + "'; use " + format_suffixes() +
              " or a DICOM directory (or --input-format)");
}

volume read_volume(const std::string& path, const read_options& opt) {
  const input_format f = format_of(path, opt);
  std::error_code ec;
  if (f != input_format::dicom && fs::is_directory(path, ec))
    detail::fail(path, "is a directory (only a DICOM series is read from a directory)");
  if (f == input_format::dicom && !fs::is_directory(path, ec))
    detail::fail(path, "a DICOM series is read from the directory that holds its files");
  volume v = detail::reader_for(f).read(path, opt);
  detail::check_read_bytes(path, opt, v);
  return v;
}

volume_info probe_volume(const std::string& path, const read_options& opt) {
  const detail::format_reader& r = detail::reader_for(format_of(path, opt));
  if (r.probe) return r.probe(path, opt);
  const volume v = read_volume(path, opt);
  volume_info info;
  info.format = r.format;
  info.dims = v.view.dims;
  info.extent_begin = v.view.extent_begin;
  return info;
}

volume read_volume_box(const std::string& path, const read_options& opt,
                       const std::array<std::int64_t, 3>& begin,
                       const std::array<std::int64_t, 3>& end) {
  const volume_info info = probe_volume(path, opt);
  for (int a = 0; a < 3; ++a)
    if (begin[a] < 0 || end[a] > info.dims[a] || begin[a] >= end[a])
      detail::fail(path, "the box [" + std::to_string(begin[a]) + ", " + std::to_string(end[a]) +
                             ") on axis " + std::to_string(a) + " is outside its " +
                             std::to_string(info.dims[a]) + " samples");
  const detail::format_reader& r = detail::reader_for(info.format);
  if (r.read_box) {
    volume box = r.read_box(path, opt, info, begin, end);
    detail::check_read_bytes(path, opt, box);
    return box;
  }
  volume whole = read_volume(path, opt);
  whole.notes.push_back("read whole: this format has no partial reads");
  return detail::crop(path, std::move(whole), info.extent_begin, begin, end);
}

std::array<double, 2> value_range(const volume_view& v) { return fleet::detail::value_range(v); }

}  // namespace fleet::io
