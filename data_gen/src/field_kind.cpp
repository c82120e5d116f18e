// field_kind names.
#include <cctype>
#include <string>

#include "fleet/data_gen.h"

namespace fleet::data_gen {

const char* field_kind_name(field_kind k) noexcept {
  switch (k) {
    case field_kind::sphere: return "sphere";
    case field_kind::gyroid: return "gyroid";
    case field_kind::tangle: return "tangle";
    case field_kind::wavelet: return "wavelet";
    case field_kind::marschner_lobb: return "marschner_lobb";
    case field_kind::noise: return "noise";
    case field_kind::shepp_logan: return "shepp_logan";
  }
  return "unknown";
}

field_kind parse_field_kind(std::string_view name) {
  std::string key(name);
  for (char& c : key) {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (c == '-') c = '_';
  }
  for (field_kind k : all_field_kinds)
    if (key == field_kind_name(k)) return k;
  std::string msg = "unknown field kind '" + std::string(name) + "'; valid names are";
  const char* sep = " ";
  for (field_kind k : all_field_kinds) {
    msg += sep;
    msg += field_kind_name(k);
    sep = ", ";
  }
  throw error(msg);
}

}  // namespace fleet::data_gen
