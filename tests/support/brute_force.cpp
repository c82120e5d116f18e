#include "support/brute_force.h"
#include "support/scalar_types.h"

#include <algorithm>
#include <cmath>

namespace fleet::test {

double value_at(const fleet::volume_view& v, std::int64_t idx) {
  return with_scalar_type(v.type, [&](auto tag) {
    return static_cast<double>(static_cast<const typename decltype(tag)::type*>(v.data)[idx]);
  });
}

namespace {

double crossing(double c, double a, double b) {
  const double t = (c - a) / (b - a);
  return std::isnan(t) ? 0.5 : std::clamp(t, 0.0, 1.0);
}

std::array<double, 3> to_world(const fleet::volume_view& v, const double idx_local[3]) {
  std::array<double, 3> w;
  for (int r = 0; r < 3; ++r) {
    w[r] = v.origin[r];
    for (int col = 0; col < 3; ++col)
      w[r] += v.direction[3 * r + col] * v.spacing[col] *
              (static_cast<double>(v.extent_begin[col]) + idx_local[col]);
  }
  return w;
}

}  // namespace

/// Brute-force marching squares on any plane view, straight from the definitions: for every
/// pixel, its four corners; a corner is inside when double(value) >= c; each crossed edge gets a
/// point at the linear crossing (t clamped to [0, 1], 0.5 when undefined); two crossings make a
/// segment, four make two, each around an inside corner; a segment runs with the inside to its
/// left (judged from the edge midpoints, which no corner is collinear with). Points are not
/// shared: the comparison is geometric.
plain_lines brute_force_lines(const fleet::volume_view& v, const std::vector<double>& values) {
  plain_lines out;
  int n = 0;
  while (v.dims[n] != 1) ++n;
  const int a = n == 0 ? 1 : 0, b = n == 2 ? 1 : 2;
  const auto inc = v.effective_increments();
  auto world = [&](double qa, double qb) {
    double idx[3];
    idx[a] = qa;
    idx[b] = qb;
    idx[n] = 0;
    return to_world(v, idx);
  };
  for (double c : values)
    for (std::int64_t j = 0; j + 1 < v.dims[b]; ++j)
      for (std::int64_t i = 0; i + 1 < v.dims[a]; ++i) {
        const std::int64_t corner_ij[4][2] = {{i, j}, {i + 1, j}, {i, j + 1}, {i + 1, j + 1}};
        double s[4];
        bool in[4];
        for (int k = 0; k < 4; ++k) {
          s[k] = value_at(v, v.component + corner_ij[k][0] * inc[a] + corner_ij[k][1] * inc[b]);
          in[k] = s[k] >= c;
        }
        const int edge[4][2] = {{0, 1}, {2, 3}, {0, 2}, {1, 3}};
        std::int64_t pid[4] = {-1, -1, -1, -1};
        double mid[4][2];
        for (int e = 0; e < 4; ++e) {
          const int p = edge[e][0], q = edge[e][1];
          mid[e][0] = 0.5 * double(corner_ij[p][0] + corner_ij[q][0] - 2 * i);
          mid[e][1] = 0.5 * double(corner_ij[p][1] + corner_ij[q][1] - 2 * j);
          if (in[p] == in[q]) continue;
          const double t = crossing(c, s[p], s[q]);
          const double qa = double(corner_ij[p][0]) + t * double(corner_ij[q][0] - corner_ij[p][0]);
          const double qb = double(corner_ij[p][1]) + t * double(corner_ij[q][1] - corner_ij[p][1]);
          pid[e] = static_cast<std::int64_t>(out.points.size());
          out.points.push_back(world(qa, qb));
          out.scalars.push_back(c);
        }
        std::vector<std::array<int, 3>> segs;  // edge, edge, a corner on the cut-off side
        std::vector<int> crossed;
        for (int e = 0; e < 4; ++e)
          if (pid[e] >= 0) crossed.push_back(e);
        if (crossed.size() == 2) segs.push_back({crossed[0], crossed[1], 0});
        if (crossed.size() == 4)
          for (int k = 0; k < 4; ++k)
            if (in[k]) {
              std::vector<int> mine;
              for (int e = 0; e < 4; ++e)
                if (edge[e][0] == k || edge[e][1] == k) mine.push_back(e);
              segs.push_back({mine[0], mine[1], k});
            }
        for (auto [e0, e1, k] : segs) {
          const double ka = double(corner_ij[k][0] - i), kb = double(corner_ij[k][1] - j);
          const double side = (mid[e1][0] - mid[e0][0]) * (kb - mid[e0][1]) -
                              (mid[e1][1] - mid[e0][1]) * (ka - mid[e0][0]);
          if ((side > 0) != in[k]) std::swap(e0, e1);
          out.segments.push_back({pid[e0], pid[e1]});
        }
      }
  return out;
}

cell_reference brute_force_cells(const fleet::volume_view& v, const std::vector<double>& values) {
  cell_reference ref;
  const auto inc = v.effective_increments();
  // Corner c of a cell sits at (c & 1, c >> 1 & 1, c >> 2 & 1); the twelve edges by corners.
  const int edges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                            {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  // The six faces, each by its four corners in cyclic order.
  const int faces[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
  auto edge_of = [&](int p, int q) {
    for (int e = 0; e < 12; ++e)
      if ((edges[e][0] == p && edges[e][1] == q) || (edges[e][0] == q && edges[e][1] == p)) return e;
    return -1;
  };
  auto sample = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    return value_at(v, v.component + i * inc[0] + j * inc[1] + k * inc[2]);
  };
  for (std::size_t vi = 0; vi < values.size(); ++vi) {
    const double c = values[vi];
    // Points: every crossed edge of the grid, once.
    for (std::int64_t k = 0; k < v.dims[2]; ++k)
      for (std::int64_t j = 0; j < v.dims[1]; ++j)
        for (std::int64_t i = 0; i < v.dims[0]; ++i) {
          const double s0 = sample(i, j, k);
          const std::int64_t ijk[3] = {i, j, k};
          for (int axis = 0; axis < 3; ++axis) {
            if (ijk[axis] + 1 >= v.dims[axis]) continue;
            std::int64_t q[3] = {i, j, k};
            ++q[axis];
            const double s1 = sample(q[0], q[1], q[2]);
            if ((s0 >= c) == (s1 >= c)) continue;
            double idx[3] = {double(i), double(j), double(k)};
            idx[axis] += crossing(c, s0, s1);
            ref.points.push_back(to_world(v, idx));
          }
        }
    // Triangles: per cell, the crossed edges form loops on the faces; a loop of n edges is an
    // n-gon, n - 2 triangles.
    for (std::int64_t k = 0; k + 1 < v.dims[2]; ++k)
      for (std::int64_t j = 0; j + 1 < v.dims[1]; ++j)
        for (std::int64_t i = 0; i + 1 < v.dims[0]; ++i) {
          bool in[8];
          for (int cr = 0; cr < 8; ++cr)
            in[cr] = sample(i + (cr & 1), j + ((cr >> 1) & 1), k + ((cr >> 2) & 1)) >= c;
          int crossed = 0;
          for (int e = 0; e < 12; ++e) crossed += in[edges[e][0]] != in[edges[e][1]];
          if (crossed == 0) continue;
          std::vector<std::vector<int>> adj(12);
          for (const auto& f : faces) {
            std::vector<int> fe;
            for (int s = 0; s < 4; ++s) {
              const int p = f[s], q = f[(s + 1) % 4];
              if (in[p] != in[q]) fe.push_back(edge_of(p, q));
            }
            if (fe.size() == 2) {
              adj[fe[0]].push_back(fe[1]);
              adj[fe[1]].push_back(fe[0]);
            } else if (fe.size() == 4) {
              for (int s = 0; s < 4; ++s) {
                if (!in[f[s]]) continue;
                const int e0 = edge_of(f[s], f[(s + 1) % 4]), e1 = edge_of(f[s], f[(s + 3) % 4]);
                adj[e0].push_back(e1);
                adj[e1].push_back(e0);
              }
            }
          }
          int loops = 0;
          std::vector<char> seen(12, 0);
          for (int e = 0; e < 12; ++e) {
            if (seen[e] || adj[e].empty()) continue;
            ++loops;
            std::vector<int> stack{e};
            seen[e] = 1;
            while (!stack.empty()) {
              const int x = stack.back();
              stack.pop_back();
              for (int y : adj[x])
                if (!seen[y]) {
                  seen[y] = 1;
                  stack.push_back(y);
                }
            }
          }
          const int tris = crossed - 2 * loops;
          ref.triangles[{i, j, k, std::int64_t(vi)}] = tris;
          ref.total_triangles += tris;
        }
  }
  return ref;
}

}  // namespace fleet::test
