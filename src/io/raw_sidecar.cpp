#include "io/raw_sidecar.h"

#include <nlohmann/json.hpp>

#include <cmath>

namespace fleet::io::detail {
namespace {

// Ordered: the first bad key in the file's order is the one an error names.
using json = nlohmann::ordered_json;

constexpr scalar_type kTypes[] = {scalar_type::int8,   scalar_type::uint8,  scalar_type::int16,
                                  scalar_type::uint16, scalar_type::int32,  scalar_type::uint32,
                                  scalar_type::int64,  scalar_type::uint64, scalar_type::float32,
                                  scalar_type::float64};

class sidecar_reader {
public:
  explicit sidecar_reader(const std::string& path) : path_(path) {}

  [[noreturn]] void bad(const std::string& what) const {
    throw error("fleet: cannot read the sidecar '" + path_ + "': " + what);
  }

  std::array<double, 3> three(const json& v, const std::string& key) const {
    if (!v.is_array() || v.size() != 3) bad("'" + key + "' needs 3 numbers");
    std::array<double, 3> out{};
    for (std::size_t a = 0; a < 3; ++a) {
      if (!v[a].is_number()) bad("'" + key + "' needs 3 numbers");
      out[a] = v[a].get<double>();
    }
    return out;
  }

  std::array<std::int64_t, 3> three_int(const json& v, const std::string& key) const {
    const auto d = three(v, key);
    std::array<std::int64_t, 3> out{};
    for (int a = 0; a < 3; ++a) {
      if (d[a] != std::floor(d[a]) || std::abs(d[a]) > 9.0e15) bad("'" + key + "' needs integers");
      out[a] = static_cast<std::int64_t>(d[a]);
    }
    return out;
  }

  std::string text(const json& v, const std::string& key) const {
    if (!v.is_string()) bad("'" + key + "' needs a string");
    return v.get<std::string>();
  }

  std::uint64_t count(const json& v, const std::string& key) const {
    if (v.is_number_unsigned()) return v.get<std::uint64_t>();
    // 2^64 is exact as a double; everything below it that is integral converts.
    if (!v.is_number_float() || v.get<double>() < 0 ||
        v.get<double>() != std::floor(v.get<double>()) || v.get<double>() >= 18446744073709551616.0)
      bad("'" + key + "' must be a non-negative integer");
    return static_cast<std::uint64_t>(v.get<double>());
  }

private:
  std::string path_;
};

}  // namespace

raw_sidecar parse_raw_sidecar(const std::string& text, const std::string& json_path) {
  const sidecar_reader r(json_path);
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    r.bad("not valid JSON (at byte " + std::to_string(e.byte) + ")");
  } catch (const json::exception&) {
    // The parser's other errors, such as a number past double's range (1e1111).
    r.bad("not valid JSON (a number out of range)");
  }
  if (!doc.is_object()) r.bad("not a JSON object");
  raw_sidecar out;
  for (const auto& [key, value] : doc.items()) {
    if (key == "dims") {
      out.dims = r.three_int(value, key);
    } else if (key == "type") {
      const std::string t = r.text(value, key);
      for (scalar_type st : kTypes)
        if (t == scalar_type_name(st)) out.type = st;
      if (!out.type) r.bad("unsupported type '" + t + "'");
    } else if (key == "byte_order") {
      const std::string b = r.text(value, key);
      if (b != "little" && b != "big") r.bad("byte_order must be \"little\" or \"big\"");
      out.big_endian = b == "big";
    } else if (key == "spacing") {
      out.spacing = r.three(value, key);
    } else if (key == "origin") {
      out.origin = r.three(value, key);
    } else if (key == "extent_begin") {
      out.extent_begin = r.three_int(value, key);
    } else if (key == "offset") {
      out.offset = r.count(value, key);
    }
  }
  if (!out.dims || !out.type) r.bad("it needs \"dims\" and \"type\"");
  return out;
}

std::string raw_sidecar_text(const volume_view& v) {
  // In the order a reader expects to see them, not alphabetically.
  json j;
  j["dims"] = v.dims;
  j["type"] = scalar_type_name(v.type);
  j["byte_order"] = "little";
  j["spacing"] = v.spacing;
  j["origin"] = v.origin;
  j["extent_begin"] = v.extent_begin;
  return j.dump(2) + "\n";
}

}  // namespace fleet::io::detail
