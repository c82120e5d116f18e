#include "io/nrrd_header.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "io/header_text.h"
#include "io/reader_common.h"

namespace fleet::io::detail {
namespace {

/// What a field's description must be.
enum class value_kind {
  text,          // anything
  number,        // one number
  integer,       // one integer
  per_axis_words,
  per_axis_numbers,  // "dimension" numbers, nan allowed
  per_axis_quoted,   // "dimension" quoted strings
  space_quoted,      // "space dimension" quoted strings
  space_vectors,     // "space dimension" vectors
  dimension, type, encoding, endian, sizes, spacings, space, space_dimension, space_origin,
  space_directions, data_file, line_skip, byte_skip,
};

struct field_spec {
  const char* name;
  /// Synonyms share a name here ("byte skip" and "byteskip").
  const char* field;
  value_kind kind;
};

// The fields NRRD defines (up to NRRD0005), with the spellings NRRD's library accepts.
constexpr field_spec kFields[] = {
    {"dimension", "dimension", value_kind::dimension},
    {"type", "type", value_kind::type},
    {"encoding", "encoding", value_kind::encoding},
    {"endian", "endian", value_kind::endian},
    {"sizes", "sizes", value_kind::sizes},
    {"spacings", "spacings", value_kind::spacings},
    {"thicknesses", "thicknesses", value_kind::per_axis_numbers},
    {"axis mins", "axis mins", value_kind::per_axis_numbers},
    {"axismins", "axis mins", value_kind::per_axis_numbers},
    {"axis maxs", "axis maxs", value_kind::per_axis_numbers},
    {"axismaxs", "axis maxs", value_kind::per_axis_numbers},
    {"centers", "centers", value_kind::per_axis_words},
    {"centerings", "centers", value_kind::per_axis_words},
    {"kinds", "kinds", value_kind::per_axis_words},
    {"labels", "labels", value_kind::per_axis_quoted},
    {"units", "units", value_kind::per_axis_quoted},
    {"content", "content", value_kind::text},
    {"sample units", "sample units", value_kind::text},
    {"sampleunits", "sample units", value_kind::text},
    {"min", "min", value_kind::number},
    {"max", "max", value_kind::number},
    {"old min", "old min", value_kind::number},
    {"oldmin", "old min", value_kind::number},
    {"old max", "old max", value_kind::number},
    {"oldmax", "old max", value_kind::number},
    {"number", "number", value_kind::text},
    {"block size", "block size", value_kind::integer},
    {"blocksize", "block size", value_kind::integer},
    {"space", "space", value_kind::space},
    {"space dimension", "space dimension", value_kind::space_dimension},
    {"space units", "space units", value_kind::space_quoted},
    {"space origin", "space origin", value_kind::space_origin},
    {"space directions", "space directions", value_kind::space_directions},
    {"measurement frame", "measurement frame", value_kind::space_vectors},
    {"data file", "data file", value_kind::data_file},
    {"datafile", "data file", value_kind::data_file},
    {"line skip", "line skip", value_kind::line_skip},
    {"lineskip", "line skip", value_kind::line_skip},
    {"byte skip", "byte skip", value_kind::byte_skip},
    {"byteskip", "byte skip", value_kind::byte_skip},
};

struct type_name {
  const char* name;
  scalar_type type;
};
constexpr type_name kTypes[] = {
    {"signed char", scalar_type::int8},
    {"int8", scalar_type::int8},
    {"int8_t", scalar_type::int8},
    {"uchar", scalar_type::uint8},
    {"unsigned char", scalar_type::uint8},
    {"uint8", scalar_type::uint8},
    {"uint8_t", scalar_type::uint8},
    {"short", scalar_type::int16},
    {"short int", scalar_type::int16},
    {"signed short", scalar_type::int16},
    {"signed short int", scalar_type::int16},
    {"int16", scalar_type::int16},
    {"int16_t", scalar_type::int16},
    {"ushort", scalar_type::uint16},
    {"unsigned short", scalar_type::uint16},
    {"unsigned short int", scalar_type::uint16},
    {"uint16", scalar_type::uint16},
    {"uint16_t", scalar_type::uint16},
    {"int", scalar_type::int32},
    {"signed int", scalar_type::int32},
    {"int32", scalar_type::int32},
    {"int32_t", scalar_type::int32},
    {"uint", scalar_type::uint32},
    {"unsigned int", scalar_type::uint32},
    {"uint32", scalar_type::uint32},
    {"uint32_t", scalar_type::uint32},
    {"longlong", scalar_type::int64},
    {"long long", scalar_type::int64},
    {"long long int", scalar_type::int64},
    {"signed long long", scalar_type::int64},
    {"signed long long int", scalar_type::int64},
    {"int64", scalar_type::int64},
    {"int64_t", scalar_type::int64},
    {"ulonglong", scalar_type::uint64},
    {"unsigned long long", scalar_type::uint64},
    {"unsigned long long int", scalar_type::uint64},
    {"uint64", scalar_type::uint64},
    {"uint64_t", scalar_type::uint64},
    {"float", scalar_type::float32},
    {"double", scalar_type::float64},
};

// "space" values: 3D spaces; those with time are not read (vtkNrrdReader refused them too).
constexpr const char* kSpaces[] = {"right-anterior-superior", "RAS", "left-anterior-superior",
                                   "LAS", "left-posterior-superior", "LPS", "scanner-xyz",
                                   "3D-right-handed", "3D-left-handed"};
constexpr const char* kTimeSpaces[] = {"right-anterior-superior-time", "RAST",
                                       "left-anterior-superior-time", "LAST",
                                       "left-posterior-superior-time", "LPST", "scanner-xyz-time",
                                       "3D-right-handed-time", "3D-left-handed-time"};

/// "(a,b,c)" items and "none", separated by white space; nothing when @p s is not that.
/// A vector's numbers are finite; "none" is an empty vector.
std::optional<std::vector<std::vector<double>>> vectors(std::string_view s) {
  std::vector<std::vector<double>> out;
  std::size_t i = 0;
  while (true) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    if (i == s.size()) return out;
    if (s.substr(i, 4) == "none") {
      out.emplace_back();
      i += 4;
      continue;
    }
    if (s[i] != '(') return std::nullopt;
    const std::size_t close = s.find(')', i);
    if (close == std::string_view::npos) return std::nullopt;
    std::vector<double> v;
    std::string_view inside = s.substr(i + 1, close - i - 1);
    while (true) {
      const std::size_t comma = inside.find(',');
      const auto x = to_finite(trim(inside.substr(0, comma)));
      if (!x) return std::nullopt;
      v.push_back(*x);
      if (comma == std::string_view::npos) break;
      inside.remove_prefix(comma + 1);
    }
    out.push_back(std::move(v));
    i = close + 1;
    if (i < s.size() && s[i] != ' ' && s[i] != '\t') return std::nullopt;
  }
}

/// The "..." strings of @p s (a backslash quotes the next character); nothing when @p s is not
/// only that.
std::optional<std::vector<std::string>> quoted_strings(std::string_view s) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (true) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    if (i == s.size()) return out;
    if (s[i] != '"') return std::nullopt;
    std::string v;
    for (++i; i < s.size() && s[i] != '"'; ++i) {
      if (s[i] == '\\' && i + 1 < s.size()) ++i;
      v += s[i];
    }
    if (i == s.size()) return std::nullopt;
    ++i;
    out.push_back(std::move(v));
  }
}

}  // namespace

nrrd_header parse_nrrd_header(std::string_view text, const std::string& path) {
  auto bad = [&](const std::string& what) { fail(path, "corrupt NRRD header: " + what); };
  if (text.size() < 9 || text.substr(0, 7) != "NRRD000" || text[7] < '1' || text[7] > '5' ||
      (text[8] != '\n' && !(text[8] == '\r' && text.size() > 9 && text[9] == '\n')))
    fail(path, "not a NRRD file (no NRRD0001 ... NRRD0005 magic line)");
  nrrd_header h;
  std::vector<std::pair<const field_spec*, std::size_t>> seen;
  int dimension = 0, space_dim = 0;
  std::vector<std::int64_t> sizes;
  std::vector<double> spacings;
  std::vector<std::vector<double>> directions;
  bool has_type = false, has_encoding = false, has_spacings = false, has_directions = false;
  bool ended = false;
  std::size_t at = text.find('\n') + 1;
  for (std::size_t line_no = 2; !ended && at < text.size(); ++line_no) {
    const std::size_t nl = text.find('\n', at);
    const std::size_t end = nl == std::string_view::npos ? text.size() : nl;
    std::string_view line = text.substr(at, end - at);
    at = nl == std::string_view::npos ? text.size() : nl + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::string where = "line " + std::to_string(line_no);
    for (std::size_t i = 0; i < line.size(); ++i)
      if (!header_byte(static_cast<unsigned char>(line[i])))
        bad(where + ": byte " + std::to_string(i + 1) + " is not text");
    if (line.empty()) {
      if (nl != std::string_view::npos) ended = true;
      h.header_bytes = at;
      continue;
    }
    if (line[0] == '#') continue;
    const std::size_t colon = line.find(": "), pair = line.find(":=");
    if (pair != std::string_view::npos && (colon == std::string_view::npos || pair < colon)) {
      if (pair == 0) bad(where + " " + quoted(line) + ": a key/value pair without a key");
      continue;  // key:=value pairs are free text that Fleet does not use
    }
    if (colon == std::string_view::npos || colon == 0)
      bad(where + " " + quoted(line) + " is not 'field: description' nor 'key:=value'");
    const std::string_view name = line.substr(0, colon), value = trim(line.substr(colon + 2));
    const field_spec* spec = nullptr;
    for (const field_spec& f : kFields)
      if (name == f.name) spec = &f;
    if (!spec) bad(where + ": unknown field " + quoted(name));
    for (const auto& [s, l] : seen)
      if (std::string_view(s->field) == spec->field)
        bad(where + ": field '" + spec->name + "' repeats '" + s->name + "' (line " +
            std::to_string(l) + ")");
    seen.emplace_back(spec, line_no);
    const std::string say = where + ": " + spec->name + " " + quoted(value);
    const auto w = words(value);
    const bool per_axis = spec->kind == value_kind::sizes || spec->kind == value_kind::spacings ||
                          spec->kind == value_kind::per_axis_words ||
                          spec->kind == value_kind::per_axis_numbers ||
                          spec->kind == value_kind::per_axis_quoted ||
                          spec->kind == value_kind::space_directions;
    if (per_axis && dimension == 0) bad(say + " comes before dimension");
    const bool space_sized = spec->kind == value_kind::space_quoted ||
                             spec->kind == value_kind::space_vectors ||
                             spec->kind == value_kind::space_origin ||
                             spec->kind == value_kind::space_directions;
    if (space_sized && space_dim == 0) bad(say + " comes before space or space dimension");
    auto axis_count = [&](std::size_t n) {
      if (n != std::size_t(dimension))
        bad(say + ": " + std::to_string(dimension) + " values expected (dimension), " +
            std::to_string(n) + " given");
    };
    switch (spec->kind) {
      case value_kind::text: break;
      case value_kind::number:
        if (w.size() != 1 || !to_number(w[0])) bad(say + " is not a number");
        break;
      case value_kind::integer:
        if (w.size() != 1 || !to_integer<std::int64_t>(w[0])) bad(say + " is not an integer");
        break;
      case value_kind::per_axis_words: axis_count(w.size()); break;
      case value_kind::per_axis_numbers:
        axis_count(w.size());
        for (const auto x : w)
          if (!to_number(x)) bad(say + ": " + quoted(x) + " is not a number");
        break;
      case value_kind::per_axis_quoted: {
        const auto q = quoted_strings(value);
        if (!q) bad(say + " is not a list of \"quoted\" strings");
        axis_count(q->size());
        if (spec->field == std::string_view("labels")) h.array_name = q->front();
        break;
      }
      case value_kind::space_quoted: {
        const auto q = quoted_strings(value);
        if (!q || q->size() != std::size_t(space_dim))
          bad(say + " is not " + std::to_string(space_dim) + " \"quoted\" strings");
        break;
      }
      case value_kind::space_vectors: {
        const auto v = vectors(value);
        bool ok = v && v->size() == std::size_t(space_dim);
        for (std::size_t i = 0; ok && i < v->size(); ++i) ok = (*v)[i].size() == std::size_t(space_dim);
        if (!ok) bad(say + " is not " + std::to_string(space_dim) + " vectors");
        break;
      }
      case value_kind::dimension: {
        const auto n = w.size() == 1 ? to_integer<int>(w[0]) : std::nullopt;
        if (!n || *n < 1 || *n > 16) bad(say + " is not a dimension in [1, 16]");
        dimension = *n;
        break;
      }
      case value_kind::type: {
        for (const type_name& t : kTypes)
          if (value == t.name) {
            h.type = t.type;
            has_type = true;
          }
        if (!has_type) bad(say + " is not a number type NRRD defines (block is not read)");
        break;
      }
      case value_kind::encoding:
        has_encoding = true;
        if (value == "raw") h.encoding = sample_encoding::raw;
        else if (value == "ascii" || value == "text" || value == "txt")
          h.encoding = sample_encoding::text;
        else if (value == "gzip" || value == "gz") h.encoding = sample_encoding::zlib;
        else if (value == "hex" || value == "bzip2" || value == "bz2")
          fail(path, "NRRD encoding " + quoted(value) + " is not read (raw, ascii and gzip are)");
        else bad(say + " is not an encoding NRRD defines");
        break;
      case value_kind::endian:
        if (value == "big") h.big_endian = true;
        else if (value != "little") bad(say + " is not little or big");
        break;
      case value_kind::sizes:
        axis_count(w.size());
        for (const auto x : w) {
          const auto n = to_integer<std::int64_t>(x);
          if (!n || *n < 1) bad(say + ": " + quoted(x) + " is not a size >= 1");
          sizes.push_back(*n);
        }
        break;
      case value_kind::spacings:
        axis_count(w.size());
        has_spacings = true;
        for (const auto x : w) {
          const auto s = to_number(x);
          if (!s || std::isinf(*s)) bad(say + ": " + quoted(x) + " is not a spacing (or nan)");
          spacings.push_back(*s);
        }
        break;
      case value_kind::space:
      case value_kind::space_dimension: {
        for (const auto& [s, l] : seen)
          if ((s->kind == value_kind::space || s->kind == value_kind::space_dimension) &&
              s != spec)
            bad(say + ": space and space dimension are both given (line " + std::to_string(l) + ")");
        if (spec->kind == value_kind::space_dimension) {
          const auto n = w.size() == 1 ? to_integer<int>(w[0]) : std::nullopt;
          if (!n || *n < 1 || *n > 16) bad(say + " is not a space dimension in [1, 16]");
          space_dim = *n;
        } else {
          for (const char* s : kTimeSpaces)
            if (value == s) fail(path, "NRRD space " + quoted(value) + " has time: not read");
          for (const char* s : kSpaces)
            if (value == s) space_dim = 3;
          if (space_dim == 0) bad(say + " is not a space NRRD defines");
          h.flip_y = value == "left-anterior-superior" || value == "LAS" ||
                     value == "3D-left-handed";
        }
        break;
      }
      case value_kind::space_origin: {
        const auto v = vectors(value);
        if (!v || v->size() != 1 || v->front().size() != std::size_t(space_dim))
          bad(say + " is not one vector of " + std::to_string(space_dim) + " numbers");
        for (std::size_t i = 0; i < 3 && i < v->front().size(); ++i) h.origin[i] = v->front()[i];
        break;
      }
      case value_kind::space_directions: {
        const auto v = vectors(value);
        if (!v) bad(say + " is not a list of vectors and none");
        axis_count(v->size());
        for (const auto& d : *v)
          if (!d.empty() && d.size() != std::size_t(space_dim))
            bad(say + ": a vector of other than " + std::to_string(space_dim) + " numbers");
        directions = *v;
        has_directions = true;
        break;
      }
      case value_kind::data_file:
        if (w.empty()) bad(say + ": no file named");
        if (w.size() > 1 || w[0] == "LIST" || w[0].find('%') != std::string_view::npos)
          fail(path, "NRRD data file " + quoted(value) +
                         " is not one file name (file lists and patterns are not read)");
        h.data_file = std::string(w[0]);
        break;
      case value_kind::line_skip:
      case value_kind::byte_skip: {
        const auto n = w.size() == 1 ? to_integer<std::int64_t>(w[0]) : std::nullopt;
        const bool bytes = spec->kind == value_kind::byte_skip;
        if (!n || *n < (bytes ? -1 : 0)) bad(say + " is not a count");
        (bytes ? h.byte_skip : h.line_skip) = *n;
        break;
      }
    }
  }
  if (!ended) {
    if (text.size() >= kNrrdHeaderLimit)
      bad("no empty line ends it within " + std::to_string(kNrrdHeaderLimit) + " bytes");
    // A detached header may end with its file: its samples are in its data file.
    if (h.data_file.empty()) bad("no empty line ends it (the samples follow one)");
    h.header_bytes = text.size();
  }
  if (dimension == 0) bad("no dimension");
  if (sizes.empty() || !has_type || !has_encoding)
    bad(std::string("no ") + (sizes.empty() ? "sizes" : !has_type ? "type" : "encoding") +
        " field (NRRD requires dimension, sizes, type and encoding)");
  if (has_spacings && has_directions) bad("spacings and space directions are both given");
  if (h.byte_skip < 0 && h.encoding != sample_encoding::raw)
    bad("byte skip -1 with other than raw data");
  // Each axis's spacing as vtkNrrdReader takes it: spacings, or the length of the direction
  // ("none": 0).
  std::vector<double> spacing(std::size_t(dimension), 1.0);
  for (int a = 0; a < dimension; ++a) {
    if (has_spacings) spacing[std::size_t(a)] = spacings[std::size_t(a)];
    if (has_directions) {
      double len = 0;
      for (const double x : directions[std::size_t(a)]) len += x * x;
      spacing[std::size_t(a)] = std::sqrt(len);
    }
  }
  const bool component_axis = dimension > 3 || sizes[0] <= 9 || spacing[0] == 0;
  if (component_axis) {
    if (sizes[0] > (1 << 20)) bad("a component axis of " + std::to_string(sizes[0]) + " values");
    h.components = int(sizes[0]);
  }
  const int first = component_axis ? 1 : 0;
  for (int a = first; a < dimension; ++a) {
    const int i = a - first;
    if (i >= 3) {
      if (sizes[std::size_t(a)] != 1)
        fail(path, "NRRD files of more than three axes (besides the components) are not read");
      continue;
    }
    h.dims[i] = sizes[std::size_t(a)];
    const double s = spacing[std::size_t(a)];
    if (!std::isfinite(s) || s == 0)
      bad("the spacing of axis " + std::to_string(a) + " is " + (s == 0 ? "0" : "not finite"));
    h.spacing[i] = s;
    if (has_directions) {
      const auto& d = directions[std::size_t(a)];
      for (std::size_t r = 0; r < d.size(); ++r)
        h.rotated = h.rotated || (r != std::size_t(i) && d[r] != 0) || (r == std::size_t(i) && d[r] < 0);
    }
  }
  return h;
}

}  // namespace fleet::io::detail
