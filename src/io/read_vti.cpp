// VTK XML image data: .vti (vtkXMLImageDataReader) and .pvti with its piece files
// (vtkXMLPImageDataReader); both read boxes through the update extent. Fuzzed by
// fuzz/fuzz_read_vti.
#include <vtkBase64Utilities.h>
#include <vtkNew.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLPImageDataReader.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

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

/// The bytes the values of @p array (a <DataArray> element) take as VTK reads them: the tuples
/// of its piece's extent (points, or cells under <CellData>) times NumberOfComponents times the
/// type's size; 0 when that cannot be told (VTK then refuses the array itself).
std::uint64_t array_bytes(vtkXMLDataElement* array) {
  static const std::pair<const char*, unsigned> sizes[] = {
      {"Int8", 1},   {"UInt8", 1},  {"Int16", 2},  {"UInt16", 2},  {"Int32", 4},
      {"UInt32", 4}, {"Int64", 8},  {"UInt64", 8}, {"Float32", 4}, {"Float64", 8}};
  const char* type = array->GetAttribute("type");
  unsigned size = 0;
  for (const auto& [n, b] : sizes)
    if (type && std::strcmp(type, n) == 0) size = b;
  vtkXMLDataElement* section = array->GetParent();
  vtkXMLDataElement* piece = section ? section->GetParent() : nullptr;
  int e[6];
  if (size == 0 || !piece || piece->GetVectorAttribute("Extent", 6, e) != 6) return 0;
  const bool cells = section->GetName() && std::strcmp(section->GetName(), "CellData") == 0;
  std::uint64_t tuples = 1;
  for (int a = 0; a < 3; ++a) {
    const long long n = (long long)e[2 * a + 1] - e[2 * a] + 1;
    if (n <= 0) return 0;
    // A structured extent's cells: n - 1 along each axis of two or more points (VTK's count).
    tuples = fleet::detail::saturating_mul(tuples, std::uint64_t(cells && n > 1 ? n - 1 : n));
  }
  int components = 1;
  if (array->GetAttribute("NumberOfComponents") &&
      (!array->GetScalarAttribute("NumberOfComponents", components) || components < 1))
    return 0;
  return fleet::detail::saturating_mul(fleet::detail::saturating_mul(tuples, std::uint64_t(components)),
                                       size);
}

/// Every <DataArray> under @p e, in document order.
void data_arrays(vtkXMLDataElement* e, std::vector<vtkXMLDataElement*>& out) {
  for (int n = 0; n < e->GetNumberOfNestedElements(); ++n) {
    vtkXMLDataElement* c = e->GetNestedElement(n);
    if (c->GetName() && std::strcmp(c->GetName(), "DataArray") == 0) out.push_back(c);
    data_arrays(c, out);
  }
}

/// vtkXMLDataParser 9.1 sizes its block tables and buffers by the compression header of each
/// compressed array (block count, block size, last block size, then a compressed size per
/// block) before reading any of it, and then reads the array's values from the blocks without
/// checking that they hold them: a block count or size from a corrupt file makes it allocate
/// gigabytes (fuzz/fuzz_read_vti: minutes, then out of memory), and blocks that hold fewer bytes
/// than the values take make it read past its block table (a SEGV). So each array's header is
/// read here first, appended (raw or base64) or inline (base64): the block table must fit in the
/// file, the uncompressed bytes it describes in the memory available, and they must hold the
/// array's values. The file's XML is parsed by VTK's own parser (expat, which the reader uses
/// too), so that every attribute, entity and tag is seen exactly as the reader sees it; the
/// headers themselves are decoded here. The image's extents are checked first. Each array's
/// uncompressed bytes must fit @p memory_limit (read_options::memory_limit; 0: the memory
/// available), and for a whole read (@p whole_read) so must all the arrays together: VTK allocates
/// them by their pieces' extents before reading, so a few bytes of XML can claim any size. (A
/// box read allocates only the box: a file larger than memory can be read by boxes.)
void check_vti_xml(const std::string& path, std::uint64_t memory_limit, bool whole_read) {
  std::error_code ec;
  const std::uint64_t size = fs::file_size(path, ec);
  vtkNew<vtkXMLDataParser> parser;
  parser->SetFileName(path.c_str());
  {
    capture_vtk_output quiet;  // a file VTK cannot parse is refused by the reader itself, in its words
    if (!parser->Parse()) return;
  }
  vtkXMLDataElement* root = parser->GetRootElement();
  if (!root) return;
  // The extents: VTK 9.1 copies a piece's rows by the whole and piece extents without checking
  // them against each other, so a whole extent with a negative length, or a piece outside the
  // whole extent, made it copy with overlapping or negative sizes (fuzz/regressions/
  // fuzz_read_vti/vti-piece-outside-an-inverted-whole-extent).
  for (int n = 0; n < root->GetNumberOfNestedElements(); ++n) {
    vtkXMLDataElement* image = root->GetNestedElement(n);
    if (!image->GetName() || (std::strcmp(image->GetName(), "ImageData") != 0 &&
                              std::strcmp(image->GetName(), "PImageData") != 0))
      continue;
    int whole[6];
    if (image->GetVectorAttribute("WholeExtent", 6, whole) != 6) continue;  // VTK refuses it
    for (int a = 0; a < 3; ++a)
      if (whole[2 * a] > whole[2 * a + 1])
        fail(path, "corrupt .vti: WholeExtent is empty along axis " + std::to_string(a));
    for (int m = 0; m < image->GetNumberOfNestedElements(); ++m) {
      vtkXMLDataElement* piece = image->GetNestedElement(m);
      int e[6];
      if (!piece->GetName() || std::strcmp(piece->GetName(), "Piece") != 0 ||
          piece->GetVectorAttribute("Extent", 6, e) != 6)
        continue;
      for (int a = 0; a < 3; ++a)
        if (e[2 * a] > e[2 * a + 1] || e[2 * a] < whole[2 * a] || e[2 * a + 1] > whole[2 * a + 1])
          fail(path, "corrupt .vti: a piece's Extent is not within WholeExtent along axis " +
                         std::to_string(a));
    }
  }
  std::vector<vtkXMLDataElement*> arrays;
  data_arrays(root, arrays);
  if (whole_read) {
    std::uint64_t total = 0;
    for (vtkXMLDataElement* array : arrays) {
      const std::uint64_t b = array_bytes(array);
      total = b > UINT64_MAX - total ? UINT64_MAX : total + b;
    }
    check_claimed_bytes(path, "", total, "its arrays", memory_limit);
  }
  if (!root->GetAttribute("compressor")) return;
  const char* header_type = root->GetAttribute("header_type");
  const std::uint64_t word = header_type && std::strcmp(header_type, "UInt64") == 0 ? 8 : 4;
  vtkXMLDataElement* appended_element = root->FindNestedElementWithName("AppendedData");
  const char* encoding = appended_element ? appended_element->GetAttribute("encoding") : nullptr;
  const bool appended_base64 = encoding && std::strcmp(encoding, "base64") == 0;
  // Where VTK reads appended arrays from: after the first character that follows the tag and its
  // white space, whatever it is (the format calls for '_').
  const std::int64_t appended = appended_element ? parser->GetAppendedDataPosition() : -1;
  std::ifstream f(path, std::ios::binary);
  auto read_at = [&](std::uint64_t p, std::size_t n) {
    std::string raw(n, '\0');
    f.clear();
    f.seekg(std::streamoff(p));
    f.read(raw.data(), std::streamsize(n));
    raw.resize(std::size_t(f.gcount()));
    return raw;
  };
  if (appended_element) {
    if (appended <= 0 || std::uint64_t(appended) > size || read_at(std::uint64_t(appended) - 1, 1) != "_")
      fail(path, "corrupt .vti: the <AppendedData> section does not open with '_'");
  }
  for (vtkXMLDataElement* array : arrays) {
    const char* format = array->GetAttribute("format");
    const std::string name = array->GetAttribute("Name") ? array->GetAttribute("Name") : "";
    std::string header;
    std::uint64_t left = 0;
    // As VTK decides: an array with an offset is appended, whatever its format says; one
    // without is ASCII unless its format is exactly "binary".
    const bool is_appended = array->GetAttribute("offset") != nullptr;
    const double scale = !is_appended || appended_base64 ? 4.0 / 3.0 : 1.0;  // base64: 4 for 3
    if (!is_appended && format && std::strcmp(format, "binary") == 0) {
      // VTK finds inline data after the first '>' from the element's start (its start tag's
      // end, as it scans for it), then skips white space.
      const std::int64_t tag = array->GetXMLByteIndex();
      if (tag < 0 || std::uint64_t(tag) >= size) continue;  // VTK finds no data and says so
      const std::string text = read_at(std::uint64_t(tag), std::size_t(1) << 16);
      const std::size_t close = text.find('>');
      if (close == std::string::npos) continue;
      header = base64_prefix(text, close + 1, 3 * word);
      left = size - std::uint64_t(tag) - close;
    } else if (is_appended) {
      if (!appended_element)
        fail(path, "corrupt .vti: array '" + name +
                       "' is appended, but the file has no <AppendedData> section");
      const std::uint64_t off = std::strtoull(array->GetAttribute("offset"), nullptr, 10);
      if (off >= size - std::uint64_t(appended))
        fail(path, "corrupt .vti: array '" + name + "' starts past the end of the file");
      const std::uint64_t p = std::uint64_t(appended) + off;
      const std::string raw = read_at(p, std::size_t(4 * word));  // 3 words, base64 or not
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
    // The block buffer VTK decompresses into (a block's size, 32 KiB by default, whatever the
    // array's) against the memory available; the values also against a limit when one is set.
    check_claimed_bytes(path, "corrupt .vti: ", std::max(bytes, h[1]), "array '" + name + "'", 0);
    if (memory_limit != 0)
      check_claimed_bytes(path, "", bytes, "array '" + name + "'", memory_limit);
    if (const std::uint64_t needed = array_bytes(array); bytes < needed)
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
  check_vti_xml(path, opt.memory_limit, true);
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
  // A box is read by the same code as the whole image.
  check_vti_xml(path, opt.memory_limit, false);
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

// Named in reader_table.cpp.
extern const format_reader vti_reader{input_format::vti, nullptr, {nullptr, nullptr},
                                      read_vti,          probe_vti, read_vti_box};
extern const format_reader pvti_reader{input_format::pvti, nullptr, {nullptr, nullptr},
                                       read_pvti,          probe_pvti, read_pvti_box};

}  // namespace fleet::io::detail
