// fleet_io's way to the OpenVDB functions (vdb_module.h): the ones linked into the program, or
// the module's, loaded the first time a .vdb file is read or written.
#include "io/io_module.h"
#include "io/vdb_module.h"

// Weak: null unless fleet_io_vdb_objects is linked into the program (a weak reference does not
// pull it in).
extern "C" const fleet::io::detail::vdb_functions* fleet_io_vdb_functions()
    __attribute__((weak));

namespace fleet::io::detail {

const vdb_functions& vdb() {
  return io_module_functions(fleet_io_vdb_functions, vdb_module_file, "fleet_io_vdb_functions",
                             "fleet: .vdb files need Fleet's OpenVDB module");
}

}  // namespace fleet::io::detail
