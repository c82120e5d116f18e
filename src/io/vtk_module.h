// Fleet's I/O through VTK (the .vti, .pvti, .vtk, NIfTI and DICOM readers; the .vti, NIfTI and
// MetaImage volume writers; the .vtp, .vtk and .gltf mesh writers, the last for VTK's base64),
// kept out of fleet_io's base so that the fleet command loads VTK (tens of milliseconds) only
// for a file in one of those formats. The functions live in fleet_io_vtk_objects: linked into a
// program (every program that links fleet_io), they are used directly; the fleet command's
// module links only fleet_io_base and loads them on first use from the module fleet_io_vtk.so
// beside it. Internal to fleet_io.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "fleet/mesh.h"
#include "io/mesh_writer.h"
#include "io/reader_table.h"
#include "io/volume_writer.h"

namespace fleet::io::detail {

/// The module's file name.
inline constexpr const char* vtk_module_file = "fleet_io_vtk.so";

struct vtk_functions {
  /// The reader entry (read, probe, read_box) of a format the module reads: vti, pvti,
  /// vtk_legacy, nifti or dicom.
  const format_reader& (*reader)(input_format f);
  /// write_vtk_mesh (mesh_writer.h).
  void (*write_mesh)(const std::string& tmp, const std::string& path, const triangle_mesh& mesh,
                     mesh_format format, const mesh_write_options& options);
  /// Writes @p v, whose samples are @p data (contiguous, x fastest), to @p tmp with VTK's writer
  /// for @p f (vti, metaimage or nifti); whether the file was written.
  bool (*write_image)(const std::string& tmp, const volume_view& v,
                      const std::vector<std::byte>& data, volume_format f);
  /// Base64 of in[0, n) into out (4 characters per 3 bytes, padded); the characters written.
  std::size_t (*base64)(const unsigned char* in, std::size_t n, unsigned char* out);
};

/// The VTK functions, linked in or loaded from the module (once, thread-safe).
/// @throw fleet::error naming the module and where it was looked for, when it cannot be loaded.
const vtk_functions& vtk();

}  // namespace fleet::io::detail

/// The entry fleet_io_vtk_objects defines (and the module exports).
extern "C" __attribute__((visibility("default"))) const fleet::io::detail::vtk_functions*
fleet_io_vtk_functions();
