// The surface the host shows: a volume (generated or read from a .vti file) contoured by a
// fleet::progressive_contour session (a strided low-resolution surface at once, the full one from
// the session's background thread), each result shown through a vtkPolyData that points into
// the session's mesh (no copy).
#pragma once

#include <vtkImageData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <memory>
#include <string>

#include "fleet/data_gen.h"
#include "fleet/flying_edges.h"
#include "fleet/interactive.h"
#include "fleet/slice_session.h"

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

/// The host's low-resolution factor: @p stride along every axis, shortened on an axis with fewer
/// than stride + 1 samples to the largest stride that keeps two samples there.
/// @pre stride >= 1 and volume.dims >= 2 on every axis.
fleet::sample_rate host_rate(const fleet::volume_view& volume, int stride);

/// The host's surface session over @p volume (whose samples must outlive it): each request()
/// returns the surface at once, strided at host_rate(volume, stride) or, when
/// @p budget_seconds > 0, at the factor the frame budget picks; the full-resolution surface
/// follows from the session's background thread (poll()). Normals on, row min/max on every
/// level.
/// @throw fleet::error as fleet::progressive_contour's constructor.
std::unique_ptr<fleet::progressive_contour> make_session(const fleet::volume_view& volume,
                                                         int stride, double budget_seconds);

/// The host's slice session over @p volume (whose samples must outlive it): each plane is cut
/// on the session's thread, first strided at host_rate(volume, stride) or, when
/// @p budget_seconds > 0, at the factor the frame budget picks, then at full resolution; the data
/// interpolated onto the cut's points (its scalars, for the lookup table).
/// @throw fleet::error as fleet::slice_session's constructor.
std::unique_ptr<fleet::slice_session> make_slice_session(const fleet::volume_view& volume,
                                                         int stride, double budget_seconds);

/// Makes @p surface show @p mesh, without copying it (fleet::vtk::to_polydata): its points,
/// normals and triangles point into the mesh, which they keep alive until the next show()
/// replaces them (the session then reuses the mesh's memory).
/// @throw fleet::error for a null mesh.
void show(vtkPolyData* surface, std::shared_ptr<const fleet::triangle_mesh> mesh);

}  // namespace fleet::host
