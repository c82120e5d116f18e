// Converts Fleet's triangle_mesh into the tests' plain_mesh.
#pragma once

#include <cstring>

#include "fleet/mesh.h"
#include "support/mesh_compare.h"

namespace fleet::test {

inline double scalar_at(const fleet::triangle_mesh& m, std::int64_t i) {
  const std::byte* p = m.scalars.data() + i * fleet::scalar_type_size(m.layout.scalars_type);
  switch (m.layout.scalars_type) {
#define FLEET_CASE(E, T) \
  case fleet::scalar_type::E: { T v; std::memcpy(&v, p, sizeof v); return static_cast<double>(v); }
    FLEET_CASE(int8, std::int8_t)
    FLEET_CASE(uint8, std::uint8_t)
    FLEET_CASE(int16, std::int16_t)
    FLEET_CASE(uint16, std::uint16_t)
    FLEET_CASE(int32, std::int32_t)
    FLEET_CASE(uint32, std::uint32_t)
    FLEET_CASE(int64, std::int64_t)
    FLEET_CASE(uint64, std::uint64_t)
    FLEET_CASE(float32, float)
    FLEET_CASE(float64, double)
#undef FLEET_CASE
  }
  return 0;
}

inline plain_mesh to_plain(const fleet::triangle_mesh& m) {
  plain_mesh out;
  const std::int64_t np = m.point_count();
  out.points.resize(np);
  for (std::int64_t i = 0; i < np; ++i)
    out.points[i] = {m.points[3 * i], m.points[3 * i + 1], m.points[3 * i + 2]};
  if (m.layout.normals) {
    out.normals.resize(np);
    for (std::int64_t i = 0; i < np; ++i)
      out.normals[i] = {m.normals[3 * i], m.normals[3 * i + 1], m.normals[3 * i + 2]};
  }
  if (m.layout.gradients) {
    out.gradients.resize(np);
    for (std::int64_t i = 0; i < np; ++i)
      out.gradients[i] = {m.gradients[3 * i], m.gradients[3 * i + 1], m.gradients[3 * i + 2]};
  }
  if (m.layout.scalars) {
    out.scalars.resize(np);
    for (std::int64_t i = 0; i < np; ++i) out.scalars[i] = scalar_at(m, i);
  }
  out.triangles.resize(m.cell_count());
  for (std::int64_t t = 0; t < m.cell_count(); ++t)
    out.triangles[t] = {m.cell_vertex(t, 0), m.cell_vertex(t, 1), m.cell_vertex(t, 2)};
  return out;
}

}  // namespace fleet::test

#include "support/line_compare.h"

namespace fleet::test {

/// The line segments of a mesh from flying_edges_2d (vertices_per_cell == 2).
inline plain_lines to_plain_lines(const fleet::triangle_mesh& m) {
  plain_lines out;
  const std::int64_t np = m.point_count();
  out.points.resize(np);
  for (std::int64_t i = 0; i < np; ++i)
    out.points[i] = {m.points[3 * i], m.points[3 * i + 1], m.points[3 * i + 2]};
  if (m.layout.scalars) {
    out.scalars.resize(np);
    for (std::int64_t i = 0; i < np; ++i) out.scalars[i] = scalar_at(m, i);
  }
  out.segments.resize(m.cell_count());
  for (std::int64_t s = 0; s < m.cell_count(); ++s)
    out.segments[s] = {m.cell_vertex(s, 0), m.cell_vertex(s, 1)};
  return out;
}

}  // namespace fleet::test
