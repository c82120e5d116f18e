// The range of a view's values. Internal (src/ only): the interactive mode's frame budget and the
// command line (`fleet info`, `fleet contour`) both need it.
#pragma once

#include <array>

#include "fleet/volume.h"

namespace fleet::detail {

/// Smallest and largest finite value of component v.component over every sample of @p v (read
/// through its increments, so a strided view reads only its own samples); {NaN, NaN} when no
/// sample is finite.
/// @pre v is valid (volume_view::validate()).
std::array<double, 2> value_range(const volume_view& v);

}  // namespace fleet::detail
