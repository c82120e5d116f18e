// Writing volumes to the files scientists use: VTK XML image data, NIfTI, MetaImage, raw with a
// JSON sidecar, and OpenVDB. Used by `fleet gen`; on VTK's and OpenVDB's own writers.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "fleet/volume.h"

namespace fleet::io {

enum class volume_format { vti, nifti, metaimage, raw, vdb };

/// "vti", "nifti", "metaimage", "raw", "vdb".
const char* volume_format_name(volume_format f) noexcept;

/// The format a file name asks for: .vti, .nii or .nii.gz, .mha, .raw, .vdb.
/// @throw fleet::error for any other extension, listing the supported ones.
volume_format volume_format_for_path(const std::string& path);

/// Parses a format name as volume_format_name() spells it.
/// @throw fleet::error for an unknown name.
volume_format parse_volume_format(std::string_view name);

/// Writes component v.component of @p v to @p path in format @p format (default: by extension).
/// Placement: .vti keeps origin, spacing and extent; .mha origin and spacing; .nii spacing (and
/// origin in its qform); raw writes the samples x fastest, little-endian, and `PATH.json` with
/// dims, type, spacing, origin and extent start; .vdb writes an OpenVDB FloatGrid named
/// "density" (samples converted to float; background 0, exact zeros stay inactive) whose
/// transform maps voxel (i, j, k) to origin + spacing * (i, j, k).
/// The file is written under a temporary name in the same folder and renamed when complete.
/// @pre the direction is the identity (only .vti and .mha could store one).
/// @throw fleet::error for an invalid view, a rotated direction, a missing folder, or a writer
///        failure; nothing is left at @p path then.
void write_volume(const std::string& path, const volume_view& v,
                  std::optional<volume_format> format = std::nullopt);

}  // namespace fleet::io
