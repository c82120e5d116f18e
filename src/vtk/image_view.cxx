#include "vtk/image_view.h"

#include <vtkMatrix3x3.h>
#include <vtkType.h>

#include <string>

namespace fleet::vtk_adapter {

std::optional<scalar_type> to_fleet_type(int t) noexcept {
  switch (t) {
    case VTK_CHAR:
    case VTK_SIGNED_CHAR: return scalar_type::int8;
    case VTK_UNSIGNED_CHAR: return scalar_type::uint8;
    case VTK_SHORT: return scalar_type::int16;
    case VTK_UNSIGNED_SHORT: return scalar_type::uint16;
    case VTK_INT: return scalar_type::int32;
    case VTK_UNSIGNED_INT: return scalar_type::uint32;
    case VTK_LONG: return sizeof(long) == 8 ? scalar_type::int64 : scalar_type::int32;
    case VTK_UNSIGNED_LONG:
      return sizeof(unsigned long) == 8 ? scalar_type::uint64 : scalar_type::uint32;
    case VTK_LONG_LONG:
    case VTK_ID_TYPE: return scalar_type::int64;
    case VTK_UNSIGNED_LONG_LONG: return scalar_type::uint64;
    case VTK_FLOAT: return scalar_type::float32;
    case VTK_DOUBLE: return scalar_type::float64;
    default: return std::nullopt;
  }
}

volume_view make_volume_view(vtkImageData* image, vtkDataArray* array, int component,
                             vtkSmartPointer<vtkDataArray>& holder) {
  const auto type = to_fleet_type(array->GetDataType());
  if (!type)
    throw error(std::string("array '") + (array->GetName() ? array->GetName() : "") +
                "' has unsupported type " + array->GetDataTypeAsString());
  const int comps = array->GetNumberOfComponents();
  if (component < 0 || component >= comps)
    throw error("ArrayComponent " + std::to_string(component) + " is out of range: array '" +
                (array->GetName() ? array->GetName() : "") + "' has " + std::to_string(comps) +
                " component(s)");
  if (array->GetNumberOfTuples() != image->GetNumberOfPoints())
    throw error("array has " + std::to_string(array->GetNumberOfTuples()) +
                " tuples but the image has " + std::to_string(image->GetNumberOfPoints()) +
                " points");
  vtkDataArray* data = array;
  if (!array->HasStandardMemoryLayout()) {
    holder.TakeReference(vtkDataArray::CreateDataArray(array->GetDataType()));
    holder->DeepCopy(array);
    data = holder;
  }
  volume_view v;
  v.data = data->GetVoidPointer(0);
  v.type = *type;
  v.components = comps;
  v.component = component;
  int dims[3], ext[6];
  image->GetDimensions(dims);
  image->GetExtent(ext);
  const double* spacing = image->GetSpacing();
  const double* origin = image->GetOrigin();
  const double* dir = image->GetDirectionMatrix()->GetData();
  for (int a = 0; a < 3; ++a) {
    v.dims[a] = dims[a];
    v.extent_begin[a] = ext[2 * a];
    v.spacing[a] = spacing[a];
    v.origin[a] = origin[a];
  }
  for (int n = 0; n < 9; ++n) v.direction[n] = dir[n];
  return v;
}

}  // namespace fleet::vtk_adapter
