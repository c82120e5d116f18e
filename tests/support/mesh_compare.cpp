#include "support/mesh_compare.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>

namespace fleet::test {
namespace {

using vec = std::array<double, 3>;

struct key_hash {
  std::size_t operator()(const std::array<std::int64_t, 3>& k) const {
    return static_cast<std::size_t>(k[0] * 73856093LL ^ k[1] * 19349663LL ^ k[2] * 83492791LL);
  }
};

/// Spatial hash for nearest-point queries within tol.
class point_grid {
public:
  explicit point_grid(double tol) : cell_(std::max(tol, 1e-12) * 2), tol_(tol) {}
  void insert(const vec& p, std::int64_t id) { cells_[key(p)].push_back({p, id}); }
  /// Id of a stored point within tol of p, or -1.
  std::int64_t find(const vec& p) const {
    const auto k = key(p);
    std::int64_t best = -1;
    double bestd = tol_ * tol_;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          auto it = cells_.find({k[0] + dx, k[1] + dy, k[2] + dz});
          if (it == cells_.end()) continue;
          for (const auto& [q, id] : it->second) {
            const double d = (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                             (p[2] - q[2]) * (p[2] - q[2]);
            if (d <= bestd) {
              bestd = d;
              best = id;
            }
          }
        }
    return best;
  }

private:
  std::array<std::int64_t, 3> key(const vec& p) const {
    return {static_cast<std::int64_t>(std::floor(p[0] / cell_)),
            static_cast<std::int64_t>(std::floor(p[1] / cell_)),
            static_cast<std::int64_t>(std::floor(p[2] / cell_))};
  }
  double cell_, tol_;
  std::unordered_map<std::array<std::int64_t, 3>, std::vector<std::pair<vec, std::int64_t>>,
                     key_hash>
      cells_;
};

std::vector<vec> to_index(const plain_mesh& m, const grid_transform& g) {
  std::vector<vec> out(m.points.size());
  for (std::size_t i = 0; i < m.points.size(); ++i) out[i] = g.to_index(m.points[i]);
  return out;
}

using chain = std::map<std::pair<std::int64_t, std::int64_t>, int>;

using cell_t = std::array<std::int64_t, 3>;

/// A non-degenerate triangle in welded ids, with the cells that may hold it.
struct placed_triangle {
  std::array<std::int64_t, 3> v;
  std::vector<cell_t> cells;
};

/// Places every non-degenerate triangle in the grid cell that holds it. Along an axis where the
/// triangle has extent, the midpoint of that extent names the cell. A triangle lying flat in a
/// grid face (a triangulation of a polygon that touches an ambiguous face twice may put one
/// there) lies in both cells beside the face: both are returned, and the comparison merges them.
std::vector<placed_triangle> place(const plain_mesh& m, const std::vector<vec>& q,
                                   const std::vector<std::int64_t>& ids) {
  std::vector<placed_triangle> out;
  for (const auto& t : m.triangles) {
    placed_triangle pt{{ids[t[0]], ids[t[1]], ids[t[2]]}, {cell_t{0, 0, 0}}};
    if (pt.v[0] == pt.v[1] || pt.v[1] == pt.v[2] || pt.v[0] == pt.v[2]) continue;
    for (int d = 0; d < 3; ++d) {
      const double lo = std::min({q[t[0]][d], q[t[1]][d], q[t[2]][d]});
      const double hi = std::max({q[t[0]][d], q[t[1]][d], q[t[2]][d]});
      const double mid = 0.5 * (lo + hi), nearest = std::round(mid);
      if (hi - lo < 1e-4 && std::abs(mid - nearest) < 1e-4) {
        std::vector<cell_t> next;
        for (auto c : pt.cells) {
          c[d] = static_cast<std::int64_t>(nearest) - 1;
          next.push_back(c);
          c[d] += 1;
          next.push_back(c);
        }
        pt.cells = next;
      } else {
        for (auto& c : pt.cells) c[d] = static_cast<std::int64_t>(std::floor(mid));
      }
    }
    out.push_back(std::move(pt));
  }
  return out;
}

/// Union-find over cells: cells that a flat triangle could belong to are compared as one.
class cell_groups {
public:
  cell_t find(const cell_t& c) {
    auto it = parent_.find(c);
    if (it == parent_.end()) {
      parent_[c] = c;
      return c;
    }
    if (it->second == c) return c;
    const cell_t root = find(it->second);
    parent_[c] = root;
    return root;
  }
  void join(const cell_t& a, const cell_t& b) {
    const cell_t ra = find(a), rb = find(b);
    if (ra != rb) parent_[std::max(ra, rb)] = std::min(ra, rb);
  }

private:
  std::map<cell_t, cell_t> parent_;
};

/// Signed boundary chain of each group's triangles.
std::map<cell_t, chain> group_chains(const std::vector<placed_triangle>& tris, cell_groups& g) {
  std::map<cell_t, chain> out;
  for (const auto& t : tris) {
    chain& ch = out[g.find(t.cells[0])];
    for (int e = 0; e < 3; ++e) {
      const std::int64_t p = t.v[e], r = t.v[(e + 1) % 3];
      if (p < r) ch[{p, r}] += 1; else ch[{r, p}] -= 1;
    }
  }
  for (auto& [cell, ch] : out)
    for (auto it = ch.begin(); it != ch.end();) it = it->second == 0 ? ch.erase(it) : ++it;
  return out;
}

double norm(const vec& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

}  // namespace

vec grid_transform::to_index(const vec& x) const {
  const auto& m = A;
  const double det = m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
                     m[2] * (m[3] * m[7] - m[4] * m[6]);
  const double inv[9] = {(m[4] * m[8] - m[5] * m[7]) / det, (m[2] * m[7] - m[1] * m[8]) / det,
                         (m[1] * m[5] - m[2] * m[4]) / det, (m[5] * m[6] - m[3] * m[8]) / det,
                         (m[0] * m[8] - m[2] * m[6]) / det, (m[2] * m[3] - m[0] * m[5]) / det,
                         (m[3] * m[7] - m[4] * m[6]) / det, (m[1] * m[6] - m[0] * m[7]) / det,
                         (m[0] * m[4] - m[1] * m[3]) / det};
  const vec d{x[0] - offset[0], x[1] - offset[1], x[2] - offset[2]};
  return {inv[0] * d[0] + inv[1] * d[1] + inv[2] * d[2], inv[3] * d[0] + inv[4] * d[1] + inv[5] * d[2],
          inv[6] * d[0] + inv[7] * d[1] + inv[8] * d[2]};
}

std::vector<std::int64_t> weld(const std::vector<vec>& q, double tol, std::int64_t* distinct) {
  point_grid grid(tol);
  std::vector<std::int64_t> ids(q.size());
  std::int64_t next = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const std::int64_t found = grid.find(q[i]);
    if (found >= 0) {
      ids[i] = found;
    } else {
      ids[i] = next;
      grid.insert(q[i], next++);
    }
  }
  if (distinct) *distinct = next;
  return ids;
}

surface_diff compare_surfaces(const plain_mesh& a, const plain_mesh& b, const grid_transform& g,
                              double tol) {
  surface_diff d;
  const auto qa = to_index(a, g), qb = to_index(b, g);
  // Weld each mesh on its own, at a tolerance well below the matching one.
  const auto wa = weld(qa, tol * 0.1, &d.points_a);
  const auto wb = weld(qb, tol * 0.1, &d.points_b);
  // Representative index position of every welded point of a, and a map b -> a.
  std::vector<vec> rep_a(static_cast<std::size_t>(d.points_a));
  std::vector<std::int64_t> any_a(static_cast<std::size_t>(d.points_a), -1);
  for (std::size_t i = 0; i < qa.size(); ++i) {
    rep_a[wa[i]] = qa[i];
    if (any_a[wa[i]] < 0) any_a[wa[i]] = static_cast<std::int64_t>(i);
  }
  point_grid grid(tol);
  for (std::int64_t i = 0; i < d.points_a; ++i) grid.insert(rep_a[i], i);
  std::vector<std::int64_t> b_to_a(static_cast<std::size_t>(d.points_b), -1);
  std::vector<std::int64_t> b_any(static_cast<std::size_t>(d.points_b), -1);
  for (std::size_t i = 0; i < qb.size(); ++i)
    if (b_any[wb[i]] < 0) b_any[wb[i]] = static_cast<std::int64_t>(i);
  std::vector<char> a_hit(static_cast<std::size_t>(d.points_a), 0);
  std::ostringstream problem;
  for (std::int64_t i = 0; i < d.points_b; ++i) {
    const std::int64_t m = grid.find(qb[b_any[i]]);
    b_to_a[i] = m;
    if (m < 0) {
      if (d.unmatched_points++ == 0) {
        const auto& p = qb[b_any[i]];
        problem << "point of B at index (" << p[0] << ", " << p[1] << ", " << p[2]
                << ") has no partner in A; ";
      }
      continue;
    }
    a_hit[m] = 1;
    const std::size_t ia = static_cast<std::size_t>(any_a[m]), ib = static_cast<std::size_t>(b_any[i]);
    if (!a.normals.empty() && !b.normals.empty()) {
      const auto& na = a.normals[ia];
      const auto& nb = b.normals[ib];
      d.max_normal_diff = std::max(d.max_normal_diff, norm({na[0] - nb[0], na[1] - nb[1], na[2] - nb[2]}));
    }
    if (!a.gradients.empty() && !b.gradients.empty()) {
      const auto& ga = a.gradients[ia];
      const auto& gb = b.gradients[ib];
      const double scale = std::max(1.0, norm(ga));
      d.max_gradient_diff = std::max(
          d.max_gradient_diff, norm({ga[0] - gb[0], ga[1] - gb[1], ga[2] - gb[2]}) / scale);
    }
    if (!a.scalars.empty() && !b.scalars.empty())
      d.max_scalar_diff = std::max(d.max_scalar_diff, std::abs(a.scalars[ia] - b.scalars[ib]));
    for (const auto& [name, arr] : a.arrays) {
      auto it = b.arrays.find(name);
      if (it == b.arrays.end() || it->second.components != arr.components) continue;
      for (int c = 0; c < arr.components; ++c) {
        const double x = arr.values[ia * arr.components + c];
        const double y = it->second.values[ib * arr.components + c];
        d.max_array_diff =
            std::max(d.max_array_diff, std::abs(x - y) / std::max(1.0, std::abs(x)));
      }
    }
  }
  for (std::int64_t i = 0; i < d.points_a; ++i)
    if (!a_hit[i] && d.unmatched_points++ == 0) problem << "a point of A has no partner in B; ";

  // Express b's triangles in a's welded ids (unmatched points get ids past a's range).
  std::vector<std::int64_t> b_ids(qb.size());
  for (std::size_t i = 0; i < qb.size(); ++i) {
    const std::int64_t m = b_to_a[wb[i]];
    b_ids[i] = m >= 0 ? m : d.points_a + wb[i];
  }
  const auto ta = place(a, qa, wa);
  const auto tb = place(b, qb, b_ids);
  d.triangles_a = static_cast<std::int64_t>(ta.size());
  d.triangles_b = static_cast<std::int64_t>(tb.size());
  cell_groups groups;
  for (const auto* tris : {&ta, &tb})
    for (const auto& t : *tris)
      for (std::size_t n = 1; n < t.cells.size(); ++n) groups.join(t.cells[0], t.cells[n]);
  const auto ca = group_chains(ta, groups);
  const auto cb = group_chains(tb, groups);
  std::map<std::array<std::int64_t, 3>, int> all;
  for (const auto& [cell, ch] : ca) all[cell] |= 1;
  for (const auto& [cell, ch] : cb) all[cell] |= 2;
  static const chain empty;
  for (const auto& [cell, which] : all) {
    ++d.cells_compared;
    const chain& x = (which & 1) ? ca.at(cell) : empty;
    const chain& y = (which & 2) ? cb.at(cell) : empty;
    if (x != y && d.cells_differing++ == 0) {
      problem << "cell (" << cell[0] << ", " << cell[1] << ", " << cell[2]
              << ") has different polygons (" << x.size() << " vs " << y.size()
              << " boundary edges):";
      auto show = [&](const chain& ch, const std::vector<vec>& pos, const std::vector<std::int64_t>& any) {
        for (const auto& [e, n] : ch) {
          const auto& p0 = pos[static_cast<std::size_t>(any[e.first])];
          const auto& p1 = pos[static_cast<std::size_t>(any[e.second])];
          problem << " [" << n << ": (" << p0[0] << "," << p0[1] << "," << p0[2] << ")-(" << p1[0]
                  << "," << p1[1] << "," << p1[2] << ")]";
        }
      };
      problem << " A:";
      show(x, qa, any_a);
      problem << " B:";
      show(y, qa, any_a);
      problem << "; ";
    }
  }
  d.first_problem = problem.str();
  return d;
}

std::int64_t bad_edges(const plain_mesh& m, const grid_transform& g, double tol) {
  const auto q = to_index(m, g);
  const auto ids = weld(q, tol);
  std::map<std::pair<std::int64_t, std::int64_t>, int> directed;
  for (const auto& t : m.triangles) {
    const std::int64_t v[3] = {ids[t[0]], ids[t[1]], ids[t[2]]};
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) continue;
    for (int e = 0; e < 3; ++e) directed[{v[e], v[(e + 1) % 3]}] += 1;
  }
  std::int64_t bad = 0;
  for (const auto& [e, n] : directed) {
    auto it = directed.find({e.second, e.first});
    if (n != 1 || it == directed.end() || it->second != 1) ++bad;
  }
  return bad;
}

double area(const plain_mesh& m) {
  double s = 0;
  for (const auto& t : m.triangles) {
    const auto &p = m.points[t[0]], &q = m.points[t[1]], &r = m.points[t[2]];
    const vec u{q[0] - p[0], q[1] - p[1], q[2] - p[2]}, v{r[0] - p[0], r[1] - p[1], r[2] - p[2]};
    s += 0.5 * norm({u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]});
  }
  return s;
}

double enclosed_volume(const plain_mesh& m) {
  double s = 0;
  for (const auto& t : m.triangles) {
    const auto &p = m.points[t[0]], &q = m.points[t[1]], &r = m.points[t[2]];
    s += p[0] * (q[1] * r[2] - q[2] * r[1]) - p[1] * (q[0] * r[2] - q[2] * r[0]) +
         p[2] * (q[0] * r[1] - q[1] * r[0]);
  }
  return s / 6.0;
}

}  // namespace fleet::test
