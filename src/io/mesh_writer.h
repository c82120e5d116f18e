// Writing meshes to the files viewers open: VTK XML PolyData (.vtp, ParaView), binary PLY
// (MeshLab, Blender), binary STL (printers, CAD), Wavefront OBJ, legacy VTK (.vtk) and glTF 2.0
// (game engines, the web), as JSON with its buffer embedded (.gltf) or binary (.glb). Every
// writer writes under a temporary name in the target's folder and renames when complete, so a
// failed write never leaves a partial file.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fleet/mesh.h"

namespace fleet::io {

enum class mesh_format { vtp, ply, stl, obj, vtk, gltf, glb };

/// "vtp", "ply", "stl", "obj", "vtk", "gltf", "glb".
const char* mesh_format_name(mesh_format f) noexcept;

/// The format a file name asks for, by extension (case-insensitive).
/// @throw fleet::error for any other extension, listing the supported ones.
mesh_format mesh_format_for_path(const std::string& path);

/// Parses a format name as mesh_format_name() spells it.
/// @throw fleet::error for an unknown name, listing the known ones.
mesh_format parse_mesh_format(std::string_view name);

/// Whether this build can write @p f (.vtp, .vtk and .gltf need VTK: its writers, its base64).
bool can_write_mesh_format(mesh_format f) noexcept;

/// What to name the arrays that go along with the points (formats that can hold them).
struct mesh_write_options {
  /// Name of the per-point scalars (.vtp, .vtk), when the mesh has them.
  std::string scalars_name = "scalars";
  /// .vtp and .vtk only, for a piece of a distributed run: one flag per point, written as VTK's
  /// ghost array (vtkGhostType; 1 = DUPLICATEPOINT, a point another piece owns), and one global
  /// id per point (GlobalPointIds, set as the global ids). Null: not written.
  const std::uint8_t* ghost = nullptr;
  const std::int64_t* global_ids = nullptr;
  /// .gltf and .glb only: the triangles in groups, one glTF primitive each (a label map's
  /// labels): group n is triangles [cell_groups[n], cell_groups[n + 1]), its primitive's extras
  /// {"label": group_labels[n]}. All primitives share the points. Empty: one primitive.
  /// @pre cell_groups rises from 0 to the mesh's triangle count; one label per group.
  std::vector<std::int64_t> cell_groups;
  std::vector<double> group_labels;
};

/// Writes the triangles of @p mesh to @p path in @p format (default: by extension).
/// What each format holds: .vtp and .vtk points, triangles, and the Normals, Gradients and scalars
/// arrays the mesh has (binary); .ply points, normals when present, triangles (binary little
/// endian, 32-bit indices); .stl triangles with their facet normals (binary; STL has no shared
/// points); .obj points, normals when present (`vn`), triangles (1-based, `f a//a ...`); .gltf
/// and .glb one mesh primitive (or one per group: mesh_write_options::cell_groups) with POSITION (with its min and max), NORMAL when present and
/// 32-bit indices, in one buffer: embedded as a base64 data URI (.gltf) or the binary chunk of a
/// GLB container (.glb). An empty mesh is written as a valid empty file of the format.
/// @pre mesh.layout.vertices_per_cell == 3.
/// @throw fleet::error for an unknown extension, a folder that does not exist or is not
///        writable, a full disk, a mesh too large for the format (PLY, glTF and STL indices or
///        counts are 32-bit; a .glb file is at most 4 GiB); a format this build cannot write;
///        nothing is left at @p path then.
void write_mesh(const std::string& path, const triangle_mesh& mesh,
                std::optional<mesh_format> format = std::nullopt,
                const mesh_write_options& options = {});

/// write_mesh(path, mesh, mesh_format::ply): kept for fleet demo.
void write_ply(const std::string& path, const triangle_mesh& mesh);

namespace detail {
/// The .vtp and .vtk writers (in mesh_writer_vtk.cpp, on VTK's own writers, in the VTK module:
/// vtk_module.h); @p tmp is the temporary file to write. @throw fleet::error when VTK fails.
void write_vtk_mesh(const std::string& tmp, const std::string& path, const triangle_mesh& mesh,
                    mesh_format format, const mesh_write_options& options);
}  // namespace detail

}  // namespace fleet::io
