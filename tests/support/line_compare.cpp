#include "support/line_compare.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <tuple>

namespace fleet::test {
namespace {

using key = std::tuple<std::int64_t, std::int64_t, std::int64_t>;

key bucket(const std::array<double, 3>& p, double cell) {
  return {static_cast<std::int64_t>(std::floor(p[0] / cell)),
          static_cast<std::int64_t>(std::floor(p[1] / cell)),
          static_cast<std::int64_t>(std::floor(p[2] / cell))};
}

bool near(const std::array<double, 3>& p, const std::array<double, 3>& q, double tol) {
  return std::abs(p[0] - q[0]) <= tol && std::abs(p[1] - q[1]) <= tol &&
         std::abs(p[2] - q[2]) <= tol;
}

std::string describe(const plain_lines& l, std::int64_t s, const char* where) {
  std::ostringstream o;
  const auto& p = l.points[l.segments[s][0]];
  const auto& q = l.points[l.segments[s][1]];
  o << "segment " << s << " only in " << where << ": (" << p[0] << ", " << p[1] << ", " << p[2]
    << ") -> (" << q[0] << ", " << q[1] << ", " << q[2] << ")";
  return o.str();
}

/// Spatial hash of points: ids by bucket of size >= 2 tol, so a near point is in one of the 27
/// buckets around a query.
struct point_grid {
  double cell;
  std::map<key, std::vector<std::int64_t>> cells;
  template <class F>
  void for_near(const std::array<double, 3>& p, F f) const {
    const auto [x, y, z] = bucket(p, cell);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          auto it = cells.find({x + dx, y + dy, z + dz});
          if (it == cells.end()) continue;
          for (std::int64_t id : it->second) f(id);
        }
  }
};

}  // namespace

segment_diff compare_segments(const plain_lines& a, const plain_lines& b, double tol,
                              bool directed) {
  // Bucket b's segments by their first endpoint, and, when undirected, by the second as well.
  const double cell = std::max(4 * tol, 1e-12);
  point_grid starts{cell, {}};
  for (std::int64_t s = 0; s < static_cast<std::int64_t>(b.segments.size()); ++s) {
    starts.cells[bucket(b.points[b.segments[s][0]], cell)].push_back(s);
    if (!directed) starts.cells[bucket(b.points[b.segments[s][1]], cell)].push_back(s);
  }
  std::vector<char> used(b.segments.size(), 0);
  segment_diff d;
  for (std::int64_t s = 0; s < static_cast<std::int64_t>(a.segments.size()); ++s) {
    const auto& p = a.points[a.segments[s][0]];
    const auto& q = a.points[a.segments[s][1]];
    // The closest unmatched candidate, not the first one within tol: tiny segments near one
    // corner (crossings at t ~ 1e-4) are all within tol of each other.
    std::int64_t match = -1;
    double best = 0;
    starts.for_near(p, [&](std::int64_t t) {
      if (used[t]) return;
      const auto& u = b.points[b.segments[t][0]];
      const auto& v = b.points[b.segments[t][1]];
      auto err = [](const std::array<double, 3>& x, const std::array<double, 3>& y) {
        return std::max({std::abs(x[0] - y[0]), std::abs(x[1] - y[1]), std::abs(x[2] - y[2])});
      };
      double e = -1;
      if (near(p, u, tol) && near(q, v, tol)) e = std::max(err(p, u), err(q, v));
      if (!directed && near(p, v, tol) && near(q, u, tol)) {
        const double e2 = std::max(err(p, v), err(q, u));
        if (e < 0 || e2 < e) e = e2;
      }
      if (e >= 0 && (match < 0 || e < best)) {
        match = t;
        best = e;
      }
    });
    if (match >= 0) {
      used[match] = 1;
    } else {
      if (d.first.empty()) d.first = describe(a, s, "a");
      ++d.only_in_a;
    }
  }
  for (std::int64_t t = 0; t < static_cast<std::int64_t>(b.segments.size()); ++t)
    if (!used[t]) {
      if (d.first.empty()) d.first = describe(b, t, "b");
      ++d.only_in_b;
    }
  return d;
}

double total_length(const plain_lines& l) {
  double sum = 0;
  for (const auto& s : l.segments) {
    const auto& p = l.points[s[0]];
    const auto& q = l.points[s[1]];
    sum += std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                     (p[2] - q[2]) * (p[2] - q[2]));
  }
  return sum;
}

namespace {
/// Representative id of each point after welding points within tol.
std::vector<std::int64_t> weld_points(const plain_lines& l, double tol) {
  point_grid g{std::max(4 * tol, 1e-12), {}};
  std::vector<std::int64_t> rep(l.points.size());
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(l.points.size()); ++i) {
    std::int64_t r = i;
    g.for_near(l.points[i], [&](std::int64_t j) {
      if (r == i && near(l.points[i], l.points[j], tol)) r = rep[j];
    });
    rep[i] = r;
    g.cells[bucket(l.points[i], g.cell)].push_back(i);
  }
  return rep;
}
}  // namespace

std::int64_t unbalanced_points(const plain_lines& l, double tol) {
  const auto rep = weld_points(l, tol);
  std::map<std::int64_t, std::int64_t> balance;
  for (const auto& s : l.segments) {
    ++balance[rep[s[0]]];
    --balance[rep[s[1]]];
  }
  std::int64_t n = 0;
  for (const auto& [id, b] : balance) n += b != 0;
  return n;
}

std::int64_t duplicate_points(const plain_lines& l, double tol) {
  const auto rep = weld_points(l, tol);
  std::int64_t n = 0;
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(rep.size()); ++i) n += rep[i] != i;
  return n;
}

}  // namespace fleet::test
