// The meshes a progressive session writes its surfaces into, reused once the caller has dropped
// every copy of a result. Internal to the interactive layer.
#pragma once

#include <memory>
#include <mutex>
#include <vector>

#include "fleet/mesh.h"

namespace fleet::detail {

/// Spare meshes, at most two, those with the most room. A result's shared pointer hands its
/// mesh back here when its last copy is dropped (under the pool's lock, so that a later writer
/// is ordered after the last reader); the pool outlives the session while results are held.
///
/// Threading: every member may be called from any thread.
class mesh_pool : public std::enable_shared_from_this<mesh_pool> {
public:
  /// The room a mesh has: the bytes its buffers hold. A mesh with more holds a finer level's
  /// surface without growing, which would fault in new pages inside the frame.
  static std::size_t room(const triangle_mesh& t) noexcept { return t.capacity_bytes(); }

  /// The spare mesh with the most room, or a new empty one.
  std::unique_ptr<triangle_mesh> take();
  /// A spare mesh to grow for output @p layout: null where two spares have room for it already;
  /// else the one with the most room of those that lack it, or a new one where taking a spare
  /// would leave none for the next request.
  std::unique_ptr<triangle_mesh> take_to_grow(const mesh_layout& layout);
  /// Whether a spare mesh has room for output @p layout.
  bool has_room_for(const mesh_layout& layout);
  /// Keeps @p mesh as a spare if it has more room than the spare with the least (at most two).
  void give_back(std::unique_ptr<triangle_mesh> mesh);
  /// @p mesh as a shared result whose last copy gives it back to this pool.
  /// @pre the pool is owned by a std::shared_ptr.
  std::shared_ptr<const triangle_mesh> share(std::unique_ptr<triangle_mesh> mesh);

private:
  std::mutex mutex_;
  std::vector<std::unique_ptr<triangle_mesh>> spare_;
};

}  // namespace fleet::detail
