// fleet_io's way to the VTK functions (vtk_module.h): the ones linked into the program, or the
// module's, loaded the first time a file in one of their formats is read or written.
#include <mutex>
#include <string>

#include "fleet/volume.h"
#include "io/io_module.h"
#include "io/vtk_module.h"

// Weak: null unless fleet_io_vtk_objects is linked into the program (a weak reference does not
// pull it in).
extern "C" const fleet::io::detail::vtk_functions* fleet_io_vtk_functions()
    __attribute__((weak));

namespace fleet::io::detail {

const vtk_functions& vtk() {
  static std::once_flag once;
  static const vtk_functions* functions = nullptr;
  static std::string failure;
  std::call_once(once, [] {
    functions = fleet_io_vtk_functions
                    ? fleet_io_vtk_functions()
                    : static_cast<const vtk_functions*>(
                          load_io_module(vtk_module_file, "fleet_io_vtk_functions", failure));
  });
  if (functions == nullptr)
    throw error("fleet: this file needs Fleet's VTK module, which could not be loaded: " +
                failure);
  return *functions;
}

}  // namespace fleet::io::detail
