// A file written under a temporary name in its target's folder and renamed over the target when
// complete, so that a failed or interrupted write never leaves a partial file. The kernel's copy
// of the bytes into the page cache runs on a writer thread of the file's own, so that the caller
// makes the next records while the last ones are written (the mesh writers' binary records).
// Internal to fleet_io.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>

namespace fleet::io::detail {

/// The temporary name a file is written under before it is renamed onto @p path: in the same
/// folder (a rename across file systems would copy), unique to this process.
std::string temporary_name(const std::string& path);

/// @throw fleet::error unless the folder @p path goes into exists.
void check_folder(const std::string& path);

class atomic_file {
public:
  /// Bytes a buffer holds: write_records() makes at most this much at a time.
  static constexpr std::size_t kBuffer = std::size_t(1) << 20;
  /// Bytes a record maker may write past its last record (scratch, overwritten by what follows).
  static constexpr std::size_t kSlack = 16;

  /// Creates the temporary file beside @p path.
  /// @throw fleet::error when the folder does not exist or the file cannot be created.
  explicit atomic_file(const std::string& path);
  /// Removes the temporary file unless commit() succeeded.
  ~atomic_file();
  atomic_file(const atomic_file&) = delete;
  atomic_file& operator=(const atomic_file&) = delete;

  /// Appends @p bytes from @p data (copied before this returns).
  /// @throw fleet::error when an earlier write failed.
  void write(const void* data, std::size_t bytes);
  void write(std::string_view s) { write(s.data(), s.size()); }
  /// Appends @p bytes from @p data without copying them: the memory must stay unchanged until
  /// commit() returns or the file is destroyed.
  /// @throw fleet::error when an earlier write failed.
  void write_kept(const void* data, std::size_t bytes);
  /// Appends @p count records of @p record_bytes (at most kBuffer) each, which @p make(dst,
  /// first, last) writes to dst for records [first, last); it may write up to kSlack bytes past
  /// the last record.
  /// @throw fleet::error when a write failed; what @p make throws.
  template <class Make>
  void write_records(std::int64_t count, std::size_t record_bytes, Make make) {
    const auto per = static_cast<std::int64_t>(kBuffer / record_bytes);
    for (std::int64_t first = 0; first < count; first += per) {
      const std::int64_t last = count - first < per ? count : first + per;
      const std::size_t bytes = static_cast<std::size_t>(last - first) * record_bytes;
      if (size_ + bytes > kBuffer) flush();
      make(buffer() + size_, first, last);
      size_ += bytes;
    }
  }
  /// Writes what is left, closes the file and renames it onto the target.
  /// @throw fleet::error when a write, the close or the rename failed.
  void commit();

private:
  struct job {
    const char* data;
    std::size_t bytes;
    int buffer;  // the buffer it empties, or -1 for kept memory
  };
  char* buffer() noexcept { return buffers_[current_].get(); }
  /// Hands the current buffer to the writer and takes the other once it is free.
  void flush();
  void enqueue(const job& j);
  /// Waits until the writer has written everything handed to it; throws its error, if any.
  void drain();
  void writer_loop();
  /// write(2) until done; false with errno on failure.
  bool write_all(const char* p, std::size_t n) noexcept;
  void throw_write_error(int err) const;

  std::string path_, tmp_;
  int fd_ = -1;
  bool committed_ = false;
  std::unique_ptr<char[]> buffers_[2];
  bool busy_[2] = {false, false};  // handed to the writer, not yet written
  int current_ = 0;
  std::size_t size_ = 0;

  std::mutex mutex_;
  std::condition_variable wake_writer_, wake_caller_;
  std::deque<job> jobs_;
  bool stop_ = false;
  int error_ = 0;  // errno of the first failed write
  std::thread writer_;
};

}  // namespace fleet::io::detail
