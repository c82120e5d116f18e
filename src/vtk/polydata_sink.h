// A mesh_sink that has the core write straight into the arrays of a vtkPolyData: no copy of the
// core's output is ever made. Arrays are kept between executions and reused when nothing else
// holds them and they are large enough. Internal to fleet::vtk.
#pragma once

#include <vtkDataArray.h>
#include <vtkFloatArray.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkTypeInt32Array.h>
#include <vtkTypeInt64Array.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "fleet/mesh.h"

namespace fleet::vtk_adapter {

/// Output array cache of one filter. Holds a reference to every array it handed out; an array
/// whose only other owner has let go (reference count 1) may be resized and refilled.
class polydata_arrays {
public:
  /// A float array of @p tuples tuples of @p comps components named @p name.
  vtkFloatArray* floats(const std::string& key, vtkIdType tuples, int comps);
  /// A numeric array of VTK type @p vtk_type.
  vtkDataArray* typed(const std::string& key, int vtk_type, vtkIdType tuples, int comps);
  vtkTypeInt32Array* ids32(const std::string& key, vtkIdType values);
  vtkTypeInt64Array* ids64(const std::string& key, vtkIdType values);
  /// How many leading entries of the cached offsets array hold 0, k, 2k, ... already.
  vtkIdType& filled_offsets(const std::string& key) { return filled_[key]; }
  /// Drops every cached array.
  void clear() {
    cache_.clear();
    filled_.clear();
  }

private:
  /// @param make creates an empty array of the right class (vtkCellArray needs exactly
  ///        vtkTypeInt32Array / vtkTypeInt64Array, which CreateDataArray does not give).
  vtkDataArray* get(const std::string& key, int vtk_type, vtkIdType tuples, int comps,
                    vtkDataArray* (*make)(int vtk_type));
  std::map<std::string, vtkSmartPointer<vtkDataArray>> cache_;
  std::map<std::string, vtkIdType> filled_;
};

/// Fills @p output: points, triangles (or lines), the point arrays the layout asks for, and the
/// per-cell label pairs (mesh_layout::cell_labels) as the 2-component cell scalars
/// "BoundaryLabels", vtkSurfaceNets3D's name, of the labels' type.
class polydata_sink final : public mesh_sink {
public:
  /// @param scalars_name name of the per-point contour-value array: the input scalars' name,
  ///        or null for an unnamed array, as VTK's filters leave it
  /// @param scalars_vtk_type VTK type of that array (the input scalars' type)
  polydata_sink(vtkPolyData* output, polydata_arrays& cache, const char* scalars_name,
                int scalars_vtk_type);

  mesh_buffers allocate(const mesh_layout& layout) override;

  /// Call after the core returned: builds the cells' offsets, marks every array the core wrote
  /// modified and attaches everything to the output.
  void finish();

private:
  vtkPolyData* output_;
  polydata_arrays& cache_;
  std::string scalars_name_;
  bool scalars_named_;
  int scalars_type_;
  mesh_layout layout_;
  vtkSmartPointer<vtkFloatArray> points_, normals_, gradients_;
  vtkSmartPointer<vtkDataArray> scalars_;
  std::vector<vtkSmartPointer<vtkDataArray>> attributes_;
  vtkSmartPointer<vtkDataArray> cell_labels_;
  vtkSmartPointer<vtkDataArray> connectivity_, offsets_;
  bool ids64_ = false;
};

}  // namespace fleet::vtk_adapter
