// Converts Fleet's triangle_mesh into the tests' plain_mesh.
#pragma once

#include <cstring>

#include "fleet/mesh.h"
#include "support/mesh_compare.h"
#include "support/scalar_types.h"

namespace fleet::test {

inline double scalar_at(const fleet::triangle_mesh& m, std::int64_t i) {
  const std::byte* p = m.scalars.data() + i * fleet::scalar_type_size(m.layout.scalars_type);
  return with_scalar_type(m.layout.scalars_type, [p](auto tag) {
    typename decltype(tag)::type v;
    std::memcpy(&v, p, sizeof v);
    return static_cast<double>(v);
  });
}

/// The first @p n triples of @p xyz into @p out (resized to @p n).
template <class Out, class In>
void copy_triples(const In& xyz, std::int64_t n, Out& out) {
  out.resize(n);
  for (std::int64_t i = 0; i < n; ++i) out[i] = {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
}

/// @p m's point scalars as doubles into @p out, when it has them.
template <class Out>
void copy_scalars(const fleet::triangle_mesh& m, Out& out) {
  if (!m.layout.scalars) return;
  out.resize(m.point_count());
  for (std::int64_t i = 0; i < m.point_count(); ++i) out[i] = scalar_at(m, i);
}

inline plain_mesh to_plain(const fleet::triangle_mesh& m) {
  plain_mesh out;
  const std::int64_t np = m.point_count();
  copy_triples(m.points, np, out.points);
  if (m.layout.normals) copy_triples(m.normals, np, out.normals);
  if (m.layout.gradients) copy_triples(m.gradients, np, out.gradients);
  copy_scalars(m, out.scalars);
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
  copy_triples(m.points, m.point_count(), out.points);
  copy_scalars(m, out.scalars);
  out.segments.resize(m.cell_count());
  for (std::int64_t s = 0; s < m.cell_count(); ++s)
    out.segments[s] = {m.cell_vertex(s, 0), m.cell_vertex(s, 1)};
  return out;
}

}  // namespace fleet::test
