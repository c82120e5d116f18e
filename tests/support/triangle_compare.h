// Compares two triangle meshes of the same grid as oriented triangle sets: the strictest check
// of a triangulation (which diagonal splits each polygon, and which way each triangle faces).
#pragma once

#include <cstdint>
#include <string>

#include "support/mesh_compare.h"

namespace fleet::test {

/// How two meshes' oriented triangles differ, after welding the points of both together and
/// dropping the triangles that welding or flatness leaves without area.
struct triangle_diff {
  std::int64_t kept_a = 0, kept_b = 0;  // triangles compared
  std::int64_t only_a = 0, only_b = 0;  // triangles of one that the other lacks (with repeats)
  std::string example;
  bool same() const { return only_a == 0 && only_b == 0; }
};

/// The oriented triangles of @p a and @p b (points in world coordinates of grid @p g), after
/// welding the points of both together in index space and dropping the triangles that welding
/// or flatness leaves without area; each triangle counted with its repeats.
triangle_diff compare_triangles(const plain_mesh& a, const plain_mesh& b, const grid_transform& g);

}  // namespace fleet::test
