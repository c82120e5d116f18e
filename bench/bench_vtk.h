// The VTK side of the comparison benchmarks (a header of theirs): a vtkImageData over the
// samples of a Fleet view, so that VTK's filters and Fleet's read the same memory.
#pragma once

#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkShortArray.h>
#include <vtkSmartPointer.h>

#include <stdexcept>

#include "fleet/volume.h"

namespace fleet_bench {

/// A vtkImageData over @p v's samples (no copy), placed as @p v is (extent, spacing, origin), its
/// scalars named "scalars". @pre v is float32 or int16, one component, contiguous.
/// @throw std::invalid_argument for another type.
inline vtkSmartPointer<vtkImageData> image_of(const fleet::volume_view& v) {
  auto img = vtkSmartPointer<vtkImageData>::New();
  int extent[6];
  for (int axis = 0; axis < 3; ++axis) {
    extent[2 * axis] = static_cast<int>(v.extent_begin[axis]);
    extent[2 * axis + 1] = static_cast<int>(v.extent_begin[axis] + v.dims[axis] - 1);
  }
  img->SetExtent(extent);
  img->SetSpacing(v.spacing.data());
  img->SetOrigin(v.origin.data());
  vtkSmartPointer<vtkDataArray> a;
  if (v.type == fleet::scalar_type::float32) {
    auto f = vtkSmartPointer<vtkFloatArray>::New();
    f->SetArray(static_cast<float*>(const_cast<void*>(v.data)), v.sample_count(), 1);
    a = f;
  } else if (v.type == fleet::scalar_type::int16) {
    auto s = vtkSmartPointer<vtkShortArray>::New();
    s->SetArray(static_cast<short*>(const_cast<void*>(v.data)), v.sample_count(), 1);
    a = s;
  } else {
    throw std::invalid_argument("image_of: float32 or int16 samples only");
  }
  a->SetName("scalars");
  img->GetPointData()->SetScalars(a);
  return img;
}

}  // namespace fleet_bench
