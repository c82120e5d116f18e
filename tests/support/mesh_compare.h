// Independent checks of triangle meshes for Fleet's tests: welding, topology (watertight,
// oriented), area and enclosed volume, and a triangulation-independent comparison of two
// contour surfaces cell by cell. Knows nothing of Fleet's internals or of VTK.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace fleet::test {

/// A plain triangle mesh in world coordinates, with optional per-point arrays.
struct plain_mesh {
  std::vector<std::array<double, 3>> points;
  std::vector<std::array<std::int64_t, 3>> triangles;
  std::vector<std::array<double, 3>> normals;    // empty or one per point
  std::vector<std::array<double, 3>> gradients;  // empty or one per point
  std::vector<double> scalars;                   // empty or one per point
  /// Further point arrays by name, each with `components` values per point.
  struct array {
    int components = 1;
    std::vector<double> values;
  };
  std::map<std::string, array> arrays;
};

/// world = offset + A * index; the inverse maps points back to grid index space.
struct grid_transform {
  std::array<double, 9> A{1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::array<double, 3> offset{0, 0, 0};
  std::array<double, 3> to_index(const std::array<double, 3>& x) const;
};

/// Welds points closer than @p tol (in index units) into one id; returns the id of each input
/// point and the number of distinct points.
std::vector<std::int64_t> weld(const std::vector<std::array<double, 3>>& index_points, double tol,
                               std::int64_t* distinct = nullptr);

/// Result of comparing two contour surfaces.
struct surface_diff {
  std::int64_t points_a = 0, points_b = 0;      // distinct welded points
  std::int64_t unmatched_points = 0;            // points of one with no partner in the other
  std::int64_t cells_compared = 0;             // cells, or merged pairs of cells
  std::int64_t cells_differing = 0;             // cells whose polygon boundaries differ
  std::int64_t triangles_a = 0, triangles_b = 0;  // non-degenerate, after welding
  double max_normal_diff = 0;                   // over matched points, when both have normals
  double max_gradient_diff = 0;                 // relative to the gradient's magnitude
  double max_scalar_diff = 0;
  double max_array_diff = 0;  // over the arrays both have, relative to max(1, |value|)
  std::string first_problem;
  bool same_surface() const { return unmatched_points == 0 && cells_differing == 0; }
};

/// Compares two contour surfaces of the same grid: welds each, matches points (tolerance
/// @p tol in index units), places every non-degenerate triangle in the grid cell that holds it,
/// and compares, cell by cell, the oriented boundary of the union of the cell's triangles. Two
/// triangulations of the same oriented polygons compare equal; a different polygon, a flipped
/// orientation or a missing piece does not. A triangle lying flat in a grid face could belong to
/// either cell beside it: those two cells are then compared as one.
surface_diff compare_surfaces(const plain_mesh& a, const plain_mesh& b, const grid_transform& g,
                              double tol = 1e-3);

/// Topology of a welded mesh: every undirected edge used by exactly two triangles, once in each
/// direction. Returns the number of edges that break that (0 for a closed, consistently
/// oriented surface).
std::int64_t bad_edges(const plain_mesh& m, const grid_transform& g, double tol = 1e-4);

/// Surface area and signed enclosed volume (divergence theorem; positive when the triangles'
/// right-hand normals point outwards).
double area(const plain_mesh& m);
double enclosed_volume(const plain_mesh& m);

}  // namespace fleet::test
