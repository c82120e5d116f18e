#include "io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "fleet/volume.h"  // fleet::error

namespace fleet::io::detail {

std::string temporary_name(const std::string& path) {
  return path + ".tmp-" + std::to_string(::getpid());
}

void check_folder(const std::string& path) {
  const std::filesystem::path p(path);
  const auto dir = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw error("fleet: output folder '" + dir.string() + "' does not exist");
}

atomic_file::atomic_file(const std::string& path) : path_(path), tmp_(temporary_name(path)) {
  check_folder(path);
  for (auto& b : buffers_) b.reset(new char[kBuffer + kSlack]);
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd_ < 0) throw error("fleet: cannot write '" + path + "': " + std::strerror(errno));
  try {
    writer_ = std::thread([this] { writer_loop(); });
  } catch (const std::system_error&) {  // no thread: every write is made on the caller's
  }
}

atomic_file::~atomic_file() {
  if (writer_.joinable()) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;  // what is still queued is dropped: the file is removed below
    }
    wake_writer_.notify_one();
    writer_.join();
  }
  if (fd_ >= 0) ::close(fd_);
  if (!committed_) std::remove(tmp_.c_str());
}

bool atomic_file::write_all(const char* p, std::size_t n) noexcept {
  while (n > 0) {
    const ssize_t w = ::write(fd_, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    if (w == 0) {  // a regular file that takes nothing: treat as full
      errno = ENOSPC;
      return false;
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

void atomic_file::throw_write_error(int err) const {
  throw error("fleet: writing '" + path_ + "' failed: " + std::strerror(err));
}

void atomic_file::writer_loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_writer_.wait(lock, [&] { return stop_ || !jobs_.empty(); });
    if (stop_) return;
    const job j = jobs_.front();
    const bool skip = error_ != 0;  // after a failure the rest is not written
    lock.unlock();
    const int err = skip || write_all(j.data, j.bytes) ? 0 : errno;
    lock.lock();
    if (err && !error_) error_ = err;
    jobs_.pop_front();
    if (j.buffer >= 0) busy_[j.buffer] = false;
    wake_caller_.notify_all();
  }
}

void atomic_file::enqueue(const job& j) {
  if (!writer_.joinable()) {
    if (!error_ && !write_all(j.data, j.bytes)) error_ = errno;
    if (error_) throw_write_error(error_);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (error_) throw_write_error(error_);
    if (j.buffer >= 0) busy_[j.buffer] = true;
    jobs_.push_back(j);
  }
  wake_writer_.notify_one();
}

void atomic_file::flush() {
  if (size_ == 0) return;
  enqueue({buffer(), size_, current_});
  size_ = 0;
  current_ ^= 1;
  if (!writer_.joinable()) return;
  std::unique_lock<std::mutex> lock(mutex_);
  wake_caller_.wait(lock, [&] { return !busy_[current_] || error_ != 0; });
  if (error_) throw_write_error(error_);
}

void atomic_file::drain() {
  if (writer_.joinable()) {
    std::unique_lock<std::mutex> lock(mutex_);
    wake_caller_.wait(lock, [&] { return jobs_.empty(); });
  }
  if (error_) throw_write_error(error_);
}

void atomic_file::write(const void* data, std::size_t bytes) {
  if (bytes == 0) return;  // an empty mesh's buffers may be null
  if (bytes >= kBuffer) {
    // Too large to gather: written from the caller's memory, which must outlive the write.
    flush();
    write_kept(data, bytes);
    drain();
    return;
  }
  if (size_ + bytes > kBuffer) flush();
  std::memcpy(buffer() + size_, data, bytes);
  size_ += bytes;
}

void atomic_file::write_kept(const void* data, std::size_t bytes) {
  if (bytes == 0) return;
  flush();
  enqueue({static_cast<const char*>(data), bytes, -1});
}

void atomic_file::commit() {
  flush();
  drain();
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) throw_write_error(errno);
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0)
    throw error("fleet: cannot rename onto '" + path_ + "': " + std::strerror(errno));
  committed_ = true;
}

}  // namespace fleet::io::detail
