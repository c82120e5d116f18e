// Memory blocks behind fleet::buffer: small ones from malloc or a pool of huge-page chunks,
// large ones whole huge pages, kept after they are freed for the next buffer (fleet/mesh.h's
// fleet::detail functions).
#include "fleet/mesh.h"

#include "fleet/smp.h"

#include <pthread.h>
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
#ifdef MADV_POPULATE_WRITE
constexpr int kPopulateWrite = MADV_POPULATE_WRITE;
#else
constexpr int kPopulateWrite = 23;  // Linux 5.14; older kernels refuse it (EINVAL)
#endif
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
/// would otherwise wait on (fresh_memory_seconds_per_byte()). A new block is a cached one that
/// fits, else the front of a larger one split off; a new or growing block that no single cached
/// block covers is made of the pages of cached blocks (moved, not copied: contents are not kept)
/// as far as they go, and fresh pages for the rest.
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
    // A larger one: its first pages, split off where they are (no mapping calls, each of which
    // stops the process's other threads for a TLB flush); the rest stays cached. The block
    // then has no room to grow in place: it grows by moving, as one that outgrew its room.
    if (it != free_.end()) {
      size = rounded;
      return split_front(it, rounded);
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

  /// Its lock, held around fork() (fork_handlers_registered).
  void lock() noexcept { mutex_.lock(); }
  void unlock() noexcept { mutex_.unlock(); }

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

  /// Hands out the first @p want bytes (a multiple of kHugePage, less than its size) of cached
  /// block @p it as a block of their own; the rest stays cached, at its new start.
  void* split_front(free_list::iterator it, std::size_t want) {
    void* p = it->second;
    const std::size_t total = it->first;
    free_.erase(it);
    cached_ -= total;
    entry& e = blocks_.at(p);
    const auto a = reinterpret_cast<std::uintptr_t>(p);
    entry rest;
    rest.cached = true;
    rest.b.end = e.b.end;
    rest.b.size = total - want;
    for (std::size_t c : e.b.cuts)
      if (c > want) rest.b.cuts.push_back(c - want);
    std::erase_if(e.b.cuts, [want](std::size_t c) { return c >= want; });
    e.b.size = want;
    e.b.end = a + want;
    e.cached = false;
    void* q = reinterpret_cast<void*>(a + want);
    blocks_.emplace(q, std::move(rest));
    free_.emplace(total - want, q);
    cached_ += total - want;
    return p;
  }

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

/// Blocks of 16 KiB up to 1 MiB, a power of two each, carved from 2 MiB chunks mapped as large
/// blocks are: a workspace's row arrays and a small mesh's arrays share huge pages (a fault per
/// 2 MiB where malloc's fresh mappings take one per 4 KiB, each a host fault on a VM that hands
/// freed memory back), and a freed block is handed out again with its pages. A block of a size
/// none is free of is split from the smallest larger free one (halves, not merged again), so
/// that all sizes share chunks. A chunk is a large block of the cache's; it goes back to the
/// cache at trim() once none of its blocks is in use.
class small_pool {
public:
  static constexpr std::size_t kMin = std::size_t{16} << 10;
  static constexpr std::size_t kMax = kHugeThreshold;
  static constexpr int kSizes = 7;  // 16, 32, 64, 128, 256, 512 KiB, 1 MiB
  static_assert((kMin << (kSizes - 1)) == kMax && 2 * kMax == kHugePage);

  /// A block of at least @p bytes (kMin to kMax), its size into @p size; null if the system
  /// refuses memory.
  void* allocate(std::size_t bytes, std::size_t& size) {
    int c = 0;
    while ((kMin << c) < bytes) ++c;
    size = kMin << c;
    std::lock_guard<std::mutex> lock(mutex_);
    int k = c;
    while (k < kSizes && free_[k].empty()) ++k;
    if (k == kSizes) {
      // A large block of one huge page: the large blocks' cache gives one it holds, or pages
      // moved from one, before fresh ones (stock_block_cache() fills it ahead of time).
      std::size_t got = 0;
      void* chunk = cache().allocate(kHugePage, got);
      if (!chunk) return nullptr;
      const auto a = reinterpret_cast<std::uintptr_t>(chunk);
      chunks_.emplace(a, 0);
      k = kSizes - 1;
      free_[k].push_back(a + kMax);
      free_[k].push_back(a);  // handed out first: a chunk fills from its start
    }
    for (; k > c; --k) {  // halves: the upper one free, the lower one split on or handed out
      const std::uintptr_t b = free_[k].back();
      free_[k].pop_back();
      free_[k - 1].push_back(b + (kMin << (k - 1)));
      free_[k - 1].push_back(b);
    }
    const std::uintptr_t b = free_[c].back();
    free_[c].pop_back();
    ++chunks_.at(chunk_of(b));
    used_.emplace(b, c);
    return reinterpret_cast<void*>(b);
  }

  /// Bytes of the chunks it holds (in use or not).
  std::size_t chunk_bytes() noexcept {
    std::lock_guard<std::mutex> lock(mutex_);
    return chunks_.size() * kHugePage;
  }

  /// Its lock, held around fork() (fork_handlers_registered).
  void lock() noexcept { mutex_.lock(); }
  void unlock() noexcept { mutex_.unlock(); }

  /// Whether block @p p is one it handed out (a chunk's first block has the chunk's address,
  /// which the large blocks' cache knows as a block of its own).
  bool owns(const void* p) noexcept {
    std::lock_guard<std::mutex> lock(mutex_);
    return used_.contains(reinterpret_cast<std::uintptr_t>(p));
  }

  /// Takes back block @p p if it handed it out; false if it did not.
  bool give_back(void* p) noexcept {
    const auto b = reinterpret_cast<std::uintptr_t>(p);
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = used_.find(b);
    if (it == used_.end()) return false;
    --chunks_.at(chunk_of(b));
    free_[it->second].push_back(b);
    used_.erase(it);
    return true;
  }

  /// Gives the chunks none of whose blocks is handed out back to the large blocks' cache.
  void trim() noexcept {
    std::vector<std::uintptr_t> release;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (auto it = chunks_.begin(); it != chunks_.end();) {
        if (it->second == 0) {
          release.push_back(it->first);
          it = chunks_.erase(it);
        } else {
          ++it;
        }
      }
      for (auto& list : free_)
        std::erase_if(list, [this](std::uintptr_t b) { return !chunks_.contains(chunk_of(b)); });
    }
    for (std::uintptr_t a : release) cache().give_back(reinterpret_cast<void*>(a));
  }

private:
  static std::uintptr_t chunk_of(std::uintptr_t b) noexcept {
    return b & ~(std::uintptr_t{kHugePage} - 1);
  }

  std::mutex mutex_;
  std::vector<std::uintptr_t> free_[kSizes];
  std::unordered_map<std::uintptr_t, std::size_t> chunks_;  // start -> blocks handed out
  std::unordered_map<std::uintptr_t, int> used_;            // block -> its size's index
};

#if defined(__SANITIZE_ADDRESS__)
// The address sanitizer checks malloc's blocks for overruns, not the pool's mappings.
constexpr bool kUsePool = false;
#else
constexpr bool kUsePool = true;
#endif

small_pool& pool() {
  // Never destroyed, as the cache.
  static small_pool* p = new small_pool;
  return *p;
}

/// A fork() while another thread (prepare_first_extraction()'s, a worker's) holds the pool's or
/// the cache's lock would leave them locked for good in the child: both are taken around it, in
/// the order an allocation takes them. Registered when the library is loaded, with both made
/// then, so that no thread can be inside their first construction when another forks.
const bool fork_handlers_registered = [] {
  pool();
  cache();
  return ::pthread_atfork(
             [] {
               if (kUsePool) pool().lock();
               cache().lock();
             },
             [] {
               cache().unlock();
               if (kUsePool) pool().unlock();
             },
             [] {
               cache().unlock();
               if (kUsePool) pool().unlock();
             }) == 0;
}();

std::size_t round_to_huge(std::size_t bytes) {
  if (bytes > std::numeric_limits<std::size_t>::max() - kHugePage) throw std::bad_alloc();
  return (bytes + kHugePage - 1) / kHugePage * kHugePage;
}

}  // namespace

void* allocate_bytes(std::size_t bytes, std::size_t* usable) {
  if (bytes == 0) bytes = 64;
  if (bytes < kHugeThreshold) {
    if (kUsePool && bytes >= small_pool::kMin) {
      std::size_t size = 0;
      if (void* p = pool().allocate(bytes, size)) {
        if (usable) *usable = size;
        return p;
      }
    }
    void* p = std::aligned_alloc(64, (bytes + 63) / 64 * 64);
    if (!p) throw std::bad_alloc();
    // The size asked for, not the rounded one: free_bytes tells malloc's blocks from cached ones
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
  const bool pooled = kUsePool && p && pool().owns(p);
  if (const std::size_t old = p && !pooled ? cache().size_of(p) : 0; old > 0) {  // a large block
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
    ::madvise(reinterpret_cast<void*>(lo), len, kPopulateWrite);
    return;
  }
  const auto pieces = static_cast<std::int64_t>((len + kPiece - 1) / kPiece);
  smp::parallel_for(0, pieces, 1, [&](std::int64_t b, std::int64_t e) {
    const std::uintptr_t from = lo + std::size_t(b) * kPiece;
    const std::uintptr_t to = std::min(hi, lo + std::size_t(e) * kPiece);
    ::madvise(reinterpret_cast<void*>(from), to - from, kPopulateWrite);
  });
}

void free_bytes(void* p, std::size_t bytes) noexcept {
  if (!p) return;
  if (kUsePool && bytes >= small_pool::kMin && bytes <= small_pool::kMax && pool().give_back(p))
    return;
  if (bytes < kHugeThreshold && bytes != 0) {
    std::free(p);
    return;
  }
  cache().give_back(p);
}

void free_block(void* p) noexcept {
  if (!p || (kUsePool && pool().give_back(p))) return;
  cache().give_back(p);
}

void trim_block_cache() noexcept {
  if (kUsePool) pool().trim();  // its free chunks go to the cache, which unmaps them
  cache().trim();
}

void stock_block_cache(std::size_t bytes, const std::atomic<bool>* stop) noexcept {
  try {
    std::size_t size = 0;
    void* p = cache().allocate(round_to_huge(bytes), size);
    if (!p) return;
    // On this thread: the call is made on one that has nothing else to do meanwhile. A huge
    // page at a time, so that a process that is done (stop set at exit) waits for one at most.
    auto* b = static_cast<char*>(p);
    for (std::size_t at = 0; at < size && !(stop && stop->load(std::memory_order_relaxed));
         at += kHugePage)
      ::madvise(b + at, std::min(kHugePage, size - at), kPopulateWrite);
    cache().give_back(p);
  } catch (...) {  // no memory: the extraction that needs it reports that
  }
}

std::size_t block_cache_bytes() noexcept { return cache().cached(); }

std::size_t block_pool_bytes() noexcept { return kUsePool ? pool().chunk_bytes() : 0; }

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
}  // namespace fleet
