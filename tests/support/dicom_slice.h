// A DICOM file written byte by byte (explicit VR little endian, the minimal set of elements an
// image needs): VTK has no DICOM writer, and none is installed. Used by the reader tests
// (tests/io) and by the fuzz seed generator (fuzz/make_seeds.cpp).
#pragma once

#include <string>

#include "fleet/volume.h"

namespace fleet::test {

/// The bytes of a DICOM file (a CT image of series "1.2.3.4.5", instance k + 1) holding slice
/// @p k of @p v: dims[0] columns by dims[1] rows of int16, PixelSpacing spacing[1]\spacing[0]
/// (row spacing first, as the standard orders it), SliceThickness spacing[2], ImagePosition
/// origin + k * spacing[2] along z, an identity ImageOrientation.
/// @pre v.type is int16, v is contiguous (no increments, one component) and 0 <= k < dims[2];
///      dims[0] and dims[1] below 65536.
std::string dicom_slice(const volume_view& v, int k);

}  // namespace fleet::test
