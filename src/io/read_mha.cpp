// MetaImage, .mha and .mhd (vtkMetaImageReader, on VTK's MetaIO). Fuzzed by fuzz/fuzz_read_mha.
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkMetaImageReader.h>
#include <vtkNew.h>
#include <vtkPointData.h>

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/memory_limit.h"
#include "io/reader_table.h"
#include "io/vtk_image_volume.h"

namespace fleet::io::detail {
namespace {

namespace fs = std::filesystem;
using fleet::detail::saturating_mul;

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
    fail(path, std::string("truncated: the ") + (compressed ? "compressed " : "") +
                   "samples need " + std::to_string(expected) + " bytes, the file has " +
                   std::to_string(have));
  return rotated;
}

/// MetaIO inflates compressed LOCAL data in a loop that a corrupt stream can keep from ending
/// (found by fuzz/fuzz_read_mha): the stream, @p compressed_size bytes from byte @p header, is
/// inflated here first, bounded, and must give exactly the image's @p expected bytes.
void check_metaimage_stream(const std::string& path, std::uint64_t header,
                            std::uint64_t compressed_size, std::uint64_t expected) {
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
    if (eq > 64)
      fail(path, "corrupt MetaImage header: a field name of " + std::to_string(eq) + " bytes");

    std::istringstream key_in(line.substr(0, eq)), value_in(line.substr(eq + 1));
    std::string key, value;
    key_in >> key;
    value_in >> value;
    // MetaIO takes any value starting with T (or t) as true.
    if (key == "CompressedData")
      compressed = !value.empty() && (value[0] == 'T' || value[0] == 't');
    if (key == "CompressedDataSize") compressed_size = std::strtoull(value.c_str(), nullptr, 10);
    if (key == "ElementNumberOfChannels")
      channels = std::max<std::uint64_t>(1, std::strtoull(value.c_str(), nullptr, 10));
    if (key == "ElementType") {
      static const std::pair<const char*, std::uint64_t> kTypes[] = {
          {"MET_DOUBLE", 8}, {"MET_LONG_LONG", 8}, {"MET_ULONG_LONG", 8}, {"MET_LONG", 8},
          {"MET_ULONG", 8},  {"MET_FLOAT", 4},     {"MET_INT", 4},        {"MET_UINT", 4},
          {"MET_SHORT", 2},  {"MET_USHORT", 2}};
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
        samples = saturating_mul(samples, d >= 1 && d < 1e18 ? std::uint64_t(d) : ~0ull);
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
  const std::uint64_t expected = saturating_mul(saturating_mul(samples, channels), type_bytes);
  if (compressed && local && expected < (std::uint64_t(1) << 32))
    check_metaimage_stream(path, header, compressed_size, expected);
  check_claimed_bytes(path, "corrupt MetaImage header: ", expected,
                      "the image its header describes");
}

volume read_metaimage(const std::string& path, const read_options& opt) {
  vtkNew<vtkMetaImageReader> r;
  check_can_read(r.Get(), path, "MetaImage (.mha/.mhd)");
  check_metaimage_header(path);
  volume out = read_image(r.Get(), path, opt, input_format::metaimage);
  vtkDataArray* a = r->GetOutput()->GetPointData()->GetArray(out.array_name.c_str());
  if (check_metaimage_size(
          path,
          a ? std::uint64_t(a->GetNumberOfValues()) * std::uint64_t(a->GetDataTypeSize()) : 0))
    out.notes.push_back(
        "the MetaImage TransformMatrix is not applied (vtkMetaImageReader 9.1 drops "
        "it): the volume is placed axis-aligned");
  return out;
}

}  // namespace

extern const format_reader metaimage_reader{input_format::metaimage, "metaimage", {".mha", ".mhd"},
                                            read_metaimage,          nullptr,     nullptr};

}  // namespace fleet::io::detail
