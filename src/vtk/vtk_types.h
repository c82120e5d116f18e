// The VTK array type for each Fleet scalar type. Header-only, so that every adapter that talks to
// VTK (src/vtk, src/io) uses the one mapping without linking fleet::vtk. Internal.
#pragma once

#include <vtkType.h>

#include "fleet/volume.h"

namespace fleet::vtk_adapter {

/// VTK_SIGNED_CHAR ... VTK_DOUBLE for @p t (64-bit integers as VTK_LONG_LONG types).
inline int to_vtk_type(scalar_type t) noexcept {
  switch (t) {
    case scalar_type::int8: return VTK_SIGNED_CHAR;
    case scalar_type::uint8: return VTK_UNSIGNED_CHAR;
    case scalar_type::int16: return VTK_SHORT;
    case scalar_type::uint16: return VTK_UNSIGNED_SHORT;
    case scalar_type::int32: return VTK_INT;
    case scalar_type::uint32: return VTK_UNSIGNED_INT;
    case scalar_type::int64: return VTK_LONG_LONG;
    case scalar_type::uint64: return VTK_UNSIGNED_LONG_LONG;
    case scalar_type::float32: return VTK_FLOAT;
    case scalar_type::float64: return VTK_DOUBLE;
  }
  return VTK_FLOAT;
}

}  // namespace fleet::vtk_adapter
