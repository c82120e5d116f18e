// The surface the host shows: a volume (generated or read from a .vti file) contoured by Fleet's
// core straight into a vtkPolyData, at full resolution or on a strided view of the volume for the
// low-resolution mode used while the iso value moves.
#pragma once

#include <vtkImageData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <memory>
#include <string>

#include "fleet/data_gen.h"
#include "fleet/flying_edges.h"

namespace fleet::host {

/// A volume that the host owns (its samples stay alive as long as it does).
struct loaded_volume {
  fleet::volume_view view;
  /// The suggested iso value and the range of the samples, for the keys that move it.
  double iso = 0, lo = 0, hi = 1;
  std::string description;
  // One of the two holds the samples.
  fleet::data_gen::volume generated;
  vtkSmartPointer<vtkImageData> image;
};

/// A generated field (fleet::data_gen) of @p size samples per axis, spacing 1 / (size - 1)
/// (so it spans the unit cube) centred on the origin.
/// @throw fleet::error for an unknown field name or a size < 2.
loaded_volume load_generated(const std::string& field, int size);

/// A .vti file, read with vtkXMLImageDataReader; its active point scalars (component 0).
/// @throw fleet::error if the file does not exist, is not a readable .vti, has no point scalars,
///        or has a scalar type the core does not read.
loaded_volume load_vti(const std::string& path);

/// The host's low-resolution view, through fleet::strided_view (fleet/interactive.h): every
/// @p stride-th sample along each axis, by strides in the view (no copy):
/// dims' = (dims - 1) / stride + 1, increments * stride, spacing * stride, the origin moved to the
/// first sample. An axis with fewer than stride + 1 samples uses the largest stride it allows.
/// Samples past the last full stride are dropped (up to stride - 1 layers at the far faces).
/// @pre stride >= 1 and volume.dims >= 2 on every axis.
fleet::volume_view strided_view(const fleet::volume_view& volume, int stride);

/// Contours @p volume at @p iso with normals into @p out (points, normals, triangles), reusing
/// @p out's arrays when they are large enough. Returns what the core reports.
/// @throw fleet::error as fleet::flying_edges_3d().
fleet::contour_stats contour_into(const fleet::volume_view& volume, double iso, vtkPolyData* out,
                                  fleet::contour_workspace& workspace);

}  // namespace fleet::host
