#include "io/raw_samples.h"

#include <fcntl.h>
#include <zlib.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <memory>

#include "fleet/mesh.h"
#include "fleet/smp.h"
#include "io/reader_common.h"

namespace fleet::io::detail {

namespace {

/// Reads of a whole volume at least this large go in pieces of kPieceBytes on every thread.
constexpr std::size_t kSplitBytes = std::size_t(16) << 20, kPieceBytes = std::size_t(4) << 20;

/// pread until @p n bytes from @p off are in @p out; false on an error or the file's end.
bool pread_all(int fd, std::byte* out, std::size_t n, std::uint64_t off) noexcept {
  while (n > 0) {
    const ssize_t got = ::pread(fd, out, n, static_cast<off_t>(off));
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return false;
    out += got;
    off += std::uint64_t(got);
    n -= std::size_t(got);
  }
  return true;
}

/// Reads box [b, e) of @p src's samples into @p out (d[0] * d[1] * d[2] values, x fastest) and
/// swaps them to this machine's byte order. @throw fleet::error naming @p path.
void read_box_into(const std::string& path, const raw_source& src,
                   const std::array<std::int64_t, 3>& b, const std::array<std::int64_t, 3>& e,
                   std::byte* out) {
  const volume_view& v = src.view;
  const std::size_t tsize = scalar_type_size(v.type);
  const std::array<std::int64_t, 3> d{e[0] - b[0], e[1] - b[1], e[2] - b[2]};
  const std::size_t bytes = std::size_t(d[0] * d[1] * d[2]) * tsize;
  // Unbuffered reads: a buffered stream would read a whole buffer around every short run.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail(path, std::strerror(errno));
  const bool full_x = d[0] == v.dims[0], full_xy = full_x && d[1] == v.dims[1];
  const std::int64_t run = full_xy ? d[0] * d[1] * d[2] : full_x ? d[0] * d[1] : d[0];
  bool ok = true;
  if (full_xy && bytes >= kSplitBytes) {
    // One run: read in pieces on the SMP backend's threads, so that the page cache's copy and
    // the fresh pages it fills are spread over the cores.
    const std::uint64_t start =
        src.offset + std::uint64_t(b[0] + v.dims[0] * (b[1] + v.dims[1] * b[2])) * tsize;
    const std::int64_t pieces = std::int64_t((bytes + kPieceBytes - 1) / kPieceBytes);
    std::atomic<bool> all{true};
    smp::parallel_for(0, pieces, 1, [&](std::int64_t p0, std::int64_t p1) {
      for (std::int64_t p = p0; p < p1; ++p) {
        const std::size_t first = std::size_t(p) * kPieceBytes;
        if (!pread_all(fd, out + first, std::min(kPieceBytes, bytes - first), start + first))
          all.store(false, std::memory_order_relaxed);
      }
    });
    ok = all.load();
  } else {
    std::size_t at = 0;
    for (std::int64_t k = b[2]; ok && k < e[2]; k += full_xy ? d[2] : 1)
      for (std::int64_t j = b[1]; ok && j < e[1]; j += full_x ? d[1] : 1) {
        const std::uint64_t off =
            src.offset + std::uint64_t(b[0] + v.dims[0] * (j + v.dims[1] * k)) * tsize;
        const std::size_t n = std::size_t(run) * tsize;
        ok = pread_all(fd, out + at, n, off);
        at += n;
      }
  }
  ::close(fd);
  if (!ok) fail(path, "reading failed");
  if (src.big_endian) swap_bytes(out, bytes, tsize);
}

/// The view of @p data (@p src.view's samples, box [b, b + dims)) as a volume that owns it.
volume volume_of(const raw_source& src, std::shared_ptr<fleet::buffer<std::byte>> data,
                 const std::array<std::int64_t, 3>& b, const std::array<std::int64_t, 3>& dims) {
  volume_view v = src.view;
  v.data = data->data();
  v.dims = dims;
  v.increments = {0, 0, 0};
  for (int a = 0; a < 3; ++a) v.extent_begin[a] += b[a];
  v.validate();
  volume out;
  out.view = v;
  out.format = input_format::raw;
  out.owner = data;
  out.size_bytes = data->size();
  return out;
}

}  // namespace

volume read_samples_box(const std::string& path, const raw_source& src,
                        const std::array<std::int64_t, 3>& b,
                        const std::array<std::int64_t, 3>& e) {
  const std::array<std::int64_t, 3> d{e[0] - b[0], e[1] - b[1], e[2] - b[2]};
  const std::size_t bytes = std::size_t(d[0] * d[1] * d[2]) * scalar_type_size(src.view.type);
  // fleet::buffer: no zero fill of memory the reads overwrite at once.
  auto data = std::make_shared<fleet::buffer<std::byte>>();
  data->resize(bytes);
  read_box_into(path, src, b, e, data->data());
  return volume_of(src, std::move(data), b, d);
}

volume read_gzip_samples(const std::string& path, const raw_source& src) {
  const auto& d = src.view.dims;
  const std::size_t tsize = scalar_type_size(src.view.type);
  const std::uint64_t bytes = std::uint64_t(d[0] * d[1] * d[2]) * tsize;
  auto data = std::make_shared<fleet::buffer<std::byte>>();
  data->resize(std::size_t(bytes));
  gzFile g = gzopen(path.c_str(), "rb");
  if (!g) fail(path, std::strerror(errno));
  gzbuffer(g, 1 << 20);
  std::int64_t got = -1;
  if (gzseek(g, z_off_t(src.offset), SEEK_SET) == z_off_t(src.offset))
    got = gzip_read(g, data->data(), bytes);
  else if (gzseek(g, 0, SEEK_CUR) >= 0)
    got = 0;  // the stream ends before the samples start
  gzclose(g);
  if (got < 0) fail(path, "corrupt gzip stream");
  if (std::uint64_t(got) < bytes)
    fail(path, "truncated: the stream ends " + std::to_string(bytes - std::uint64_t(got)) +
                   " bytes before the samples do");
  if (src.big_endian) swap_bytes(data->data(), std::size_t(bytes), tsize);
  return volume_of(src, std::move(data), {0, 0, 0}, d);
}

std::int64_t gzip_read(void* g, std::byte* out, std::uint64_t bytes) noexcept {
  std::uint64_t at = 0;
  while (at < bytes) {
    const unsigned n = unsigned(std::min<std::uint64_t>(bytes - at, 1u << 30));
    const int got = gzread(static_cast<gzFile>(g), out + at, n);
    if (got < 0) return -1;
    if (got == 0) break;
    at += std::uint64_t(got);
  }
  return std::int64_t(at);
}

void swap_bytes(std::byte* p, std::size_t bytes, std::size_t size) noexcept {
  if (size > 1)
    for (std::size_t n = 0; n + size <= bytes; n += size) std::reverse(p + n, p + n + size);
}

void read_samples_into(const std::string& path, const raw_source& src, void* out,
                       std::size_t bytes) {
  const std::size_t need = std::size_t(src.view.dims[0] * src.view.dims[1] * src.view.dims[2]) *
                           scalar_type_size(src.view.type);
  if (bytes != need)
    fail(path, "the samples are " + std::to_string(need) + " bytes, the buffer " +
                   std::to_string(bytes));
  read_box_into(path, src, {0, 0, 0}, src.view.dims, static_cast<std::byte*>(out));
}

}  // namespace fleet::io::detail
