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
  /// What inside_bits hold, for contour_options::by_value: the classification of the volume of
  /// the value_index numbered index_id at the threshold whose bytes are in threshold, when
  /// valid. Every pass 1 clears valid first, so a call that fails midway leaves it clear.
  struct classified {
    std::uint64_t index_id = 0;
    std::uint64_t threshold = 0;
    bool valid = false;
  } last;
  /// One byte per word of inside_bits, set where a reclassification flipped a flag; all zero
  /// between calls (and sized with inside_bits when first used).
  buffer<std::uint8_t> word_dirty;
};

}  // namespace fleet
