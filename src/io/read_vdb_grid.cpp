// OpenVDB grids (.vdb, openvdb::io::File), after Fleet's own walk of the file (vdb_check.h),
// copied dense (vdb_dense.h); in fleet_io_vdb_objects (vdb_module.h). Fuzzed by
// fuzz/fuzz_read_vdb.
#include <openvdb/openvdb.h>

#include <algorithm>
#include <new>
#include <vector>

#include "io/reader_common.h"
#include "io/vdb_check.h"
#include "io/vdb_dense.h"
#include "io/vdb_module.h"

namespace fleet::io::detail {

volume read_vdb_file(const std::string& path, const read_options& opt) {
  openvdb::initialize();
  // OpenVDB 10 trusts the lengths and counts in the file (see io/vdb_check.h): Fleet walks them
  // first, so that a corrupt file is refused instead of running for minutes through gigabytes.
  check_vdb_file(path);
  try {
    openvdb::io::File file(path);
    file.open(false);  // no delayed loading: a truncated file fails here or in readGrid
    std::vector<std::string> names, usable;
    openvdb::GridPtrVecPtr meta = file.readAllGridMetadata();
    for (const auto& g : *meta) {
      names.push_back(g->getName());
      if (g->isType<openvdb::FloatGrid>() || g->isType<openvdb::DoubleGrid>())
        usable.push_back(g->getName());
    }
    std::string name = opt.array;
    if (name.empty()) {
      if (usable.empty()) {
        std::string all;
        for (const auto& g : *meta)
          all += (all.empty() ? "" : ", ") + g->getName() + " (" + g->type() + ")";
        fail(path, "no float or double grid (unsupported type; the file has: " +
                       (all.empty() ? "no grids" : all) + ")");
      }
      name = usable.front();
    } else if (std::find(names.begin(), names.end(), name) == names.end()) {
      std::string all;
      for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
      fail(path, "no grid named '" + name + "' (the file has: " + all + ")");
    }
    openvdb::GridBase::Ptr base = file.readGrid(name);
    file.close();
    volume out = dense_volume_of_grid(path, base, opt.memory_limit);
    // The grid's transform places the samples: a non-finite or zero voxel size is refused.
    check_placement(path, out);
    out.available_arrays = names;
    return out;
  } catch (const openvdb::Exception& e) {
    fail(path, std::string("OpenVDB: ") + e.what());
  } catch (const std::bad_alloc&) {
    fail(path, "OpenVDB ran out of memory reading it (corrupt?)");
  }
}

}  // namespace fleet::io::detail
