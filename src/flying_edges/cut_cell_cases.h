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
#include <vector>

namespace fleet::detail {

/// Chunks of bytes that pass 2's tasks take one at a time; a workspace keeps them from call to
/// call, so that a scrub (one volume, new values) allocates none after the first call.
class case_chunks {
public:
  /// Forgets what the chunks hold; from now on take() gives chunks of at least @p size bytes
  /// (held chunks that are smaller are freed).
  void reset(std::size_t size) {
    const std::lock_guard<std::mutex> lock(m_);
    if (size > size_) {
      chunks_.clear();
      size_ = size;
    }
    used_ = 0;
  }

  /// A chunk of chunk_size() bytes, not given out since the last reset(). Thread-safe.
  /// @throw std::bad_alloc when a new chunk cannot be had.
  std::uint8_t* take() {
    const std::lock_guard<std::mutex> lock(m_);
    if (used_ == chunks_.size()) chunks_.emplace_back(new std::uint8_t[size_]);  // not zeroed
    return chunks_[used_++].get();
  }

  std::size_t chunk_size() const noexcept { return size_; }

  /// Bytes held.
  std::size_t bytes() const noexcept { return chunks_.size() * size_; }

  /// The chunk size for rows of @p nx samples: a row's room (4 + at most nx + 64 bytes) fits
  /// several times over; a task leaves at most one chunk partly used.
  static std::size_t size_for(std::int64_t nx) noexcept {
    return std::max<std::size_t>(std::size_t{16} << 10, 4 * (static_cast<std::size_t>(nx) + 68));
  }

private:
  std::mutex m_;
  std::vector<std::unique_ptr<std::uint8_t[]>> chunks_;
  std::size_t size_ = 0, used_ = 0;
};

/// One task's writer into case_chunks. A row's list is its count (4 bytes, unaligned), then one
/// case byte per cut cell.
class case_writer {
public:
  explicit case_writer(case_chunks& chunks) noexcept : chunks_(chunks) {}

  /// Where the cases of a row of at most @p cells cut cells go (cells <= nx + 64, the bound of
  /// case_chunks::size_for).
  std::uint8_t* begin_row(std::int64_t cells) {
    if (end_ - next_ < 4 + cells) {
      next_ = chunks_.take();
      end_ = next_ + chunks_.chunk_size();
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

/// Calls @p f(case) for each case of the list @p list (from case_writer::end_row), in order. @p f
/// is taken by value: a mutable lambda's state (running ids, the next triangle) is then a local
/// of this loop that the compiler keeps in registers. Captured by reference, it lived in the
/// caller's frame, where every store of triangle ids might alias it.
template <class F>
void for_each_listed_case(const std::uint8_t* list, F f) {
  std::uint32_t n;
  std::memcpy(&n, list, 4);
  for (const std::uint8_t *p = list + 4, *e = list + 4 + n; p != e; ++p) f(*p);
}

}  // namespace fleet::detail
