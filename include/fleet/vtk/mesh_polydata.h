// A core mesh (fleet::triangle_mesh, as fleet::progressive_contour delivers them) as a
// vtkPolyData, without copying it: the poly data's arrays point into the mesh's buffers and keep
// the mesh alive. This is how a VTK application shows the surfaces of the interactive mode's core
// API (fleet/interactive.h): each result's mesh goes to the renderer as it is, and back to the
// session's pool once VTK lets go of the last array that points into it.
#pragma once

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <memory>
#include <string>

#include "fleet/mesh.h"

namespace fleet::vtk {

/// A vtkPolyData over @p mesh's buffers: float points; triangles as polys (line segments, from
/// the 2D core, as lines), with 32-bit connectivity unless the mesh holds 64-bit ids; and the
/// point arrays the mesh has: "Normals" (set as the normals), "Gradients", the contour value as
/// @p scalars_name (set as the scalars, of the mesh's scalar type), "EdgeIds" (int64) and the
/// interpolated attributes under their names. Only the cells' offsets are new memory (one id per
/// cell, plus one).
///
/// Every array that points into the mesh holds a reference to it, released when VTK frees or
/// reallocates that array: shallow copies of the poly data, and filters downstream that pass
/// arrays through, keep the mesh alive as long as they need it. The arrays alias memory that the
/// caller declared const: treat them as read-only (VTK filters write new arrays, as usual).
///
/// @pre @p mesh is not null and nobody writes to it while the poly data or any of its arrays is
///      alive (a progressive_contour does not reuse a mesh that is still referenced).
/// @throw fleet::error for a null mesh or a mesh whose buffers are smaller than its layout says;
///        std::bad_alloc.
vtkSmartPointer<vtkPolyData> to_polydata(std::shared_ptr<const triangle_mesh> mesh,
                                         const std::string& scalars_name = "Scalars");

}  // namespace fleet::vtk
