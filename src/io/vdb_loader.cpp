// fleet_io's way to the OpenVDB functions (vdb_module.h): the ones linked into the program, or
// the module's, loaded the first time a .vdb file is read or written.
#include <mutex>
#include <string>

#include "fleet/volume.h"
#include "io/io_module.h"
#include "io/vdb_module.h"

// Weak: null unless fleet_io_vdb_objects is linked into the program (a weak reference does not
// pull it in).
extern "C" const fleet::io::detail::vdb_functions* fleet_io_vdb_functions()
    __attribute__((weak));

namespace fleet::io::detail {

const vdb_functions& vdb() {
  static std::once_flag once;
  static const vdb_functions* functions = nullptr;
  static std::string failure;
  std::call_once(once, [] {
    functions = fleet_io_vdb_functions
                    ? fleet_io_vdb_functions()
                    : static_cast<const vdb_functions*>(
                          load_io_module(vdb_module_file, "fleet_io_vdb_functions", failure));
  });
  if (functions == nullptr)
    throw error("fleet: .vdb files need Fleet's OpenVDB module, which could not be loaded: " +
                failure);
  return *functions;
}

}  // namespace fleet::io::detail
