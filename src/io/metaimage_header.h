// The MetaImage header (.mha, .mhd), parsed by Fleet with a strict grammar: "Key = Value" lines
// up to ElementDataFile, which ends it. MetaIO's fields for an image are known, each at most once,
// each with a value of its count and type; other keys are skipped, as MetaIO skips them. The
// samples are read by read_mha.cpp (sample_data.h): MetaIO never sees an untrusted header.
// Internal to fleet_io.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "fleet/volume.h"

namespace fleet::io::detail {

struct metaimage_header {
  /// NDims (1 to 3) and DimSize (each >= 1; 1 past NDims).
  int ndims = 0;
  std::array<std::int64_t, 3> dims{1, 1, 1};
  /// ElementType (MET_CHAR ... MET_DOUBLE; MET_LONG and MET_ULONG are 32-bit, as in MetaIO).
  scalar_type type = scalar_type::uint8;
  /// ElementNumberOfChannels (>= 1).
  int channels = 1;
  /// ElementSpacing, else ElementSize, else 1; Offset (or Position, Origin), else 0. Past NDims:
  /// 1 and 0.
  std::array<double, 3> spacing{1, 1, 1}, origin{0, 0, 0};
  /// TransformMatrix (or Rotation, Orientation), row-major NDims x NDims; whether it is other
  /// than the identity.
  bool rotated = false;
  /// BinaryData (default true), BinaryDataByteOrderMSB / ElementByteOrderMSB, CompressedData.
  bool binary = true, big_endian = false, compressed = false;
  /// CompressedDataSize (0: not given).
  std::uint64_t compressed_size = 0;
  /// HeaderSize: bytes to skip in a data file of its own; -1: the samples end the file.
  std::int64_t header_size = 0;
  /// ElementDataFile: "LOCAL" (the samples follow the header) or one file name.
  std::string data_file;
  bool local = false;
  /// Bytes of the header, up to and including the ElementDataFile line's end.
  std::uint64_t header_bytes = 0;
};

/// The longest header read: a header is a few hundred bytes.
inline constexpr std::size_t kMetaImageHeaderLimit = 1u << 20;

/// Parses the header at the start of @p text (the file's first bytes, up to
/// kMetaImageHeaderLimit), of the file @p path (named in errors).
/// @throw fleet::error "corrupt MetaImage header: ..." naming the line and what is wrong: a line
///        that is not "Key = Value", a byte that is not text, a field given twice (synonyms
///        count as one), a value of the wrong count or type, NDims outside 1 to 3, an unknown
///        ElementType, ObjectType other than Image, a missing NDims, DimSize, ElementType or
///        ElementDataFile, an ElementDataFile that is a list or a pattern (not read), HeaderSize
///        on LOCAL data or -1 on compressed data, text samples compressed.
metaimage_header parse_metaimage_header(std::string_view text, const std::string& path);

}  // namespace fleet::io::detail
