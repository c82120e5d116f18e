// The volume readers by format: one entry per input_format, with its name, its file name
// suffixes and its functions, each defined in the format's own file (read_<format>.cpp, beside
// fuzz/fuzz_read_<format>.cpp). volume_reader.cpp answers the public API from this table.
// Internal to fleet_io.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>

#include "io/volume_reader.h"

namespace fleet::io::detail {

using box_corner = std::array<std::int64_t, 3>;

struct format_reader {
  input_format format;
  /// As input_format_name() spells it.
  const char* name;
  /// What input_format_for_path() recognises, in lower case; unused entries are null.
  std::array<const char*, 2> suffixes;
  /// read_volume() for this format (the path exists; a directory only for DICOM).
  volume (*read)(const std::string& path, const read_options& opt);
  /// probe_volume() from the header alone; null: the volume is read whole.
  volume_info (*probe)(const std::string& path, const read_options& opt);
  /// read_volume_box() for a box inside @p info's volume; null: read whole, then cropped.
  volume (*read_box)(const std::string& path, const read_options& opt, const volume_info& info,
                     const box_corner& begin, const box_corner& end);
};

/// Every format's entry, in the order of input_format.
std::span<const format_reader* const> format_readers() noexcept;

/// The entry of @p f.
const format_reader& reader_for(input_format f);

// Each format's entry, defined in its own file with the functions it names.
extern const format_reader vti_reader, pvti_reader, vtk_legacy_reader, metaimage_reader,
    nrrd_reader, nifti_reader, dicom_reader, raw_reader, vdb_reader;

}  // namespace fleet::io::detail
