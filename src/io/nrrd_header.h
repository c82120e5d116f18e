// The NRRD header (.nrrd, .nhdr), parsed by Fleet with the format's grammar: the "NRRD000n"
// magic line (n 1 to 5), then "field: description" lines (each field NRRD defines at most once,
// an unknown field refused, as NRRD's own library refuses it), "key:=value" pairs and "#"
// comments, up to the empty line that ends it (or the end of a detached header). The samples
// are read by read_nrrd.cpp (sample_data.h): vtkNrrdReader never sees an untrusted header.
// Internal to fleet_io.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "fleet/volume.h"
#include "io/sample_data.h"

namespace fleet::io::detail {

struct nrrd_header {
  /// The volume as vtkNrrdReader 9.1 lays it out: the first axis holds the components when
  /// there are more than three axes, when it has at most 9 samples, or when its space direction
  /// is "none"; the next (up to three) axes are x, y and z.
  int components = 1;
  std::array<std::int64_t, 3> dims{1, 1, 1};
  scalar_type type = scalar_type::uint8;
  /// From "spacings" or the lengths of "space directions" (their directions are dropped, as
  /// vtkNrrdReader drops them); 1 when neither is given. "space origin", else 0.
  std::array<double, 3> spacing{1, 1, 1}, origin{0, 0, 0};
  /// Whether the direction of "space directions" is other than the axes themselves.
  bool rotated = false;
  /// "raw", "ascii" / "text" / "txt", "gzip" / "gz"; "endian" (default: little).
  sample_encoding encoding = sample_encoding::raw;
  bool big_endian = false;
  /// "data file": one file name (empty: the samples follow the header).
  std::string data_file;
  /// "line skip" (>= 0) and "byte skip" (>= 0; -1 for raw data: the samples end the file).
  std::int64_t line_skip = 0, byte_skip = 0;
  /// The first of "labels", which vtkNrrdReader names its array by; else "ImageFile".
  std::string array_name = "ImageFile";
  /// "space" is left-anterior-superior (LAS, 3D-left-handed): vtkNrrdReader then reads rows in
  /// y from the last to the first, and so does Fleet.
  bool flip_y = false;
  /// Bytes of the header, its empty last line included.
  std::uint64_t header_bytes = 0;
};

/// The longest header read.
inline constexpr std::size_t kNrrdHeaderLimit = 1u << 20;

/// Parses the header at the start of @p text (the file's first bytes, up to kNrrdHeaderLimit)
/// of the file @p path (named in errors). A header that names a data file may end with its file.
/// @throw fleet::error "corrupt NRRD header: ..." naming the line: no magic, a byte that is not
///        text, a line that is neither a field, a key/value pair nor a comment, an unknown or
///        repeated field, a per-axis field before "dimension" or with other than "dimension"
///        values, a value of the wrong type (sizes >= 1, finite spacings, vectors of "space
///        dimension" numbers), a missing dimension, type, sizes or encoding, "spacings" with
///        "space directions", more than three axes besides the components, a list or pattern of
///        data files, a time space, and encodings Fleet does not read (hex, bzip2).
nrrd_header parse_nrrd_header(std::string_view text, const std::string& path);

}  // namespace fleet::io::detail
