// Output buffers: uninitialized, 64-byte aligned, huge pages for large blocks.
#include "fleet/mesh.h"

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <iterator>
#include <map>
#include <mutex>
#include <unordered_map>
#include <vector>
#include <limits>
#include <new>

namespace fleet {
namespace detail {

namespace {
constexpr std::size_t kHugePage = std::size_t{2} << 20;
// From 1 MiB on, blocks are whole huge pages (at most one more than they need; untouched ones
// cost nothing): a 3 MiB block of small pages takes 770 faults, about 8 ms on these machines,
// against well under 1 ms in two huge pages, and output buffers of that size are what a mesh
// of a few hundred thousand points grows by while an iso value is dragged.
constexpr std::size_t kHugeThreshold = std::size_t{1} << 20;

std::size_t cache_limit() {
  if (const char* env = std::getenv("FLEET_BUFFER_CACHE_MB"); env && *env) {
    char* end = nullptr;
    const unsigned long long mb = std::strtoull(env, &end, 10);
    if (end && *end == '\0') return static_cast<std::size_t>(mb) << 20;
  }
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  const std::size_t phys = pages > 0 && page > 0 ? std::size_t(pages) * std::size_t(page) : 0;
  return std::min<std::size_t>(phys / 8, std::size_t{2048} << 20);
}

/// The first 2 MiB boundary in mapping @p raw (which has kHugePage bytes to spare).
std::uintptr_t aligned_in(void* raw) noexcept {
  const auto r = reinterpret_cast<std::uintptr_t>(raw);
  return (r + kHugePage - 1) & ~(std::uintptr_t{kHugePage} - 1);
}

/// Unmaps what lies outside [a, a + rounded) of the mapping @p raw (rounded + kHugePage bytes).
void unmap_around(void* raw, std::uintptr_t a, std::size_t rounded) noexcept {
  const auto r = reinterpret_cast<std::uintptr_t>(raw);
  if (a > r) ::munmap(raw, a - r);
  if (const std::size_t tail = kHugePage - (a - r); tail > 0)
    ::munmap(reinterpret_cast<void*>(a + rounded), tail);
}

/// Maps @p rounded bytes (a multiple of kHugePage) at a 2 MiB boundary, advised for huge pages;
/// null if the system refuses. Large blocks are mappings of their own so that a growing buffer
/// can be remapped (regrow_bytes), keeping the pages it has.
void* map_block(std::size_t rounded) noexcept {
  void* raw = ::mmap(nullptr, rounded + kHugePage, PROT_READ | PROT_WRITE,
                     MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) return nullptr;
  const std::uintptr_t a = aligned_in(raw);
  unmap_around(raw, a, rounded);
  void* p = reinterpret_cast<void*>(a);
  // A 2 MiB huge page covers 512 small pages with one fault. Advice only: where THP is off this
  // is a no-op.
  ::madvise(p, rounded, MADV_HUGEPAGE);
  return p;
}

/// Moves block @p p (@p old bytes) to a new 2 MiB boundary with @p rounded bytes, its pages
/// with it (the rest is new); null (and @p p untouched) if the system refuses.
void* remap_block(void* p, std::size_t old, std::size_t rounded) noexcept {
  // Reserve an address range with room to align, then move the block onto its aligned part
  // (MREMAP_FIXED replaces the reservation there).
  void* raw = ::mmap(nullptr, rounded + kHugePage, PROT_NONE,
                     MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (raw == MAP_FAILED) return nullptr;
  const std::uintptr_t a = aligned_in(raw);
  void* q = ::mremap(p, old, rounded, MREMAP_MAYMOVE | MREMAP_FIXED, reinterpret_cast<void*>(a));
  if (q == MAP_FAILED) {
    ::munmap(raw, rounded + kHugePage);
    return nullptr;
  }
  unmap_around(raw, a, rounded);
  ::madvise(q, rounded, MADV_HUGEPAGE);
  return q;
}

/// Large blocks: those handed out (with their sizes) and those freed and kept. A freed block
/// keeps its physical pages, so handing it out again costs no page faults; that is the point,
/// since on these machines a fresh 4 KiB page costs about 10 us.
class block_cache {
public:
  /// A cached block of at least @p rounded bytes, its size into @p size; null if none fits.
  void* take(std::size_t rounded, std::size_t& size) {
    std::lock_guard<std::mutex> lock(mutex_);
    // The smallest cached block that fits, if it wastes at most a third of itself.
    auto it = free_.lower_bound(rounded);
    if (it != free_.end() && it->first - rounded <= it->first / 3) {
      void* p = it->second;
      size = it->first;
      outstanding_[p] = it->first;
      cached_ -= it->first;
      free_.erase(it);
      return p;
    }
    return nullptr;
  }
  void handed_out(void* p, std::size_t size) {
    std::lock_guard<std::mutex> lock(mutex_);
    outstanding_[p] = size;
  }
  /// The size of block @p p, which it handed out; 0 if it did not.
  std::size_t size_of(void* p) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = outstanding_.find(p);
    return it == outstanding_.end() ? 0 : it->second;
  }
  /// Block @p p, handed out, is now @p q of @p size bytes (regrow).
  void moved(void* p, void* q, std::size_t size) {
    std::lock_guard<std::mutex> lock(mutex_);
    outstanding_.erase(p);
    outstanding_[q] = size;
  }
  /// Takes back a block it handed out; frees what does not fit under the limit.
  void give_back(void* p) noexcept {
    std::vector<std::pair<void*, std::size_t>> release;  // size 0: not a mapped block
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = outstanding_.find(p);
      if (it == outstanding_.end()) {
        release.emplace_back(p, 0);  // a small block (a VTK array's): plain free
      } else {
        const std::size_t size = it->second;
        outstanding_.erase(it);
        if (size > limit_) {
          release.emplace_back(p, size);
        } else {
          // Make room by dropping the largest blocks first: they are the least likely to fit
          // the next request without waste.
          while (cached_ + size > limit_ && !free_.empty()) {
            auto last = std::prev(free_.end());
            cached_ -= last->first;
            release.emplace_back(last->second, last->first);
            free_.erase(last);
          }
          free_.emplace(size, p);
          cached_ += size;
        }
      }
    }
    for (auto [q, size] : release) {
      if (size) ::munmap(q, size);
      else std::free(q);
    }
  }
  void trim() noexcept {
    std::multimap<std::size_t, void*> drop;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      drop.swap(free_);
      cached_ = 0;
    }
    for (auto& [size, p] : drop) ::munmap(p, size);
  }
  std::size_t cached() noexcept {
    std::lock_guard<std::mutex> lock(mutex_);
    return cached_;
  }

private:
  std::mutex mutex_;
  std::multimap<std::size_t, void*> free_;
  std::unordered_map<void*, std::size_t> outstanding_;
  std::size_t cached_ = 0;
  const std::size_t limit_ = cache_limit();
};

block_cache& cache() {
  // Never destroyed: VTK arrays that own cached blocks may be freed during static destruction.
  static block_cache* c = new block_cache;
  return *c;
}

std::size_t round_to_huge(std::size_t bytes) {
  if (bytes > std::numeric_limits<std::size_t>::max() - kHugePage) throw std::bad_alloc();
  return (bytes + kHugePage - 1) / kHugePage * kHugePage;
}

}  // namespace

void* allocate_bytes(std::size_t bytes, std::size_t* usable) {
  if (bytes == 0) bytes = 64;
  if (bytes < kHugeThreshold) {
    void* p = std::aligned_alloc(64, (bytes + 63) / 64 * 64);
    if (!p) throw std::bad_alloc();
    // The size asked for, not the rounded one: free_bytes tells small blocks from cached ones
    // by the size it is given.
    if (usable) *usable = bytes;
    return p;
  }
  const std::size_t rounded = round_to_huge(bytes);
  std::size_t size = rounded;
  if (void* p = cache().take(rounded, size)) {
    if (usable) *usable = size;
    return p;
  }
  void* p = map_block(rounded);
  if (!p) throw std::bad_alloc();
  cache().handed_out(p, rounded);
  if (usable) *usable = rounded;
  return p;
}

void* regrow_bytes(void* p, std::size_t bytes, std::size_t* usable) {
  if (const std::size_t old = p ? cache().size_of(p) : 0; old > 0) {  // a large block
    if (bytes <= old) {
      if (usable) *usable = old;
      return p;
    }
    const std::size_t rounded = round_to_huge(bytes);
    if (void* q = remap_block(p, old, rounded)) {
      cache().moved(p, q, rounded);
      if (usable) *usable = rounded;
      return q;
    }
  }
  // A small block, or the system refused the remap: a new block replaces it.
  void* q = allocate_bytes(bytes, usable);
  if (p) free_block(p);
  return q;
}

void free_bytes(void* p, std::size_t bytes) noexcept {
  if (!p) return;
  if (bytes < kHugeThreshold && bytes != 0) {
    std::free(p);
    return;
  }
  cache().give_back(p);
}

void free_block(void* p) noexcept {
  if (p) cache().give_back(p);
}

void trim_block_cache() noexcept { cache().trim(); }

std::size_t block_cache_bytes() noexcept { return cache().cached(); }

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
  if (l.edge_ids) {
    edge_ids.resize(np);
    b.edge_ids = edge_ids.data();
  } else {
    edge_ids.resize(0);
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
