// Output of the contouring core: a sink that is asked once, after the counting passes, for
// buffers of exactly the right size, which the core then fills in place. The triangle_mesh sink
// below serves tests, benchmarks and the command line; the VTK adapter has its own sink that
// writes straight into vtkPoints and vtkCellArray storage.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "fleet/volume.h"

namespace fleet {

/// What the core is about to write: sizes and which optional arrays.
struct mesh_layout {
  std::int64_t points = 0;
  /// Triangles for a 3D volume, line segments for a 2D image.
  std::int64_t cells = 0;
  /// 3 for triangles, 2 for line segments.
  int vertices_per_cell = 3;
  bool normals = false;
  bool gradients = false;
  /// Per-point contour value, of type scalar_type (the input's type).
  bool scalars = false;
  scalar_type scalars_type = scalar_type::float32;
  /// Per-point int64 id of the grid edge the point lies on (contour_options::compute_edge_ids).
  bool edge_ids = false;
  /// One entry per interpolated point array: its name, type and component count.
  struct attribute {
    std::string name;
    scalar_type type;
    int components;
  };
  std::vector<attribute> attributes;
  /// Per-cell pair of values, two of type cell_labels_type per cell: the labels on either side
  /// of a boundary face (label_options::shared_boundaries, larger first). Off everywhere else.
  bool cell_labels = false;
  scalar_type cell_labels_type = scalar_type::int32;
};

/// Where the core writes. Any pointer for an array that the layout does not ask for is ignored.
struct mesh_buffers {
  float* points = nullptr;     ///< 3 * points floats (x, y, z).
  float* normals = nullptr;    ///< 3 * points floats, unit length (or 0 where undefined).
  float* gradients = nullptr;  ///< 3 * points floats.
  void* scalars = nullptr;     ///< points values of layout.scalars_type.
  std::int64_t* edge_ids = nullptr;  ///< points ids when layout.edge_ids.
  std::vector<void*> attributes;  ///< points * components values of each attribute's type.
  void* cell_labels = nullptr;  ///< 2 * cells values of layout.cell_labels_type when layout.cell_labels.
  /// Connectivity, vertices_per_cell ids per cell: exactly one of the two is set. 32-bit ids are
  /// only allowed when points <= 2^31 - 1.
  std::int32_t* cells32 = nullptr;
  std::int64_t* cells64 = nullptr;
};

/// Receives the output of one contouring call.
class mesh_sink {
public:
  virtual ~mesh_sink() = default;
  /// Called exactly once per contouring call, after counting and before any output is written,
  /// from the calling thread. Must return buffers of at least the sizes in @p layout. May throw
  /// (for example std::bad_alloc); the core then propagates the exception.
  virtual mesh_buffers allocate(const mesh_layout& layout) = 0;
};

/// A growable array of trivially copyable T that never zero-fills and, once grown, keeps its
/// memory: resize() to a size within capacity does not touch memory. Large blocks ask the kernel
/// for transparent huge pages, so the first touch of a big output faults 512 times less often.
template <class T>
class buffer {
public:
  buffer() = default;
  buffer(buffer&& o) noexcept : data_(o.data_), size_(o.size_), capacity_(o.capacity_) {
    o.data_ = nullptr;
    o.size_ = o.capacity_ = 0;
  }
  buffer& operator=(buffer&& o) noexcept {
    if (this != &o) {
      release();
      data_ = o.data_;
      size_ = o.size_;
      capacity_ = o.capacity_;
      o.data_ = nullptr;
      o.size_ = o.capacity_ = 0;
    }
    return *this;
  }
  buffer(const buffer&) = delete;
  buffer& operator=(const buffer&) = delete;
  ~buffer() { release(); }

  /// Sets the size to @p n elements; new elements are uninitialized. Grows capacity only when
  /// needed; existing contents are not preserved when it grows. Capacity is what the block
  /// holds (large blocks are whole huge pages), and a buffer that grows again gets a quarter
  /// more than @p n, in a large block grown in place with the pages it has: outputs that grow a
  /// little at each call (an iso-value slider dragged toward a larger surface) then grow once
  /// in a while rather than at every call, and fault in only what the cache of freed blocks
  /// cannot give (detail::regrow_bytes). Untouched room costs no physical memory.
  /// @throw std::bad_alloc when the memory cannot be had.
  void resize(std::size_t n);
  /// Makes room for @p n elements (growing as resize() does) and writes to every page of it, so
  /// that a later resize() to at most @p n and the writing of its elements fault in no page.
  /// Leaves the size 0: contents are not kept. For a buffer that will be filled where page
  /// faults cost too much (inside a frame), grown beforehand elsewhere. @p pause, if set, is
  /// called before each 512 KiB of pages is written: a background thread growing a buffer
  /// waits there while the work it must not slow down runs. @throw std::bad_alloc when the
  /// memory cannot be had; what @p pause throws.
  void reserve_touched(std::size_t n, const std::function<void()>& pause = {});
  /// Frees the memory.
  void release() noexcept;

  T* data() noexcept { return data_; }
  const T* data() const noexcept { return data_; }
  std::size_t size() const noexcept { return size_; }
  std::size_t capacity() const noexcept { return capacity_; }
  bool empty() const noexcept { return size_ == 0; }
  T& operator[](std::size_t i) noexcept { return data_[i]; }
  const T& operator[](std::size_t i) const noexcept { return data_[i]; }
  T* begin() noexcept { return data_; }
  T* end() noexcept { return data_ + size_; }
  const T* begin() const noexcept { return data_; }
  const T* end() const noexcept { return data_ + size_; }

private:
  /// Grows the capacity to at least @p n (as resize() describes), without touching the memory.
  void grow(std::size_t n);

  T* data_ = nullptr;
  std::size_t size_ = 0;
  std::size_t capacity_ = 0;
};

namespace detail {
/// Allocates @p bytes aligned to 64 bytes. Blocks of 16 KiB to 1 MiB are a power of two each,
/// carved from 2 MiB chunks advised for huge pages and handed out again, pages and all, once
/// freed (the chunks go back to the system at trim_block_cache() when none of their blocks is in
/// use; not under the address sanitizer, which then checks them as malloc's). Blocks of 1 MiB
/// and more are 2 MiB aligned, advised
/// for transparent huge pages, and come from (and go back to) a process-wide cache of recently
/// freed large blocks, whose pages are already faulted in: a new filter, or a new mesh, on a
/// volume like the last one pays no page faults. Where no cached block fits, the new block is
/// made of cached blocks' pages (moved, not copied) as far as they go, and fresh pages for the
/// rest. The cache holds at most $FLEET_BUFFER_CACHE_MB MiB (default: 1/8 of physical memory, at
/// most 2048; 0 disables it). If @p usable is not null it receives the block's size, at least
/// @p bytes (large blocks are whole huge pages, and a cached block may be up to a third larger
/// than asked for).
/// @throw std::bad_alloc.
void* allocate_bytes(std::size_t bytes, std::size_t* usable = nullptr);
/// Block @p p from allocate_bytes() (or null) grown to at least @p bytes, its size into
/// @p usable (if not null); its contents are not kept. A large block grows in place, into
/// address space reserved after it (as much again as it had, at least 32 MiB), keeping the pages
/// it has; what it gains comes from cached blocks' pages first, so a growing output faults in
/// only what the cache cannot give. Otherwise a new block replaces it. On failure @p p is still
/// valid. @throw std::bad_alloc.
void* regrow_bytes(void* p, std::size_t bytes, std::size_t* usable = nullptr);
/// Faults in the pages of [p, p + bytes) for writing (Linux 5.14's MADV_POPULATE_WRITE, where
/// the kernel has it; else nothing): a page faulted in that way costs a fraction of the trap a
/// first write takes on its own (about 0.6 against 9 us on the project's VMs). Ranges of 4 MiB
/// and more go in 2 MiB pieces on the SMP backend in force on the calling thread (inline inside
/// a parallel region), so that the kernel zeroes them on every thread. Contents are unchanged;
/// pages already there cost almost nothing. Ranges under 16 KiB are left to the writes.
void prefault_bytes(void* p, std::size_t bytes) noexcept;
/// Returns a block from allocate_bytes(); @p bytes is the size asked for (or the usable size it
/// gave).
void free_bytes(void* p, std::size_t bytes) noexcept;
/// Returns a block from allocate_bytes() whose size the caller does not know (a VTK array's
/// free function). Null is ignored.
void free_block(void* p) noexcept;
/// Frees every cached block, and every pool chunk with no block in use, now (the memory goes back
/// to the system).
void trim_block_cache() noexcept;
/// Puts @p bytes of memory, faulted in, into the cache of large blocks (at most its limit), for
/// the next blocks to take instead of fresh pages; blocks on the calling thread, which should
/// have nothing else to do (fleet::prepare_first_extraction() calls it on a thread of its own).
/// Never throws: where the system refuses, nothing is cached. With @p stop, the faulting in stops
/// at the next 2 MiB once *stop is set (what was faulted in by then is cached all the same).
void stock_block_cache(std::size_t bytes, const std::atomic<bool>* stop = nullptr) noexcept;
/// Bytes held by the cache of freed blocks.
std::size_t block_cache_bytes() noexcept;
/// Bytes of the 2 MiB chunks that blocks of 16 KiB to 1 MiB are carved from, with blocks in use
/// or not (a chunk comes from the cache, and goes back to it at trim_block_cache() when none of
/// its blocks is in use); 0 under the address sanitizer.
std::size_t block_pool_bytes() noexcept;
/// What fresh memory costs to fault in on this machine, in seconds per byte: measured once per
/// process, at the first call, by mapping 4 MiB as a large block is mapped, writing to each of
/// its pages and unmapping it (1024 page faults where transparent huge pages are off). 0 where
/// the mapping failed.
double fresh_memory_seconds_per_byte() noexcept;
/// For tests: makes fresh_memory_seconds_per_byte() return @p seconds_per_byte from now on in
/// this process (0 restores the measured cost), so that a test can make any growth of a mesh
/// too costly for a frame budget.
void set_fresh_memory_seconds_per_byte(double seconds_per_byte) noexcept;
}  // namespace detail

template <class T>
void buffer<T>::grow(std::size_t n) {
  std::size_t usable = 0;
  if (data_) {
    void* p = detail::regrow_bytes(data_, (n + n / 4) * sizeof(T), &usable);
    data_ = static_cast<T*>(p);
  } else {
    data_ = static_cast<T*>(detail::allocate_bytes(n * sizeof(T), &usable));
  }
  capacity_ = usable / sizeof(T);
}

template <class T>
void buffer<T>::resize(std::size_t n) {
  if (n > capacity_) {
    grow(n);
    // The caller writes the n elements next: their fresh pages in one call, not a trap each.
    detail::prefault_bytes(data_, n * sizeof(T));
  }
  size_ = n;
}

template <class T>
void buffer<T>::reserve_touched(std::size_t n, const std::function<void()>& pause) {
  if (n > capacity_) grow(n);
  size_ = 0;
  // 512 KiB at a time, the pause before each: populated in one call (prefault_bytes), then a
  // write per 4 KiB page, which faults in what the kernel did not populate.
  constexpr std::size_t kPiece = std::size_t(512) << 10;
  auto* bytes = reinterpret_cast<volatile unsigned char*>(data_);
  const std::size_t len = n * sizeof(T);
  for (std::size_t at = 0; at < len; at += kPiece) {
    if (pause) pause();
    const std::size_t end = std::min(len, at + kPiece);
    detail::prefault_bytes(data_ ? reinterpret_cast<unsigned char*>(data_) + at : nullptr, end - at);
    for (std::size_t i = at; i < end; i += 4096) bytes[i] = 0;
  }
}

template <class T>
void buffer<T>::release() noexcept {
  if (data_) detail::free_bytes(data_, capacity_ * sizeof(T));
  data_ = nullptr;
  size_ = capacity_ = 0;
}

/// A self-contained mesh in plain arrays: the default sink. Reusing one triangle_mesh across calls
/// reuses its memory (nothing is freed or re-faulted when the new output fits).
class triangle_mesh final : public mesh_sink {
public:
  mesh_layout layout;
  buffer<float> points;      ///< 3 per point
  buffer<float> normals;     ///< 3 per point when layout.normals
  buffer<float> gradients;   ///< 3 per point when layout.gradients
  buffer<std::byte> scalars; ///< one layout.scalars_type value per point when layout.scalars
  buffer<std::int64_t> edge_ids; ///< one per point when layout.edge_ids
  std::vector<buffer<std::byte>> attributes;
  buffer<std::byte> cell_labels; ///< two layout.cell_labels_type values per cell when layout.cell_labels
  buffer<std::int32_t> cells; ///< vertices_per_cell ids per cell (32-bit; see use_64bit_ids)
  buffer<std::int64_t> cells64;
  /// When true, connectivity goes to cells64 instead of cells. Set automatically when the point
  /// count exceeds 2^31 - 1.
  bool use_64bit_ids = false;

  std::int64_t point_count() const noexcept { return layout.points; }
  std::int64_t cell_count() const noexcept { return layout.cells; }
  /// Id of vertex @p v of cell @p c, whichever width is stored.
  std::int64_t cell_vertex(std::int64_t c, int v) const noexcept {
    const std::size_t i = static_cast<std::size_t>(c * layout.vertices_per_cell + v);
    return use_64bit_ids ? cells64[i] : cells[i];
  }

  mesh_buffers allocate(const mesh_layout& l) override;

  /// Bytes of memory its buffers hold (their capacity, not the output's size).
  std::size_t capacity_bytes() const noexcept;
  /// Bytes its buffers would have to grow by to hold an output of layout @p l: 0 when it fits
  /// in the memory they hold.
  std::size_t missing_bytes(const mesh_layout& l) const noexcept;
  /// Makes room for an output of layout @p l and faults its pages in (buffer::reserve_touched,
  /// which calls @p pause, if set, before each 512 KiB of pages), so that a later output of at
  /// most that size writes no fresh page. Leaves the mesh empty (no points, no cells).
  /// @throw std::bad_alloc, or what @p pause throws; the mesh is then empty, with the room it
  /// has gained so far.
  void reserve(const mesh_layout& l, const std::function<void()>& pause = {});
};

}  // namespace fleet
