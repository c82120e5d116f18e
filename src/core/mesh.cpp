// Output buffers: uninitialized, 64-byte aligned, huge pages for large blocks.
#include "fleet/mesh.h"

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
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
constexpr std::size_t kHugeThreshold = std::size_t{4} << 20;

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

/// Large blocks: those handed out (with their rounded sizes) and those freed and kept. A freed
/// block keeps its physical pages, so handing it out again costs no page faults; that is the
/// point, since on these machines a fresh 4 KiB page costs about 10 us.
class block_cache {
public:
  void* take(std::size_t rounded) {
    std::lock_guard<std::mutex> lock(mutex_);
    // The smallest cached block that fits, if it wastes at most a third of itself.
    auto it = free_.lower_bound(rounded);
    if (it != free_.end() && it->first - rounded <= it->first / 3) {
      void* p = it->second;
      outstanding_[p] = it->first;
      cached_ -= it->first;
      free_.erase(it);
      return p;
    }
    return nullptr;
  }
  void handed_out(void* p, std::size_t rounded) {
    std::lock_guard<std::mutex> lock(mutex_);
    outstanding_[p] = rounded;
  }
  /// Takes back a block it handed out; frees what does not fit under the limit.
  void give_back(void* p) noexcept {
    std::vector<void*> release;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = outstanding_.find(p);
      if (it == outstanding_.end()) {
        release.push_back(p);  // not a cached-size block: plain free
      } else {
        const std::size_t size = it->second;
        outstanding_.erase(it);
        if (size > limit_) {
          release.push_back(p);
        } else {
          // Make room by dropping the largest blocks first: they are the least likely to fit
          // the next request without waste.
          while (cached_ + size > limit_ && !free_.empty()) {
            auto last = std::prev(free_.end());
            cached_ -= last->first;
            release.push_back(last->second);
            free_.erase(last);
          }
          free_.emplace(size, p);
          cached_ += size;
        }
      }
    }
    for (void* q : release) std::free(q);
  }
  void trim() noexcept {
    std::multimap<std::size_t, void*> drop;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      drop.swap(free_);
      cached_ = 0;
    }
    for (auto& [size, p] : drop) std::free(p);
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

}  // namespace

void* allocate_bytes(std::size_t bytes) {
  if (bytes == 0) bytes = 64;
  if (bytes < kHugeThreshold) {
    void* p = std::aligned_alloc(64, (bytes + 63) / 64 * 64);
    if (!p) throw std::bad_alloc();
    return p;
  }
  const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  if (void* p = cache().take(rounded)) return p;
  void* p = std::aligned_alloc(kHugePage, rounded);
  if (!p) throw std::bad_alloc();
  // A 2 MiB huge page covers 512 small pages with one fault. Advice only: where THP is off this
  // is a no-op.
  ::madvise(p, rounded, MADV_HUGEPAGE);
  cache().handed_out(p, rounded);
  return p;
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
