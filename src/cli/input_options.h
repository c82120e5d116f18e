// Options shared by the programs that read a volume (fleet info, fleet contour, fleet-mpi): the
// array, the input format and the raw layout; and the strided view behind --sample-rate.
#pragma once

#include <CLI/CLI.hpp>

#include "fleet/volume.h"
#include "io/volume_reader.h"

namespace fleet::cli {

/// Adds the input options (--array, --input-format, --dims, --type, --spacing, --origin,
/// --offset) to @p app, in the help group "input", storing into @p opt (which must outlive the
/// parse). A malformed value is a usage error naming its option. @p origin_option names the raw
/// origin's option (fleet slice keeps --origin for its plane).
void add_input_options(CLI::App& app, io::read_options& opt,
                       const std::string& origin_option = "--origin");

/// Every k-th sample of @p v along each axis, as a view of the same memory: dims (n - 1) / k + 1,
/// increments and spacing times k, the first sample where it was (the extent start folded into
/// the origin), same direction. k = 1 returns @p v unchanged.
/// Done by fleet::strided_view (fleet/interactive.h).
/// @pre k >= 1.
volume_view strided_view(const volume_view& v, int k);

}  // namespace fleet::cli
