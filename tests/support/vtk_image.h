// Generated volumes as vtkImageData, and an image's scalars as a volume view, for the tests of
// Fleet's VTK filters.
#pragma once

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkType.h>

#include <cstring>
#include <optional>

#include "fleet/data_gen.h"

namespace fleet::test {

/// The VTK type of a Fleet scalar type (written out here, independently of src/vtk).
inline int vtk_type(fleet::scalar_type t) {
  switch (t) {
    case fleet::scalar_type::int8: return VTK_SIGNED_CHAR;
    case fleet::scalar_type::uint8: return VTK_UNSIGNED_CHAR;
    case fleet::scalar_type::int16: return VTK_SHORT;
    case fleet::scalar_type::uint16: return VTK_UNSIGNED_SHORT;
    case fleet::scalar_type::int32: return VTK_INT;
    case fleet::scalar_type::uint32: return VTK_UNSIGNED_INT;
    case fleet::scalar_type::int64: return VTK_LONG_LONG;
    case fleet::scalar_type::uint64: return VTK_UNSIGNED_LONG_LONG;
    case fleet::scalar_type::float32: return VTK_FLOAT;
    case fleet::scalar_type::float64: return VTK_DOUBLE;
  }
  return VTK_FLOAT;
}

/// A vtkImageData holding a copy of a generated volume, named "scalars".
inline vtkSmartPointer<vtkImageData> to_image(const fleet::data_gen::volume& vol) {
  const fleet::volume_view v = vol.view();
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetExtent(int(v.extent_begin[0]), int(v.extent_begin[0] + v.dims[0] - 1),
                 int(v.extent_begin[1]), int(v.extent_begin[1] + v.dims[1] - 1),
                 int(v.extent_begin[2]), int(v.extent_begin[2] + v.dims[2] - 1));
  img->SetSpacing(v.spacing.data());
  img->SetOrigin(v.origin.data());
  vtkSmartPointer<vtkDataArray> a;
  a.TakeReference(vtkDataArray::CreateDataArray(vtk_type(v.type)));
  a->SetName("scalars");
  a->SetNumberOfTuples(v.sample_count());
  std::memcpy(a->GetVoidPointer(0), v.data, v.sample_count() * fleet::scalar_type_size(v.type));
  img->GetPointData()->SetScalars(a);
  return img;
}

/// A view of @p img's active point scalars (one component, an axis-aligned image), placed as the
/// image is, without a copy; nothing for a type this helper does not map (written out here,
/// independently of src/vtk).
inline std::optional<fleet::volume_view> view_of(vtkImageData* img) {
  vtkDataArray* a = img->GetPointData()->GetScalars();
  if (!a || a->GetNumberOfComponents() != 1) return std::nullopt;
  fleet::volume_view v;
  switch (a->GetDataType()) {
    case VTK_UNSIGNED_CHAR: v.type = fleet::scalar_type::uint8; break;
    case VTK_SHORT: v.type = fleet::scalar_type::int16; break;
    case VTK_UNSIGNED_SHORT: v.type = fleet::scalar_type::uint16; break;
    case VTK_INT: v.type = fleet::scalar_type::int32; break;
    case VTK_FLOAT: v.type = fleet::scalar_type::float32; break;
    case VTK_DOUBLE: v.type = fleet::scalar_type::float64; break;
    default: return std::nullopt;
  }
  v.data = a->GetVoidPointer(0);
  int ext[6];
  img->GetExtent(ext);
  for (int axis = 0; axis < 3; ++axis) {
    v.dims[axis] = ext[2 * axis + 1] - ext[2 * axis] + 1;
    v.extent_begin[axis] = ext[2 * axis];
    v.spacing[axis] = img->GetSpacing()[axis];
    v.origin[axis] = img->GetOrigin()[axis];
  }
  return v;
}

}  // namespace fleet::test
