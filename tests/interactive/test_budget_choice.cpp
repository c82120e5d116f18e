// The frame budget's choice among a session's levels, from their predicted costs alone
// (src/interactive/budget_choice.h): the finest that fits, the growth that keeps a level out
// and asks for a spare, and the hysteresis of a run of requests. Expected picks are worked out
// by hand from the costs given here.
#include "interactive/budget_choice.h"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

namespace {

using fleet::detail::budget_choice;
using fleet::detail::choose_level;
using fleet::detail::level_cost;

constexpr double inf = std::numeric_limits<double>::infinity();

// Four levels, coarsest first (k = 8, 4, 2, 1), in ms against a budget of 11.1 ms.
std::vector<level_cost> levels(double k8, double k4, double k2, double k1) {
  return {{k8, 0}, {k4, 0}, {k2, 0}, {k1, 0}};
}

TEST(BudgetChoice, TheFinestThatFitsOrTheCoarsest) {
  EXPECT_EQ(3u, choose_level(levels(0.2, 0.6, 2.2, 11.1), 11.1, {}).level);  // k = 1 just fits
  EXPECT_EQ(2u, choose_level(levels(0.2, 0.6, 2.2, 11.2), 11.1, {}).level);
  EXPECT_EQ(0u, choose_level(levels(12, 20, 30, 40), 11.1, {}).level);  // none: the coarsest
  const std::vector<level_cost> one{{5.0, 0}};
  EXPECT_EQ(0u, choose_level(one, 1.0, {}).level);
}

TEST(BudgetChoice, GrowthKeepsALevelOutAndAsksForASpare) {
  std::vector<level_cost> c = levels(0.2, 0.6, 2.2, 7.0);
  c[3].growth = 9.0;  // 7 + 9 > 11.1: k = 2, and a spare grown for k = 1
  budget_choice b = choose_level(c, 11.1, {});
  EXPECT_EQ(2u, b.level);
  ASSERT_TRUE(b.grow_for.has_value());
  EXPECT_EQ(3u, *b.grow_for);
  c[3].growth = 4.0;  // 7 + 4 fits: k = 1, nothing to grow
  b = choose_level(c, 11.1, {});
  EXPECT_EQ(3u, b.level);
  EXPECT_FALSE(b.grow_for.has_value());
  // A growth running (infinite) keeps out every level that needs one; the spare asked for is
  // the finest level whose extraction alone fits.
  c = levels(0.2, 0.6, 2.2, 12.0);
  c[1].growth = c[2].growth = c[3].growth = inf;
  b = choose_level(c, 11.1, {});
  EXPECT_EQ(0u, b.level);
  ASSERT_TRUE(b.grow_for.has_value());
  EXPECT_EQ(2u, *b.grow_for);
  // A finer level out by its extraction alone is not grown for.
  c = levels(0.2, 0.6, 2.2, 12.0);
  EXPECT_FALSE(choose_level(c, 11.1, {}).grow_for.has_value());
}

TEST(BudgetChoice, GoingFinerNeedsRoomToSpareGoingCoarserDoesNot) {
  const double share = fleet::detail::finer_share * 11.1;  // 9.435 ms
  // From k = 2, k = 1 at 10 ms fits the budget but not the share: stay at k = 2.
  EXPECT_EQ(2u, choose_level(levels(0.2, 0.6, 2.2, 10.0), 11.1, 2).level);
  // Within the share: go to k = 1.
  EXPECT_EQ(3u, choose_level(levels(0.2, 0.6, 2.2, share - 0.01), 11.1, 2).level);
  // Already at k = 1: stay while it fits the budget.
  EXPECT_EQ(3u, choose_level(levels(0.2, 0.6, 2.2, 10.0), 11.1, 3).level);
  // Going coarser is immediate: from k = 1 at 12 ms to k = 2.
  EXPECT_EQ(2u, choose_level(levels(0.2, 0.6, 2.2, 12.0), 11.1, 3).level);
}

TEST(BudgetChoice, FromACoarseLevelTheFinestWithRoomToSpareNotTheLastOne) {
  // From k = 8, k = 1 at 10 ms is over the share; k = 2 (2.2 ms) has room: k = 2, not k = 8.
  EXPECT_EQ(2u, choose_level(levels(0.2, 0.6, 2.2, 10.0), 11.1, 0).level);
  // k = 2 over the share too (9.5 ms), k = 4 within it: k = 4.
  EXPECT_EQ(1u, choose_level(levels(0.2, 0.6, 9.5, 10.0), 11.1, 0).level);
  // None finer within the share: stay at k = 8.
  EXPECT_EQ(0u, choose_level(levels(0.2, 9.6, 9.7, 10.0), 11.1, 0).level);
  // The last level no longer fits and none finer is within the share: the finest that fits.
  EXPECT_EQ(3u, choose_level(levels(11.5, 9.6, 9.7, 10.0), 11.1, 0).level);
}

}  // namespace
