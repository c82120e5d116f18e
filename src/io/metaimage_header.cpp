#include "io/metaimage_header.h"

#include <algorithm>
#include <limits>
#include <optional>
#include <vector>

#include "io/header_text.h"
#include "io/reader_common.h"

namespace fleet::io::detail {
namespace {

/// What a field's value must be. Counts in NDims are checked once NDims is known.
enum class value_kind {
  text,          // anything (Comment, Name, ...)
  word,          // one word
  boolean,       // True or False
  integer,       // one integer
  count,         // one integer >= 0
  number,        // one finite number
  numbers4,      // four finite numbers (Color)
  per_axis,      // NDims finite numbers
  per_axis_sq,   // NDims x NDims finite numbers
  dims,          // NDims integers >= 1
  orientation,   // AnatomicalOrientation: one word of R, L, A, P, S, I or ?
  ndims,
  element_type,
  channels,
  header_size,
  data_file,
};

struct field_spec {
  const char* key;
  /// Synonyms share a name here (Offset, Position and Origin are one field).
  const char* field;
  value_kind kind;
};

// MetaIO's fields of an image (MetaObject's and MetaImage's).
constexpr field_spec kFields[] = {
    {"Comment", "Comment", value_kind::text},
    {"ObjectType", "ObjectType", value_kind::word},
    {"ObjectSubType", "ObjectSubType", value_kind::text},
    {"TransformType", "TransformType", value_kind::text},
    {"NDims", "NDims", value_kind::ndims},
    {"Name", "Name", value_kind::text},
    {"ID", "ID", value_kind::integer},
    {"ParentID", "ParentID", value_kind::integer},
    {"AcquisitionDate", "AcquisitionDate", value_kind::text},
    {"FormTypeName", "FormTypeName", value_kind::text},
    {"Color", "Color", value_kind::numbers4},
    {"CompressedData", "CompressedData", value_kind::boolean},
    {"CompressedDataSize", "CompressedDataSize", value_kind::count},
    {"BinaryData", "BinaryData", value_kind::boolean},
    {"BinaryDataByteOrderMSB", "ByteOrderMSB", value_kind::boolean},
    {"ElementByteOrderMSB", "ByteOrderMSB", value_kind::boolean},
    {"Offset", "Offset", value_kind::per_axis},
    {"Position", "Offset", value_kind::per_axis},
    {"Origin", "Offset", value_kind::per_axis},
    {"TransformMatrix", "TransformMatrix", value_kind::per_axis_sq},
    {"Rotation", "TransformMatrix", value_kind::per_axis_sq},
    {"Orientation", "TransformMatrix", value_kind::per_axis_sq},
    {"CenterOfRotation", "CenterOfRotation", value_kind::per_axis},
    {"AnatomicalOrientation", "AnatomicalOrientation", value_kind::orientation},
    {"DistanceUnits", "DistanceUnits", value_kind::word},
    {"ElementSpacing", "ElementSpacing", value_kind::per_axis},
    {"ElementSize", "ElementSize", value_kind::per_axis},
    {"DimSize", "DimSize", value_kind::dims},
    {"HeaderSize", "HeaderSize", value_kind::header_size},
    {"Modality", "Modality", value_kind::word},
    {"SequenceID", "SequenceID", value_kind::text},
    {"ElementMin", "ElementMin", value_kind::number},
    {"ElementMax", "ElementMax", value_kind::number},
    {"ElementNumberOfChannels", "ElementNumberOfChannels", value_kind::channels},
    {"ElementType", "ElementType", value_kind::element_type},
    {"ElementDataFile", "ElementDataFile", value_kind::data_file},
};

// MetaIO's element types that are numbers, with Fleet's type of the same size (MetaIO's own
// sizes: MET_LONG and MET_ULONG are 4 bytes).
constexpr std::pair<const char*, scalar_type> kTypes[] = {
    {"MET_CHAR", scalar_type::int8},         {"MET_UCHAR", scalar_type::uint8},
    {"MET_SHORT", scalar_type::int16},       {"MET_USHORT", scalar_type::uint16},
    {"MET_INT", scalar_type::int32},         {"MET_UINT", scalar_type::uint32},
    {"MET_LONG", scalar_type::int32},        {"MET_ULONG", scalar_type::uint32},
    {"MET_LONG_LONG", scalar_type::int64},   {"MET_ULONG_LONG", scalar_type::uint64},
    {"MET_FLOAT", scalar_type::float32},     {"MET_DOUBLE", scalar_type::float64}};

struct entry {
  const field_spec* spec;
  std::string_view value;
  std::size_t line;
};

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

}  // namespace

metaimage_header parse_metaimage_header(std::string_view text, const std::string& path) {
  auto bad = [&](const std::string& what) { fail(path, "corrupt MetaImage header: " + what); };
  std::vector<entry> entries;
  metaimage_header h;
  bool ended = false;
  std::size_t at = 0;
  for (std::size_t line_no = 1; !ended && at < text.size(); ++line_no) {
    const std::size_t nl = text.find('\n', at);
    const std::size_t end = nl == std::string_view::npos ? text.size() : nl;
    const std::string_view line = text.substr(at, end - at);
    const std::string where = "line " + std::to_string(line_no);
    at = nl == std::string_view::npos ? text.size() : nl + 1;
    for (std::size_t i = 0; i < line.size(); ++i)
      if (!header_byte(static_cast<unsigned char>(line[i])) &&
          !(line[i] == '\r' && i + 1 == line.size()))
        bad(where + ": byte " + std::to_string(i + 1) + " is not text");
    if (trim(line).empty()) continue;
    const std::size_t eq = line.find('=');
    if (eq == std::string_view::npos) bad(where + " " + quoted(line) + " is not 'Key = Value'");
    const std::string_view key = trim(line.substr(0, eq)), value = trim(line.substr(eq + 1));
    if (key.empty() || key.size() > 256 || key.find_first_of(" \t") != std::string_view::npos)
      bad(where + " " + quoted(line) + " is not 'Key = Value'");
    const field_spec* spec = nullptr;
    for (const field_spec& f : kFields)
      if (key == f.key) spec = &f;
    if (!spec) continue;  // MetaIO skips keys it does not know; so does Fleet
    for (const entry& e : entries)
      if (std::string_view(e.spec->field) == spec->field)
        bad(where + ": " + std::string(key) + " repeats " + e.spec->key + " (line " +
            std::to_string(e.line) + ")");
    entries.push_back({spec, value, line_no});
    if (spec->kind == value_kind::data_file) {
      ended = true;
      h.header_bytes = at;
    }
  }
  if (!ended)
    bad(text.size() >= kMetaImageHeaderLimit
            ? "no ElementDataFile line within " + std::to_string(kMetaImageHeaderLimit) + " bytes"
            : "no ElementDataFile line (it ends the header)");

  auto find = [&](const char* field) -> const entry* {
    for (const entry& e : entries)
      if (std::string_view(e.spec->field) == field) return &e;
    return nullptr;
  };
  auto say = [](const entry& e) {
    return "line " + std::to_string(e.line) + ": " + e.spec->key + " " + quoted(e.value);
  };
  const entry* nd = find("NDims");
  if (!nd) bad("no NDims");
  {
    const auto n = to_integer<int>(nd->value);
    if (!n || *n < 1 || *n > 3) bad(say(*nd) + " is not 1, 2 or 3");
    h.ndims = *n;
  }
  const int n = h.ndims;
  // Each value in its kind; the ones Fleet uses are kept.
  std::optional<std::array<double, 3>> spacing, size;
  for (const entry& e : entries) {
    const auto w = words(e.value);
    auto numbers = [&](std::size_t count) {
      std::vector<double> x;
      if (w.size() != count)
        bad(say(e) + ": " + std::to_string(count) + " numbers expected, " +
            std::to_string(w.size()) + " given");
      for (const auto word : w) {
        const auto v = to_finite(word);
        if (!v) bad(say(e) + ": " + quoted(word) + " is not a finite number");
        x.push_back(*v);
      }
      return x;
    };
    auto one_word = [&] {
      if (w.size() != 1) bad(say(e) + " is not one word");
      return w[0];
    };
    auto boolean = [&] {
      const auto v = one_word();
      if (iequals(v, "true")) return true;
      if (iequals(v, "false")) return false;
      bad(say(e) + " is not True or False");
      return false;
    };
    const std::string_view field = e.spec->field;
    switch (e.spec->kind) {
      case value_kind::text: break;
      case value_kind::word: {
        const auto v = one_word();
        if (field == "ObjectType" && v != "Image")
          bad(say(e) + ": Fleet reads MetaImage files of ObjectType Image");
        break;
      }
      case value_kind::boolean: {
        const bool v = boolean();
        if (field == "CompressedData") h.compressed = v;
        if (field == "BinaryData") h.binary = v;
        if (field == "ByteOrderMSB") h.big_endian = v;
        break;
      }
      case value_kind::integer:
        if (!to_integer<std::int64_t>(one_word())) bad(say(e) + " is not an integer");
        break;
      case value_kind::count: {
        const auto v = to_integer<std::uint64_t>(one_word());
        if (!v) bad(say(e) + " is not a byte count");
        h.compressed_size = *v;
        break;
      }
      case value_kind::number: numbers(1); break;
      case value_kind::numbers4: numbers(4); break;
      case value_kind::per_axis: {
        const auto x = numbers(std::size_t(n));
        std::array<double, 3> a{};
        for (int i = 0; i < n; ++i) a[i] = x[i];
        if (field == "Offset")
          for (int i = 0; i < n; ++i) h.origin[i] = x[i];
        if (field == "ElementSpacing") spacing = a;
        if (field == "ElementSize") size = a;
        break;
      }
      case value_kind::per_axis_sq: {
        const auto x = numbers(std::size_t(n * n));
        for (int r = 0; r < n; ++r)
          for (int c = 0; c < n; ++c)
            h.rotated = h.rotated || x[std::size_t(r * n + c)] != (r == c ? 1.0 : 0.0);
        break;
      }
      case value_kind::dims: {
        if (w.size() != std::size_t(n))
          bad(say(e) + ": " + std::to_string(n) + " sizes expected (NDims), " +
              std::to_string(w.size()) + " given");
        for (int i = 0; i < n; ++i) {
          const auto v = to_integer<std::int64_t>(w[std::size_t(i)]);
          if (!v || *v < 1) bad(say(e) + ": " + quoted(w[std::size_t(i)]) + " is not a size >= 1");
          h.dims[i] = *v;
        }
        break;
      }
      case value_kind::orientation: {
        const auto v = one_word();
        if (v.size() > 3 || v.find_first_not_of("RLAPSI?") != std::string_view::npos)
          bad(say(e) + " is not an orientation (such as RAI, or ?\?\? when unknown)");
        break;
      }
      case value_kind::ndims: break;
      case value_kind::element_type: break;
      case value_kind::channels: {
        const auto v = to_integer<int>(one_word());
        if (!v || *v < 1) bad(say(e) + " is not a channel count >= 1");
        h.channels = *v;
        break;
      }
      case value_kind::header_size: {
        const auto v = to_integer<std::int64_t>(one_word());
        if (!v || *v < -1) bad(say(e) + " is not a byte count (or -1)");
        h.header_size = *v;
        break;
      }
      case value_kind::data_file: {
        // A list ("LIST") or a pattern ("name%03d.raw min max step") names many files: Fleet
        // reads LOCAL data or one file.
        if (w.empty()) bad(say(e) + ": no file named");
        if (w.size() > 1 || w[0] == "LIST" || w[0].find('%') != std::string_view::npos)
          bad(say(e) + " is not LOCAL or one file name (file lists and patterns are not read)");
        h.local = iequals(w[0], "LOCAL");
        h.data_file = std::string(w[0]);
        break;
      }
    }
  }
  const entry* type = find("ElementType");
  if (!type) bad("no ElementType");
  {
    bool known = false;
    for (const auto& [name, t] : kTypes)
      if (type->value == name) {
        h.type = t;
        known = true;
      }
    if (!known) bad(say(*type) + " is not a number type (MET_CHAR ... MET_DOUBLE)");
  }
  if (!find("DimSize")) bad("no DimSize");
  // MetaIO takes the spacing from ElementSize when ElementSpacing is not given.
  if (spacing || size)
    for (int i = 0; i < n; ++i) {
      h.spacing[i] = spacing ? (*spacing)[i] : (*size)[i];
      if (h.spacing[i] == 0) bad("the spacing along axis " + std::to_string(i) + " is 0");
    }
  if (h.local && h.header_size != 0)
    bad("HeaderSize with LOCAL data (the samples follow the header)");
  if (h.compressed && h.header_size < 0) bad("HeaderSize -1 with compressed data");
  if (h.compressed && !h.binary) bad("CompressedData with text samples (BinaryData False)");
  return h;
}

}  // namespace fleet::io::detail
