// MetaImage, .mha and .mhd, read by Fleet itself: the header by metaimage_header.h's strict
// grammar, the samples (raw, text or zlib, LOCAL or in one data file) by sample_data.h. Fuzzed
// by fuzz/fuzz_read_mha. VTK 9.1's MetaIO (vtkMetaImageReader) corrupted the heap, crashed and
// looped on corrupt headers under fuzzing, so no header reaches it; the volume is the one it gave
// for valid files (same dims, spacing, origin, type, samples, array name "MetaImage").
#include <filesystem>

#include "io/metaimage_header.h"
#include "io/reader_common.h"
#include "io/reader_table.h"
#include "io/sample_data.h"

namespace fleet::io::detail {
namespace {

namespace fs = std::filesystem;

/// What vtkMetaImageReader calls its array.
constexpr const char* kArrayName = "MetaImage";

volume read_metaimage(const std::string& path, const read_options& opt) {
  const metaimage_header h = parse_metaimage_header(file_head(path, kMetaImageHeaderLimit), path);
  sample_source s;
  s.path = path;
  s.type = h.type;
  s.components = h.channels;
  s.dims = h.dims;
  s.big_endian = h.big_endian;
  s.encoding = h.compressed ? sample_encoding::zlib
               : h.binary   ? sample_encoding::raw
                            : sample_encoding::text;
  s.memory_limit = opt.memory_limit;
  check_claimed_bytes(path, "corrupt MetaImage header: ", sample_bytes(s),
                      "the image its header describes", opt.memory_limit);
  if (h.local) {
    s.data_path = path;
    s.offset = h.header_bytes;
  } else {
    // A name relative to the header's folder, as MetaIO takes it.
    s.data_path = (fs::path(path).parent_path() / h.data_file).string();
    std::error_code ec;
    if (!fs::is_regular_file(s.data_path, ec))
      fail(path, "its data file '" + s.data_path + "' cannot be read");
    if (h.header_size >= 0) {
      s.offset = std::uint64_t(h.header_size);
    } else {  // -1: the samples are the file's last bytes
      const std::uint64_t size = fs::file_size(s.data_path, ec);
      if (ec || size < sample_bytes(s))
        fail(path, "truncated: its data file '" + s.data_path + "' is shorter than the samples");
      s.offset = size - sample_bytes(s);
    }
  }
  s.stored_bytes = h.compressed ? h.compressed_size : 0;
  check_single_array(path, opt, kArrayName);
  volume out = sample_volume(s, read_sample_data(s), h.spacing, h.origin,
                             input_format::metaimage, kArrayName);
  if (h.rotated)
    out.notes.push_back(
        "the MetaImage TransformMatrix is not applied (as vtkMetaImageReader 9.1 does not): "
        "the volume is placed axis-aligned");
  return out;
}

}  // namespace

extern const format_reader metaimage_reader{input_format::metaimage, "metaimage", {".mha", ".mhd"},
                                            read_metaimage,          nullptr,     nullptr};

}  // namespace fleet::io::detail
