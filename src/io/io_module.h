// Loading one of fleet_io's optional modules (OpenVDB's, VTK's: vdb_module.h, vtk_module.h) on
// first use, from beside the binary that holds fleet_io (the fleet command's module, in the build
// tree and installed), so that a program that never meets their formats never loads their
// libraries. Internal to fleet_io.
#pragma once

#include <string>

namespace fleet::io::detail {

/// What the entry function @p entry (taking nothing, returning a pointer) of the module @p file
/// returns; the module stays loaded for the life of the process. Null, with the reason in
/// @p failure, when the module or its entry cannot be found.
const void* load_io_module(const char* file, const char* entry, std::string& failure);

}  // namespace fleet::io::detail
