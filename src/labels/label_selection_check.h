// The checks of a label selection that every label call makes. Internal.
#pragma once

#include <cmath>

#include "fleet/label_surfaces.h"

namespace fleet::detail {

/// @throw fleet::error for a non-finite background, an empty or non-finite label list, a
///        non-finite or reversed range, or an unknown selection.
inline void check_label_selection(const label_options& opt) {
  if (!std::isfinite(opt.background)) throw error("fleet: the background label must be finite");
  if (opt.select == label_selection::list) {
    if (opt.labels.empty()) throw error("fleet: label_selection::list with no labels");
    for (double l : opt.labels)
      if (!std::isfinite(l)) throw error("fleet: labels must be finite");
  } else if (opt.select == label_selection::range) {
    if (!std::isfinite(opt.range_first) || !std::isfinite(opt.range_last))
      throw error("fleet: the label range must be finite");
    if (opt.range_first > opt.range_last)
      throw error("fleet: the label range is reversed (range_first > range_last)");
  } else if (opt.select != label_selection::all) {
    throw error("fleet: unknown label_selection");
  }
}

}  // namespace fleet::detail
