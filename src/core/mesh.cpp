// Output buffers: uninitialized, 64-byte aligned, huge pages for large blocks.
#include "fleet/mesh.h"

#include "fleet/smp.h"

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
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
// cost nothing): a 3 MiB block of small pages takes 768 faults where two huge pages take two,
// and output buffers of that size are what a mesh of a few hundred thousand points grows by
// while an iso value is dragged.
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

/// A large block: [p, p + size) readable and writable, then [p + size, end) reserved address
/// space (no access, no memory), into which the block can grow in place. Unmapping [p, end)
/// frees all of it.
struct block {
  std::size_t size = 0;
  std::uintptr_t end = 0;
  /// Offsets in (0, size) where a mapping of its own may begin (pages moved in from other blocks,
  /// or fresh ones after them): a move of the block's pages goes mapping by mapping, since
  /// older kernels move only one mapping per mremap call.
  std::vector<std::size_t> cuts;
};

/// At most this many mappings per block: pages are moved in from other blocks only while the
/// block stays under it, so that the process's mappings stay few.
constexpr std::size_t kMaxPieces = 16;

/// Address space reserved after a block of @p rounded bytes, for growth in place: as much again,
/// and at least 32 MiB. It costs no memory.
std::size_t headroom(std::size_t rounded) noexcept {
  const std::size_t h = std::max(rounded, std::size_t{16} * kHugePage);
  return rounded > std::numeric_limits<std::size_t>::max() / 4 ? 0 : h;
}

/// Reserves @p len bytes of address space at a 2 MiB boundary (no access, no memory); 0 if the
/// system refuses.
std::uintptr_t reserve(std::size_t len) noexcept {
  void* raw = ::mmap(nullptr, len + kHugePage, PROT_NONE,
                     MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (raw == MAP_FAILED) return 0;
  const auto r = reinterpret_cast<std::uintptr_t>(raw);
  const std::uintptr_t a = (r + kHugePage - 1) & ~(std::uintptr_t{kHugePage} - 1);
  if (a > r) ::munmap(raw, a - r);
  if (const std::size_t tail = kHugePage - (a - r); tail > 0)
    ::munmap(reinterpret_cast<void*>(a + len), tail);
  return a;
}

/// Maps fresh memory over [a, a + len) (inside a reservation), advised for huge pages.
bool map_fresh(std::uintptr_t a, std::size_t len) noexcept {
  void* p = ::mmap(reinterpret_cast<void*>(a), len, PROT_READ | PROT_WRITE,
                   MAP_PRIVATE | MAP_ANONYMOUS | MAP_FIXED, -1, 0);
  if (p == MAP_FAILED) return false;
  // A 2 MiB huge page covers 512 small pages with one fault. Advice only: where THP is off this
  // is a no-op.
  ::madvise(p, len, MADV_HUGEPAGE);
  return true;
}

/// Large blocks: those handed out and those freed and kept. A freed block keeps its physical
/// pages, so handing it out again costs no page faults, which are what writing a fresh output
/// would otherwise wait on (fresh_memory_seconds_per_byte()). A new or growing block that no
/// single cached block fits is made of the pages of cached blocks (moved, not copied: contents
/// are not kept) as far as they go, and fresh pages for the rest.
class block_cache {
public:
  /// A block of at least @p rounded bytes (a multiple of kHugePage), its size into @p size:
  /// a cached one if one fits, else a new one. Null if the system refuses.
  void* allocate(std::size_t rounded, std::size_t& size) {
    std::lock_guard<std::mutex> lock(mutex_);
    // The smallest cached block that fits, if it wastes at most a third of itself.
    auto it = free_.lower_bound(rounded);
    if (it != free_.end() && it->first - rounded <= it->first / 3) {
      void* p = it->second;
      size = it->first;
      cached_ -= it->first;
      free_.erase(it);
      blocks_.at(p).cached = false;
      return p;
    }
    const std::size_t room = headroom(rounded);
    const std::uintptr_t a = room ? reserve(rounded + room) : 0;
    if (!a) return nullptr;
    entry e;
    e.b.end = a + rounded + room;
    if (!fill(a, rounded, e.b)) {
      ::munmap(reinterpret_cast<void*>(a), rounded + room);
      return nullptr;
    }
    e.b.size = rounded;
    void* p = reinterpret_cast<void*>(a);
    blocks_.emplace(p, std::move(e));
    size = rounded;
    return p;
  }

  /// The size of block @p p, which it handed out; 0 if it did not.
  std::size_t size_of(void* p) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = blocks_.find(p);
    return it == blocks_.end() || it->second.cached ? 0 : it->second.b.size;
  }

  /// Block @p p, handed out, grown in place to @p rounded bytes (more than it has), within the
  /// address space reserved after it. Null, with @p p as it was, where that reservation is too
  /// small or the system refuses memory: the caller then takes a new block instead (and gives
  /// this one back, for its pages to serve later blocks).
  void* grow(void* p, std::size_t rounded) {
    std::lock_guard<std::mutex> lock(mutex_);
    entry& e = blocks_.at(p);
    const auto a = reinterpret_cast<std::uintptr_t>(p);
    if (rounded > e.b.end - a || !fill(a + e.b.size, rounded - e.b.size, e.b)) return nullptr;
    e.b.size = rounded;
    return p;
  }

  /// Takes back a block it handed out; frees what does not fit under the limit.
  void give_back(void* p) noexcept {
    std::vector<std::pair<void*, std::size_t>> release;  // size 0: not a mapped block
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = blocks_.find(p);
      if (it == blocks_.end()) {
        release.emplace_back(p, 0);  // a small block (a VTK array's): plain free
      } else {
        const std::size_t size = it->second.b.size;
        if (size > limit_) {
          release.emplace_back(p, it->second.b.end - reinterpret_cast<std::uintptr_t>(p));
          blocks_.erase(it);
        } else {
          // Make room by dropping the largest blocks first: they are the least likely to fit
          // the next request without waste.
          while (cached_ + size > limit_ && !free_.empty()) {
            auto last = std::prev(free_.end());
            void* q = last->second;
            release.emplace_back(q, drop(last));
          }
          it->second.cached = true;
          free_.emplace(size, p);
          cached_ += size;
        }
      }
    }
    for (auto [q, len] : release) {
      if (len) ::munmap(q, len);
      else std::free(q);
    }
  }

  void trim() noexcept {
    std::vector<std::pair<void*, std::size_t>> release;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      while (!free_.empty()) {
        void* q = free_.begin()->second;
        release.emplace_back(q, drop(free_.begin()));
      }
    }
    for (auto [q, len] : release) ::munmap(q, len);
  }

  std::size_t cached() noexcept {
    std::lock_guard<std::mutex> lock(mutex_);
    return cached_;
  }

private:
  struct entry {
    block b;
    bool cached = false;
  };
  using free_list = std::multimap<std::size_t, void*>;

  /// Forgets cached block @p it and returns the length to unmap at its address.
  std::size_t drop(free_list::iterator it) {
    void* p = it->second;
    cached_ -= it->first;
    free_.erase(it);
    auto b = blocks_.find(p);
    const std::size_t len = b->second.b.end - reinterpret_cast<std::uintptr_t>(p);
    blocks_.erase(b);
    return len;
  }

  /// Moves the first @p want bytes (a multiple of kHugePage, at most src.size) of block @p src
  /// at @p a to @p dst, mapping by mapping, and records in @p into where the moved mappings
  /// begin (dst is at offset into.size of it). Returns the bytes moved: @p want, or less where
  /// the system refused a move.
  static std::size_t move_prefix(const block& src, std::uintptr_t a, std::size_t want,
                                 std::uintptr_t dst, block& into) {
    std::size_t moved = 0, next_cut = 0;
    while (moved < want) {
      while (next_cut < src.cuts.size() && src.cuts[next_cut] <= moved) ++next_cut;
      const std::size_t piece_end =
          std::min(want, next_cut < src.cuts.size() ? src.cuts[next_cut] : src.size);
      const std::size_t len = piece_end - moved;
      if (::mremap(reinterpret_cast<void*>(a + moved), len, len, MREMAP_MAYMOVE | MREMAP_FIXED,
                   reinterpret_cast<void*>(dst + moved)) == MAP_FAILED)
        break;
      if (into.size + moved > 0) into.cuts.push_back(into.size + moved);
      moved = piece_end;
    }
    return moved;
  }

  /// Block @p p (entry @p e) after its first @p gone bytes were moved away: re-registered at its
  /// new start, or forgotten (and its reservation unmapped) if nothing is left.
  void* shrink_front(void* p, entry& e, std::size_t gone) {
    if (gone == 0) return p;
    const auto a = reinterpret_cast<std::uintptr_t>(p);
    entry rest;
    rest.cached = e.cached;
    rest.b.end = e.b.end;
    rest.b.size = e.b.size - gone;
    for (std::size_t c : e.b.cuts)
      if (c > gone) rest.b.cuts.push_back(c - gone);
    blocks_.erase(p);
    if (rest.b.size == 0) {
      ::munmap(reinterpret_cast<void*>(a + gone), rest.b.end - (a + gone));
      return nullptr;
    }
    void* q = reinterpret_cast<void*>(a + gone);
    blocks_.emplace(q, std::move(rest));
    return q;
  }

  /// Makes [a, a + len) of block @p b (which ends at a, b.size bytes from its start so far)
  /// readable and writable: pages moved from cached blocks first (the smallest that covers what
  /// is left, else the largest), fresh ones for the rest. False if the system refused fresh
  /// memory.
  bool fill(std::uintptr_t a, std::size_t len, block& b) {
    const std::size_t start = b.size;
    std::size_t done = 0;
    while (done < len && !free_.empty()) {
      auto it = free_.lower_bound(len - done);
      if (it == free_.end()) it = std::prev(free_.end());
      void* d = it->second;
      entry& donor = blocks_.at(d);
      const std::size_t want = std::min(len - done, donor.b.size);
      if (b.cuts.size() + donor.b.cuts.size() + 2 > kMaxPieces) break;
      b.size = start + done;  // where move_prefix's pieces begin
      const std::size_t moved = move_prefix(donor.b, reinterpret_cast<std::uintptr_t>(d), want,
                                            a + done, b);
      if (moved == 0) break;
      free_.erase(it);
      cached_ -= donor.b.size;
      if (void* rest = shrink_front(d, donor, moved)) {
        const std::size_t left = blocks_.at(rest).b.size;
        free_.emplace(left, rest);
        cached_ += left;
      }
      done += moved;
    }
    b.size = start;
    if (done < len) {
      if (!map_fresh(a + done, len - done)) {
        // The pages moved in lie past the block's size now, where a later fill or the block's
        // unmapping replaces them; its cuts must stay within its size.
        std::erase_if(b.cuts, [start](std::size_t c) { return c >= start; });
        return false;
      }
      if (start + done > 0) b.cuts.push_back(start + done);
    }
    return true;
  }

  std::mutex mutex_;
  free_list free_;
  std::unordered_map<void*, entry> blocks_;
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
  std::size_t size = 0;
  void* p = cache().allocate(round_to_huge(bytes), size);
  if (!p) throw std::bad_alloc();
  if (usable) *usable = size;
  return p;
}

void* regrow_bytes(void* p, std::size_t bytes, std::size_t* usable) {
  if (const std::size_t old = p ? cache().size_of(p) : 0; old > 0) {  // a large block
    if (bytes <= old) {
      if (usable) *usable = old;
      return p;
    }
    if (void* q = cache().grow(p, round_to_huge(bytes))) {
      if (usable) *usable = cache().size_of(q);
      return q;
    }
  }
  // A small block, or the system refused: a new block replaces it.
  void* q = allocate_bytes(bytes, usable);
  if (p) free_block(p);
  return q;
}

void prefault_bytes(void* p, std::size_t bytes) noexcept {
#ifndef MADV_POPULATE_WRITE
  constexpr int MADV_POPULATE_WRITE = 23;  // Linux 5.14; older kernels refuse it (EINVAL)
#endif
  constexpr std::size_t kMin = std::size_t{16} << 10;
  if (!p || bytes < kMin) return;
  static const std::size_t page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  // Whole pages only: a partial first or last page may hold another allocation's bytes, which
  // populating would not change anyway, but madvise wants page-aligned starts.
  const auto a = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t lo = (a + page - 1) & ~(page - 1);
  const std::uintptr_t hi = (a + bytes) & ~(page - 1);
  if (hi <= lo) return;
  // Large ranges in 2 MiB pieces on the SMP layer's threads: the kernel zeroes each thread's
  // pages on that thread, so a fresh output's zeroing (most of a cold call's extra time) is
  // shared out as the extraction's work is. Inside a parallel region the call runs inline.
  constexpr std::size_t kPiece = std::size_t{2} << 20;
  const std::size_t len = hi - lo;
  if (len < 2 * kPiece || smp::in_parallel()) {
    ::madvise(reinterpret_cast<void*>(lo), len, MADV_POPULATE_WRITE);
    return;
  }
  const auto pieces = static_cast<std::int64_t>((len + kPiece - 1) / kPiece);
  smp::parallel_for(0, pieces, 1, [&](std::int64_t b, std::int64_t e) {
    const std::uintptr_t from = lo + std::size_t(b) * kPiece;
    const std::uintptr_t to = std::min(hi, lo + std::size_t(e) * kPiece);
    ::madvise(reinterpret_cast<void*>(from), to - from, MADV_POPULATE_WRITE);
  });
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

namespace {
std::atomic<double> fresh_memory_cost_override{0.0};
}  // namespace

void set_fresh_memory_seconds_per_byte(double seconds_per_byte) noexcept {
  fresh_memory_cost_override.store(seconds_per_byte);
}

double fresh_memory_seconds_per_byte() noexcept {
  if (const double o = fresh_memory_cost_override.load(); o > 0) return o;
  static const double cost = [] {
    // Two huge pages, mapped as a large block is (2 MiB aligned, advised for huge pages), one
    // write per 4 KiB page: where THP is off that is 1024 faults.
    constexpr std::size_t len = 2 * kHugePage;
    const std::uintptr_t a = reserve(len);
    if (!a) return 0.0;
    double seconds = 0.0;
    if (map_fresh(a, len)) {
      auto* bytes = reinterpret_cast<volatile unsigned char*>(a);
      const auto t0 = std::chrono::steady_clock::now();
      for (std::size_t i = 0; i < len; i += 4096) bytes[i] = 1;
      seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    ::munmap(reinterpret_cast<void*>(a), len);
    return seconds / double(len);
  }();
  return cost;
}

}  // namespace detail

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
