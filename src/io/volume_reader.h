// Reading the volumes scientists have: VTK image data (.vti, legacy .vtk), MetaImage (.mha/.mhd),
// NRRD, NIfTI (.nii/.nii.gz, with its qform/sform), a DICOM series directory, raw samples (with
// options or the JSON sidecar `fleet gen` writes) and OpenVDB grids. Used by `fleet info` and
// `fleet contour`; on VTK's and OpenVDB's own readers, with the checks they leave out.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fleet/volume.h"

namespace fleet::io {

enum class input_format { vti, pvti, vtk_legacy, metaimage, nrrd, nifti, dicom, raw, vdb };

/// "vti", "pvti", "vtk", "metaimage", "nrrd", "nifti", "dicom", "raw", "vdb".
const char* input_format_name(input_format f) noexcept;

/// Parses a format name as input_format_name() spells it.
/// @throw fleet::error for an unknown name, listing the known ones.
input_format parse_input_format(std::string_view name);

/// The format @p path asks for: a directory is a DICOM series; otherwise by extension (.vti, .vtk,
/// .pvti, .mha, .mhd, .nrrd, .nhdr, .nii, .nii.gz, .raw, .bin, .vdb).
/// @throw fleet::error for any other extension, listing the supported ones.
input_format input_format_for_path(const std::string& path);

/// How to read a file. Everything is optional except the raw layout, which comes either from
/// here or from the JSON sidecar PATH.json (`fleet gen` writes one).
struct read_options {
  /// Overrides the format chosen by extension.
  std::optional<input_format> format;
  /// The point array to read (VTK formats), or the grid (OpenVDB). Default: the active scalars,
  /// else the first numeric point array; the first float or double grid.
  std::string array;
  /// Raw input: samples per axis, type, spacing and origin. When dims is set, the sidecar is
  /// ignored; spacing and origin default to 1 and 0. Samples are x fastest, little-endian.
  std::optional<std::array<std::int64_t, 3>> raw_dims;
  scalar_type raw_type = scalar_type::float32;
  std::array<double, 3> raw_spacing{1.0, 1.0, 1.0};
  std::array<double, 3> raw_origin{0.0, 0.0, 0.0};
  /// Bytes to skip at the start of a raw file (a header Fleet does not know).
  std::uint64_t raw_offset = 0;
  /// The most bytes the samples read may take; 0: the memory available when the file is read.
  /// A file whose header (or OpenVDB grid) claims more is refused before the samples are
  /// allocated; a format whose samples are bounded by the file's own size (raw, legacy .vtk,
  /// DICOM, uncompressed .nii) is refused after the read when they take more. For a service that
  /// reads files it did not write: a small file can claim gigabytes (a compressed stream, a
  /// sparse grid's dense box).
  std::uint64_t memory_limit = 0;
};

/// A volume read from a file: it owns its samples (through owner) and views them. Move-only in
/// practice: copies share the samples.
struct volume {
  /// The samples, all components, placed in the world (origin, spacing, direction as the file
  /// says; see read_volume()). Valid while this volume (or a copy) lives.
  volume_view view;
  input_format format = input_format::raw;
  /// The name of the array or grid that was read ("" when the format has no names).
  std::string array_name;
  /// Every numeric array (or grid) the file holds, for `fleet info` and error messages.
  std::vector<std::string> available_arrays;
  /// What was left out or worth knowing (a NIfTI intensity scaling not applied, ...), a line each.
  std::vector<std::string> notes;
  /// Keeps the samples alive (a vtkImageData, a std::vector).
  std::shared_ptr<void> owner;
  /// Bytes of sample memory held.
  std::size_t size_bytes = 0;
};

/// Reads the volume at @p path.
///
/// Placement in the world, per format: .vti, .vtk, .mha/.mhd and .nrrd as VTK's readers give it
/// (VTK 9.1's readers keep origin and spacing; the .vti reader also the direction); .nii/.nii.gz
/// with the sform applied when its code is > 0, else the qform when its code is > 0 (VTK's reader
/// leaves both out): origin, direction and spacing then map each sample to NIfTI world (RAS)
/// coordinates; the DICOM series as vtkDICOMImageReader gives it (origin and spacing, axis-
/// aligned); raw from the options or the sidecar; .vdb from the grid's affine transform, the
/// volume being the grid's active bounding box copied dense (inactive voxels take the background
/// value).
///
/// @throw fleet::error with a message naming the file for: a missing file; an unknown format; a
///        file VTK or OpenVDB cannot parse, a truncated or corrupt file (VTK's readers often only
///        print and return an empty image: that is detected); no numeric point array, or no array
///        of the requested name; an unsupported sample type (bit, string; OpenVDB grids other than
///        float and double); a raw file whose size does not match its layout; a raw file with no
///        layout (no dims and no sidecar); a non-linear OpenVDB transform; an empty grid.
volume read_volume(const std::string& path, const read_options& options = {});

/// What a file holds, from as little of it as its format allows.
struct volume_info {
  input_format format = input_format::raw;
  /// Samples per axis and the structured index of the first one (as read_volume() gives them).
  std::array<std::int64_t, 3> dims{0, 0, 0};
  std::array<std::int64_t, 3> extent_begin{0, 0, 0};
  /// True when read_volume_box() reads only (about) the box: raw files, .vti, .pvti (only the
  /// piece files the box touches) and uncompressed .nii (through the readers' update extent).
  /// Other formats are read whole and cropped.
  bool partial_reads = false;
};

/// The format, dims and first index of the volume at @p path: from the header (raw sidecar, VTK
/// readers' information pass), or, for formats without one, by reading it.
/// @throw fleet::error as read_volume().
volume_info probe_volume(const std::string& path, const read_options& options = {});

/// Reads the samples [begin, end) (counted from the first sample) of the volume at @p path, placed
/// in the world as read_volume() places the whole volume (the view's extent_begin is the whole
/// one's plus @p begin), reading as little of the file as its format allows (volume_info).
/// @throw fleet::error for a box outside the volume, and as read_volume().
volume read_volume_box(const std::string& path, const read_options& options,
                       const std::array<std::int64_t, 3>& begin,
                       const std::array<std::int64_t, 3>& end);

/// Smallest and largest finite value of component v.component over every sample; {NaN, NaN}
/// when no sample is finite.
/// @pre v is valid (volume_view::validate()).
std::array<double, 2> value_range(const volume_view& v);

}  // namespace fleet::io
