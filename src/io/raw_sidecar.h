// The JSON sidecar of a raw file, PATH.json beside PATH: its layout, as `fleet gen` writes it and
// `fleet info` / `fleet contour` read it. On nlohmann-json. Internal to fleet_io.
//
//   {"dims": [NX, NY, NZ], "type": "float32", "byte_order": "little",
//    "spacing": [SX, SY, SZ], "origin": [OX, OY, OZ], "extent_begin": [I, J, K], "offset": BYTES}
//
// dims and type are required; spacing 1, origin 0, extent_begin 0, little-endian and offset 0 by
// default. Other keys are skipped, so that later versions can add some.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "fleet/volume.h"

namespace fleet::io::detail {

struct raw_sidecar {
  std::optional<std::array<std::int64_t, 3>> dims;
  std::optional<scalar_type> type;
  std::array<double, 3> spacing{1, 1, 1}, origin{0, 0, 0};
  std::array<std::int64_t, 3> extent_begin{0, 0, 0};
  bool big_endian = false;
  std::uint64_t offset = 0;
};

/// Parses the sidecar text @p text of file @p json_path.
/// @throw fleet::error "cannot read the sidecar '<json_path>': ..." for text that is not JSON (with
///        where it stops being so), not an object, a key whose value has the wrong kind (naming
///        the key and what it needs), an unknown type or byte order, or no dims or no type.
raw_sidecar parse_raw_sidecar(const std::string& text, const std::string& json_path);

/// The sidecar of @p v's layout (dims, type, little-endian, spacing, origin, extent_begin), as
/// indented JSON text ending in a newline.
std::string raw_sidecar_text(const volume_view& v);

}  // namespace fleet::io::detail
