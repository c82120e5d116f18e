// Writing meshes to files. Internal to the fleet command for now (the I/O issue adds the other
// formats); depends on the core only.
#pragma once

#include <string>

#include "fleet/mesh.h"

namespace fleet::io {

/// Writes @p mesh (triangles, with normals when it has them) as binary little-endian PLY, which
/// ParaView, MeshLab and Blender open. The file is written under a temporary name in the same
/// folder and renamed when complete, so a failed write never leaves a partial file.
/// @pre mesh.layout.vertices_per_cell == 3.
/// @throw fleet::error when the folder does not exist or is not writable, or the disk fills up.
void write_ply(const std::string& path, const triangle_mesh& mesh);

}  // namespace fleet::io
