// Legacy VTK files holding STRUCTURED_POINTS (vtkDataSetReader). Fuzzed by fuzz/fuzz_read_vtk.
#include <vtkDataSetReader.h>
#include <vtkImageData.h>
#include <vtkNew.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/memory_limit.h"
#include "io/reader_table.h"
#include "io/vtk_image_volume.h"

namespace fleet::io::detail {
namespace {

namespace fs = std::filesystem;

/// vtkStructuredPointsReader (VTK 9.1) crashes on a FIELD block at the dataset level that it
/// cannot read whole (a name, an array count, then each array's header and values): its
/// field-data reader returns null, and the caller uses it. So the dataset-level keywords of a
/// STRUCTURED_POINTS file are walked as that reader walks them (tokens compared by their
/// lowercase prefix), up to POINT_DATA or CELL_DATA, and a FIELD block is checked array by
/// array: each header `name components tuples type` of a numeric type, followed by that many
/// numbers. Such arrays are checked in ASCII files only, and within the first 4096 tokens; a
/// binary file's or a larger block is refused rather than handed to the reader unchecked.
/// Keywords this walk does not know are left to VTK, which reports them.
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
    // VTK reads a token into a char buffer and compares it as a C string: up to its first NUL.
    t.resize(std::strlen(t.c_str()));
    tokens.push_back(t);
  }
  auto lower = [](std::string v) {
    for (char& ch : v) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return v;
  };
  auto starts = [](const std::string& v, const char* prefix) { return v.rfind(prefix, 0) == 0; };
  auto count = [](const std::string& v, std::uint64_t& n) {
    if (v.empty() || v.size() > 12 || v.find_first_not_of("0123456789") != std::string::npos)
      return false;
    n = std::stoull(v);
    return true;
  };
  auto number = [](const std::string& v) {
    char* end = nullptr;
    std::strtod(v.c_str(), &end);
    return !v.empty() && end == v.c_str() + v.size();
  };
  auto corrupt = [&](const std::string& what) { fail(path, "corrupt legacy VTK file: " + what); };
  // An attribute array (SCALARS, VECTORS, NORMALS, TENSORS, TEXTURE_COORDINATES, keywords by
  // their prefix) of a type that is not numeric (VTK takes "string..." as strings, by prefix too)
  // is refused before VTK reads it: it reads each string of a binary file by a length the file
  // gives, which ran a 1.5 KB file out of 4 GB (fuzz/regressions/fuzz_read_vtk/vtk-string-...).
  {
    static const char* const kNumeric[] = {
        "bit",          "unsigned_char", "char",  "signed_char", "unsigned_short",
        "short",        "unsigned_int",  "int",   "unsigned_long", "long",
        "vtktypeint64", "vtktypeuint64", "float", "double",      "vtkidtype"};
    static const std::pair<const char*, std::size_t> kAttributes[] = {
        {"scalars", 2}, {"vectors", 2}, {"normals", 2}, {"tensors", 2},
        {"texture_coordinates", 3}};
    // VTK allocates an attribute array (tuples from POINT_DATA or CELL_DATA, times its
    // components) before reading its values: a SCALARS component count of 11111111111111112 (an
    // int overflow in VTK's atoi) made it allocate 65 GB and take 20 s to give up on a 157-byte
    // file (fuzz/regressions/fuzz_read_vtk/vtk-scalars-component-count-past-int-range-...).
    // Every value takes at least a byte of the file, so an array of more values than the file
    // has bytes is refused.
    std::error_code ec;
    const std::uint64_t file_bytes = fs::file_size(path, ec);
    std::uint64_t tuples = 0;
    bool in_attributes = false;
    for (std::size_t k = 0; k < tokens.size(); ++k) {
      const std::string w = lower(tokens[k]);
      if (starts(w, "point_data") || starts(w, "cell_data")) {
        in_attributes = true;
        std::uint64_t n = 0;
        // A count VTK cannot read as one is its to report; one past 12 digits is huge.
        tuples = k + 1 < tokens.size() && count(tokens[k + 1], n) ? n : UINT64_MAX;
      }
      if (!in_attributes) continue;
      for (const auto& [keyword, type_at] : kAttributes) {
        if (!starts(w, keyword) || k + type_at >= tokens.size()) continue;
        const std::string type = lower(tokens[k + type_at]);
        bool numeric = false;
        for (const char* n : kNumeric) numeric = numeric || starts(type, n);
        if (!numeric)
          corrupt("an attribute array of type '" + tokens[k + type_at] +
                  "' (Fleet reads numeric arrays only)");
        std::uint64_t components = 1;
        if (starts(keyword, "vectors") || starts(keyword, "normals")) components = 3;
        if (starts(keyword, "tensors")) components = 9;
        if (starts(keyword, "texture_coordinates") && !count(tokens[k + 2], components))
          components = UINT64_MAX;
        if (starts(keyword, "scalars") && k + 3 < tokens.size() &&
            !starts(lower(tokens[k + 3]), "lookup_table")) {
          // VTK reads the optional component count with atoi: any digits (overflowing an int).
          const std::string& c = tokens[k + 3];
          if (!count(c, components))
            components = !c.empty() && std::isdigit(static_cast<unsigned char>(c[0]))
                             ? UINT64_MAX
                             : 1;
        }
        if (!ec && fleet::detail::saturating_mul(tuples, components) > file_bytes)
          corrupt("an attribute array of " +
                  (tuples == UINT64_MAX ? std::string("an unreadable count of")
                                        : std::to_string(tuples)) +
                  " tuples of " +
                  (components == UINT64_MAX ? std::string("an out-of-range count of")
                                            : std::to_string(components)) +
                  " components, more values than the file (" + std::to_string(file_bytes) +
                  " bytes) can hold");
      }
    }
  }
  // Keywords by their prefix, as VTK compares them ("DATASETSET" is DATASET to VTK).
  const bool binary = !tokens.empty() && starts(lower(tokens[0]), "binary");
  std::size_t i = 0;
  while (i < tokens.size() && !starts(lower(tokens[i]), "dataset")) ++i;
  if (i + 1 >= tokens.size() || !starts(lower(tokens[i + 1]), "structured_points")) return;
  // VTK reads a number with operator>>, which stops where the number does: "0field" is 0, then
  // the keyword "field". So a value is taken from the front of its token, and what is left of
  // the token is read next. Returns false where no number starts the token (VTK reports that).
  auto take_number = [&](std::size_t& at) {
    if (at >= tokens.size()) return false;
    const char* b = tokens[at].c_str();
    char* end = nullptr;
    std::strtod(b, &end);
    if (end == b) return false;
    if (*end == '\0')
      ++at;
    else
      tokens[at] = end;
    return true;
  };
  for (i += 2; i < tokens.size();) {
    const std::string k = lower(tokens[i]);
    if (starts(k, "dimensions") || starts(k, "spacing") || starts(k, "aspect_ratio") ||
        starts(k, "origin")) {
      ++i;
      for (int n = 0; n < 3; ++n)
        if (!take_number(i)) return;  // VTK reports a keyword without its three numbers
      continue;
    }
    if (!starts(k, "field")) return;  // POINT_DATA, CELL_DATA, or a keyword VTK itself reports
    std::uint64_t arrays = 0;
    // The count must be a whole token: a count VTK reads from the front of "2abc" is refused
    // rather than followed.
    if (i + 2 >= tokens.size() || !count(tokens[i + 2], arrays))
      corrupt("a FIELD block without a name and an array count");
    i += 3;
    if (arrays > 0 && binary)
      fail(path, "a legacy VTK file with arrays in a dataset-level FIELD block is read only in "
                 "ASCII (this one is BINARY)");
    for (std::uint64_t a = 0; a < arrays; ++a) {
      if (i < tokens.size() && lower(tokens[i]) == "null_array") {
        ++i;
        continue;
      }
      std::uint64_t components = 0, tuples = 0;
      static const char* const kTypes[] = {"unsigned_char", "char", "signed_char",
                                           "unsigned_short", "short", "unsigned_int", "int",
                                           "unsigned_long", "long", "vtktypeint64",
                                           "vtktypeuint64", "float", "double", "vtkidtype"};
      const bool typed =
          i + 3 < tokens.size() &&
          std::find(std::begin(kTypes), std::end(kTypes), lower(tokens[i + 3])) != std::end(kTypes);
      if (!(i + 3 < tokens.size() && count(tokens[i + 1], components) && components > 0 &&
            count(tokens[i + 2], tuples) && typed))
        corrupt("a FIELD array without a name, a component count, a tuple count and a numeric "
                "type");
      i += 4;
      const std::uint64_t values = components * tuples;
      if (components > (1u << 20) || tuples > (std::uint64_t(1) << 40) ||
          values > tokens.size() - i)
        fail(path, "a dataset-level FIELD array of " + std::to_string(components) + " x " +
                       std::to_string(tuples) + " values that the file does not hold, or too " +
                       "large for Fleet to check before VTK reads it");
      for (std::uint64_t v = 0; v < values; ++v)
        if (!number(tokens[i + v])) corrupt("a FIELD array value that is not a number");
      i += values;
      if (i < tokens.size() && lower(tokens[i]) == "metadata") return;  // left to VTK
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
  check_samples_fit(path, start + 1, bytes);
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

}  // namespace

// Named in reader_table.cpp.
extern const format_reader vtk_legacy_reader{input_format::vtk_legacy, nullptr, {nullptr, nullptr},
                                             read_vtk_legacy,          nullptr, nullptr};

}  // namespace fleet::io::detail
