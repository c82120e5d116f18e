#include "io/volume_reader.h"
#include "fleet/mesh.h"

#include <DICOMAppHelper.h>
#include <DICOMParser.h>
#include <vtkAlgorithm.h>
#include <vtkDICOMImageReader.h>
#include <vtkDataArray.h>
#include <vtkDataObject.h>
#include <vtkDataSetReader.h>
#include <vtkImageData.h>
#include <vtkLogger.h>
#include <vtkMatrix4x4.h>
#include <vtkMetaImageReader.h>
#include <vtkNIFTIImageHeader.h>
#include <vtkNIFTIImageReader.h>
#include <vtkNew.h>
#include <vtkNrrdReader.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLPImageDataReader.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkInformation.h>

#include <openvdb/openvdb.h>
#include <openvdb/tools/Dense.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <fcntl.h>
#include <unistd.h>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <mutex>
#include <optional>
#include <sstream>
#include <vector>

#include <zlib.h>

#include "core/memory_limit.h"
#include "core/scalar_dispatch.h"
#include "io/vdb_check.h"
#include "vtk/image_view.h"

namespace fleet::io {
namespace {

namespace fs = std::filesystem;

bool ends_with(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() &&
         std::equal(suffix.begin(), suffix.end(), s.end() - std::ptrdiff_t(suffix.size()),
                    [](char suffix_char, char c) { return std::tolower(static_cast<unsigned char>(c)) == suffix_char; });
}

struct known_suffix {
  const char* suffix;
  input_format format;
};
constexpr known_suffix kSuffixes[] = {
    {".nii.gz", input_format::nifti}, {".nii", input_format::nifti},
    {".vti", input_format::vti},      {".pvti", input_format::pvti},
    {".vtk", input_format::vtk_legacy},
    {".mha", input_format::metaimage}, {".mhd", input_format::metaimage},
    {".nrrd", input_format::nrrd},    {".nhdr", input_format::nrrd},
    {".raw", input_format::raw},      {".bin", input_format::raw},
    {".vdb", input_format::vdb},
};

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw error("fleet: cannot read '" + path + "': " + what);
}

// ---------------------------------------------------------------------------------------------
// VTK's readers report most problems by printing through vtkOutputWindow and returning an empty
// (or partly filled) image. While a reader runs, this window collects what they print instead, so
// that it can become the message of an exception.
class capture_window : public vtkOutputWindow {
public:
  static capture_window* New();
  vtkTypeMacro(capture_window, vtkOutputWindow);
  void DisplayText(const char* t) override { other += t ? t : ""; }
  void DisplayErrorText(const char* t) override { errors += t ? t : ""; }
  void DisplayWarningText(const char* t) override { warnings += t ? t : ""; }
  void DisplayGenericWarningText(const char* t) override { warnings += t ? t : ""; }
  void DisplayDebugText(const char*) override {}
  std::string errors, warnings, other;
};
vtkStandardNewMacro(capture_window);

/// Installs a capture_window for its lifetime (one at a time: the window is process-wide).
class capture_vtk_output {
public:
  capture_vtk_output() : lock_(mutex()) {
    previous_ = vtkOutputWindow::GetInstance();
    vtkOutputWindow::SetInstance(window_);
    // VTK 9 also logs errors to stderr through vtkLogger, beside the output window: silence it
    // while capturing (the message comes back in the exception).
    previous_verbosity_ = vtkLogger::GetCurrentVerbosityCutoff();
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  }
  ~capture_vtk_output() {
    vtkLogger::SetStderrVerbosity(previous_verbosity_);
    vtkOutputWindow::SetInstance(previous_);
  }
  capture_vtk_output(const capture_vtk_output&) = delete;
  capture_vtk_output& operator=(const capture_vtk_output&) = delete;
  /// The first error VTK printed, without VTK's "ERROR: In file, line N\nclass (0x...): " prefix.
  std::string first_error() const {
    std::string e = window_->errors;
    // VTK's messages look like "ERROR: In /path/x.cxx, line 12\nvtkFoo (0x...): the message".
    const auto paren = e.find("): ");
    if (paren != std::string::npos) e = e.substr(paren + 3);
    while (!e.empty() && std::isspace(static_cast<unsigned char>(e.back()))) e.pop_back();
    const auto nl = e.find('\n');
    if (nl != std::string::npos) e = e.substr(0, nl);
    return e;
  }
  bool had_error() const { return !window_->errors.empty(); }

private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  vtkSmartPointer<vtkOutputWindow> previous_;
  vtkNew<capture_window> window_;
  vtkLogger::Verbosity previous_verbosity_ = vtkLogger::VERBOSITY_WARNING;
};

/// What a VTK-read volume keeps alive.
struct vtk_owner {
  vtkSmartPointer<vtkImageData> image;
  vtkSmartPointer<vtkDataArray> holder;  // a contiguous copy of a non-AOS array
};

bool numeric(vtkDataArray* a) {
  return a && vtk_adapter::to_fleet_type(a->GetDataType()).has_value();
}

/// Makes a volume of one point array of @p image (already read), checking what VTK does not.
volume volume_from_image(const std::string& path, vtkImageData* image, const read_options& opt,
                         input_format format) {
  if (!image || image->GetNumberOfPoints() == 0)
    fail(path, "the file holds no image data (empty, truncated or not in the format its name says)");
  vtkPointData* pd = image->GetPointData();
  volume out;
  out.format = format;
  for (int n = 0; n < pd->GetNumberOfArrays(); ++n)
    if (vtkDataArray* a = pd->GetArray(n); a && a->GetName()) out.available_arrays.push_back(a->GetName());
  vtkDataArray* array = nullptr;
  if (!opt.array.empty()) {
    array = pd->GetArray(opt.array.c_str());
    if (!array) {
      std::string names;
      for (const auto& n : out.available_arrays) names += (names.empty() ? "" : ", ") + n;
      fail(path, "no point array named '" + opt.array + "' (the file has: " +
                     (names.empty() ? "none" : names) + ")");
    }
  } else {
    array = pd->GetScalars();
    for (int n = 0; !array && n < pd->GetNumberOfArrays(); ++n)
      if (pd->GetArray(n)) array = pd->GetArray(n);
    if (!array) fail(path, "the image has no point data array to contour");
  }
  if (!numeric(array))
    fail(path, std::string("array '") + (array->GetName() ? array->GetName() : "") +
                   "' has unsupported type " + array->GetDataTypeAsString() +
                   " (Fleet reads int8 ... uint64, float and double)");
  auto owner = std::make_shared<vtk_owner>();
  owner->image = image;
  try {
    out.view = vtk_adapter::make_volume_view(image, array, 0, owner->holder);
  } catch (const error& e) {
    fail(path, e.what());
  }
  out.array_name = array->GetName() ? array->GetName() : "";
  out.size_bytes = std::size_t(array->GetNumberOfValues()) * std::size_t(array->GetDataTypeSize());
  out.owner = owner;
  return out;
}

/// The first @p n bytes of a file (fewer when it is shorter).
std::string file_head(const std::string& path, std::size_t n) {
  std::ifstream f(path, std::ios::binary);
  std::string s(n, '\0');
  f.read(s.data(), std::streamsize(n));
  s.resize(std::size_t(f.gcount()));
  return s;
}

/// Bytes of the samples of the array that was read.
std::uint64_t array_bytes(const volume& v) {
  return std::uint64_t(v.view.sample_count()) * std::uint64_t(v.view.components) *
         scalar_type_size(v.view.type);
}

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

/// The bytes that the base64 text at @p p (up to @p end) encodes, as far as @p n bytes.
std::string base64_prefix(const std::string& s, std::size_t p, std::size_t n) {
  static const std::string kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::uint32_t acc = 0;
  int bits = 0;
  for (; p < s.size() && out.size() < n; ++p) {
    const auto d = kDigits.find(s[p]);
    if (std::isspace(static_cast<unsigned char>(s[p]))) continue;
    if (d == std::string::npos) break;  // '=' or the end of the text
    acc = (acc << 6) | std::uint32_t(d);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += char((acc >> bits) & 0xff);
    }
  }
  return out;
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
    data = text.find('_', tag_end);
  }
  auto has_attribute = [](const std::string& tag, const std::string& name) {
    return tag.find(" " + name + "=\"") != std::string::npos;
  };
  auto attribute = [&](const std::string& tag, const std::string& name) -> std::string {
    if (!has_attribute(tag, name)) return "";
    const std::size_t b = tag.find(" " + name + "=\"") + name.size() + 3;
    return tag.substr(b, tag.find('"', b) - b);
  };
  for (std::size_t at = text.find("<DataArray"); at < xml_end; at = text.find("<DataArray", at + 1)) {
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
        fail(path, "corrupt .vti: array '" + name + "' is appended, but the file has no <AppendedData> section opened by '_'");
      const std::uint64_t off = std::strtoull(attribute(tag, "offset").c_str(), nullptr, 10);
      if (off >= size - data - 1) fail(path, "corrupt .vti: array '" + name + "' starts past the end of the file");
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
    if (header.size() < 3 * word) fail(path, "corrupt .vti: array '" + name + "' has no complete compression header");
    std::uint64_t h[3] = {0, 0, 0};
    for (int n = 0; n < 3; ++n) std::memcpy(&h[n], header.data() + n * word, word);  // little-endian
    // The block table: 3 + blocks words.
    if (h[0] > (left / scale) / word || (3 + h[0]) * word * scale > double(left))
      fail(path, "corrupt .vti: array '" + name + "' claims " + std::to_string(h[0]) + " compressed blocks, more than the file holds");
    const std::uint64_t bytes =
        h[0] == 0 ? 0 : fleet::detail::saturating_mul(h[0] - 1, h[1]) + std::min<std::uint64_t>(h[2] ? h[2] : h[1], h[1]);
    if (h[2] > h[1]) fail(path, "corrupt .vti: array '" + name + "' has a last block larger than its blocks");
    try {
      fleet::detail::check_memory(std::max(bytes, h[1]), 0, "array '" + name + "'", nullptr);
    } catch (const error& e) {
      fail(path, "corrupt .vti: " + std::string(e.what()).substr(std::strlen("fleet: ")));
    }
  }
}

/// vtkStructuredPointsReader (VTK 9.1) crashes on a FIELD block at the dataset level whose name
/// or array count cannot be read: its field-data reader returns null, and the caller uses it.
/// So the dataset-level keywords of a STRUCTURED_POINTS file are walked as that reader walks
/// them (tokens compared by their lowercase prefix), up to POINT_DATA or CELL_DATA, and such a
/// block is refused here. Keywords this walk does not know are left to VTK, which reports them.
void check_legacy_field_blocks(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::string line;
  std::getline(f, line);  // the version line
  std::getline(f, line);  // the title: free text, not keywords
  std::vector<std::string> tokens;
  std::string t;
  std::size_t bytes = 0;
  while (tokens.size() < 4096 && bytes < (1u << 20) && f >> t) {
    bytes += t.size() + 1;
    tokens.push_back(t);
  }
  auto lower = [](std::string v) {
    for (char& ch : v) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return v;
  };
  auto starts = [](const std::string& v, const char* prefix) { return v.rfind(prefix, 0) == 0; };
  std::size_t i = 0;
  while (i < tokens.size() && lower(tokens[i]) != "dataset") ++i;
  if (i + 1 >= tokens.size() || !starts(lower(tokens[i + 1]), "structured_points")) return;
  for (i += 2; i < tokens.size();) {
    const std::string k = lower(tokens[i]);
    if (starts(k, "dimensions") || starts(k, "spacing") || starts(k, "aspect_ratio") ||
        starts(k, "origin")) {
      i += 4;
    } else if (starts(k, "field")) {
      const bool named = i + 1 < tokens.size();
      const bool counted = i + 2 < tokens.size() && !tokens[i + 2].empty() &&
                           tokens[i + 2].find_first_not_of("0123456789") == std::string::npos;
      if (!named || !counted)
        fail(path, "corrupt legacy VTK file: a FIELD block without a name and an array count");
      if (tokens[i + 2].find_first_not_of('0') != std::string::npos) return;  // arrays follow
      i += 3;
    } else {
      return;  // POINT_DATA, CELL_DATA, or a keyword VTK itself reports
    }
  }
}

/// vtkDataReader reads a binary legacy file cut inside its samples without a word. The samples
/// of the array named @p name start after its SCALARS line and the LOOKUP_TABLE line below it.
void check_legacy_complete(const std::string& path, const std::string& name, std::uint64_t bytes) {
  const std::string head = file_head(path, 1 << 16);
  const auto binary = head.find("\nBINARY");
  if (binary == std::string::npos || binary > 512) return;  // ASCII: VTK reports short reads
  const auto scalars = head.find("\nSCALARS " + name + " ");
  if (scalars == std::string::npos) return;
  const auto table = head.find("\nLOOKUP_TABLE", scalars + 1);
  if (table == std::string::npos) return;
  const auto start = head.find('\n', table + 1);
  if (start == std::string::npos) return;
  std::error_code ec;
  const std::uint64_t size = fs::file_size(path, ec);
  if (size < start + 1 + bytes)
    fail(path, "truncated: the samples need " + std::to_string(bytes) + " bytes after the header, the file has " +
                   std::to_string(size > start + 1 ? size - start - 1 : 0));
}

/// vtkNrrdReader reads an attached raw NRRD cut short without a word: the header ends at the
/// first empty line, and the samples follow it.
void check_nrrd_complete(const std::string& path, std::uint64_t bytes) {
  const std::string head = file_head(path, 1 << 16);
  const auto end = head.find("\n\n");
  if (end == std::string::npos) return;
  const std::string header = head.substr(0, end);
  if (header.find("\ndata file:") != std::string::npos || header.find("\ndatafile:") != std::string::npos ||
      header.find("encoding: raw") == std::string::npos)
    return;
  std::error_code ec;
  const std::uint64_t size = fs::file_size(path, ec);
  if (size < end + 2 + bytes)
    fail(path, "truncated: the samples need " + std::to_string(bytes) + " bytes after the header, the file has " +
                   std::to_string(size > end + 2 ? size - end - 2 : 0));
}

/// Runs @p reader with VTK's messages captured; any error it printed, and any exception that
/// escapes it (VTK's bundled parsers throw std::logic_error on some corrupt files), becomes a
/// fleet::error.
void update_reader(const std::string& path, vtkAlgorithm* reader) {
  capture_vtk_output capture;
  try {
    reader->Update();
  } catch (const std::exception& e) {
    fail(path, std::string("the reader failed: ") + e.what());
  }
  if (capture.had_error()) fail(path, capture.first_error());
}

/// Reads a VTK XML image (.vti, or .pvti with its piece files) with @p Reader.
template <class Reader>
volume read_xml_image(const std::string& path, const read_options& opt, input_format format,
                      const char* what) {
  vtkNew<Reader> r;
  {
    capture_vtk_output capture;
    if (!r->CanReadFile(path.c_str())) fail(path, std::string("not a ") + what + " file");
  }
  check_vti_compression_headers(path);
  r->SetFileName(path.c_str());
  update_reader(path, r);
  return volume_from_image(path, r->GetOutput(), opt, format);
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

volume read_vtk_legacy(const std::string& path, const read_options& opt) {
  check_legacy_field_blocks(path);
  vtkNew<vtkDataSetReader> r;
  r->SetFileName(path.c_str());
  r->ReadAllScalarsOn();
  update_reader(path, r);
  vtkDataSet* ds = r->GetOutput();
  auto* image = vtkImageData::SafeDownCast(ds);
  if (ds && !image)
    fail(path, std::string("the file holds a ") + ds->GetClassName() +
                   ", not image data (STRUCTURED_POINTS)");
  volume out = volume_from_image(path, image, opt, input_format::vtk_legacy);
  check_legacy_complete(path, out.array_name, array_bytes(out));
  return out;
}

/// vtkMetaImageReader reads a truncated uncompressed file without a word and leaves the missing
/// samples as whatever memory held. The header is text up to the ElementDataFile line; the
/// samples follow it (LOCAL) or are in the file it names: their byte count must be the image's.
/// Returns whether the header has a TransformMatrix other than the identity (VTK 9.1's reader
/// drops it).
bool check_metaimage_size(const std::string& path, std::uint64_t expected) {
  std::ifstream f(path, std::ios::binary);
  std::string line, data_file;
  bool compressed = false, rotated = false;
  std::uint64_t header = 0, compressed_size = 0;
  while (std::getline(f, line) && header < (1u << 20)) {
    header += line.size() + 1;
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    auto trim = [](std::string t) {
      while (!t.empty() && std::isspace(static_cast<unsigned char>(t.back()))) t.pop_back();
      while (!t.empty() && std::isspace(static_cast<unsigned char>(t.front()))) t.erase(t.begin());
      return t;
    };
    const std::string key = trim(line.substr(0, eq)), value = trim(line.substr(eq + 1));
    if (key == "CompressedData") compressed = value == "True" || value == "true";
    if (key == "CompressedDataSize") compressed_size = std::strtoull(value.c_str(), nullptr, 10);
    if (key == "TransformMatrix" || key == "Rotation" || key == "Orientation") {
      std::istringstream m(value);
      double x = 0;
      for (int n = 0; m >> x; ++n) rotated = rotated || x != ((n % 4 == 0) ? 1.0 : 0.0);
    }
    if (key == "ElementDataFile") {
      data_file = value;
      break;
    }
  }
  // A compressed stream must be as long as its header says; lists of slice files are not checked.
  if (compressed) expected = compressed_size;
  if (data_file.empty() || data_file == "LIST" || data_file.find('%') != std::string::npos)
    return rotated;
  std::error_code ec;
  std::uint64_t have = 0;
  if (data_file == "LOCAL") {
    const std::uint64_t size = fs::file_size(path, ec);
    have = size > header ? size - header : 0;
  } else {
    const fs::path p = fs::path(path).parent_path() / data_file;
    have = fs::file_size(p, ec);
    if (ec) fail(path, "its data file '" + p.string() + "' cannot be read");
  }
  if (have < expected)
    fail(path, std::string("truncated: the ") + (compressed ? "compressed " : "") + "samples need " + std::to_string(expected) + " bytes, the file has " +
                   std::to_string(have));
  return rotated;
}

/// VTK 9.1's MetaIO sizes its buffers from the header before reading: a compressed file whose
/// CompressedDataSize it cannot read makes it ask for 2^63 bytes (found by fuzz/fuzz_read_mha),
/// and DimSize, ElementNumberOfChannels and ElementType set the image's allocation. So the
/// header (text lines up to ElementDataFile, within 1 MiB) is read here first: a compressed file
/// needs a CompressedDataSize of at least 1 byte, the image must fit in the memory available, and
/// the data must be LOCAL or in one file.
void check_metaimage_header(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::string line;
  std::uint64_t header = 0, samples = 1, channels = 1, type_bytes = 1, compressed_size = 0;
  bool compressed = false;
  int ndims = -1, dim_values = 0;
  bool local = false;
  while (std::getline(f, line) && header < (1u << 20)) {
    header += line.size() + 1;
    const auto eq = line.find('=');
    // MetaIO reads a field name up to its '=' (across line ends) into a fixed buffer with
    // strcpy(): a long one overflows it (found by fuzz/fuzz_read_mha). A header line is
    // "Key = Value" with a short key.
    if (eq == std::string::npos) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      fail(path, "corrupt MetaImage header: a line without '=' (" + std::to_string(header) +
                     " bytes in)");
    }
    if (eq > 64) fail(path, "corrupt MetaImage header: a field name of " + std::to_string(eq) + " bytes");

    std::istringstream key_in(line.substr(0, eq)), value_in(line.substr(eq + 1));
    std::string key, value;
    key_in >> key;
    value_in >> value;
    // MetaIO takes any value starting with T (or t) as true.
    if (key == "CompressedData") compressed = !value.empty() && (value[0] == 'T' || value[0] == 't');
    if (key == "CompressedDataSize") compressed_size = std::strtoull(value.c_str(), nullptr, 10);
    if (key == "ElementNumberOfChannels") channels = std::max<std::uint64_t>(1, std::strtoull(value.c_str(), nullptr, 10));
    if (key == "ElementType") {
      static const std::pair<const char*, std::uint64_t> kTypes[] = {
          {"MET_DOUBLE", 8}, {"MET_LONG_LONG", 8}, {"MET_ULONG_LONG", 8}, {"MET_LONG", 8}, {"MET_ULONG", 8},
          {"MET_FLOAT", 4},  {"MET_INT", 4},       {"MET_UINT", 4},        {"MET_SHORT", 2}, {"MET_USHORT", 2}};
      for (const auto& [name, bytes] : kTypes)
        if (value == name) type_bytes = bytes;
    }
    if (key == "NDims") {
      // MetaIO sizes its buffers by NDims and DimSize: NDims 0 made it read the samples into a
      // buffer of one (a heap overflow, found by fuzz/fuzz_read_mha).
      char* end = nullptr;
      const long n = std::strtol(value.c_str(), &end, 10);
      ndims = end && *end == '\0' && !value.empty() && n >= 1 && n <= 3 ? int(n) : 0;
    }
    if (key == "DimSize") {
      std::istringstream dims(line.substr(eq + 1));
      samples = 1;
      dim_values = 0;
      for (double d; dims >> d; ++dim_values)
        samples = fleet::detail::saturating_mul(samples, d >= 1 && d < 1e18 ? std::uint64_t(d) : ~0ull);
    }
    if (key == "ElementDataFile") local = value == "LOCAL";
    if (key == "ElementDataFile") {
      // A value with more than one word is a file pattern ("name%03d.raw min max step"), whose
      // slice count MetaIO divides by a step it may not have read: a division by zero (SIGFPE,
      // found by fuzz/fuzz_read_mha on a corrupt name). Fleet reads LOCAL data or one file.
      std::istringstream words(line.substr(eq + 1));
      std::string word, more;
      words >> word >> more;
      if (word.empty() || !more.empty() || word.find('%') != std::string::npos || word == "LIST")
        fail(path, "MetaImage ElementDataFile '" + line.substr(eq + 1) +
                       "' is not LOCAL or one file name (file lists and patterns are not read)");
      break;
    }
  }
  if (compressed && compressed_size == 0)
    fail(path, "corrupt MetaImage header: CompressedData without a CompressedDataSize");
  if (ndims < 1 || dim_values != ndims)
    fail(path, "corrupt MetaImage header: NDims must be 1, 2 or 3, with as many DimSize values");
  // MetaIO inflates compressed LOCAL data in a loop that a corrupt stream can keep from ending
  // (found by fuzz/fuzz_read_mha): the stream is inflated here first, bounded, and must give
  // exactly the image's bytes.
  const std::uint64_t expected =
      fleet::detail::saturating_mul(fleet::detail::saturating_mul(samples, channels), type_bytes);
  if (compressed && local && expected < (std::uint64_t(1) << 32)) {
    std::ifstream data(path, std::ios::binary);
    data.seekg(std::streamoff(header));
    std::vector<unsigned char> in(std::size_t(std::min<std::uint64_t>(compressed_size, 1u << 30)));
    data.read(reinterpret_cast<char*>(in.data()), std::streamsize(in.size()));
    in.resize(std::size_t(data.gcount()));
    z_stream z{};
    if (inflateInit(&z) != Z_OK) fail(path, "zlib could not start");
    std::vector<unsigned char> out(1 << 16);
    z.next_in = in.data();
    z.avail_in = static_cast<uInt>(in.size());
    int rc = Z_OK;
    std::uint64_t total = 0;
    while (rc == Z_OK && total <= expected) {
      z.next_out = out.data();
      z.avail_out = static_cast<uInt>(out.size());
      rc = inflate(&z, Z_NO_FLUSH);
      total += out.size() - z.avail_out;
      if (rc == Z_BUF_ERROR || (rc == Z_OK && z.avail_in == 0 && z.avail_out != 0)) break;
    }
    inflateEnd(&z);
    if (rc != Z_STREAM_END || total != expected)
      fail(path, "corrupt MetaImage: its compressed data does not inflate to the " +
                     std::to_string(expected) + " bytes of the image");
  }
  try {
    fleet::detail::check_memory(
        fleet::detail::saturating_mul(fleet::detail::saturating_mul(samples, channels), type_bytes), 0,
        "the image its header describes", nullptr);
  } catch (const error& e) {
    fail(path, "corrupt MetaImage header: " + std::string(e.what()).substr(std::strlen("fleet: ")));
  }
}

volume read_metaimage(const std::string& path, const read_options& opt) {
  vtkNew<vtkMetaImageReader> r;
  {
    capture_vtk_output capture;
    if (!r->CanReadFile(path.c_str())) fail(path, "not a MetaImage (.mha/.mhd) file");
  }
  check_metaimage_header(path);
  r->SetFileName(path.c_str());
  update_reader(path, r);
  volume out = volume_from_image(path, r->GetOutput(), opt, input_format::metaimage);
  vtkDataArray* a = r->GetOutput()->GetPointData()->GetArray(out.array_name.c_str());
  if (check_metaimage_size(path, a ? std::uint64_t(a->GetNumberOfValues()) * std::uint64_t(a->GetDataTypeSize()) : 0))
    out.notes.push_back("the MetaImage TransformMatrix is not applied (vtkMetaImageReader 9.1 drops "
                        "it): the volume is placed axis-aligned");
  return out;
}

/// vtkNrrdReader 9.1 loops forever or crashes on corrupt headers (found by fuzz/fuzz_read_volume:
/// a header line holding NUL bytes; a "sizes:" line that is not numbers), so the header is checked
/// first: text lines (printable ASCII and tabs) after the "NRRD000n" magic, up to the empty line
/// that ends it (or the end of a detached .nhdr), within 64 KiB; every other line a comment (#)
/// or "key: value" / "key:=value"; "dimension" an integer in [1, 16] given before "sizes" and
/// "spacings", which must hold that many positive integers and numbers; "type" and "encoding"
/// present, with values NRRD defines.
void check_nrrd_header(const std::string& path) {
  const std::string head = file_head(path, 1 << 16);
  if (head.rfind("NRRD000", 0) != 0) fail(path, "not a NRRD file (no NRRD000n magic)");
  const std::size_t end = head.find("\n\n");
  const bool detached = ends_with(path, ".nhdr") || ends_with(path, ".NHDR");
  if (end == std::string::npos && !(detached && head.size() < (1u << 16)))
    fail(path, "corrupt NRRD header: no empty line ends it within 64 KiB");
  const std::size_t n = end == std::string::npos ? head.size() : end;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(head[i]);
    if (c != '\n' && c != '\t' && c != '\r' && (c < 0x20 || c > 0x7e))
      fail(path, "corrupt NRRD header: byte " + std::to_string(i) + " is not text");
  }
  auto bad = [&](const std::string& what) { fail(path, "corrupt NRRD header: " + what); };
  auto words = [](const std::string& v) {
    std::vector<std::string> out;
    std::istringstream in(v);
    for (std::string w; in >> w;) out.push_back(w);
    return out;
  };
  auto integer = [](const std::string& w, long long& x) {
    const char* b = w.data();
    const auto r = std::from_chars(b, b + w.size(), x);
    return r.ec == std::errc() && r.ptr == b + w.size();
  };
  long long dimension = -1;
  bool has_sizes = false, has_type = false, has_encoding = false;
  std::istringstream lines(head.substr(0, n));
  std::string line;
  std::getline(lines, line);  // the magic
  while (std::getline(lines, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos || colon == 0) bad("line '" + line + "' is not 'key: value'");
    if (line.compare(colon, 2, ":=") == 0) continue;  // key/value pairs: free text
    if (colon + 1 >= line.size() || line[colon + 1] != ' ') bad("line '" + line + "' is not 'key: value'");
    const std::string key = line.substr(0, colon), value = line.substr(colon + 2);
    const auto w = words(value);
    if (key == "dimension") {
      if (w.size() != 1 || !integer(w[0], dimension) || dimension < 1 || dimension > 16)
        bad("dimension '" + value + "'");
    } else if (key == "sizes") {
      has_sizes = true;
      if (dimension < 0 || static_cast<long long>(w.size()) != dimension) bad("sizes '" + value + "'");
      for (const auto& x : w) {
        long long v = 0;
        if (!integer(x, v) || v < 1) bad("sizes '" + value + "'");
      }
    } else if (key == "spacings") {
      if (dimension < 0 || static_cast<long long>(w.size()) != dimension) bad("spacings '" + value + "'");
      for (const auto& x : w) {
        if (x == "nan" || x == "NaN") continue;
        char* e = nullptr;
        const double d = std::strtod(x.c_str(), &e);
        if (!e || *e || !std::isfinite(d)) bad("spacings '" + value + "'");
      }
    } else if (key == "type") {
      has_type = true;
      static const char* kTypes[] = {"signed char", "int8", "int8_t", "uchar", "unsigned char",
                                     "uint8", "uint8_t", "short", "short int", "signed short",
                                     "signed short int", "int16", "int16_t", "ushort",
                                     "unsigned short", "unsigned short int", "uint16", "uint16_t",
                                     "int", "signed int", "int32", "int32_t", "uint",
                                     "unsigned int", "uint32", "uint32_t", "longlong", "long long",
                                     "long long int", "signed long long", "signed long long int",
                                     "int64", "int64_t", "ulonglong", "unsigned long long",
                                     "unsigned long long int", "uint64", "uint64_t", "float",
                                     "double"};
      bool known = false;
      for (const char* t : kTypes) known |= value == t;
      if (!known) bad("type '" + value + "'");
    } else if (key == "encoding") {
      has_encoding = true;
      static const char* kEnc[] = {"raw", "txt", "text", "ascii", "hex", "gz", "gzip", "bz2", "bzip2"};
      bool known = false;
      for (const char* t : kEnc) known |= value == t;
      if (!known) bad("encoding '" + value + "'");
    }
  }
  if (dimension < 0) bad("no dimension");
  if (!has_sizes || !has_type || !has_encoding)
    bad(std::string("no ") + (!has_sizes ? "sizes" : !has_type ? "type" : "encoding") +
        " field (NRRD requires dimension, sizes, type and encoding)");
}

volume read_nrrd(const std::string& path, const read_options& opt) {
  check_nrrd_header(path);
  vtkNew<vtkNrrdReader> r;
  {
    capture_vtk_output capture;
    if (!r->CanReadFile(path.c_str())) fail(path, "not a NRRD file");
  }
  r->SetFileName(path.c_str());
  update_reader(path, r);
  volume out = volume_from_image(path, r->GetOutput(), opt, input_format::nrrd);
  check_nrrd_complete(path, array_bytes(out));
  return out;
}

/// Applies the 4x4 index-to-world matrix @p m (acting on VTK's data coordinates
/// origin + spacing * ijk) to the view: the new origin is m applied to the old one, and each axis's
/// direction and spacing come from m's 3x3 part times the old spacing.
void apply_affine(volume_view& v, const vtkMatrix4x4* m) {
  const double* e = m->GetData();  // row-major
  std::array<double, 3> o{};
  for (int r = 0; r < 3; ++r)
    o[r] = e[4 * r + 0] * v.origin[0] + e[4 * r + 1] * v.origin[1] + e[4 * r + 2] * v.origin[2] +
           e[4 * r + 3];
  // Sample with structured index idx is at VTK coordinate origin + spacing * idx, and so at
  // (A origin + t) + A spacing idx in the world: extent_begin stays as it is.
  std::array<double, 9> dir{};
  std::array<double, 3> spacing{};
  for (int a = 0; a < 3; ++a) {
    const double c[3] = {e[4 * 0 + a] * v.spacing[a], e[4 * 1 + a] * v.spacing[a],
                         e[4 * 2 + a] * v.spacing[a]};
    const double len = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    spacing[a] = len;
    for (int r = 0; r < 3; ++r) dir[3 * r + a] = len > 0 ? c[r] / len : 0.0;
  }
  v.origin = o;
  v.spacing = spacing;
  v.direction = dir;
}

/// vtkNIFTIImageReader 9.1 crashes (SIGBUS) on some corrupt headers (found by
/// fuzz/fuzz_read_volume: a 348-byte header without the magic, datatype 0, vox_offset 0), so a
/// single-file NIfTI-1 header is checked first: sizeof_hdr 348 (either byte order), the magic
/// "n+1", 1 to 7 dimensions each >= 1, a known datatype whose bitpix matches, a finite
/// vox_offset >= 352, and (uncompressed) a file long enough for the samples. NIfTI-2 headers
/// (sizeof_hdr 540) get the magic and dimension checks.
void check_nifti_header(const std::string& path) {
  unsigned char h[540] = {};
  int got = 0;
  if (gzFile g = gzopen(path.c_str(), "rb")) {  // reads plain files too
    got = gzread(g, h, sizeof h);
    gzclose(g);
  }
  if (got < 348) fail(path, "not a NIfTI file: shorter than a NIfTI-1 header");
  auto i32 = [&](int at, bool swap) {
    std::uint32_t v;
    std::memcpy(&v, h + at, 4);
    if (swap) v = __builtin_bswap32(v);
    return static_cast<std::int32_t>(v);
  };
  auto i16 = [&](int at, bool swap) {
    std::uint16_t v;
    std::memcpy(&v, h + at, 2);
    if (swap) v = __builtin_bswap16(v);
    return static_cast<std::int16_t>(v);
  };
  auto i64 = [&](int at, bool swap) {
    std::uint64_t v;
    std::memcpy(&v, h + at, 8);
    if (swap) v = __builtin_bswap64(v);
    return static_cast<std::int64_t>(v);
  };
  const bool swap1 = i32(0, false) != 348 && i32(0, true) == 348;
  const bool swap2 = i32(0, false) != 540 && i32(0, true) == 540;
  if (i32(0, swap1) == 348) {
    if (std::memcmp(h + 344, "n+1\0", 4) != 0)
      fail(path, "corrupt NIfTI-1 header: no \"n+1\" magic (a single-file .nii must have it)");
    const int nd = i16(40, swap1);
    if (nd < 1 || nd > 7) fail(path, "corrupt NIfTI-1 header: " + std::to_string(nd) + " dimensions");
    std::uint64_t count = 1;  // saturating: seven dimensions of 32767 overflow 64 bits
    for (int d = 1; d <= nd; ++d) {
      const int n = i16(40 + 2 * d, swap1);
      if (n < 1) fail(path, "corrupt NIfTI-1 header: dimension " + std::to_string(d) + " is " + std::to_string(n));
      count = fleet::detail::saturating_mul(count, static_cast<std::uint64_t>(n));
    }
    const int datatype = i16(70, swap1), bitpix = i16(72, swap1);
    static const std::pair<int, int> kTypes[] = {{2, 8},    {4, 16},   {8, 32},   {16, 32},
                                                 {64, 64},  {256, 8},  {512, 16}, {768, 32},
                                                 {1024, 64}, {1280, 64}, {128, 24}, {2304, 32}};
    bool known = false;
    for (const auto& [t, b] : kTypes) known |= t == datatype && b == bitpix;
    if (!known)
      fail(path, "corrupt or unsupported NIfTI-1 header: datatype " + std::to_string(datatype) +
                     " with " + std::to_string(bitpix) + " bits per voxel");
    std::uint32_t bits;
    std::memcpy(&bits, h + 108, 4);
    if (swap1) bits = __builtin_bswap32(bits);
    float vox;
    std::memcpy(&vox, &bits, 4);
    // Also bounded above: converting a float beyond 2^64 to an integer is undefined.
    if (!std::isfinite(vox) || vox < 352.0f || vox > 0x1p62f)
      fail(path, "corrupt NIfTI-1 header: vox_offset " + std::to_string(vox));
    if (!ends_with(path, ".gz") && !ends_with(path, ".GZ")) {
      std::error_code ec;
      const std::uint64_t size = fs::file_size(path, ec);
      const std::uint64_t need =
          static_cast<std::uint64_t>(vox) + fleet::detail::saturating_mul(count, static_cast<std::uint64_t>(bitpix)) / 8;
      if (!ec && size < need)
        fail(path, "truncated: the header asks for " + std::to_string(need) + " bytes, the file has " +
                       std::to_string(size));
    }
  } else if (got >= 540 && i32(0, swap2) == 540) {
    if (std::memcmp(h + 4, "n+2\0", 4) != 0) fail(path, "corrupt NIfTI-2 header: no \"n+2\" magic");
    const std::int64_t nd = i64(16, swap2);
    if (nd < 1 || nd > 7) fail(path, "corrupt NIfTI-2 header: " + std::to_string(nd) + " dimensions");
    for (int d = 1; d <= nd; ++d)
      if (i64(16 + 8 * d, swap2) < 1) fail(path, "corrupt NIfTI-2 header: dimension " + std::to_string(d));
  } else {
    fail(path, "not a NIfTI-1 or NIfTI-2 file (sizeof_hdr is neither 348 nor 540)");
  }
}

void place_nifti(volume& out, vtkNIFTIImageReader* r);

volume read_nifti(const std::string& path, const read_options& opt) {
  check_nifti_header(path);
  vtkNew<vtkNIFTIImageReader> r;
  {
    capture_vtk_output capture;
    if (!r->CanReadFile(path.c_str())) fail(path, "not a NIfTI-1 or NIfTI-2 file");
  }
  r->SetFileName(path.c_str());
  update_reader(path, r);
  volume out = volume_from_image(path, r->GetOutput(), opt, input_format::nifti);
  place_nifti(out, r);
  return out;
}

/// Applies the NIfTI placement rules to a volume @p r has read.
void place_nifti(volume& out, vtkNIFTIImageReader* r) {
  vtkNIFTIImageHeader* h = r->GetNIFTIHeader();
  // NIfTI's rule: the sform (a general affine) when its code says it is set, else the qform (a
  // rotation, offset and the voxel sizes). vtkNIFTIImageReader gives both as matrices on its
  // data coordinates (having flipped the slices itself when qfac is -1) but leaves them out of the
  // image, so Fleet applies the one in force.
  if (h && h->GetSFormCode() > 0 && r->GetSFormMatrix()) {
    apply_affine(out.view, r->GetSFormMatrix());
    out.notes.push_back("placed by the NIfTI sform (code " + std::to_string(h->GetSFormCode()) + ")");
  } else if (h && h->GetQFormCode() > 0 && r->GetQFormMatrix()) {
    apply_affine(out.view, r->GetQFormMatrix());
    out.notes.push_back("placed by the NIfTI qform (code " + std::to_string(h->GetQFormCode()) + ")");
  } else {
    out.notes.push_back("no NIfTI qform or sform: origin 0, axis-aligned");
  }
  if (r->GetRescaleSlope() != 1.0 || r->GetRescaleIntercept() != 0.0) {
    std::ostringstream s;
    s << "the NIfTI intensity scaling (slope " << r->GetRescaleSlope() << ", intercept "
      << r->GetRescaleIntercept() << ") is not applied: iso values are in stored units";
    out.notes.push_back(s.str());
  }
}

/// vtkDICOMImageReader 9.1 sizes the image by the first slice's header and then copies every
/// slice's pixel data with the first slice's byte count: a slice with less pixel data makes it
/// read past that slice's buffer (a heap overflow, found by fuzz/fuzz_read_dicom), one with more
/// write past the image. So each DICOM file of the directory is read here first, with the same
/// parser the reader uses (DICOMParser and DICOMAppHelper), and must hold exactly width x height
/// x components x bits-allocated / 8 bytes of pixel data, with the same dims and sample layout as
/// the others.
/// DICOMParser::ReadHeader() on @p f. DICOMAppHelper 9.1's callbacks make a std::string of a
/// value without looking at its length: an empty or unreadable one (a null pointer) throws
/// std::logic_error out of the parser (found by fuzz/fuzz_read_dicom), which becomes a fleet::error.
void read_dicom_header(const std::string& path, const fs::path& f, DICOMParser& parser) {
  try {
    parser.ReadHeader();
  } catch (const std::exception& e) {
    fail(path, "DICOM file '" + f.filename().string() + "': " + e.what());
  }
}

/// DICOMAppHelper whose callbacks first look at the value: 9.1's own read a number or a string
/// from it without looking at its length, and the parser passes a null pointer for an empty or
/// unreadable value (a SIGSEGV in HeightCallback, found by fuzz/fuzz_read_dicom). The callbacks
/// are virtual, and RegisterCallbacks() binds them by member pointer, so these overrides run.
class checked_dicom_helper : public DICOMAppHelper {
public:
  /// The first element whose value was missing, as (group, element).
  std::optional<std::pair<unsigned, unsigned>> missing;

#define FLEET_CHECKED_CALLBACK(name)                                                          \
  void name(DICOMParser* p, doublebyte g, doublebyte e, DICOMParser::VRTypes t, unsigned char* v, \
            quadbyte l) override {                                                            \
    if (!v || l <= 0) {                                                                       \
      if (!missing) missing = std::pair<unsigned, unsigned>(g, e);                            \
      return;                                                                                 \
    }                                                                                         \
    DICOMAppHelper::name(p, g, e, t, v, l);                                                   \
  }
  FLEET_CHECKED_CALLBACK(RescaleSlopeCallback)
  FLEET_CHECKED_CALLBACK(ArrayCallback)
  FLEET_CHECKED_CALLBACK(SliceNumberCallback)
  FLEET_CHECKED_CALLBACK(SliceLocationCallback)
  FLEET_CHECKED_CALLBACK(ImagePositionPatientCallback)
  FLEET_CHECKED_CALLBACK(ImageOrientationPatientCallback)
  FLEET_CHECKED_CALLBACK(SeriesUIDCallback)
  FLEET_CHECKED_CALLBACK(TransferSyntaxCallback)
  FLEET_CHECKED_CALLBACK(BitsAllocatedCallback)
  FLEET_CHECKED_CALLBACK(ToggleSwapBytesCallback)
  FLEET_CHECKED_CALLBACK(PixelSpacingCallback)
  FLEET_CHECKED_CALLBACK(HeightCallback)
  FLEET_CHECKED_CALLBACK(WidthCallback)
  FLEET_CHECKED_CALLBACK(PixelRepresentationCallback)
  FLEET_CHECKED_CALLBACK(PhotometricInterpretationCallback)
  FLEET_CHECKED_CALLBACK(RescaleOffsetCallback)
#undef FLEET_CHECKED_CALLBACK
};

/// DICOMParser 9.1 compares the transfer syntax (0002,0010) with strcmp() on the pointer it
/// read, null when the value is empty or lies past the end of the file (a SIGSEGV, found by
/// fuzz/fuzz_read_dicom). The file meta group after the "DICM" magic is explicit VR little endian
/// by the standard: each of its elements must lie within the file and the transfer syntax must
/// have a value.
void check_dicom_meta(const std::string& path, const fs::path& f) {
  const std::string h = file_head(f.string(), 1 << 16);
  std::error_code ec;
  const std::uint64_t size = fs::file_size(f, ec);
  auto u16 = [&](std::size_t at) { return std::uint16_t(std::uint8_t(h[at]) | std::uint8_t(h[at + 1]) << 8); };
  // DICOMParser reads the transfer syntax and the pixel data where its own walk of the records
  // finds them, and that walk goes on past records the walk of the meta group below stops at (a
  // group other than 2, a VR that is no VR, no "DICM" at byte 128): found by fuzz_read_dicom,
  // which reached its strcmp() of a null transfer syntax that way. So its walk is followed here,
  // as far as the first 64 KiB go: a record is a tag, then a VR with a 2-byte length, or OB, OW,
  // UN or SQ with 2 reserved bytes and a 4-byte length, or no VR (implicit) and a 4-byte length;
  // a length that is negative as a signed number is not skipped.
  //  - (0002,0010) must have a value of at least one byte, within the file;
  //  - the pixel data (7FE0,0010) must be within the file: DICOMParser keeps its stated length and
  //    the reader copies what memory held for the bytes a cut file lacks.
  auto u32 = [&](std::size_t at) { return std::uint32_t(u16(at)) | std::uint32_t(u16(at + 2)) << 16; };
  auto one_of = [](const std::string& vr, std::initializer_list<const char*> set) {
    for (const char* v : set)
      if (vr == v) return true;
    return false;
  };
  std::size_t at = h.size() >= 132 && h.compare(128, 4, "DICM") == 0 ? 132 : 0;
  for (int records = 0; at + 8 <= h.size() && records < 100000; ++records) {
    const std::uint16_t group = u16(at), element = u16(at + 2);
    const std::string vr = h.substr(at + 4, 2);
    std::uint32_t len;
    std::size_t value;
    if (one_of(vr, {"AW", "AE", "AS", "CS", "UI", "DA", "DS", "DT", "IS", "LO", "LT", "PN", "ST",
                    "TM", "UT", "SH", "FL", "SL", "AT", "UL", "US", "SS", "FD"})) {
      len = u16(at + 6);
      value = at + 8;
    } else if (one_of(vr, {"OB", "OW", "UN", "SQ"})) {
      if (at + 12 > h.size()) break;
      len = u32(at + 8);
      value = at + 12;
    } else {
      len = u32(at + 4);
      value = at + 8;
    }
    const bool undefined = len == 0xffffffffu;
    if (group == 0x0002 && element == 0x0010 &&
        (len == 0 || undefined || value + std::uint64_t(len) > size))
      fail(path, "DICOM file '" + f.filename().string() + "': its transfer syntax (0002,0010) at "
                     "byte " + std::to_string(at) + " is empty or runs past the end of the file");
    if (group == 0x7fe0 && element == 0x0010) {
      if (!undefined && value + std::uint64_t(len) > size)
        fail(path, "DICOM file '" + f.filename().string() + "': its pixel data (" +
                       std::to_string(len) + " bytes) runs past the end of the file (" +
                       std::to_string(size) + " bytes): cut short?");
      break;
    }
    if (undefined) break;  // a sequence of undefined length: the walk stops being followable
    at = value + (static_cast<std::int32_t>(len) > 0 ? std::size_t(len) : 0);
  }
  if (h.size() < 132 || h.compare(128, 4, "DICM") != 0) return;
  for (std::size_t pos = 132; pos + 8 <= h.size() && u16(pos) == 0x0002;) {
    const std::string vr = h.substr(pos + 4, 2);
    const bool long_form = vr == "OB" || vr == "OW" || vr == "OF" || vr == "SQ" || vr == "UT" || vr == "UN";
    if (long_form && pos + 12 > h.size()) break;
    const std::uint64_t len = long_form ? std::uint64_t(u16(pos + 8)) | std::uint64_t(u16(pos + 10)) << 16 : u16(pos + 6);
    const std::uint64_t header = long_form ? 12 : 8;
    if (pos + header + len > size || (u16(pos + 2) == 0x0010 && len == 0))
      fail(path, "DICOM file '" + f.filename().string() + "': its meta element (0002," +
                     std::to_string(u16(pos + 2)) + ") is empty or runs past the end of the file");
    pos += std::size_t(header + len);
  }
}

void check_dicom_slices(const std::string& path, const std::vector<fs::path>& files) {
  std::optional<std::array<long long, 4>> layout;  // width, height, components, bits
  for (const auto& f : files) {
    DICOMParser parser;
    if (!parser.OpenFile(f.string()) || !parser.IsDICOMFile()) continue;  // the reader skips them too
    check_dicom_meta(path, f);
    checked_dicom_helper helper;
    helper.RegisterCallbacks(&parser);
    helper.RegisterPixelDataCallback(&parser);
    read_dicom_header(path, f, parser);
    if (helper.missing) {
      char tag[16];
      std::snprintf(tag, sizeof tag, "(%04x,%04x)", helper.missing->first, helper.missing->second);
      fail(path, "DICOM file '" + f.filename().string() + "': element " + tag +
                     " has no value (vtkDICOMImageReader 9.1 cannot read it then)");
    }
    void* data = nullptr;
    DICOMParser::VRTypes type{};
    unsigned long bytes = 0;
    helper.GetImageData(data, type, bytes);
    const std::array<long long, 4> l{helper.GetWidth(), helper.GetHeight(), helper.GetNumberOfComponents(),
                                     helper.GetBitsAllocated()};
    const std::string name = f.filename().string();
    if (l[0] < 1 || l[1] < 1 || l[2] < 1 || (l[3] != 8 && l[3] != 16 && l[3] != 32))
      fail(path, "DICOM file '" + name + "': " + std::to_string(l[0]) + "x" + std::to_string(l[1]) +
                     " pixels of " + std::to_string(l[2]) + " component(s), " + std::to_string(l[3]) +
                     " bits allocated (Fleet reads 8, 16 or 32 bits)");
    if (layout && *layout != l)
      fail(path, "DICOM file '" + name + "' has another image size or sample layout than the series' others");
    layout = l;
    const unsigned long long due = static_cast<unsigned long long>(l[0] * l[1] * l[2]) * (l[3] / 8);
    if (!data || bytes != due)
      fail(path, "DICOM file '" + name + "' holds " + std::to_string(bytes) + " bytes of pixel data, its header asks for " +
                     std::to_string(due));
  }
}

volume read_dicom(const std::string& path, const read_options& opt) {
  std::error_code ec;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(path, ec))
    if (entry.is_regular_file()) files.push_back(entry.path());
  if (ec || files.empty()) fail(path, "the directory holds no files (a DICOM series is read from a directory)");
  check_dicom_slices(path, files);
  vtkNew<vtkDICOMImageReader> r;
  r->SetDirectoryName(path.c_str());
  update_reader(path, r);
  volume out = volume_from_image(path, r->GetOutput(), opt, input_format::dicom);
  // DICOM's PixelSpacing is "row spacing \ column spacing": the first value is the distance
  // between rows (along y), the second between columns (along x). vtkDICOMImageReader 9.1 takes
  // them the other way round; Fleet follows the standard.
  std::swap(out.view.spacing[0], out.view.spacing[1]);
  out.notes.push_back("DICOM: as vtkDICOMImageReader orders it (rows and slices reversed, a 180-degree "
                      "rotation about x); patient position and orientation are not applied");
  return out;
}

// ---------------------------------------------------------------------------------------------
// Raw samples and the JSON sidecar. The sidecar is a flat object of numbers, strings and arrays
// of numbers (what `fleet gen` writes); this small parser reads exactly that and rejects the rest.
struct sidecar {
  std::optional<std::array<std::int64_t, 3>> dims;
  std::optional<scalar_type> type;
  std::array<double, 3> spacing{1, 1, 1}, origin{0, 0, 0};
  std::array<std::int64_t, 3> extent_begin{0, 0, 0};
  bool big_endian = false;
  std::uint64_t offset = 0;
};

class json_reader {
public:
  json_reader(std::string text, std::string path) : s_(std::move(text)), path_(std::move(path)) {}

  sidecar parse() {
    sidecar out;
    expect('{');
    if (peek() == '}') {
      ++i_;
    } else {
      for (;;) {
        const std::string key = string_value();
        expect(':');
        member(key, out);
        if (peek() == ',') {
          ++i_;
          continue;
        }
        expect('}');
        break;
      }
    }
    if (peek() != '\0') bad("text after the closing brace");
    return out;
  }

private:
  [[noreturn]] void bad(const std::string& what) {
    throw error("fleet: cannot read the sidecar '" + path_ + "': " + what + " (at byte " +
                std::to_string(i_) + ")");
  }
  char peek() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
    return i_ < s_.size() ? s_[i_] : '\0';
  }
  void expect(char c) {
    if (peek() != c) bad(std::string("expected '") + c + "'");
    ++i_;
  }
  std::string string_value() {
    expect('"');
    std::string out;
    while (i_ < s_.size() && s_[i_] != '"') {
      if (s_[i_] == '\\') bad("escapes are not supported");
      out += s_[i_++];
    }
    if (i_ >= s_.size()) bad("unterminated string");
    ++i_;
    return out;
  }
  double number() {
    peek();
    const char* b = s_.c_str() + i_;
    char* e = nullptr;
    const double v = std::strtod(b, &e);
    if (e == b) bad("expected a number");
    i_ += std::size_t(e - b);
    return v;
  }
  std::vector<double> numbers() {
    std::vector<double> out;
    expect('[');
    if (peek() == ']') {
      ++i_;
      return out;
    }
    for (;;) {
      out.push_back(number());
      if (peek() == ',') {
        ++i_;
        continue;
      }
      expect(']');
      return out;
    }
  }
  std::array<double, 3> three(const std::string& key) {
    const auto v = numbers();
    if (v.size() != 3) bad("'" + key + "' needs 3 numbers");
    return {v[0], v[1], v[2]};
  }
  std::array<std::int64_t, 3> three_int(const std::string& key) {
    const auto d = three(key);
    std::array<std::int64_t, 3> out{};
    for (int a = 0; a < 3; ++a) {
      if (d[a] != std::floor(d[a]) || std::abs(d[a]) > 9.0e15) bad("'" + key + "' needs integers");
      out[a] = static_cast<std::int64_t>(d[a]);
    }
    return out;
  }
  void member(const std::string& key, sidecar& out) {
    if (key == "dims") {
      out.dims = three_int(key);
    } else if (key == "type") {
      const std::string t = string_value();
      for (scalar_type st : {scalar_type::int8, scalar_type::uint8, scalar_type::int16,
                             scalar_type::uint16, scalar_type::int32, scalar_type::uint32,
                             scalar_type::int64, scalar_type::uint64, scalar_type::float32,
                             scalar_type::float64})
        if (t == scalar_type_name(st)) out.type = st;
      if (!out.type) bad("unsupported type '" + t + "'");
    } else if (key == "byte_order") {
      const std::string b = string_value();
      if (b != "little" && b != "big") bad("byte_order must be \"little\" or \"big\"");
      out.big_endian = b == "big";
    } else if (key == "spacing") {
      out.spacing = three(key);
    } else if (key == "origin") {
      out.origin = three(key);
    } else if (key == "extent_begin") {
      out.extent_begin = three_int(key);
    } else if (key == "offset") {
      const double o = number();
      if (o < 0 || o != std::floor(o)) bad("offset must be a non-negative integer");
      out.offset = static_cast<std::uint64_t>(o);
    } else {
      // Unknown keys are skipped, so that later versions can add some.
      if (peek() == '"') string_value();
      else if (peek() == '[') numbers();
      else number();
    }
  }

  std::string s_, path_;
  std::size_t i_ = 0;
};

/// A raw file's layout (the view without data), from the options or the sidecar, checked
/// against the file's size.
struct raw_source {
  volume_view view;
  std::uint64_t offset = 0;
  bool big_endian = false;
};

raw_source raw_layout(const std::string& path, const read_options& opt) {
  sidecar layout;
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
      fail(path, "a raw file needs its layout: --dims NX,NY,NZ and --type T (with --spacing), or "
                 "a sidecar '" + json + "'");
    std::stringstream ss;
    ss << j.rdbuf();
    layout = json_reader(ss.str(), json).parse();
    if (!layout.dims || !layout.type)
      throw error("fleet: cannot read the sidecar '" + json + "': it needs \"dims\" and \"type\"");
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
  const std::uint64_t size = fs::file_size(path, ec);
  if (ec) fail(path, ec.message());
  if (size < layout.offset || size - layout.offset != bytes)
    fail(path, "the file has " + std::to_string(size) + " bytes but " +
                   std::to_string(v.dims[0]) + "x" + std::to_string(v.dims[1]) + "x" +
                   std::to_string(v.dims[2]) + " " + scalar_type_name(v.type) + " samples" +
                   (layout.offset ? " after a " + std::to_string(layout.offset) + "-byte header" : "") +
                   " need " + std::to_string(bytes + layout.offset) +
                   (size - layout.offset < bytes ? " (truncated?)" : ""));
  return {v, layout.offset, layout.big_endian};
}

/// Reads the samples of box [b, e) of a raw file: one read per run of samples that is
/// contiguous in the file (the whole box when it spans x and y).
volume read_raw_box(const std::string& path, const raw_source& src, const std::array<std::int64_t, 3>& b,
                    const std::array<std::int64_t, 3>& e) {
  volume_view v = src.view;
  const std::size_t tsize = scalar_type_size(v.type);
  const std::array<std::int64_t, 3> d{e[0] - b[0], e[1] - b[1], e[2] - b[2]};
  const std::size_t bytes = std::size_t(d[0] * d[1] * d[2]) * tsize;
  // fleet::buffer: no zero fill of memory the reads overwrite at once.
  auto data = std::make_shared<fleet::buffer<std::byte>>();
  data->resize(bytes);
  // Unbuffered reads: a buffered stream would read a whole buffer around every short run.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail(path, std::strerror(errno));
  const bool full_x = d[0] == v.dims[0], full_xy = full_x && d[1] == v.dims[1];
  const std::int64_t run = full_xy ? d[0] * d[1] * d[2] : full_x ? d[0] * d[1] : d[0];
  std::size_t at = 0;
  bool ok = true;
  for (std::int64_t k = b[2]; ok && k < e[2]; k += full_xy ? d[2] : 1)
    for (std::int64_t j = b[1]; ok && j < e[1]; j += full_x ? d[1] : 1) {
      std::uint64_t off = src.offset + std::uint64_t(b[0] + v.dims[0] * (j + v.dims[1] * k)) * tsize;
      for (std::size_t left = std::size_t(run) * tsize; ok && left > 0;) {
        const ssize_t got = ::pread(fd, data->data() + at, left, static_cast<off_t>(off));
        if (got < 0 && errno == EINTR) continue;
        ok = got > 0;
        if (ok) {
          at += std::size_t(got);
          off += std::uint64_t(got);
          left -= std::size_t(got);
        }
      }
    }
  ::close(fd);
  if (!ok) fail(path, "reading failed");
  if (src.big_endian && tsize > 1)
    for (std::size_t n = 0; n < data->size(); n += tsize) std::reverse(&(*data)[n], &(*data)[n] + tsize);
  v.data = data->data();
  v.dims = d;
  v.increments = {0, 0, 0};
  for (int a = 0; a < 3; ++a) v.extent_begin[a] += b[a];
  v.validate();
  volume out;
  out.view = v;
  out.format = input_format::raw;
  out.owner = data;
  out.size_bytes = data->size();
  return out;
}

volume read_raw(const std::string& path, const read_options& opt) {
  const raw_source src = raw_layout(path, opt);
  return read_raw_box(path, src, {0, 0, 0}, src.view.dims);
}

// ---------------------------------------------------------------------------------------------
// OpenVDB: a sparse grid becomes the dense box of its active voxels.
template <class GridT>
volume dense_from_grid(const std::string& path, const GridT& grid) {
  using T = typename GridT::ValueType;
  const openvdb::CoordBBox box = grid.evalActiveVoxelBoundingBox();
  if (box.empty()) fail(path, "grid '" + grid.getName() + "' has no active voxels");
  if (!grid.transform().isLinear())
    fail(path, "grid '" + grid.getName() + "' has a non-linear (frustum) transform");
  // OpenVDB's own int arithmetic on the box (its dims, the midpoints where copyToDense splits it)
  // overflows for coordinates near the int32 limits; a grid that reaches past 2^30 voxels from
  // the origin is refused (fuzz/regressions/fuzz_read_vdb).
  constexpr int kReach = 1 << 30;
  for (int a = 0; a < 3; ++a)
    if (box.min()[a] <= -kReach || box.max()[a] >= kReach)
      fail(path, "grid '" + grid.getName() + "' has active voxels " + std::to_string(kReach) +
                     " or more from the origin (" + std::to_string(box.min()[a]) + " to " +
                     std::to_string(box.max()[a]) + " along axis " + std::to_string(a) + ")");
  const openvdb::Coord d = box.dim();
  // Active tiles can span far more voxels than the file holds (one root tile: 4096^3): the dense
  // copy must fit before it is made. The dims of an int32 box are at most 2^32 each.
  const std::uint64_t count = fleet::detail::saturating_mul(
      fleet::detail::saturating_mul(std::uint64_t(std::uint32_t(d.x())), std::uint64_t(std::uint32_t(d.y()))),
      std::uint64_t(std::uint32_t(d.z())));
  try {
    fleet::detail::check_memory(fleet::detail::saturating_mul(count, sizeof(T)), 0,
                         "the dense copy of grid '" + grid.getName() + "' (" + std::to_string(d.x()) + "x" +
                             std::to_string(d.y()) + "x" + std::to_string(d.z()) + " voxels)",
                         nullptr);
  } catch (const error& e) {
    fail(path, std::string(e.what()).substr(std::strlen("fleet: ")));
  }
  auto data = std::make_shared<std::vector<T>>(static_cast<std::size_t>(count));
  openvdb::tools::Dense<T, openvdb::tools::LayoutXYZ> dense(box, data->data());
  openvdb::tools::copyToDense(grid, dense);
  volume out;
  volume_view& v = out.view;
  v.data = data->data();
  v.type = scalar_type_of<T>();
  v.dims = {d.x(), d.y(), d.z()};
  // World position of voxel min + ijk is the affine map of the index: its origin is the map of the
  // box's first voxel, and each axis's direction and spacing the map's change along that axis.
  const openvdb::Vec3d o = grid.transform().indexToWorld(box.min());
  v.origin = {o.x(), o.y(), o.z()};
  for (int a = 0; a < 3; ++a) {
    openvdb::Coord c = box.min();
    c[a] += 1;
    const openvdb::Vec3d col = grid.transform().indexToWorld(c) - o;
    const double len = col.length();
    v.spacing[a] = len;
    for (int r = 0; r < 3; ++r) v.direction[3 * r + a] = len > 0 ? col[r] / len : 0.0;
  }
  out.owner = data;
  out.size_bytes = data->size() * sizeof(T);
  out.array_name = grid.getName();
  out.format = input_format::vdb;
  return out;
}

volume read_vdb(const std::string& path, const read_options& opt) {
  openvdb::initialize();
  // OpenVDB 10 trusts the lengths and counts in the file (see io/vdb_check.h): Fleet walks them
  // first, so that a corrupt file is refused instead of running for minutes through gigabytes.
  detail::check_vdb_file(path);
  try {
    openvdb::io::File file(path);
    file.open(false);  // no delayed loading: a truncated file fails here or in readGrid
    std::vector<std::string> names, usable;
    openvdb::GridPtrVecPtr meta = file.readAllGridMetadata();
    for (const auto& g : *meta) {
      names.push_back(g->getName());
      if (g->isType<openvdb::FloatGrid>() || g->isType<openvdb::DoubleGrid>())
        usable.push_back(g->getName());
    }
    std::string name = opt.array;
    if (name.empty()) {
      if (usable.empty()) {
        std::string all;
        for (const auto& g : *meta) all += (all.empty() ? "" : ", ") + g->getName() + " (" + g->type() + ")";
        fail(path, "no float or double grid (unsupported type; the file has: " +
                       (all.empty() ? "no grids" : all) + ")");
      }
      name = usable.front();
    } else if (std::find(names.begin(), names.end(), name) == names.end()) {
      std::string all;
      for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
      fail(path, "no grid named '" + name + "' (the file has: " + all + ")");
    }
    openvdb::GridBase::Ptr base = file.readGrid(name);
    file.close();
    volume out;
    if (auto f = openvdb::gridPtrCast<openvdb::FloatGrid>(base)) out = dense_from_grid(path, *f);
    else if (auto d = openvdb::gridPtrCast<openvdb::DoubleGrid>(base)) out = dense_from_grid(path, *d);
    else fail(path, "grid '" + name + "' has unsupported type " + base->type() +
                        " (Fleet reads float and double grids)");
    out.available_arrays = names;
    return out;
  } catch (const openvdb::Exception& e) {
    fail(path, std::string("OpenVDB: ") + e.what());
  } catch (const std::bad_alloc&) {
    fail(path, "OpenVDB ran out of memory reading it (corrupt?)");
  }
}

}  // namespace

const char* input_format_name(input_format f) noexcept {
  switch (f) {
    case input_format::vti: return "vti";
    case input_format::pvti: return "pvti";
    case input_format::vtk_legacy: return "vtk";
    case input_format::metaimage: return "metaimage";
    case input_format::nrrd: return "nrrd";
    case input_format::nifti: return "nifti";
    case input_format::dicom: return "dicom";
    case input_format::raw: return "raw";
    case input_format::vdb: return "vdb";
  }
  return "unknown";
}

input_format parse_input_format(std::string_view name) {
  for (input_format f : {input_format::vti, input_format::pvti, input_format::vtk_legacy,
                         input_format::metaimage,
                         input_format::nrrd, input_format::nifti, input_format::dicom,
                         input_format::raw, input_format::vdb})
    if (name == input_format_name(f)) return f;
  throw error("fleet: unknown input format '" + std::string(name) +
              "'; known: vti, pvti, vtk, metaimage, nrrd, nifti, dicom, raw, vdb");
}

input_format input_format_for_path(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return input_format::dicom;
  for (const auto& k : kSuffixes)
    if (ends_with(path, k.suffix)) return k.format;
  throw error("fleet: cannot tell the format of '" + path +
              "'; use .vti, .pvti, .vtk, .mha, .mhd, .nrrd, .nhdr, .nii, .nii.gz, .raw, .bin, .vdb or a "
              "DICOM directory (or --input-format)");
}

volume read_volume(const std::string& path, const read_options& opt) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw error("fleet: '" + path + "' does not exist");
  const input_format f = opt.format ? *opt.format : input_format_for_path(path);
  if (f != input_format::dicom && fs::is_directory(path, ec))
    fail(path, "is a directory (only a DICOM series is read from a directory)");
  if (f == input_format::dicom && !fs::is_directory(path, ec))
    fail(path, "a DICOM series is read from the directory that holds its files");
  switch (f) {
    case input_format::vti: return read_vti(path, opt);
    case input_format::pvti: return read_pvti(path, opt);
    case input_format::vtk_legacy: return read_vtk_legacy(path, opt);
    case input_format::metaimage: return read_metaimage(path, opt);
    case input_format::nrrd: return read_nrrd(path, opt);
    case input_format::nifti: return read_nifti(path, opt);
    case input_format::dicom: return read_dicom(path, opt);
    case input_format::raw: return read_raw(path, opt);
    case input_format::vdb: return read_vdb(path, opt);
  }
  fail(path, "unknown format");
}

namespace {

/// The samples [b, e) (counted from the first sample of the whole volume, @p whole_begin being
/// its structured index) of a volume that holds at least them: a view into the same memory.
volume crop(const std::string& path, volume v, const std::array<std::int64_t, 3>& whole_begin,
            const std::array<std::int64_t, 3>& b, const std::array<std::int64_t, 3>& e) {
  const auto inc = v.view.effective_increments();
  std::int64_t shift = 0;
  for (int a = 0; a < 3; ++a) {
    const std::int64_t lo = whole_begin[a] + b[a] - v.view.extent_begin[a];
    if (lo < 0 || lo + (e[a] - b[a]) > v.view.dims[a])
      fail(path, "the reader returned samples that do not cover the requested box");
    shift += lo * inc[a];
    v.view.dims[a] = e[a] - b[a];
    v.view.extent_begin[a] += lo;
  }
  v.view.increments = inc;
  v.view.data = static_cast<const std::byte*>(v.view.data) +
                shift * std::int64_t(scalar_type_size(v.view.type));
  return v;
}

/// Whole extent of a VTK reader's output, from its information pass alone.
std::array<int, 6> whole_extent(const std::string& path, vtkAlgorithm* reader) {
  capture_vtk_output capture;
  reader->UpdateInformation();
  if (capture.had_error()) fail(path, capture.first_error());
  std::array<int, 6> w{0, -1, 0, -1, 0, -1};
  vtkInformation* info = reader->GetOutputInformation(0);
  if (!info || !info->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
    fail(path, "the reader gives no extent (not an image file?)");
  info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), w.data());
  for (int a = 0; a < 3; ++a)
    if (w[2 * a + 1] < w[2 * a]) fail(path, "the file holds no samples");
  return w;
}

/// A VTK reader set up for @p path (the formats whose readers honour an update extent).
vtkSmartPointer<vtkAlgorithm> extent_reader(const std::string& path, input_format f) {
  if (f == input_format::nifti) {
    check_nifti_header(path);
    auto r = vtkSmartPointer<vtkNIFTIImageReader>::New();
    r->SetFileName(path.c_str());
    return r;
  }
  if (f == input_format::vti) {
    auto r = vtkSmartPointer<vtkXMLImageDataReader>::New();
    r->SetFileName(path.c_str());
    return r;
  }
  auto r = vtkSmartPointer<vtkXMLPImageDataReader>::New();
  r->SetFileName(path.c_str());
  return r;
}

bool reads_boxes(input_format f) {
  return f == input_format::raw || f == input_format::vti || f == input_format::pvti ||
         (f == input_format::nifti);
}

input_format format_of(const std::string& path, const read_options& opt) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw error("fleet: '" + path + "' does not exist");
  return opt.format ? *opt.format : input_format_for_path(path);
}

}  // namespace

volume_info probe_volume(const std::string& path, const read_options& opt) {
  volume_info info;
  info.format = format_of(path, opt);
  info.partial_reads = reads_boxes(info.format) &&
                       !(info.format == input_format::nifti && ends_with(path, ".gz"));
  if (info.format == input_format::raw) {
    const raw_source src = raw_layout(path, opt);
    info.dims = src.view.dims;
    info.extent_begin = src.view.extent_begin;
  } else if (reads_boxes(info.format)) {
    const auto w = whole_extent(path, extent_reader(path, info.format));
    for (int a = 0; a < 3; ++a) {
      info.dims[a] = std::int64_t(w[2 * a + 1]) - w[2 * a] + 1;
      info.extent_begin[a] = w[2 * a];
    }
  } else {
    const volume v = read_volume(path, opt);
    info.dims = v.view.dims;
    info.extent_begin = v.view.extent_begin;
  }
  return info;
}

volume read_volume_box(const std::string& path, const read_options& opt,
                       const std::array<std::int64_t, 3>& begin,
                       const std::array<std::int64_t, 3>& end) {
  const volume_info info = probe_volume(path, opt);
  for (int a = 0; a < 3; ++a)
    if (begin[a] < 0 || end[a] > info.dims[a] || begin[a] >= end[a])
      fail(path, "the box [" + std::to_string(begin[a]) + ", " + std::to_string(end[a]) +
                     ") on axis " + std::to_string(a) + " is outside its " +
                     std::to_string(info.dims[a]) + " samples");
  if (info.format == input_format::raw)
    return read_raw_box(path, raw_layout(path, opt), begin, end);
  if (!reads_boxes(info.format)) {
    volume whole = read_volume(path, opt);
    whole.notes.push_back("read whole: this format has no partial reads");
    return crop(path, std::move(whole), info.extent_begin, begin, end);
  }
  vtkSmartPointer<vtkAlgorithm> r = extent_reader(path, info.format);
  whole_extent(path, r);
  if (info.format == input_format::nifti && info.partial_reads) {
    // vtkNIFTIImageReader reads a file from its start up to the last slice asked for; an
    // uncompressed file with positive qfac (VTK flips the slices otherwise) and a plain scalar
    // type is read by Fleet itself, a run of samples at a time, then placed as VTK places it.
    auto* nr = vtkNIFTIImageReader::SafeDownCast(r);
    vtkNIFTIImageHeader* h = nr->GetNIFTIHeader();
    static const std::pair<int, scalar_type> kTypes[] = {
        {2, scalar_type::uint8},    {4, scalar_type::int16},    {8, scalar_type::int32},
        {16, scalar_type::float32}, {64, scalar_type::float64}, {256, scalar_type::int8},
        {512, scalar_type::uint16}, {768, scalar_type::uint32}, {1024, scalar_type::int64},
        {1280, scalar_type::uint64}};
    std::optional<scalar_type> type;
    for (const auto& [code, t] : kTypes)
      if (h && h->GetDataType() == code) type = t;
    bool plain = h && type && nr->GetQFac() > 0;
    for (int d = 4; plain && d <= 7 && d <= h->GetDim(0); ++d) plain = h->GetDim(d) <= 1;
    if (plain) {
      raw_source src;
      src.offset = std::uint64_t(h->GetVoxOffset());
      src.big_endian = nr->GetSwapBytes() != 0;  // "swap" relative to this little-endian machine
      src.view.type = *type;
      src.view.dims = info.dims;
      src.view.extent_begin = info.extent_begin;
      vtkInformation* oi = r->GetOutputInformation(0);
      double sp[3] = {1, 1, 1}, org[3] = {0, 0, 0};
      if (oi->Has(vtkDataObject::SPACING())) oi->Get(vtkDataObject::SPACING(), sp);
      if (oi->Has(vtkDataObject::ORIGIN())) oi->Get(vtkDataObject::ORIGIN(), org);
      src.view.spacing = {sp[0], sp[1], sp[2]};
      src.view.origin = {org[0], org[1], org[2]};
      volume out = read_raw_box(path, src, begin, end);
      out.format = input_format::nifti;
      place_nifti(out, nr);
      return out;
    }
  }
  int ext[6];
  for (int a = 0; a < 3; ++a) {
    ext[2 * a] = static_cast<int>(info.extent_begin[a] + begin[a]);
    ext[2 * a + 1] = static_cast<int>(info.extent_begin[a] + end[a] - 1);
  }
  {
    capture_vtk_output capture;
    r->UpdateExtent(ext);
    if (capture.had_error()) fail(path, capture.first_error());
  }
  auto* image = vtkImageData::SafeDownCast(r->GetOutputDataObject(0));
  volume out = volume_from_image(path, image, opt, info.format);
  if (info.format == input_format::nifti) place_nifti(out, vtkNIFTIImageReader::SafeDownCast(r));
  return crop(path, std::move(out), info.extent_begin, begin, end);
}

}  // namespace fleet::io
