#include "io/sample_data.h"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <new>
#include <vector>

#include "core/memory_limit.h"
#include "io/header_text.h"
#include "io/reader_common.h"

namespace fleet::io::detail {
namespace {

using fleet::detail::saturating_mul;

std::uint64_t file_size_of(const sample_source& s) {
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(s.data_path, ec);
  if (ec) fail(s.path, "its data file '" + s.data_path + "' cannot be read: " + ec.message());
  return size;
}

void read_raw(const sample_source& s, std::byte* out, std::uint64_t bytes) {
  const std::uint64_t size = file_size_of(s);
  if (size < s.offset || size - s.offset < bytes)
    fail(s.path, "truncated: the samples need " + std::to_string(bytes) + " bytes from byte " +
                     std::to_string(s.offset) + ", the file has " +
                     std::to_string(size > s.offset ? size - s.offset : 0));
  const int fd = ::open(s.data_path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail(s.path, "its data file '" + s.data_path + "': " + std::strerror(errno));
  std::uint64_t at = 0;
  while (at < bytes) {
    const std::size_t want = std::size_t(std::min<std::uint64_t>(bytes - at, 1u << 30));
    const ssize_t got = ::pread(fd, out + at, want, static_cast<off_t>(s.offset + at));
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) break;
    at += std::uint64_t(got);
  }
  ::close(fd);
  if (at != bytes) fail(s.path, "reading its samples failed");
}

/// Stores the text number @p w as value @p n of type T.
template <class T>
bool store_number(std::string_view w, std::byte* out, std::uint64_t n) {
  T v{};
  if constexpr (std::is_floating_point_v<T>) {
    const auto x = to_number(w);
    if (!x) return false;
    v = static_cast<T>(*x);
  } else {
    const auto x = to_integer<T>(w);
    if (!x) return false;
    v = *x;
  }
  std::memcpy(out + n * sizeof(T), &v, sizeof(T));
  return true;
}

void read_text(const sample_source& s, std::byte* out, std::uint64_t count) {
  const std::uint64_t size = file_size_of(s);
  if (size < s.offset) fail(s.path, "truncated: no text samples after the header");
  check_claimed_bytes(s.path, "", size - s.offset, "its text samples", s.memory_limit);
  std::ifstream f(s.data_path, std::ios::binary);
  f.seekg(static_cast<std::streamoff>(s.offset));
  std::string text(std::size_t(size - s.offset), '\0');
  f.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(std::size_t(f.gcount()));
  std::uint64_t n = 0;
  std::size_t i = 0;
  auto space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  while (true) {
    while (i < text.size() && space(text[i])) ++i;
    if (i == text.size()) break;
    std::size_t e = i;
    while (e < text.size() && !space(text[e])) ++e;
    const std::string_view w(text.data() + i, e - i);
    if (n == count)
      fail(s.path, "its text samples hold more than the " + std::to_string(count) +
                       " values of the image");
    bool ok = false;
    switch (s.type) {
      case scalar_type::int8: ok = store_number<std::int8_t>(w, out, n); break;
      case scalar_type::uint8: ok = store_number<std::uint8_t>(w, out, n); break;
      case scalar_type::int16: ok = store_number<std::int16_t>(w, out, n); break;
      case scalar_type::uint16: ok = store_number<std::uint16_t>(w, out, n); break;
      case scalar_type::int32: ok = store_number<std::int32_t>(w, out, n); break;
      case scalar_type::uint32: ok = store_number<std::uint32_t>(w, out, n); break;
      case scalar_type::int64: ok = store_number<std::int64_t>(w, out, n); break;
      case scalar_type::uint64: ok = store_number<std::uint64_t>(w, out, n); break;
      case scalar_type::float32: ok = store_number<float>(w, out, n); break;
      case scalar_type::float64: ok = store_number<double>(w, out, n); break;
    }
    if (!ok)
      fail(s.path, "text sample " + std::to_string(n) + " " + quoted(w) + " is not a " +
                       scalar_type_name(s.type) + " value");
    ++n;
    i = e;
  }
  if (n != count)
    fail(s.path, "truncated: its text samples hold " + std::to_string(n) + " of the " +
                     std::to_string(count) + " values of the image");
}

void read_zlib(const sample_source& s, std::byte* out, std::uint64_t bytes) {
  const std::uint64_t size = file_size_of(s);
  if (size < s.offset) fail(s.path, "truncated: no compressed samples after the header");
  const std::uint64_t stored = s.stored_bytes ? s.stored_bytes : size - s.offset;
  if (size - s.offset < stored)
    fail(s.path, "truncated: the compressed samples need " + std::to_string(stored) +
                     " bytes, the file has " + std::to_string(size - s.offset));
  std::ifstream f(s.data_path, std::ios::binary);
  f.seekg(static_cast<std::streamoff>(s.offset));
  z_stream z{};
  if (inflateInit2(&z, 15 + 32) != Z_OK) fail(s.path, "zlib could not start");  // zlib or gzip
  std::vector<unsigned char> in(1 << 16), scratch(1 << 16);
  std::uint64_t left = stored;
  int rc = Z_OK;
  std::string error;
  // Inflates into [p, p + n) until it is full or the stream ends; returns what is left unfilled.
  auto fill = [&](unsigned char* p, std::uint64_t n) {
    while (n > 0 && rc == Z_OK) {
      if (z.avail_in == 0 && left > 0) {
        const auto want = std::size_t(std::min<std::uint64_t>(left, in.size()));
        f.read(reinterpret_cast<char*>(in.data()), static_cast<std::streamsize>(want));
        if (std::size_t(f.gcount()) != want) {
          rc = Z_ERRNO;
          error = "reading its compressed samples failed";
          break;
        }
        left -= want;
        z.next_in = in.data();
        z.avail_in = static_cast<uInt>(want);
      }
      const auto step = static_cast<uInt>(std::min<std::uint64_t>(n, 1u << 30));
      z.next_out = p;
      z.avail_out = step;
      rc = inflate(&z, Z_NO_FLUSH);
      const std::uint64_t made = step - z.avail_out;
      p += made;
      n -= made;
      if (rc == Z_BUF_ERROR) error = "its compressed samples end before the image does";
      else if (rc != Z_OK && rc != Z_STREAM_END)
        error = std::string("its compressed samples are corrupt (zlib: ") +
                (z.msg ? z.msg : "error") + ")";
    }
    return n;
  };
  for (std::uint64_t skip = s.inflated_skip; skip > 0 && rc == Z_OK;) {
    const std::uint64_t step = std::min<std::uint64_t>(skip, scratch.size());
    skip -= step - fill(scratch.data(), step);
    if (rc == Z_STREAM_END && skip > 0) error = "its compressed samples end before the image does";
  }
  std::uint64_t unfilled = error.empty() ? fill(reinterpret_cast<unsigned char*>(out), bytes) : 1;
  if (error.empty() && unfilled > 0) error = "its compressed samples end before the image does";
  // The stream must end with the image: inflate at most one byte more to see that it does.
  if (error.empty() && rc == Z_OK && fill(scratch.data(), 1) == 0)
    error = "its compressed samples inflate to more than the " + std::to_string(bytes) +
            " bytes of the image";
  if (error.empty() && rc != Z_STREAM_END) error = "its compressed samples do not end";
  inflateEnd(&z);
  if (!error.empty()) fail(s.path, error);
}

}  // namespace

std::uint64_t sample_bytes(const sample_source& s) noexcept {
  std::uint64_t n = scalar_type_size(s.type);
  n = saturating_mul(n, std::uint64_t(std::max(s.components, 1)));
  for (const std::int64_t d : s.dims) n = saturating_mul(n, std::uint64_t(std::max<std::int64_t>(d, 1)));
  return n;
}

std::shared_ptr<fleet::buffer<std::byte>> read_sample_data(const sample_source& s) {
  const std::uint64_t bytes = sample_bytes(s);
  if (bytes > std::numeric_limits<std::size_t>::max() / 2) fail(s.path, "the image is too large");
  auto data = std::make_shared<fleet::buffer<std::byte>>();
  try {
    data->resize(std::size_t(bytes));
  } catch (const std::bad_alloc&) {
    fail(s.path, "not enough memory for the " + std::to_string(bytes) + " bytes of its samples");
  }
  const std::size_t tsize = scalar_type_size(s.type);
  switch (s.encoding) {
    case sample_encoding::raw: read_raw(s, data->data(), bytes); break;
    case sample_encoding::text: read_text(s, data->data(), bytes / tsize); break;
    case sample_encoding::zlib: read_zlib(s, data->data(), bytes); break;
  }
  if (s.big_endian && tsize > 1 && s.encoding != sample_encoding::text)
    for (std::size_t n = 0; n < data->size(); n += tsize)
      std::reverse(data->data() + n, data->data() + n + tsize);
  return data;
}

volume sample_volume(const sample_source& s, std::shared_ptr<fleet::buffer<std::byte>> data,
                     const std::array<double, 3>& spacing, const std::array<double, 3>& origin,
                     input_format format, const std::string& name) {
  volume out;
  out.format = format;
  out.view.data = data->data();
  out.view.type = s.type;
  out.view.components = s.components;
  out.view.dims = s.dims;
  out.view.spacing = spacing;
  out.view.origin = origin;
  try {
    out.view.validate();
  } catch (const error& e) {
    fail(s.path, e.what());
  }
  out.array_name = name;
  out.available_arrays = {name};
  out.size_bytes = data->size();
  out.owner = std::move(data);
  return out;
}

}  // namespace fleet::io::detail
