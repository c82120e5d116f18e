// Translation from VTK's image data to Fleet's volume views. Internal to fleet::vtk.
#pragma once

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkSmartPointer.h>

#include <optional>

#include "fleet/volume.h"

namespace fleet::vtk_adapter {

/// The Fleet type of a VTK numeric type (VTK_CHAR ... VTK_DOUBLE, VTK_ID_TYPE), or nothing for
/// types the core does not read (bit, string, variant arrays).
std::optional<scalar_type> to_fleet_type(int vtk_type) noexcept;

/// A view of @p array (one tuple per point of @p image) placed as @p image is placed (extent,
/// origin, spacing, direction). When the array does not store its values as one contiguous
/// array of tuples (VTK's AOS layout), a contiguous copy is made and kept in @p holder.
/// @throw fleet::error if the array's type is unsupported, its tuple count does not match the
/// image's point count, or @p component is out of range.
volume_view make_volume_view(vtkImageData* image, vtkDataArray* array, int component,
                             vtkSmartPointer<vtkDataArray>& holder);

}  // namespace fleet::vtk_adapter
