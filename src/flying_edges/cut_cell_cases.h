// The cases of each row of cells' cut cells, in cell order, as pass 2 of Flying Edges 3D finds
// them: pass 4 then writes a row's triangles from its list, instead of finding its cut cells and
// their cases again from the inside bits (a third of its triangle work, and a mispredicted exit
// of the bit loop every 64 cells). Internal.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "fleet/volume.h"

namespace fleet::detail {

/// Chunks of bytes that pass 2's tasks write their lists into; a workspace keeps them from call
/// to call, so that a scrub (one volume, new values) allocates none after the first call. A task
/// gives back the rest of its last chunk when it ends, and the next task that takes one starts
/// there: at most one chunk a thread is partly used.
class case_chunks {
public:
  /// Forgets what the chunks hold. From now on take() gives chunks of @p size bytes (held chunks
  /// of another size are freed), and new chunks may bring the bytes held to at most @p limit (0:
  /// no limit but the allocator's; reading the machine's available memory at each new chunk
  /// made a fresh workspace's call 5% slower on a small volume).
  void reset(std::size_t size, std::uint64_t limit) {
    const std::lock_guard<std::mutex> lock(m_);
    if (size != size_) {
      chunks_.clear();
      size_ = size;
    }
    used_ = 0;
    rests_.clear();
    limit_ = limit;
  }

  /// Frees every chunk (the next reset() and take() allocate again).
  void release() noexcept {
    const std::lock_guard<std::mutex> lock(m_);
    chunks_.clear();
    chunks_.shrink_to_fit();
    rests_.clear();
    rests_.shrink_to_fit();
    size_ = used_ = 0;
  }

  /// Room of at least @p bytes (at most the chunk size): [first, second). Thread-safe.
  /// @throw fleet::error when a new chunk would pass the limit; std::bad_alloc.
  std::pair<std::uint8_t*, std::uint8_t*> take(std::int64_t bytes) {
    const std::lock_guard<std::mutex> lock(m_);
    while (!rests_.empty()) {
      const auto rest = rests_.back();
      rests_.pop_back();
      if (rest.second - rest.first >= bytes) return rest;
    }
    if (used_ == chunks_.size()) {
      if (limit_ != 0 && (chunks_.size() + 1) * size_ > limit_)
        throw error("fleet: the scratch memory (the cut cells' cases) would exceed " +
                    std::string("contour_options::memory_limit (") + std::to_string(limit_) +
                    " bytes beside the per-row scratch)");
      chunks_.emplace_back(new std::uint8_t[size_]);  // not zeroed
    }
    std::uint8_t* const c = chunks_[used_++].get();
    return {c, c + size_};
  }

  /// Takes back the unused rest [first, last) of a chunk from take().
  void give_back(std::uint8_t* first, std::uint8_t* last) {
    const std::lock_guard<std::mutex> lock(m_);
    rests_.emplace_back(first, last);
  }

  /// Bytes held.
  std::size_t bytes() const noexcept { return chunks_.size() * size_; }

  /// The chunk size for @p cells cells in rows of @p nx samples: a row's list (4 + at most
  /// nx + 64 bytes) fits in it several times over, and it is a small part of the lists of a
  /// dense surface (a thirty-second of a case a cell), so that the rests cost little.
  static std::size_t size_for(std::int64_t nx, std::int64_t cells) noexcept {
    const std::size_t row = 4 * (static_cast<std::size_t>(nx) + 68);
    return std::max(row, std::min<std::size_t>(std::size_t{256} << 10,
                                               static_cast<std::size_t>(cells / 32)));
  }

private:
  std::mutex m_;
  std::vector<std::unique_ptr<std::uint8_t[]>> chunks_;
  std::vector<std::pair<std::uint8_t*, std::uint8_t*>> rests_;
  std::size_t size_ = 0, used_ = 0;
  std::uint64_t limit_ = 0;
};

/// One task's writer into case_chunks. A row's list is its count (4 bytes, unaligned), then one
/// case byte per cut cell.
class case_writer {
public:
  explicit case_writer(case_chunks& chunks) noexcept : chunks_(chunks) {}
  case_writer(const case_writer&) = delete;
  case_writer& operator=(const case_writer&) = delete;
  case_writer(case_writer&& o) noexcept : chunks_(o.chunks_), next_(o.next_), end_(o.end_) {
    o.next_ = o.end_ = nullptr;
  }
  ~case_writer() {
    if (next_ != end_) {
      try {
        chunks_.give_back(next_, end_);
      } catch (...) {  // the rest is lost to this call, not the lists written
      }
    }
  }

  /// Where the cases of a row of at most @p cells cut cells go (cells <= nx + 64, the bound of
  /// case_chunks::size_for).
  std::uint8_t* begin_row(std::int64_t cells) {
    if (end_ - next_ < 4 + cells) {
      if (next_ != end_) chunks_.give_back(next_, end_);
      next_ = end_ = nullptr;
      const auto room = chunks_.take(4 + cells);
      next_ = room.first;
      end_ = room.second;
    }
    return next_ + 4;
  }

  /// Ends the row begun last, with @p n cases written; returns its list.
  const std::uint8_t* end_row(std::uint32_t n) noexcept {
    std::uint8_t* const list = next_;
    std::memcpy(list, &n, 4);
    next_ += 4 + n;
    return list;
  }

private:
  case_chunks& chunks_;
  std::uint8_t* next_ = nullptr;
  std::uint8_t* end_ = nullptr;
};

}  // namespace fleet::detail
