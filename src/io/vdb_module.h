// Fleet's OpenVDB reading and writing, kept out of fleet_io so that a program that never meets a
// .vdb file never loads OpenVDB (tens of milliseconds at start). The functions live in
// fleet_io_vdb_objects: linked into a program, they are used directly; otherwise fleet_io loads
// them on first use from the module fleet_io_vdb.so, beside the binary that holds fleet_io (the
// fleet command's module, in the build tree and installed). Internal to fleet_io.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "io/volume_reader.h"

namespace fleet::io::detail {

/// The module's file name.
inline constexpr const char* vdb_module_file = "fleet_io_vdb.so";

struct vdb_functions {
  /// read_volume() of a .vdb file: Fleet's check of the file (vdb_check.h), OpenVDB's read of
  /// the grid, its dense copy (vdb_dense.h).
  volume (*read)(const std::string& path, const read_options& opt);
  /// Writes @p data (@p v's samples, contiguous, x fastest) as an OpenVDB FloatGrid "density".
  void (*write)(const std::string& path, const volume_view& v, const std::vector<std::byte>& data);
};

// What vdb_functions points to, defined in fleet_io_vdb_objects (read_vdb_grid.cpp, write_vdb.cpp).
volume read_vdb_file(const std::string& path, const read_options& opt);
void write_vdb_file(const std::string& path, const volume_view& v,
                    const std::vector<std::byte>& data);

/// The OpenVDB functions, linked in or loaded from the module (once, thread-safe).
/// @throw fleet::error naming the module and where it was looked for, when it cannot be loaded.
const vdb_functions& vdb();

}  // namespace fleet::io::detail

/// The entry fleet_io_vdb_objects defines (and the module exports).
extern "C" __attribute__((visibility("default"))) const fleet::io::detail::vdb_functions*
fleet_io_vdb_functions();
