// The session's mesh pool alone (src/interactive/mesh_pool.h): which spare it hands out, which it
// keeps, and that a shared result's last copy gives its mesh back. Room is set with
// triangle_mesh::reserve and read with capacity_bytes/missing_bytes, so every expectation
// follows from the layouts given here.
#include "interactive/mesh_pool.h"

#include <gtest/gtest.h>

#include <memory>

namespace {

using fleet::mesh_layout;
using fleet::triangle_mesh;
using fleet::detail::mesh_pool;

mesh_layout layout_of(std::int64_t cells) {
  mesh_layout l;
  l.cells = cells;
  l.points = cells / 2 + 1;
  l.normals = true;
  return l;
}

std::unique_ptr<triangle_mesh> mesh_with_room(std::int64_t cells) {
  auto m = std::make_unique<triangle_mesh>();
  m->reserve(layout_of(cells));
  return m;
}

TEST(MeshPool, HandsOutTheSpareWithTheMostRoomOrANewMesh) {
  auto pool = std::make_shared<mesh_pool>();
  auto fresh = pool->take();
  EXPECT_EQ(fresh->capacity_bytes(), 0u);  // nothing spare: a new, empty mesh
  pool->give_back(mesh_with_room(1000));
  pool->give_back(mesh_with_room(100000));
  auto best = pool->take();
  EXPECT_EQ(best->missing_bytes(layout_of(100000)), 0u);
  auto next = pool->take();
  EXPECT_EQ(next->missing_bytes(layout_of(1000)), 0u);
  EXPECT_GT(next->missing_bytes(layout_of(100000)), 0u);
}

TEST(MeshPool, KeepsTheTwoSparesWithTheMostRoom) {
  auto pool = std::make_shared<mesh_pool>();
  pool->give_back(mesh_with_room(1000));
  pool->give_back(mesh_with_room(50000));
  pool->give_back(mesh_with_room(20000));  // replaces the 1000 one
  pool->give_back(mesh_with_room(10));     // less room than both: dropped
  EXPECT_TRUE(pool->has_room_for(layout_of(50000)));
  auto a = pool->take(), b = pool->take(), c = pool->take();
  EXPECT_EQ(a->missing_bytes(layout_of(50000)), 0u);
  EXPECT_EQ(b->missing_bytes(layout_of(20000)), 0u);
  EXPECT_GT(b->missing_bytes(layout_of(50000)), 0u);
  EXPECT_EQ(c->capacity_bytes(), 0u);  // only two were kept
}

TEST(MeshPool, TakeToGrowLeavesTwoRoomySparesAlone) {
  auto pool = std::make_shared<mesh_pool>();
  const mesh_layout target = layout_of(40000);
  // Fewer than two spares: a new mesh, so that the next request still finds one.
  pool->give_back(mesh_with_room(100));
  auto grown = pool->take_to_grow(target);
  ASSERT_TRUE(grown);
  EXPECT_EQ(grown->capacity_bytes(), 0u);
  // Two spares, one lacking room: that one.
  pool->give_back(mesh_with_room(80000));
  auto lacking = pool->take_to_grow(target);
  ASSERT_TRUE(lacking);
  EXPECT_GT(lacking->missing_bytes(target), 0u);
  EXPECT_GT(lacking->capacity_bytes(), 0u);
  // Two spares with room: nothing to grow.
  pool->give_back(mesh_with_room(40000));
  EXPECT_FALSE(pool->has_room_for(layout_of(1000000)));
  pool->give_back(mesh_with_room(60000));
  EXPECT_EQ(pool->take_to_grow(target), nullptr);
}

TEST(MeshPool, ASharedResultGoesBackWhenItsLastCopyIsDropped) {
  auto pool = std::make_shared<mesh_pool>();
  std::shared_ptr<const triangle_mesh> result = pool->share(mesh_with_room(30000));
  auto copy = result;
  result.reset();
  EXPECT_FALSE(pool->has_room_for(layout_of(30000)));  // a copy is still held
  copy.reset();
  EXPECT_TRUE(pool->has_room_for(layout_of(30000)));
  // The pool outlives the session: a result dropped after the pool's owner let go is fine.
  std::weak_ptr<mesh_pool> weak = pool;
  auto late = pool->share(mesh_with_room(10));
  pool.reset();
  EXPECT_FALSE(weak.expired());
  late.reset();
  EXPECT_TRUE(weak.expired());
}

}  // namespace
