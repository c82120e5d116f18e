// The entry of fleet_io_vdb_objects: the table fleet_io's vdb() hands out (vdb_module.h).
#include "io/vdb_module.h"

const fleet::io::detail::vdb_functions* fleet_io_vdb_functions() {
  static constexpr fleet::io::detail::vdb_functions functions{
      fleet::io::detail::read_vdb_file, fleet::io::detail::write_vdb_file};
  return &functions;
}
