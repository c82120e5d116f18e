// The frame budget's cost model: predicted seconds of an extraction at each level of a
// progressive session, the margins learnt from how much slower requests ran than predicted, and
// the cost of the fresh memory a level's surface would fault in. Internal to the interactive
// layer; budget_choice.h picks a level from these costs.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "fleet/flying_edges.h"
#include "fleet/interactive.h"
#include "fleet/mesh.h"

namespace fleet::detail {

/// The budget's margin until 8 requests were timed (at a level, or in the session).
inline constexpr double first_margin = 1.2;

/// The geometric mean factor of @p r: triangles scale with its square (a surface), samples with
/// its cube.
double mean_factor(sample_rate r) noexcept;

/// What the cost model knows of one level of a session.
struct level_record {
  sample_rate rate{1, 1, 1};
  std::int64_t samples = 0;
  /// A timed extraction: its seconds and triangles.
  struct timing {
    double seconds = 0, cells = 0;
  };
  /// The last requests at this level that did not grow their mesh (a ring; 0 s: none yet).
  std::array<timing, 8> seen{};
  std::size_t seen_count = 0;
  /// The warm extraction before the first request (0 s: none), until 3 requests were timed.
  timing prepared;
  /// Measured over predicted seconds of the last requests at this level (a ring).
  std::array<double, 16> slowdowns{};
  std::size_t slowdown_count = 0;
  /// The session's request count when this level was last timed.
  std::size_t last_timed = 0;
};

/// Predicts seconds = c + a * samples + b * triangles, with triangles from the last measured
/// density, or where less, the level's own fastest recent request scaled to those triangles.
/// Not thread-safe: the session calls it with its request lock held.
class cost_model {
public:
  /// Fits c, a and b from the coarsest level @p l0 timed at @p s0 and, when the session has a
  /// second level, the next one @p l1 timed at @p s1 (null otherwise).
  void fit(const level_record& l0, const contour_stats& s0, const level_record* l1,
           const contour_stats* s1);
  /// Predicted seconds of an extraction at @p l.
  double predict(const level_record& l) const;
  /// Predicted output layout of an extraction at @p l (the last extraction's arrays).
  mesh_layout predicted_layout(const level_record& l) const;
  /// predicted_layout() with a quarter more room: the surface changes with the value.
  mesh_layout roomy_layout(const level_record& l) const;
  /// Seconds of faulting in the memory that @p into lacks for @p l's predicted surface: 0 when it
  /// has room; infinite while @p growing (a spare mesh being grown slows both down).
  double growth_seconds(const level_record& l, const triangle_mesh& into, bool growing) const;
  /// The session's margin: the 90th percentile of measured over predicted seconds of its last
  /// 32 timed requests (first_margin until 8), in [1, 2].
  double margin() const;
  /// @p l's own margin once 8 requests were timed at it (first_margin before); its excess over
  /// first_margin decays once the level went unpicked for 32 requests.
  double margin_for(const level_record& l) const;

  /// Learns from a request at @p l predicted at @p predicted seconds that ran @p st into a mesh
  /// of layout @p out; @p grew: the mesh had to grow for it.
  void learn(level_record& l, double predicted, const contour_stats& st, const mesh_layout& out,
             bool grew);
  /// Raises the cost of fresh memory where a growth of @p grown_bytes cost @p excess_seconds
  /// beyond the extraction's prediction.
  void learn_growth(double grown_bytes, double excess_seconds);
  /// Remembers @p out's layout for predicted_layout() (an extraction not timed as a request).
  void remember_layout(const mesh_layout& out);
  void set_fresh_seconds_per_byte(double s) noexcept { fresh_seconds_per_byte_ = s; }

private:
  double c_ = 0, a_ = 0, b_ = 0;
  double tri_density_ = 0;  // triangles of the last extraction times its factor squared
  mesh_layout last_layout_;
  double points_per_cell_ = 0.5;
  double fresh_seconds_per_byte_ = 0;
  std::array<double, 32> slowdowns_{};  // the session's, over every level (a ring)
  std::size_t slowdown_count_ = 0;
};

}  // namespace fleet::detail
