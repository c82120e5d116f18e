// Pass 2's lists (each chunk of rows' entries and cell items), in blocks of Fleet's buffer memory
// that the workspace keeps from call to call: huge pages where the system gives them (the blocks
// grow to 4 MiB), populated as they grow, never moved. A std::vector per chunk would take small pages, freshly
// faulted at each call, whose faults and TLB misses cost passes 2 and 4 a fifth to a third of
// their time on the project's VMs. Internal.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <memory>
#include <mutex>
#include <type_traits>
#include <vector>

#include "fleet/mesh.h"

namespace fleet::detail {

/// Lists written one after the other, each contiguous, in blocks that never move: a list that
/// outgrows its block continues (copied) in the next. One writer at a time.
template <class T>
class block_lists {
  static_assert(std::is_trivially_copyable_v<T>);

public:
  /// Starts over, keeping the blocks.
  void reset() noexcept {
    block_ = 0;
    used_ = 0;
    n_ = 0;
    begin_ = nullptr;
    total_ = 0;
  }

  /// Appends @p v to the current list.
  void push_back(const T& v) {
    if (!begin_ || used_ + n_ == blocks_[block_].size()) move_on();
    begin_[n_++] = v;
  }
  /// Elements in the current list.
  std::size_t size() const noexcept { return n_; }
  /// Ends the current list and returns where it lies (null when empty); the next push_back
  /// starts a new one.
  T* finish() noexcept {
    T* b = n_ ? begin_ : nullptr;
    used_ += n_;
    total_ += n_;
    begin_ += n_;
    n_ = 0;
    return b;
  }
  /// Elements in the lists finished since reset().
  std::size_t total() const noexcept { return total_; }
  /// Bytes held by the blocks.
  std::size_t bytes() const noexcept {
    std::size_t b = 0;
    for (const buffer<T>& x : blocks_) b += x.capacity() * sizeof(T);
    return b;
  }

private:
  // Blocks grow from 64 KiB to 4 MiB, so that a small volume does not take (and populate) 4 MiB a
  // task, nor a large one thousands of blocks.
  static constexpr std::size_t kFirstBlock = (std::size_t(64) << 10) / sizeof(T);
  static constexpr std::size_t kLargestBlock = (std::size_t(4) << 20) / sizeof(T);

  /// The current list, into the next block that holds it twice over.
  void move_on() {
    const std::size_t next = begin_ ? block_ + 1 : block_;  // null: the first list since reset()
    const std::size_t size = std::min(kLargestBlock, kFirstBlock << std::min<std::size_t>(next, 6));
    const std::size_t need = std::max(size, 2 * (n_ + 1));
    if (next == blocks_.size()) blocks_.emplace_back();
    buffer<T>& b = blocks_[next];
    if (b.size() < need) {
      b.release();
      b.resize(need);
    }
    if (n_) std::memcpy(static_cast<void*>(b.data()), begin_, n_ * sizeof(T));
    block_ = next;
    used_ = 0;
    begin_ = b.data();
  }

  std::vector<buffer<T>> blocks_;
  std::size_t block_ = 0;  // the block the current list is in
  std::size_t used_ = 0;   // its elements before the current list
  std::size_t n_ = 0;      // the current list's length
  T* begin_ = nullptr;     // the current list's start (null before the first push_back)
  std::size_t total_ = 0;
};

/// One writer's lists of pass 2: the rows' entries and the cells' items.
template <class Entry, class Item>
struct pass2_lists {
  block_lists<Entry> entries;
  block_lists<Item> items;
};

/// The writers of a call, one per task running at a time, taken at a task's start and given back
/// at its end; kept, with their blocks, from call to call.
template <class Entry, class Item>
class pass2_list_pool {
public:
  using lists = pass2_lists<Entry, Item>;

  /// Starts a call: every writer reset and free.
  void reset() {
    free_.clear();
    for (auto& w : all_) {
      w->entries.reset();
      w->items.reset();
      free_.push_back(w.get());
    }
  }
  lists& take() {
    std::lock_guard<std::mutex> lock(m_);
    if (free_.empty()) {
      all_.push_back(std::make_unique<lists>());
      return *all_.back();
    }
    lists* w = free_.back();
    free_.pop_back();
    return *w;
  }
  void give_back(lists& w) {
    std::lock_guard<std::mutex> lock(m_);
    free_.push_back(&w);
  }
  /// Entries and items finished since reset(), over every writer.
  std::size_t total_entries() const noexcept {
    std::size_t n = 0;
    for (const auto& w : all_) n += w->entries.total();
    return n;
  }
  std::size_t total_items() const noexcept {
    std::size_t n = 0;
    for (const auto& w : all_) n += w->items.total();
    return n;
  }
  std::size_t bytes() const noexcept {
    std::size_t b = 0;
    for (const auto& w : all_) b += w->entries.bytes() + w->items.bytes();
    return b;
  }
  void release() noexcept {
    free_.clear();
    all_.clear();
  }

private:
  std::mutex m_;
  std::vector<std::unique_ptr<lists>> all_;
  std::vector<lists*> free_;
};

}  // namespace fleet::detail
