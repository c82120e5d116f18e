// An OpenVDB grid copied dense: the box of its active voxels, placed by its affine transform.
// Internal to fleet_io.
#pragma once

#include <openvdb/openvdb.h>

#include <string>

#include "io/volume_reader.h"

namespace fleet::io::detail {

/// The dense copy of @p grid (read from @p path): the active voxels' bounding box, inactive
/// voxels taking the background value; origin, spacing and direction from the grid's linear
/// transform. Float and double grids only.
/// @throw fleet::error for another value type, an empty grid, a non-linear (frustum)
///        transform, active voxels 2^30 or more from the origin, or a copy larger than
///        @p memory_limit (read_options::memory_limit; 0: the memory available), before it is
///        allocated.
volume dense_volume_of_grid(const std::string& path, const openvdb::GridBase::Ptr& grid,
                            std::uint64_t memory_limit);

}  // namespace fleet::io::detail
