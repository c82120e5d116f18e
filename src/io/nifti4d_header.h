// The header of a 4D NIfTI-1 file (one volume a time point, the time points one after the other
// from byte 352): what `fleet gen --steps N -o OUT.nii` and the series benchmark write before
// the samples. Read back by read_series_nifti.cpp. Internal to fleet_io.
#pragma once

#include <cstdint>
#include <string>

#include "fleet/volume.h"

namespace fleet::io {

/// The 348-byte NIfTI-1 header and 4 bytes of no extension (352 bytes, little-endian) of
/// @p steps volumes laid out as @p layout (dims, type, spacing, origin; one component,
/// axis-aligned), @p dt apart in seconds; units mm and s; the origin in the qform.
/// @throw fleet::error for a dimension or step count above 32767, a spacing that is not > 0, or
///        more than one component.
std::string nifti4d_header(const volume_view& layout, std::int64_t steps, double dt);

}  // namespace fleet::io
