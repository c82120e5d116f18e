// Raw samples (.raw, .bin): the layout from the read options or the JSON sidecar PATH.json
// (raw_sidecar.h). Fuzzed by fuzz/fuzz_read_raw.
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "io/raw_samples.h"
#include "io/raw_sidecar.h"
#include "io/reader_common.h"
#include "io/reader_table.h"

namespace fleet::io::detail {
namespace {

/// A raw file's layout, from the options or the sidecar, checked against the file's size.
raw_source raw_layout(const std::string& path, const read_options& opt) {
  raw_sidecar layout;
  if (opt.raw_dims) {
    layout.dims = opt.raw_dims;
    layout.type = opt.raw_type;
    layout.spacing = opt.raw_spacing;
    layout.origin = opt.raw_origin;
    layout.offset = opt.raw_offset;
  } else {
    const std::string json = path + ".json";
    std::ifstream j(json);
    if (!j)
      fail(path,
           "a raw file needs its layout: --dims NX,NY,NZ and --type T (with --spacing), or "
           "a sidecar '" +
               json + "'");
    std::stringstream ss;
    ss << j.rdbuf();
    layout = parse_raw_sidecar(ss.str(), json);
  }
  volume_view v;
  v.type = *layout.type;
  v.dims = *layout.dims;
  v.spacing = layout.spacing;
  v.origin = layout.origin;
  v.extent_begin = layout.extent_begin;
  for (int a = 0; a < 3; ++a)
    if (v.dims[a] < 1) fail(path, "dims must be >= 1 each");
  const std::size_t tsize = scalar_type_size(v.type);
  std::uint64_t count = 1;
  for (int a = 0; a < 3; ++a) {
    if (count > std::numeric_limits<std::uint64_t>::max() / std::uint64_t(v.dims[a]))
      fail(path, "dims overflow");
    count *= std::uint64_t(v.dims[a]);
  }
  if (count > std::numeric_limits<std::uint64_t>::max() / tsize) fail(path, "dims overflow");
  const std::uint64_t bytes = count * tsize;
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(path, ec);
  if (ec) fail(path, ec.message());
  if (size < layout.offset || size - layout.offset != bytes)
    fail(path,
         "the file has " + std::to_string(size) + " bytes but " + std::to_string(v.dims[0]) + "x" +
             std::to_string(v.dims[1]) + "x" + std::to_string(v.dims[2]) + " " +
             scalar_type_name(v.type) + " samples" +
             (layout.offset ? " after a " + std::to_string(layout.offset) + "-byte header" : "") +
             " need " + std::to_string(bytes + layout.offset) +
             (size - layout.offset < bytes ? " (truncated?)" : ""));
  return {v, layout.offset, layout.big_endian};
}

volume read_raw(const std::string& path, const read_options& opt) {
  const raw_source src = raw_layout(path, opt);
  return read_samples_box(path, src, {0, 0, 0}, src.view.dims);
}

volume_info probe_raw(const std::string& path, const read_options& opt) {
  const raw_source src = raw_layout(path, opt);
  volume_info info;
  info.format = input_format::raw;
  info.dims = src.view.dims;
  info.extent_begin = src.view.extent_begin;
  info.partial_reads = true;
  return info;
}

volume read_raw_box(const std::string& path, const read_options& opt, const volume_info&,
                    const box_corner& begin, const box_corner& end) {
  return read_samples_box(path, raw_layout(path, opt), begin, end);
}

}  // namespace

extern const format_reader raw_reader{input_format::raw, "raw",     {".raw", ".bin"},
                                      read_raw,          probe_raw, read_raw_box};

}  // namespace fleet::io::detail
