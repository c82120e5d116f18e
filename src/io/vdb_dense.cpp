#include "io/vdb_dense.h"

#include <openvdb/tools/Dense.h>

#include <memory>
#include <vector>

#include "core/memory_limit.h"
#include "io/reader_common.h"

namespace fleet::io::detail {
namespace {

using fleet::detail::saturating_mul;

template <class GridT>
volume dense_from_grid(const std::string& path, const GridT& grid, std::uint64_t memory_limit) {
  using T = typename GridT::ValueType;
  const openvdb::CoordBBox box = grid.evalActiveVoxelBoundingBox();
  if (box.empty()) fail(path, "grid '" + grid.getName() + "' has no active voxels");
  if (!grid.transform().isLinear())
    fail(path, "grid '" + grid.getName() + "' has a non-linear (frustum) transform");
  // OpenVDB's own int arithmetic on the box (its dims, the midpoints where copyToDense splits it)
  // overflows for coordinates near the int32 limits; a grid that reaches past 2^30 voxels from
  // the origin is refused (fuzz/regressions/fuzz_read_vdb).
  constexpr int kReach = 1 << 30;
  for (int a = 0; a < 3; ++a)
    if (box.min()[a] <= -kReach || box.max()[a] >= kReach)
      fail(path, "grid '" + grid.getName() + "' has active voxels " + std::to_string(kReach) +
                     " or more from the origin (" + std::to_string(box.min()[a]) + " to " +
                     std::to_string(box.max()[a]) + " along axis " + std::to_string(a) + ")");
  const openvdb::Coord d = box.dim();
  // Active tiles can span far more voxels than the file holds (one root tile: 4096^3): the dense
  // copy must fit before it is made. The dims of an int32 box are at most 2^32 each.
  const std::uint64_t count = saturating_mul(
      saturating_mul(std::uint64_t(std::uint32_t(d.x())), std::uint64_t(std::uint32_t(d.y()))),
      std::uint64_t(std::uint32_t(d.z())));
  check_claimed_bytes(path, "", saturating_mul(count, sizeof(T)),
                      "the dense copy of grid '" + grid.getName() + "' (" + std::to_string(d.x()) +
                          "x" + std::to_string(d.y()) + "x" + std::to_string(d.z()) + " voxels)",
                      memory_limit);
  auto data = std::make_shared<std::vector<T>>(static_cast<std::size_t>(count));
  openvdb::tools::Dense<T, openvdb::tools::LayoutXYZ> dense(box, data->data());
  openvdb::tools::copyToDense(grid, dense);
  volume out;
  volume_view& v = out.view;
  v.data = data->data();
  v.type = scalar_type_of<T>();
  v.dims = {d.x(), d.y(), d.z()};
  // World position of voxel min + ijk is the affine map of the index: its origin is the map of the
  // box's first voxel, and each axis's direction and spacing the map's change along that axis.
  const openvdb::Vec3d o = grid.transform().indexToWorld(box.min());
  v.origin = {o.x(), o.y(), o.z()};
  for (int a = 0; a < 3; ++a) {
    openvdb::Coord c = box.min();
    c[a] += 1;
    const openvdb::Vec3d col = grid.transform().indexToWorld(c) - o;
    const double len = col.length();
    v.spacing[a] = len;
    for (int r = 0; r < 3; ++r) v.direction[3 * r + a] = len > 0 ? col[r] / len : 0.0;
  }
  out.owner = data;
  out.size_bytes = data->size() * sizeof(T);
  out.array_name = grid.getName();
  out.format = input_format::vdb;
  return out;
}

}  // namespace

volume dense_volume_of_grid(const std::string& path, const openvdb::GridBase::Ptr& grid,
                            std::uint64_t memory_limit) {
  if (auto f = openvdb::gridPtrCast<openvdb::FloatGrid>(grid))
    return dense_from_grid(path, *f, memory_limit);
  if (auto d = openvdb::gridPtrCast<openvdb::DoubleGrid>(grid))
    return dense_from_grid(path, *d, memory_limit);
  fail(path, "grid '" + grid->getName() + "' has unsupported type " + grid->type() +
                 " (Fleet reads float and double grids)");
}

}  // namespace fleet::io::detail
