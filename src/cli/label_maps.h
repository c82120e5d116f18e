// The command line's label-map pieces: the --labels selection (all, a list, a range), each
// label's voxel count (fleet info --labels), and a label_surfaces mesh cut into one mesh per label
// (fleet contour -o 'organ_{label}.stl').
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "fleet/label_surfaces.h"
#include "fleet/mesh.h"
#include "fleet/volume.h"

namespace fleet::cli {

/// Parses --labels: "all", a comma-separated list ("3,5,9"), or an inclusive range "A:B"; the
/// selection, list or range goes into @p opt.
/// @throw fleet::error naming what is wrong (an empty item, a number that does not parse or is
///        not finite, a reversed range).
void parse_label_selection(const std::string& spec, label_options& opt);

/// Every value of component @p v.component and how many samples hold it, ascending; NaN samples
/// are counted apart into @p nan_count (if not null). In parallel on the current backend.
/// @pre v is valid.
std::vector<std::pair<double, std::int64_t>> label_counts(const volume_view& v,
                                                          std::int64_t* nan_count = nullptr);

/// A label as it goes into a file name: an integer without a decimal point, any other value in
/// its shortest form.
std::string label_text(double label);

/// @p pattern with every "{label}" replaced by label_text(@p label).
std::string label_file_name(const std::string& pattern, double label);

/// Label @p n's surface of @p all (label_surfaces' or label_contours_2d's output, with @p result
/// its offsets) as a mesh of its own: its points and point arrays copied, its triangles (or line
/// segments) renumbered from 0.
/// @pre n < result.labels.size().
void copy_label_surface(const triangle_mesh& all, const label_surfaces_result& result,
                        std::size_t n, triangle_mesh& out);

}  // namespace fleet::cli
