#include "support/triangle_compare.h"

#include <array>
#include <map>
#include <sstream>
#include <vector>

namespace fleet::test {

triangle_diff compare_triangles(const plain_mesh& a, const plain_mesh& b,
                                const grid_transform& g) {
  std::vector<std::array<double, 3>> q;
  q.reserve(a.points.size() + b.points.size());
  for (const auto& p : a.points) q.push_back(g.to_index(p));
  for (const auto& p : b.points) q.push_back(g.to_index(p));
  // Well below any two crossings of distinct edges, well above float32 rounding of coordinates.
  const std::vector<std::int64_t> id = weld(q, 1e-4);
  const auto offset_b = static_cast<std::int64_t>(a.points.size());
  // +1 per triangle of a, -1 per triangle of b, by its vertex cycle from the smallest id.
  std::map<std::array<std::int64_t, 3>, std::int64_t> count;
  triangle_diff d;
  auto add = [&](const plain_mesh& m, std::int64_t off, int sign, std::int64_t& kept) {
    for (const auto& t : m.triangles) {
      std::array<std::int64_t, 3> w{id[off + t[0]], id[off + t[1]], id[off + t[2]]};
      if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) continue;
      const auto &p0 = q[off + t[0]], &p1 = q[off + t[1]], &p2 = q[off + t[2]];
      const double u[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
      const double v[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
      const double cx = u[1] * v[2] - u[2] * v[1], cy = u[2] * v[0] - u[0] * v[2],
                   cz = u[0] * v[1] - u[1] * v[0];
      if (cx * cx + cy * cy + cz * cz <= 1e-24) continue;
      while (!(w[0] < w[1] && w[0] < w[2])) w = {w[1], w[2], w[0]};
      count[w] += sign;
      ++kept;
    }
  };
  add(a, 0, 1, d.kept_a);
  add(b, offset_b, -1, d.kept_b);
  for (const auto& [t, n] : count) {
    if (n == 0) continue;
    (n > 0 ? d.only_a : d.only_b) += n > 0 ? n : -n;
    if (d.example.empty()) {
      const auto& p = q[static_cast<std::size_t>(t[0])];
      std::ostringstream s;
      s << (n > 0 ? "Fleet" : "VTK") << " alone has a triangle at index (" << p[0] << ", " << p[1]
        << ", " << p[2] << ")";
      d.example = s.str();
    }
  }
  return d;
}

}  // namespace fleet::test
