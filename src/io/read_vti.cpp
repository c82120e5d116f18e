// VTK XML image data: .vti (vtkXMLImageDataReader) and .pvti with its piece files
// (vtkXMLPImageDataReader); both read boxes through the update extent. Fuzzed by
// fuzz/fuzz_read_vti.
#include <vtkBase64Utilities.h>
#include <vtkNew.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLPImageDataReader.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

#include "core/memory_limit.h"
#include "io/reader_table.h"
#include "io/vtk_image_volume.h"

namespace fleet::io::detail {
namespace {

namespace fs = std::filesystem;

/// vtkXMLImageDataReader reads a .vti cut inside its appended data without a word. A complete
/// file ends with the closing </VTKFile> tag.
void check_vti_complete(const std::string& path) {
  std::error_code ec;
  const std::uint64_t size = fs::file_size(path, ec);
  std::ifstream f(path, std::ios::binary);
  const std::uint64_t tail = std::min<std::uint64_t>(size, 256);
  f.seekg(std::streamoff(size - tail));
  std::string t(tail, '\0');
  f.read(t.data(), std::streamsize(tail));
  while (!t.empty() && std::isspace(static_cast<unsigned char>(t.back()))) t.pop_back();
  if (t.size() < 10 || t.compare(t.size() - 10, 10, "</VTKFile>") != 0)
    fail(path, "truncated: the file does not end with </VTKFile>");
}

/// The first @p n bytes (n a multiple of 3) that the base64 text of @p s from @p p encodes, fewer
/// when the text ends ('=', '<', the end of @p s) before them. White space is skipped, as VTK
/// skips it; the decoding is VTK's.
std::string base64_prefix(const std::string& s, std::size_t p, std::size_t n) {
  std::string digits;
  for (; p < s.size() && digits.size() < n / 3 * 4; ++p) {
    const unsigned char c = static_cast<unsigned char>(s[p]);
    if (std::isspace(c)) continue;
    if (!std::isalnum(c) && c != '+' && c != '/') break;
    digits += char(c);
  }
  digits.resize(digits.size() / 4 * 4);  // whole groups: a part of one decodes to no whole byte
  std::string out(n, '\0');
  out.resize(vtkBase64Utilities::DecodeSafely(
      reinterpret_cast<const unsigned char*>(digits.data()), digits.size(),
      reinterpret_cast<unsigned char*>(out.data()), out.size()));
  return out;
}

/// The bytes the values of the <DataArray> whose tag @p tag starts at @p at in @p text take, as
/// VTK reads them: the tuples of the enclosing piece's extent (points, or cells for CellData)
/// times NumberOfComponents times the type's size; 0 when that cannot be told from the text
/// (VTK then refuses the array itself).
std::uint64_t array_bytes(const std::string& text, std::size_t at, const std::string& tag) {
  auto attribute = [](const std::string& t, const std::string& key) -> std::string {
    const std::size_t b = t.find(" " + key + "=\"");
    if (b == std::string::npos) return "";
    const std::size_t v = b + key.size() + 3;
    return t.substr(v, t.find('"', v) - v);
  };
  static const std::pair<const char*, unsigned> sizes[] = {
      {"Int8", 1},  {"UInt8", 1},  {"Int16", 2},   {"UInt16", 2},  {"Int32", 4},
      {"UInt32", 4}, {"Int64", 8}, {"UInt64", 8}, {"Float32", 4}, {"Float64", 8}};
  const std::string type = attribute(tag, "type");
  unsigned size = 0;
  for (const auto& [n, s] : sizes)
    if (type == n) size = s;
  const std::size_t piece = text.rfind("<Piece", at);
  if (size == 0 || piece == std::string::npos) return 0;
  const std::string piece_tag = text.substr(piece, text.find('>', piece) - piece);
  std::istringstream extent(attribute(piece_tag, "Extent"));
  long long e[6];
  for (long long& v : e)
    if (!(extent >> v)) return 0;
  const std::size_t point_data = text.rfind("<PointData", at), cell_data = text.rfind("<CellData", at);
  const bool cells = cell_data != std::string::npos && cell_data > piece &&
                     (point_data == std::string::npos || cell_data > point_data);
  std::uint64_t tuples = 1;
  for (int a = 0; a < 3; ++a) {
    const long long n = e[2 * a + 1] - e[2 * a] + 1;
    if (n <= 0) return 0;
    // A structured extent's cells: n - 1 along each axis of two or more points (VTK's count).
    tuples = fleet::detail::saturating_mul(tuples, std::uint64_t(cells && n > 1 ? n - 1 : n));
  }
  const std::string components = attribute(tag, "NumberOfComponents");
  const std::uint64_t c = components.empty() ? 1 : std::strtoull(components.c_str(), nullptr, 10);
  return fleet::detail::saturating_mul(fleet::detail::saturating_mul(tuples, c), size);
}

/// vtkXMLDataParser 9.1 sizes its block tables and buffers by the compression header of each
/// compressed array (block count, block size, last block size, then a compressed size per
/// block) before reading any of it: a block count or size from a corrupt file makes it allocate
/// gigabytes (fuzz/fuzz_read_vti: minutes, then out of memory). So each array's header is read
/// here first, appended (raw or base64) or inline (base64, within the first 64 MiB): the block
/// table must fit in the file and the uncompressed bytes it describes in the memory available.
void check_vti_compression_headers(const std::string& path) {
  std::error_code ec;
  const std::uint64_t size = fs::file_size(path, ec);
  // The XML part and the start of the appended data: headers are read from here, and an
  // appended array's header from the file at its offset (the samples are not read twice).
  const std::string text = file_head(path, std::size_t(std::min<std::uint64_t>(size, 64u << 20)));
  const std::size_t xml_end = std::min(text.find("<AppendedData"), text.size());
  const std::size_t root = text.find("<VTKFile");
  if (root == std::string::npos || text.find("compressor=", root) > text.find('>', root)) return;
  const std::string root_tag = text.substr(root, text.find('>', root) - root);
  const std::uint64_t word = root_tag.find("header_type=\"UInt64\"") != std::string::npos ? 8 : 4;
  std::size_t data = std::string::npos;
  bool appended_base64 = false;
  if (xml_end < text.size()) {
    const std::size_t tag_end = text.find('>', xml_end);
    appended_base64 = text.substr(xml_end, tag_end - xml_end).find("base64") != std::string::npos;
    // VTK takes the first character after the tag and its white space as the '_' that opens
    // the data, whatever it is, and reads the arrays from the next one on.
    data = tag_end == std::string::npos ? tag_end : tag_end + 1;
    while (data < text.size() && std::isspace(static_cast<unsigned char>(text[data]))) ++data;
    if (data >= text.size() || text[data] != '_')
      fail(path, "corrupt .vti: the <AppendedData> section does not open with '_'");
  }
  auto has_attribute = [](const std::string& tag, const std::string& name) {
    return tag.find(" " + name + "=\"") != std::string::npos;
  };
  auto attribute = [&](const std::string& tag, const std::string& name) -> std::string {
    if (!has_attribute(tag, name)) return "";
    const std::size_t b = tag.find(" " + name + "=\"") + name.size() + 3;
    return tag.substr(b, tag.find('"', b) - b);
  };
  for (std::size_t at = text.find("<DataArray"); at < xml_end;
       at = text.find("<DataArray", at + 1)) {
    const std::size_t close = text.find('>', at);
    if (close == std::string::npos) return;
    const std::string tag = text.substr(at, close - at);
    const std::string format = attribute(tag, "format"), name = attribute(tag, "Name");
    std::string header;
    std::uint64_t left = 0;
    // As VTK decides: an array with an offset is appended, whatever its format says; one
    // without is ASCII unless its format is exactly "binary".
    const bool appended = has_attribute(tag, "offset");
    const double scale = !appended || appended_base64 ? 4.0 / 3.0 : 1.0;  // base64: 4 for 3
    if (!appended && format == "binary") {
      header = base64_prefix(text, close + 1, 3 * word);
      left = text.size() - close;
    } else if (appended) {
      // VTK finds appended data after the '_' that opens it; without one it decodes whatever
      // follows as the header.
      if (data == std::string::npos)
        fail(path, "corrupt .vti: array '" + name +
                       "' is appended, but the file has no <AppendedData> section");
      const std::uint64_t off = std::strtoull(attribute(tag, "offset").c_str(), nullptr, 10);
      if (off >= size - data - 1)
        fail(path, "corrupt .vti: array '" + name + "' starts past the end of the file");
      const std::uint64_t p = data + 1 + off;
      std::ifstream f(path, std::ios::binary);
      f.seekg(std::streamoff(p));
      std::string raw(std::size_t(4 * word), '\0');  // 3 words, base64 or not
      f.read(raw.data(), std::streamsize(raw.size()));
      raw.resize(std::size_t(f.gcount()));
      header = appended_base64 ? base64_prefix(raw, 0, 3 * word) : raw.substr(0, 3 * word);
      left = size - p;
    } else {
      continue;  // ASCII
    }
    if (header.size() < 3 * word)
      fail(path, "corrupt .vti: array '" + name + "' has no complete compression header");
    std::uint64_t h[3] = {0, 0, 0};
    for (int n = 0; n < 3; ++n)
      std::memcpy(&h[n], header.data() + n * word, word);  // little-endian
    // The block table: 3 + blocks words.
    if (h[0] > (left / scale) / word || (3 + h[0]) * word * scale > double(left))
      fail(path, "corrupt .vti: array '" + name + "' claims " + std::to_string(h[0]) +
                     " compressed blocks, more than the file holds");
    const std::uint64_t bytes = h[0] == 0 ? 0
                                          : fleet::detail::saturating_mul(h[0] - 1, h[1]) +
                                                std::min<std::uint64_t>(h[2] ? h[2] : h[1], h[1]);
    if (h[2] > h[1])
      fail(path, "corrupt .vti: array '" + name + "' has a last block larger than its blocks");
    check_claimed_bytes(path, "corrupt .vti: ", std::max(bytes, h[1]), "array '" + name + "'");
    // VTK reads the array's values from its blocks without checking that the blocks hold them:
    // fewer uncompressed bytes than the values take (no block at all, say) makes it read past
    // its block table (fuzz/regressions/fuzz_read_vti/vti-compressed-blocks-hold-fewer-...).
    if (const std::uint64_t needed = array_bytes(text, at, tag); bytes < needed)
      fail(path, "corrupt .vti: array '" + name + "' holds " + std::to_string(bytes) +
                     " bytes in its compressed blocks, fewer than its values take (" +
                     std::to_string(needed) + ")");
  }
}

/// Reads a VTK XML image (.vti, or .pvti with its piece files) with @p Reader.
template <class Reader>
volume read_xml_image(const std::string& path, const read_options& opt, input_format format,
                      const char* what) {
  vtkNew<Reader> r;
  check_can_read(r.Get(), path, what);
  check_vti_compression_headers(path);
  return read_image(r.Get(), path, opt, format);
}

/// A reader of @p Reader set on @p path, for its information pass and update extent.
template <class Reader>
vtkSmartPointer<Reader> extent_reader(const std::string& path) {
  auto r = vtkSmartPointer<Reader>::New();
  r->SetFileName(path.c_str());
  return r;
}

template <class Reader>
volume read_box_with(const std::string& path, const read_options& opt, const volume_info& info,
                     const box_corner& begin, const box_corner& end) {
  const auto r = extent_reader<Reader>(path);
  whole_extent(path, r);
  return read_extent(path, r, opt, info, begin, end);
}

volume read_vti(const std::string& path, const read_options& opt) {
  volume out = read_xml_image<vtkXMLImageDataReader>(path, opt, input_format::vti,
                                                     "VTK XML image data (.vti)");
  check_vti_complete(path);
  return out;
}

volume read_pvti(const std::string& path, const read_options& opt) {
  return read_xml_image<vtkXMLPImageDataReader>(path, opt, input_format::pvti,
                                                "VTK XML parallel image data (.pvti)");
}

volume_info probe_vti(const std::string& path, const read_options&) {
  return probe_extent(path, extent_reader<vtkXMLImageDataReader>(path), input_format::vti, true);
}

volume_info probe_pvti(const std::string& path, const read_options&) {
  return probe_extent(path, extent_reader<vtkXMLPImageDataReader>(path), input_format::pvti, true);
}

volume read_vti_box(const std::string& path, const read_options& opt, const volume_info& info,
                    const box_corner& begin, const box_corner& end) {
  return read_box_with<vtkXMLImageDataReader>(path, opt, info, begin, end);
}

volume read_pvti_box(const std::string& path, const read_options& opt, const volume_info& info,
                     const box_corner& begin, const box_corner& end) {
  return read_box_with<vtkXMLPImageDataReader>(path, opt, info, begin, end);
}

}  // namespace

extern const format_reader vti_reader{input_format::vti, "vti",     {".vti", nullptr},
                                      read_vti,          probe_vti, read_vti_box};
extern const format_reader pvti_reader{input_format::pvti, "pvti",     {".pvti", nullptr},
                                       read_pvti,          probe_pvti, read_pvti_box};

}  // namespace fleet::io::detail
