// NRRD, .nrrd and .nhdr (vtkNrrdReader). Fuzzed by fuzz/fuzz_read_nrrd.
#include <vtkNew.h>
#include <vtkNrrdReader.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "io/path_suffix.h"
#include "io/reader_table.h"
#include "io/vtk_image_volume.h"

namespace fleet::io::detail {
namespace {

/// vtkNrrdReader 9.1 loops forever or crashes on corrupt headers (found by fuzz/fuzz_read_nrrd:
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
  const bool detached = ends_with_ci(path, ".nhdr");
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
    if (colon + 1 >= line.size() || line[colon + 1] != ' ')
      bad("line '" + line + "' is not 'key: value'");
    const std::string key = line.substr(0, colon), value = line.substr(colon + 2);
    const auto w = words(value);
    if (key == "dimension") {
      if (w.size() != 1 || !integer(w[0], dimension) || dimension < 1 || dimension > 16)
        bad("dimension '" + value + "'");
    } else if (key == "sizes") {
      has_sizes = true;
      if (dimension < 0 || static_cast<long long>(w.size()) != dimension)
        bad("sizes '" + value + "'");
      for (const auto& x : w) {
        long long v = 0;
        if (!integer(x, v) || v < 1) bad("sizes '" + value + "'");
      }
    } else if (key == "spacings") {
      if (dimension < 0 || static_cast<long long>(w.size()) != dimension)
        bad("spacings '" + value + "'");
      for (const auto& x : w) {
        if (x == "nan" || x == "NaN") continue;
        char* e = nullptr;
        const double d = std::strtod(x.c_str(), &e);
        if (!e || *e || !std::isfinite(d)) bad("spacings '" + value + "'");
      }
    } else if (key == "type") {
      has_type = true;
      static const char* kTypes[] = {"signed char",
                                     "int8",
                                     "int8_t",
                                     "uchar",
                                     "unsigned char",
                                     "uint8",
                                     "uint8_t",
                                     "short",
                                     "short int",
                                     "signed short",
                                     "signed short int",
                                     "int16",
                                     "int16_t",
                                     "ushort",
                                     "unsigned short",
                                     "unsigned short int",
                                     "uint16",
                                     "uint16_t",
                                     "int",
                                     "signed int",
                                     "int32",
                                     "int32_t",
                                     "uint",
                                     "unsigned int",
                                     "uint32",
                                     "uint32_t",
                                     "longlong",
                                     "long long",
                                     "long long int",
                                     "signed long long",
                                     "signed long long int",
                                     "int64",
                                     "int64_t",
                                     "ulonglong",
                                     "unsigned long long",
                                     "unsigned long long int",
                                     "uint64",
                                     "uint64_t",
                                     "float",
                                     "double"};
      bool known = false;
      for (const char* t : kTypes) known |= value == t;
      if (!known) bad("type '" + value + "'");
    } else if (key == "encoding") {
      has_encoding = true;
      static const char* kEnc[] = {"raw", "txt",  "text", "ascii", "hex",
                                   "gz",  "gzip", "bz2",  "bzip2"};
      bool known = false;
      for (const char* t : kEnc) known |= value == t;
      if (!known) bad("encoding '" + value + "'");
    }
  }
  if (dimension < 0) bad("no dimension");
  if (!has_sizes || !has_type || !has_encoding)
    bad(std::string("no ") +
        (!has_sizes  ? "sizes"
         : !has_type ? "type"
                     : "encoding") +
        " field (NRRD requires dimension, sizes, type and encoding)");
}

/// vtkNrrdReader reads an attached raw NRRD cut short without a word: the header ends at the
/// first empty line, and the samples follow it.
void check_nrrd_complete(const std::string& path, std::uint64_t bytes) {
  const std::string head = file_head(path, 1 << 16);
  const auto end = head.find("\n\n");
  if (end == std::string::npos) return;
  const std::string header = head.substr(0, end);
  if (header.find("\ndata file:") != std::string::npos ||
      header.find("\ndatafile:") != std::string::npos ||
      header.find("encoding: raw") == std::string::npos)
    return;
  check_samples_fit(path, end + 2, bytes);
}

volume read_nrrd(const std::string& path, const read_options& opt) {
  check_nrrd_header(path);
  vtkNew<vtkNrrdReader> r;
  check_can_read(r.Get(), path, "NRRD");
  volume out = read_image(r.Get(), path, opt, input_format::nrrd);
  check_nrrd_complete(path, array_bytes(out));
  return out;
}

}  // namespace

extern const format_reader nrrd_reader{input_format::nrrd, "nrrd",  {".nrrd", ".nhdr"},
                                       read_nrrd,          nullptr, nullptr};

}  // namespace fleet::io::detail
