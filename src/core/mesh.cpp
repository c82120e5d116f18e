// Output buffers: uninitialized, 64-byte aligned, huge pages for large blocks.
#include "fleet/mesh.h"

#include <sys/mman.h>

#include <cstdlib>
#include <limits>
#include <new>

namespace fleet {
namespace detail {

namespace {
constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr std::size_t kHugeThreshold = std::size_t{4} << 20;
}  // namespace

void* allocate_bytes(std::size_t bytes) {
  if (bytes == 0) bytes = 64;
  const std::size_t align = bytes >= kHugeThreshold ? kHugePage : 64;
  const std::size_t rounded = (bytes + align - 1) / align * align;
  void* p = std::aligned_alloc(align, rounded);
  if (!p) throw std::bad_alloc();
  // A fresh 4 KiB page costs about 10 us to fault in; a 2 MiB huge page covers 512 of them at
  // once. Advice only: where THP is off this is a no-op.
  if (align == kHugePage) ::madvise(p, rounded, MADV_HUGEPAGE);
  return p;
}

void free_bytes(void* p, std::size_t) noexcept { std::free(p); }

}  // namespace detail

mesh_buffers triangle_mesh::allocate(const mesh_layout& l) {
  layout = l;
  const auto np = static_cast<std::size_t>(l.points);
  const auto nc = static_cast<std::size_t>(l.cells) * static_cast<std::size_t>(l.vertices_per_cell);
  mesh_buffers b;
  points.resize(3 * np);
  b.points = points.data();
  if (l.normals) {
    normals.resize(3 * np);
    b.normals = normals.data();
  } else {
    normals.resize(0);
  }
  if (l.gradients) {
    gradients.resize(3 * np);
    b.gradients = gradients.data();
  } else {
    gradients.resize(0);
  }
  if (l.scalars) {
    scalars.resize(np * scalar_type_size(l.scalars_type));
    b.scalars = scalars.data();
  } else {
    scalars.resize(0);
  }
  attributes.resize(l.attributes.size());
  for (std::size_t i = 0; i < l.attributes.size(); ++i) {
    const auto& a = l.attributes[i];
    attributes[i].resize(np * static_cast<std::size_t>(a.components) * scalar_type_size(a.type));
    b.attributes.push_back(attributes[i].data());
  }
  use_64bit_ids = use_64bit_ids || l.points > std::numeric_limits<std::int32_t>::max();
  if (use_64bit_ids) {
    cells64.resize(nc);
    b.cells64 = cells64.data();
  } else {
    cells.resize(nc);
    b.cells32 = cells.data();
  }
  return b;
}

}  // namespace fleet
