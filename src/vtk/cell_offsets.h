// The offsets array that VTK 9's vtkCellArray keeps beside the connectivity (0, k, 2k, ..., n k
// for n cells of k points), made for a Fleet mesh, whose connectivity VTK takes as it is.
// Internal to fleet::vtk and to the I/O module's VTK writers.
#pragma once

#include <vtkAbstractArray.h>
#include <vtkSmartPointer.h>

#include <cstddef>

#include "fleet/mesh.h"

namespace fleet::vtk_adapter {

/// The offsets of @p cells cells of @p k points, in a block of Fleet's cache of warm pages (the
/// rest faulted in on every thread), which VTK hands back there when the array dies.
/// @throw std::bad_alloc.
template <class Array>
vtkSmartPointer<Array> cell_offsets(vtkIdType cells, int k) {
  using T = typename Array::ValueType;
  auto a = vtkSmartPointer<Array>::New();
  const auto values = static_cast<std::size_t>(cells) + 1;
  auto* mem = static_cast<T*>(fleet::detail::allocate_bytes(values * sizeof(T)));
  fleet::detail::prefault_bytes(mem, values * sizeof(T));
  for (std::size_t i = 0; i < values; ++i) mem[i] = static_cast<T>(i) * static_cast<T>(k);
  a->SetArray(mem, static_cast<vtkIdType>(values), 0, vtkAbstractArray::VTK_DATA_ARRAY_USER_DEFINED);
  a->SetArrayFreeFunction(&fleet::detail::free_block);
  return a;
}

}  // namespace fleet::vtk_adapter
