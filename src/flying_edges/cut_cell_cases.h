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

#include "fleet/mesh.h"
#include "fleet/volume.h"

namespace fleet::detail {

/// One call's lists, in one buffer that the workspace keeps. Pass 2's slices of rows append
/// their lists whole (case_writer), so the bytes a call takes are exactly its lists' bytes,
/// whatever the order the slices come in: the buffer grows only when a surface has more cut
/// cells than any before, and a scrub over values seen before allocates nothing. (Chunks handed
/// to the backend's tasks would make the memory depend on how the backend splits the rows: a
/// later call over the same values could take a chunk more, and fault its pages in.)
class case_lists {
public:
  /// Forgets the lists. Growth may bring the bytes held to at most @p limit (0: no limit but the
  /// allocator's); @p estimate: the bytes a first buffer is sized for.
  void reset(std::uint64_t limit, std::size_t estimate) {
    const std::lock_guard<std::mutex> lock(m_);
    used_ = 0;
    limit_ = limit;
    estimate_ = estimate;
  }

  /// Frees the buffer (the next call allocates it again).
  void release() noexcept {
    const std::lock_guard<std::mutex> lock(m_);
    buf_.release();
    used_ = 0;
  }

  /// Appends the @p n bytes at @p p; returns their offset in data(). Thread-safe.
  /// @throw fleet::error when the buffer would grow past the limit; std::bad_alloc.
  std::uint64_t append(const std::uint8_t* p, std::size_t n) {
    const std::lock_guard<std::mutex> lock(m_);
    if (used_ + n > buf_.capacity()) grow(used_ + n);
    std::memcpy(buf_.data() + used_, p, n);
    const std::uint64_t at = used_;
    used_ += n;
    return at;
  }

  /// The lists; valid once every append() has returned, until the next reset().
  const std::uint8_t* data() const noexcept { return buf_.data(); }

  /// Bytes held.
  std::size_t bytes() const noexcept { return buf_.capacity(); }

  /// A first buffer's size for @p cell_rows rows of cells of @p cells cells: a count per row and
  /// a case per 32 cells (dense surfaces cut about one cell in 25 to 30).
  static std::size_t estimate(std::int64_t cell_rows, std::int64_t cells) noexcept {
    return static_cast<std::size_t>(4 * cell_rows + cells / 32) + 4096;
  }

private:
  /// Doubles the capacity (from the estimate) until @p need fits, keeping what is written; never
  /// past the limit, so that lists that fit within it are not refused for the doubling's sake.
  void grow(std::size_t need) {
    std::size_t cap = std::max<std::size_t>(buf_.capacity(), estimate_);
    while (cap < need) cap *= 2;
    if (limit_ != 0 && cap > limit_) cap = static_cast<std::size_t>(limit_);
    if (cap < need)
      throw error("fleet: the scratch memory (the cut cells' cases) would exceed " +
                  std::string("contour_options::memory_limit (") + std::to_string(limit_) +
                  " bytes beside the per-row scratch)");
    buffer<std::uint8_t> bigger;
    bigger.resize(cap);
    if (used_) std::memcpy(bigger.data(), buf_.data(), used_);
    buf_ = std::move(bigger);
  }

  std::mutex m_;
  buffer<std::uint8_t> buf_;
  std::size_t used_ = 0, estimate_ = 0;
  std::uint64_t limit_ = 0;
};

/// A writer of lists for a range of rows of cells, slice after slice: the rows write theirs into
/// the calling thread's staging bytes, and commit() appends what is staged to the call's
/// case_lists at once, at the range's end or once the staging holds kFlush bytes. A row's list
/// is its count (4 bytes, unaligned), then one case byte per cut cell. The staging is the
/// thread's own and kept from call to call: at most one writer per thread may be in use at a
/// time. (Appending each slice on its own, a thousand appends a call at 256^3, would keep
/// pass 2's threads waiting on the lock, some in the kernel.)
class case_writer {
public:
  /// Staged bytes from which end_slice() commits.
  static constexpr std::size_t kFlush = std::size_t{64} << 10;

  /// For slices of at most @p rows rows of cells of rows of @p nx samples.
  case_writer(case_lists& lists, std::int64_t rows, std::int64_t nx) : lists_(lists), t_(staging()) {
    const std::size_t room =
        kFlush + 64 + static_cast<std::size_t>(rows * (4 + std::max<std::int64_t>(nx - 1, 0)));
    if (t_.room < room) {
      t_.bytes.reset(new std::uint8_t[room]);  // not zeroed
      t_.room = room;
    }
    t_.listed.clear();
    t_.used = 0;
  }
  case_writer(const case_writer&) = delete;
  case_writer& operator=(const case_writer&) = delete;
  case_writer(case_writer&& o) noexcept : lists_(o.lists_), t_(o.t_) {}

  /// Where the cases of the next row of cells go (at most nx - 1 of them: the row's cells),
  /// with 64 bytes of room beyond them (pass 2's AVX-512 copy stores a word's cases whole).
  std::uint8_t* begin_row() noexcept { return t_.bytes.get() + t_.used + 4; }

  /// Ends the row begun last, row of cells @p r (its first sample row's index), with @p n cases
  /// written.
  void end_row(std::int64_t r, std::uint32_t n) {
    std::memcpy(t_.bytes.get() + t_.used, &n, 4);
    t_.listed.emplace_back(r, t_.used);
    t_.used += 4 + n;
  }

  /// After each slice: commits (@p offsets as there) once kFlush bytes are staged, so that the
  /// next slice fits.
  void end_slice(std::uint64_t* offsets) {
    if (t_.used >= kFlush) commit(offsets);
  }

  /// Appends the staged lists to the call's and sets offsets[r] (the list's offset in
  /// case_lists::data()) for each row r ended since the last commit.
  /// @throw what case_lists::append throws.
  void commit(std::uint64_t* offsets) {
    if (t_.used == 0) return;
    const std::uint64_t base = lists_.append(t_.bytes.get(), t_.used);
    for (const auto& [r, at] : t_.listed) offsets[r] = base + at;
    t_.listed.clear();
    t_.used = 0;
  }

private:
  struct thread_staging {
    std::unique_ptr<std::uint8_t[]> bytes;
    std::size_t room = 0, used = 0;
    std::vector<std::pair<std::int64_t, std::size_t>> listed;
  };
  static thread_staging& staging() {
    static thread_local thread_staging t;
    return t;
  }

  case_lists& lists_;
  thread_staging& t_;
};

}  // namespace fleet::detail
