// Derives the marching-cubes triangle table from the geometry of a voxel, once, at first use.
//
// For each of the 256 inside/outside labellings of the corners:
//  1. on each of the six faces, join the crossed edges into segments: two crossings make one
//     segment; four (an ambiguous face, inside corners on a diagonal) make two segments, each
//     cutting off one inside corner;
//  2. orient each segment to run along d = o x F, where F is the face's outward normal and o
//     points from the face's inside corners to its outside corners; this makes every loop
//     counter-clockwise about the outward (decreasing-value) normal;
//  3. chain the segments into closed loops (each crossed edge ends one segment and starts
//     another) and fan-triangulate each loop from its first edge.
// The face rule depends only on the face's own corners, so neighbouring voxels agree on every
// shared face and the surface has no cracks.
#include "flying_edges/case_tables.h"

#include <algorithm>
#include <utility>

namespace fleet::detail {
namespace {

struct vec3 {
  double x, y, z;
};
vec3 operator-(vec3 a, vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
vec3 operator+(vec3 a, vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
vec3 operator*(double s, vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
double dot(vec3 a, vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
vec3 cross(vec3 a, vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

vec3 corner_pos(int c) { return {double(c & 1), double((c >> 1) & 1), double((c >> 2) & 1)}; }
vec3 edge_mid(int e) {
  return 0.5 * (corner_pos(kEdgeCorners[e][0]) + corner_pos(kEdgeCorners[e][1]));
}

int edge_between(int a, int b) {
  for (int e = 0; e < 12; ++e) {
    const auto& c = kEdgeCorners[e];
    if ((c[0] == a && c[1] == b) || (c[0] == b && c[1] == a)) return e;
  }
  return -1;
}

struct face {
  std::array<int, 4> corners;  // cyclic order around the face
  vec3 normal;                 // outward
};
constexpr std::array<face, 6> kFaces{{
    {{0, 2, 6, 4}, {-1, 0, 0}},
    {{1, 3, 7, 5}, {1, 0, 0}},
    {{0, 1, 5, 4}, {0, -1, 0}},
    {{2, 3, 7, 6}, {0, 1, 0}},
    {{0, 1, 3, 2}, {0, 0, -1}},
    {{4, 5, 7, 6}, {0, 0, 1}},
}};

vec3 mean_of(const int* corners, int n) {
  vec3 m{0, 0, 0};
  for (int i = 0; i < n; ++i) m = m + corner_pos(corners[i]);
  return (1.0 / n) * m;
}

cube_case derive_case(int index) {
  auto inside = [index](int c) { return ((index >> c) & 1) != 0; };
  std::array<int, 12> next;
  next.fill(-1);
  auto add_segment = [&](int ea, int eb, vec3 o, vec3 F) {
    const vec3 d = cross(o, F);
    if (dot(edge_mid(eb) - edge_mid(ea), d) < 0) std::swap(ea, eb);
    next[ea] = eb;
  };
  for (const face& f : kFaces) {
    int in[4], out[4], nin = 0, nout = 0;
    for (int c : f.corners) (inside(c) ? in[nin++] : out[nout++]) = c;
    if (nin == 0 || nout == 0) continue;
    if (nin == 2 && nout == 2 && edge_between(in[0], in[1]) < 0) {
      // Ambiguous: cut off each inside corner by itself.
      for (int k = 0; k < 2; ++k) {
        const int a = in[k];
        int around[2], n = 0;
        for (int c : f.corners)
          if (!inside(c) && edge_between(a, c) >= 0) around[n++] = c;
        add_segment(edge_between(a, around[0]), edge_between(a, around[1]),
                    mean_of(out, nout) - corner_pos(a), f.normal);
      }
      continue;
    }
    int crossed[2], n = 0;
    for (int i = 0; i < 4; ++i) {
      const int a = f.corners[i], b = f.corners[(i + 1) % 4];
      if (inside(a) != inside(b)) crossed[n++] = edge_between(a, b);
    }
    add_segment(crossed[0], crossed[1], mean_of(out, nout) - mean_of(in, nin), f.normal);
  }

  cube_case cc;
  for (int e = 0; e < 12; ++e)
    if (next[e] >= 0) cc.edge_mask = static_cast<std::uint16_t>(cc.edge_mask | (1u << e));
  std::array<bool, 12> used{};
  for (int start = 0; start < 12; ++start) {
    if (next[start] < 0 || used[start]) continue;
    int loop[12], n = 0;
    for (int e = start; !used[e]; e = next[e]) {
      used[e] = true;
      loop[n++] = e;
    }
    for (int t = 1; t + 1 < n; ++t) {
      std::uint8_t* tri = &cc.edges[3 * cc.triangles++];
      tri[0] = static_cast<std::uint8_t>(loop[0]);
      tri[1] = static_cast<std::uint8_t>(loop[t]);
      tri[2] = static_cast<std::uint8_t>(loop[t + 1]);
    }
  }
  return cc;
}

}  // namespace

const std::array<cube_case, 256>& cube_cases() noexcept {
  static const std::array<cube_case, 256> table = [] {
    std::array<cube_case, 256> t{};
    for (int i = 0; i < 256; ++i) t[i] = derive_case(i);
    return t;
  }();
  return table;
}

namespace {

// A pixel's table from its geometry: the crossed edges, joined in pairs (per inside corner when
// all four are crossed), each pair turned so that an inside corner lies to its left.
square_case derive_square_case(int index) {
  auto inside = [index](int c) { return ((index >> c) & 1) != 0; };
  auto crossed = [&](int e) {
    return inside(kSquareEdgeCorners[e][0]) != inside(kSquareEdgeCorners[e][1]);
  };
  auto mid = [](int e, double& x, double& y) {
    const int c0 = kSquareEdgeCorners[e][0], c1 = kSquareEdgeCorners[e][1];
    x = 0.5 * double((c0 & 1) + (c1 & 1));
    y = 0.5 * double(((c0 >> 1) & 1) + ((c1 >> 1) & 1));
  };
  // Each pair with a corner known to lie off its line on the side the pair cuts off.
  std::array<std::array<int, 3>, 2> pairs{};
  int n = 0;
  int edges[4], ne = 0;
  for (int e = 0; e < 4; ++e)
    if (crossed(e)) edges[ne++] = e;
  if (ne == 2) {
    pairs[n++] = {edges[0], edges[1], 0};
  } else if (ne == 4) {
    for (int c = 0; c < 4; ++c) {
      if (!inside(c)) continue;
      int pe[2], k = 0;
      for (int e = 0; e < 4; ++e)
        if (kSquareEdgeCorners[e][0] == c || kSquareEdgeCorners[e][1] == c) pe[k++] = e;
      pairs[n++] = {pe[0], pe[1], c};
    }
  }
  square_case sc;
  sc.segments = static_cast<std::uint8_t>(n);
  for (int s = 0; s < n; ++s) {
    int a = pairs[s][0], b = pairs[s][1];
    double ax, ay, bx, by;
    mid(a, ax, ay);
    mid(b, bx, by);
    // A corner tells the side: on the left (positive cross product) it must be inside. No
    // corner lies on a line through two edge midpoints. With one segment every corner is on
    // the side its label says; with two, only the corner that segment cuts off is sure to be.
    const int c = pairs[s][2];
    const double side = (bx - ax) * (double((c >> 1) & 1) - ay) - (by - ay) * (double(c & 1) - ax);
    if ((side > 0) != inside(c)) std::swap(a, b);
    sc.edges[2 * s] = static_cast<std::uint8_t>(a);
    sc.edges[2 * s + 1] = static_cast<std::uint8_t>(b);
  }
  return sc;
}

}  // namespace

const std::array<square_case, 16>& square_cases() noexcept {
  static const std::array<square_case, 16> table = [] {
    std::array<square_case, 16> t{};
    for (int i = 0; i < 16; ++i) t[i] = derive_square_case(i);
    return t;
  }();
  return table;
}

}  // namespace fleet::detail
