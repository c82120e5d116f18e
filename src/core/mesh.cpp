// fleet::triangle_mesh: its buffers sized for a layout (the memory itself: memory_blocks.cpp).
#include "fleet/mesh.h"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

namespace fleet {

namespace {

/// Elements each of a triangle_mesh's buffers needs for an output of layout @p l.
struct buffer_needs {
  std::size_t points = 0, normals = 0, gradients = 0, scalars = 0, edge_ids = 0;
  std::vector<std::size_t> attributes;  // bytes
  std::size_t cells = 0;                 // connectivity values
  std::size_t cell_labels = 0;           // bytes
  bool wide = false;                     // they go to cells64

  buffer_needs(const mesh_layout& l, bool use_64bit_ids) {
    const auto np = static_cast<std::size_t>(l.points);
    points = 3 * np;
    normals = l.normals ? 3 * np : 0;
    gradients = l.gradients ? 3 * np : 0;
    scalars = l.scalars ? np * scalar_type_size(l.scalars_type) : 0;
    edge_ids = l.edge_ids ? np : 0;
    for (const auto& a : l.attributes)
      attributes.push_back(np * static_cast<std::size_t>(a.components) * scalar_type_size(a.type));
    cells = static_cast<std::size_t>(l.cells) * static_cast<std::size_t>(l.vertices_per_cell);
    cell_labels = l.cell_labels ? 2 * static_cast<std::size_t>(l.cells) * scalar_type_size(l.cell_labels_type) : 0;
    wide = use_64bit_ids || l.points > std::numeric_limits<std::int32_t>::max();
  }
};

template <class T>
std::size_t shortfall(const buffer<T>& b, std::size_t n) noexcept {
  return n > b.capacity() ? (n - b.capacity()) * sizeof(T) : 0;
}

}  // namespace

mesh_buffers triangle_mesh::allocate(const mesh_layout& l) {
  layout = l;
  const buffer_needs n(l, use_64bit_ids);
  mesh_buffers b;
  points.resize(n.points);
  b.points = points.data();
  normals.resize(n.normals);
  if (l.normals) b.normals = normals.data();
  gradients.resize(n.gradients);
  if (l.gradients) b.gradients = gradients.data();
  scalars.resize(n.scalars);
  if (l.scalars) b.scalars = scalars.data();
  edge_ids.resize(n.edge_ids);
  if (l.edge_ids) b.edge_ids = edge_ids.data();
  attributes.resize(l.attributes.size());
  for (std::size_t i = 0; i < l.attributes.size(); ++i) {
    attributes[i].resize(n.attributes[i]);
    b.attributes.push_back(attributes[i].data());
  }
  cell_labels.resize(n.cell_labels);
  if (l.cell_labels) b.cell_labels = cell_labels.data();
  use_64bit_ids = n.wide;
  if (use_64bit_ids) {
    cells64.resize(n.cells);
    b.cells64 = cells64.data();
  } else {
    cells.resize(n.cells);
    b.cells32 = cells.data();
  }
  return b;
}

std::size_t triangle_mesh::capacity_bytes() const noexcept {
  std::size_t n = (points.capacity() + normals.capacity() + gradients.capacity()) * sizeof(float);
  n += scalars.capacity() + edge_ids.capacity() * sizeof(std::int64_t) + cell_labels.capacity();
  n += cells.capacity() * sizeof(std::int32_t) + cells64.capacity() * sizeof(std::int64_t);
  for (const auto& a : attributes) n += a.capacity();
  return n;
}

std::size_t triangle_mesh::missing_bytes(const mesh_layout& l) const noexcept {
  try {
    const buffer_needs n(l, use_64bit_ids);
    std::size_t m = shortfall(points, n.points) + shortfall(normals, n.normals) +
                    shortfall(gradients, n.gradients) + shortfall(scalars, n.scalars) +
                    shortfall(edge_ids, n.edge_ids) + shortfall(cell_labels, n.cell_labels) +
                    (n.wide ? shortfall(cells64, n.cells) : shortfall(cells, n.cells));
    for (std::size_t i = 0; i < n.attributes.size(); ++i)
      m += i < attributes.size() ? shortfall(attributes[i], n.attributes[i]) : n.attributes[i];
    return m;
  } catch (const std::bad_alloc&) {  // the attribute list's own memory
    return std::numeric_limits<std::size_t>::max();
  }
}

void triangle_mesh::reserve(const mesh_layout& l, const std::function<void()>& pause) {
  layout = mesh_layout{};
  points.resize(0);
  normals.resize(0);
  gradients.resize(0);
  scalars.resize(0);
  edge_ids.resize(0);
  cell_labels.resize(0);
  for (auto& a : attributes) a.resize(0);
  cells.resize(0);
  cells64.resize(0);
  const buffer_needs n(l, use_64bit_ids);
  points.reserve_touched(n.points, pause);
  normals.reserve_touched(n.normals, pause);
  gradients.reserve_touched(n.gradients, pause);
  scalars.reserve_touched(n.scalars, pause);
  edge_ids.reserve_touched(n.edge_ids, pause);
  cell_labels.reserve_touched(n.cell_labels, pause);
  attributes.resize(n.attributes.size());
  for (std::size_t i = 0; i < n.attributes.size(); ++i)
    attributes[i].reserve_touched(n.attributes[i], pause);
  if (n.wide) cells64.reserve_touched(n.cells, pause);
  else cells.reserve_touched(n.cells, pause);
}

}  // namespace fleet
