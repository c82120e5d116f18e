// OpenVDB grids (.vdb): the format's entry in the reader table. The reading itself
// (read_vdb_grid.cpp) is in fleet_io_vdb_objects, loaded on first use (vdb_module.h).
#include "io/reader_table.h"
#include "io/vdb_module.h"

namespace fleet::io::detail {
namespace {

volume read_vdb(const std::string& path, const read_options& opt) { return vdb().read(path, opt); }

}  // namespace

extern const format_reader vdb_reader{input_format::vdb, "vdb",   {".vdb", nullptr},
                                      read_vdb,          nullptr, nullptr};

}  // namespace fleet::io::detail
