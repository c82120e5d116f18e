// Changed rows only: the surface of a volume that differs from the one contoured last in a few
// x-rows (a simulation whose front moves through a still region, a scan where most tissue does not
// move), re-extracted from those rows alone. The rows whose samples, and whose neighbours'
// samples, are unchanged keep their classification in the workspace and their points and
// triangles in the previous output, which are copied (their ids shifted) instead of recomputed;
// the output is bitwise identical to a full flying_edges_3d of the new volume.
//
//   fleet::contour_workspace ws;
//   fleet::triangle_mesh a, b;
//   fleet::flying_edges_3d(step0, opt, a, &ws);                 // a full extraction
//   std::vector<std::uint8_t> changed(step0.dims[1] * step0.dims[2]);
//   fleet::find_changed_rows(step0, step1, changed.data());     // or what the simulation knows
//   fleet::flying_edges_3d_changed_rows(step1, opt, changed.data(), a, b, ws);   // b == full
#pragma once

#include <cstdint>

#include "fleet/flying_edges.h"
#include "fleet/mesh.h"
#include "fleet/volume.h"

namespace fleet {

/// Marks the x-rows (j, k) of @p a and @p b whose samples differ: changed[k * dims[1] + j] = 1
/// where any sample of the row (any component) differs bitwise, 0 elsewhere (a NaN equals
/// itself; -0 and +0 differ). Runs on the SMP backend in force on the calling thread.
/// @pre @p changed has room for dims[1] * dims[2] bytes.
/// @throw fleet::error for an invalid view, or views of different types, components or dims.
void find_changed_rows(const volume_view& a, const volume_view& b, std::uint8_t* changed);

/// The iso-surface of @p volume at options.values[0] into @p sink, from the last call made with
/// @p workspace (flying_edges_3d or this one) and its output @p previous: only the rows of cells
/// within reach of a changed row are extracted again (row of cells (j, k) reads x-rows j .. j+2,
/// k .. k+1, and with normals or gradients j-1 .. j+2, k-1 .. k+2); the others' points and triangles
/// are copied from @p previous (when every row of cells is within reach, the call is a whole
/// extraction). The output is bitwise identical to flying_edges_3d(volume, options, ...) on any
/// backend and thread count.
/// @p changed: per x-row of @p volume (index k * dims[1] + j), nonzero where the row's samples
/// may differ from those of the last call's volume (find_changed_rows gives it; a caller that
/// knows which rows it wrote may mark them itself).
/// @pre the last call with @p workspace succeeded on a volume whose rows not marked in @p changed
///      hold the same samples as @p volume's, and @p previous is that call's output, unchanged.
///      (Checked: the workspace's last call was a whole extraction of one value of the same
///      type, component, dims and geometry, with the same arrays and winding, at the same
///      value, and @p previous has its sizes. Not checked: the samples of the rows not marked.)
/// @throw fleet::error for what flying_edges_3d refuses, more than one contour value,
///        interpolated attributes, halo faces, options.build_ranges, a null @p changed, a
///        workspace whose last call does not match as above, or @p sink being @p previous;
///        fleet::cancelled; what the sink throws. After an error the workspace holds no
///        previous extraction: the next call must be flying_edges_3d.
contour_stats flying_edges_3d_changed_rows(const volume_view& volume, const contour_options& options,
                                           const std::uint8_t* changed,
                                           const triangle_mesh& previous, mesh_sink& sink,
                                           contour_workspace& workspace);

}  // namespace fleet
