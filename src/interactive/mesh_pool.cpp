// mesh_pool: reuse of a progressive session's output meshes.
#include "interactive/mesh_pool.h"

#include <algorithm>

namespace fleet::detail {

std::unique_ptr<triangle_mesh> mesh_pool::take() {
  std::lock_guard lock(mutex_);
  if (spare_.empty()) return std::make_unique<triangle_mesh>();
  auto best = std::max_element(spare_.begin(), spare_.end(),
                               [](const auto& a, const auto& b) { return room(*a) < room(*b); });
  auto p = std::move(*best);
  spare_.erase(best);
  return p;
}

std::unique_ptr<triangle_mesh> mesh_pool::take_to_grow(const mesh_layout& layout) {
  std::lock_guard lock(mutex_);
  auto lacks = [&](const auto& p) { return p->missing_bytes(layout) > 0; };
  if (std::count_if(spare_.begin(), spare_.end(), lacks) + 2 <= std::ptrdiff_t(spare_.size()))
    return nullptr;
  if (spare_.size() < 2) return std::make_unique<triangle_mesh>();
  auto best = spare_.end();
  for (auto it = spare_.begin(); it != spare_.end(); ++it)
    if (lacks(*it) && (best == spare_.end() || room(**it) > room(**best))) best = it;
  if (best == spare_.end()) return std::make_unique<triangle_mesh>();
  auto p = std::move(*best);
  spare_.erase(best);
  return p;
}

bool mesh_pool::has_room_for(const mesh_layout& layout) {
  std::lock_guard lock(mutex_);
  return std::any_of(spare_.begin(), spare_.end(),
                     [&](const auto& p) { return p->missing_bytes(layout) == 0; });
}

void mesh_pool::give_back(std::unique_ptr<triangle_mesh> mesh) {
  std::lock_guard lock(mutex_);
  if (spare_.size() < 2) {
    spare_.push_back(std::move(mesh));
    return;
  }
  auto least = std::min_element(spare_.begin(), spare_.end(),
                                [](const auto& a, const auto& b) { return room(*a) < room(*b); });
  if (room(*mesh) > room(**least)) *least = std::move(mesh);
}

std::shared_ptr<const triangle_mesh> mesh_pool::share(std::unique_ptr<triangle_mesh> mesh) {
  std::shared_ptr<mesh_pool> self = shared_from_this();
  return std::shared_ptr<const triangle_mesh>(mesh.release(), [self](const triangle_mesh* q) {
    self->give_back(std::unique_ptr<triangle_mesh>(const_cast<triangle_mesh*>(q)));
  });
}

}  // namespace fleet::detail
