// fleet_io's way to the VTK functions (vtk_module.h): the ones linked into the program, or the
// module's, loaded the first time a file in one of their formats is read or written.
#include "io/io_module.h"
#include "io/vtk_module.h"

// Weak: null unless fleet_io_vtk_objects is linked into the program (a weak reference does not
// pull it in).
extern "C" const fleet::io::detail::vtk_functions* fleet_io_vtk_functions()
    __attribute__((weak));

namespace fleet::io::detail {

const vtk_functions& vtk() {
  return io_module_functions(fleet_io_vtk_functions, vtk_module_file, "fleet_io_vtk_functions",
                             "fleet: this file needs Fleet's VTK module");
}

}  // namespace fleet::io::detail
