// The scratch memory behind fleet::contour_workspace. Internal.
#pragma once

#include <cstdint>

#include "fleet/flying_edges.h"
#include "fleet/mesh.h"
#include "flying_edges/fe3d_context.h"

namespace fleet {

struct contour_workspace::impl {
  buffer<std::uint64_t> inside_bits;
  buffer<detail::row_meta> rows;
  buffer<std::int64_t> point_base;
  buffer<std::int64_t> tri_base;
  buffer<std::uint8_t> row_state;
  buffer<std::uint64_t> row_cases;
  detail::case_lists cases;
};

}  // namespace fleet
