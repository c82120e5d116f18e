// The volume readers by format: one entry per input_format, with its name, its file name
// suffixes and its functions, each defined in the format's own file (read_<format>.cpp, beside
// fuzz/fuzz_read_<format>.cpp). The formats read through VTK have their functions in the VTK
// module (vtk_module.h) and their names here, in reader_table.cpp, so that naming or recognising
// one loads nothing. volume_reader.cpp answers the public API from this table. Internal to
// fleet_io.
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
  /// For a format read through the VTK module: the module's entry, which has the functions (this
  /// one has none); null for the others.
  const format_reader& (*module_entry)() = nullptr;
};

/// Every format's entry, in the order of input_format: names and suffixes (for a format read
/// through the VTK module, no functions: see reader_for).
std::span<const format_reader* const> format_readers() noexcept;

/// The entry of @p f with its functions (for a format read through the VTK module, the module's
/// entry: the module is loaded then).
/// @throw fleet::error for an unknown format, or when the VTK module cannot be loaded.
const format_reader& reader_for(input_format f);

// Each format's entry, defined in its own file with the functions it names (vti to dicom in the
// VTK module, without names: reader_table.cpp has them).
extern const format_reader vti_reader, pvti_reader, vtk_legacy_reader, metaimage_reader,
    nrrd_reader, nifti_reader, dicom_reader, raw_reader, vdb_reader;
// NIfTI's entry in the table (read_nifti_plain.cpp): plain files read by Fleet, the others by the
// VTK module's nifti_reader.
extern const format_reader nifti_format;

}  // namespace fleet::io::detail
