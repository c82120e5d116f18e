// The frame budget's choice among a session's levels, as a function of their predicted costs
// alone: what the session decides once cost_model.h has predicted each level. Internal to the
// interactive layer (not installed); the tests reach it through src/.
#pragma once

#include <cstddef>
#include <optional>
#include <span>

namespace fleet::detail {

/// One level's predicted seconds for a request.
struct level_cost {
  double extraction = 0;  // the extraction's, times the margin
  double growth = 0;      // faulting in the room its surface lacks (0: none; may be infinite)
};

/// Going finer than the last request's level needs the finer level predicted within this share
/// of the budget, so that timing noise does not make the factor flip from frame to frame.
inline constexpr double finer_share = 0.85;

/// What choose_level() picked: indices into its costs.
struct budget_choice {
  std::size_t level = 0;
  /// A finer level than the one picked whose extraction fits the budget but whose growth keeps
  /// it out: a spare mesh should be grown for it.
  std::optional<std::size_t> grow_for;
};

/// The finest level whose extraction and growth fit in @p budget seconds (the coarsest when none
/// does), from @p costs, the levels coarsest first. With @p last (the previous request's level,
/// for a run of requests): a level finer than @p last only within finer_share of the budget,
/// the finest such one; @p last itself when none is and it still fits.
/// @pre costs is not empty; last, if any, is an index into it.
budget_choice choose_level(std::span<const level_cost> costs, double budget,
                           std::optional<std::size_t> last);

}  // namespace fleet::detail
