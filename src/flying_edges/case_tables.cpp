// The marching-cubes triangle table is VTK's own (vtkMarchingCubesTriangleCases), so that Fleet
// gives the triangles vtkMarchingCubes and vtkFlyingEdges3D give, diagonal for diagonal. It
// comes renumbered into Fleet's corners and edges in vtk_triangle_cases.inc, which
// scripts/gen_case_tables writes from the installed VTK: the core includes no VTK header.
// The square table for Flying Edges 2D is derived from a pixel's geometry, below.
#include "flying_edges/case_tables.h"

#include <utility>

namespace fleet::detail {
namespace {

// Per case, its triangles' edge ids, -1 terminated.
constexpr std::int8_t kVtkTriangleCases[256][16] = {
#include "flying_edges/vtk_triangle_cases.inc"
};

cube_case vtk_case(int index) {
  cube_case cc;
  // Crossed edges from the corners, so the mask does not hang on the table listing them all.
  for (int e = 0; e < 12; ++e)
    if (((index >> kEdgeCorners[e][0]) & 1) != ((index >> kEdgeCorners[e][1]) & 1))
      cc.edge_mask = static_cast<std::uint16_t>(cc.edge_mask | (1u << e));
  int n = 0;
  for (; n < 15 && kVtkTriangleCases[index][n] >= 0; ++n)
    cc.edges[n] = static_cast<std::uint8_t>(kVtkTriangleCases[index][n]);
  cc.triangles = static_cast<std::uint8_t>(n / 3);
  return cc;
}

}  // namespace

const std::array<cube_case, 256>& cube_cases() noexcept {
  static const std::array<cube_case, 256> table = [] {
    std::array<cube_case, 256> t{};
    for (int i = 0; i < 256; ++i) t[i] = vtk_case(i);
    return t;
  }();
  return table;
}

const std::array<cube_case, 256>& cube_cases_reversed() noexcept {
  static const std::array<cube_case, 256> table = [] {
    std::array<cube_case, 256> t = cube_cases();
    for (cube_case& cc : t)
      for (int n = 0; n < cc.triangles; ++n) std::swap(cc.edges[3 * n + 1], cc.edges[3 * n + 2]);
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
