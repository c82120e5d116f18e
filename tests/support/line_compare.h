// Independent checks of contour lines (2D Flying Edges) for Fleet's tests: segment sets compared
// up to order (and, on request, up to direction), closed loops, shared points, length. Knows
// nothing of Fleet's internals or of VTK.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace fleet::test {

/// Line segments in world coordinates, with an optional per-point scalar.
struct plain_lines {
  std::vector<std::array<double, 3>> points;
  std::vector<std::array<std::int64_t, 2>> segments;
  std::vector<double> scalars;  // empty or one per point
};

struct segment_diff {
  std::int64_t only_in_a = 0, only_in_b = 0;
  /// A description of the first unmatched segment, for the failure message.
  std::string first;
  bool same() const { return only_in_a == 0 && only_in_b == 0; }
};

/// Matches the segments of @p a and @p b one to one: two segments match when their endpoints
/// are within @p tol (per coordinate) of each other, in the same order when @p directed, in
/// either order otherwise; each segment of @p a takes the closest such segment of @p b still free.
/// Zero-length segments are compared like any other.
segment_diff compare_segments(const plain_lines& a, const plain_lines& b, double tol,
                              bool directed);

/// Sum of segment lengths.
double total_length(const plain_lines& l);

/// Points whose number of segments starting there differs from the number ending there, after
/// welding points closer than @p tol: 0 for a set of closed, consistently oriented loops.
std::int64_t unbalanced_points(const plain_lines& l, double tol);

/// Pairs of distinct point ids closer than @p tol: 0 when every crossing has one shared point.
std::int64_t duplicate_points(const plain_lines& l, double tol);

}  // namespace fleet::test
