// The frame budget's choice among levels from their predicted costs (budget_choice.h).
#include "interactive/budget_choice.h"

namespace fleet::detail {

budget_choice choose_level(std::span<const level_cost> costs, double budget,
                           std::optional<std::size_t> last) {
  auto total = [&](std::size_t i) { return costs[i].extraction + costs[i].growth; };
  budget_choice c;
  std::optional<std::size_t> fits_if_grown;
  for (std::size_t i = 0; i < costs.size(); ++i) {
    if (total(i) <= budget) c.level = i;
    if (costs[i].extraction <= budget) fits_if_grown = i;
  }
  if (last && c.level > *last && total(c.level) > finer_share * budget) {
    // The finest level between the two that has room to spare, rather than the last one, so
    // that a session does not stay coarse for long while a finer level fits easily.
    std::size_t step = *last;
    for (std::size_t i = *last + 1; i < c.level; ++i)
      if (total(i) <= finer_share * budget) step = i;
    if (step != *last || total(*last) <= budget) c.level = step;
  }
  if (fits_if_grown && *fits_if_grown > c.level && costs[*fits_if_grown].growth > 0)
    c.grow_for = fits_if_grown;
  return c;
}

}  // namespace fleet::detail
