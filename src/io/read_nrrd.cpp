// NRRD, .nrrd and .nhdr, read by Fleet itself: the header by nrrd_header.h's grammar, the
// samples (raw, ascii or gzip, attached or in one data file) by sample_data.h. Fuzzed by
// fuzz/fuzz_read_nrrd. vtkNrrdReader 9.1 looped, crashed and read past its buffers on corrupt
// headers under fuzzing, so no header reaches it; the volume is the one it gave for valid files
// (its layout of components and axes, spacing, origin, type, samples and array name).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <vector>

#include "io/nrrd_header.h"
#include "io/reader_common.h"
#include "io/reader_table.h"
#include "io/sample_data.h"

namespace fleet::io::detail {
namespace {

namespace fs = std::filesystem;

/// The byte after the first @p lines lines of @p s.data_path from byte @p from.
std::uint64_t skip_lines(const sample_source& s, std::uint64_t from, std::int64_t lines) {
  std::ifstream f(s.data_path, std::ios::binary);
  f.seekg(static_cast<std::streamoff>(from));
  std::vector<char> chunk(1 << 16);
  std::uint64_t at = from;
  while (lines > 0 && f) {
    f.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    const auto got = std::size_t(f.gcount());
    for (std::size_t i = 0; i < got && lines > 0; ++i)
      if (chunk[i] == '\n' && --lines == 0) return at + i + 1;
    at += got;
  }
  fail(s.path, "truncated: its data file ends within its line skip");
}

/// Rows in y reversed within each slice (vtkNrrdReader's reading of left-anterior-superior
/// files, which Fleet keeps).
void flip_rows(fleet::buffer<std::byte>& data, const sample_source& s) {
  const std::size_t row = std::size_t(s.dims[0]) * std::size_t(s.components) *
                          scalar_type_size(s.type);
  const auto ny = std::size_t(s.dims[1]);
  std::vector<std::byte> tmp(row);
  for (std::size_t k = 0; k < std::size_t(s.dims[2]); ++k)
    for (std::size_t j = 0; j < ny / 2; ++j) {
      std::byte* a = data.data() + (k * ny + j) * row;
      std::byte* b = data.data() + (k * ny + ny - 1 - j) * row;
      std::copy(a, a + row, tmp.data());
      std::copy(b, b + row, a);
      std::copy(tmp.data(), tmp.data() + row, b);
    }
}

volume read_nrrd(const std::string& path, const read_options& opt) {
  const nrrd_header h = parse_nrrd_header(file_head(path, kNrrdHeaderLimit), path);
  sample_source s;
  s.path = path;
  s.type = h.type;
  s.components = h.components;
  s.dims = h.dims;
  s.big_endian = h.big_endian;
  s.encoding = h.encoding;
  s.memory_limit = opt.memory_limit;
  const std::uint64_t bytes = sample_bytes(s);
  check_claimed_bytes(path, "corrupt NRRD header: ", bytes, "the image its header describes",
                      opt.memory_limit);
  std::uint64_t start = h.header_bytes;
  if (h.data_file.empty()) {
    s.data_path = path;
  } else {
    // A name relative to the header's folder, as NRRD takes it.
    s.data_path = (fs::path(path).parent_path() / h.data_file).string();
    std::error_code ec;
    if (!fs::is_regular_file(s.data_path, ec))
      fail(path, "its data file '" + s.data_path + "' cannot be read");
    start = 0;
  }
  if (h.line_skip > 0) start = skip_lines(s, start, h.line_skip);
  if (h.byte_skip < 0) {  // raw samples that end the file
    std::error_code ec;
    const std::uint64_t size = fs::file_size(s.data_path, ec);
    if (ec || size < start + bytes) fail(path, "truncated: the file is shorter than its samples");
    s.offset = size - bytes;
  } else if (h.encoding == sample_encoding::zlib) {
    s.offset = start;
    s.inflated_skip = std::uint64_t(h.byte_skip);  // NRRD skips bytes of the inflated data
  } else {
    s.offset = start + std::uint64_t(h.byte_skip);
  }
  check_single_array(path, opt, h.array_name);
  auto data = read_sample_data(s);
  if (h.flip_y) flip_rows(*data, s);
  volume out = sample_volume(s, std::move(data), h.spacing, h.origin, input_format::nrrd,
                             h.array_name);
  if (h.rotated)
    out.notes.push_back(
        "the NRRD space directions are applied as spacings only (as vtkNrrdReader 9.1 does): "
        "the volume is placed axis-aligned");
  return out;
}

}  // namespace

extern const format_reader nrrd_reader{input_format::nrrd, "nrrd",  {".nrrd", ".nhdr"},
                                       read_nrrd,          nullptr, nullptr};

}  // namespace fleet::io::detail
