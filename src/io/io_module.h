// Loading one of fleet_io's optional modules (OpenVDB's, VTK's: vdb_module.h, vtk_module.h) on
// first use, from beside the binary that holds fleet_io (the fleet command's module, in the build
// tree and installed), so that a program that never meets their formats never loads their
// libraries. Internal to fleet_io.
#pragma once

#include <mutex>
#include <string>

#include "fleet/volume.h"

namespace fleet::io::detail {

/// What the entry function @p entry (taking nothing, returning a pointer) of the module @p file
/// returns; the module stays loaded for the life of the process. Null, with the reason in
/// @p failure, when the module or its entry cannot be found.
const void* load_io_module(const char* file, const char* entry, std::string& failure);

/// A module's table of functions, once (thread-safe): @p linked's, when the program links the
/// module's objects (a weak reference, null otherwise), else the module @p file's @p entry's.
/// @throw fleet::error starting with @p need, naming the module and where it was looked for,
///        when it cannot be loaded.
template <class Functions>
const Functions& io_module_functions(const Functions* (*linked)(), const char* file,
                                     const char* entry, const char* need) {
  static std::once_flag once;
  static const Functions* functions = nullptr;
  static std::string failure;
  std::call_once(once, [&] {
    functions = linked ? linked()
                       : static_cast<const Functions*>(load_io_module(file, entry, failure));
  });
  if (functions == nullptr)
    throw error(std::string(need) + ", which could not be loaded: " + failure);
  return *functions;
}

}  // namespace fleet::io::detail
