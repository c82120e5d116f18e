#include "io/reader_common.h"

#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/memory_limit.h"

namespace fleet::io::detail {

void fail(const std::string& path, const std::string& what) {
  throw error("fleet: cannot read '" + path + "': " + what);
}

std::string file_head(const std::string& path, std::size_t n) {
  std::ifstream f(path, std::ios::binary);
  std::string s(n, '\0');
  f.read(s.data(), std::streamsize(n));
  s.resize(std::size_t(f.gcount()));
  return s;
}

void check_samples_fit(const std::string& path, std::uint64_t data_start, std::uint64_t bytes) {
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(path, ec);
  if (size < data_start + bytes)
    fail(path, "truncated: the samples need " + std::to_string(bytes) +
                   " bytes after the header, the file has " +
                   std::to_string(size > data_start ? size - data_start : 0));
}

void check_single_array(const std::string& path, const read_options& opt,
                        const std::string& name) {
  if (!opt.array.empty() && opt.array != name)
    fail(path, "no point array named '" + opt.array + "' (the file has: " + name + ")");
}

std::uint64_t array_bytes(const volume& v) noexcept {
  return std::uint64_t(v.view.sample_count()) * std::uint64_t(v.view.components) *
         scalar_type_size(v.view.type);
}

void check_placement(const std::string& path, const volume& v) {
  try {
    v.view.validate();
  } catch (const error& e) {
    std::string why = e.what();
    if (why.rfind("fleet: ", 0) == 0) why.erase(0, 7);  // fail() names Fleet and the file
    fail(path, why);
  }
}

void check_claimed_bytes(const std::string& path, const std::string& prefix, std::uint64_t bytes,
                         const std::string& what, std::uint64_t limit) {
  try {
    fleet::detail::check_memory(
        bytes, limit, what,
        limit != 0 ? "read_options::memory_limit, fleet --max-input-size" : nullptr);
  } catch (const error& e) {
    fail(path, prefix + std::string(e.what()).substr(std::strlen("fleet: ")));
  }
}

void check_read_bytes(const std::string& path, const read_options& opt, const volume& v) {
  if (opt.memory_limit != 0)
    check_claimed_bytes(path, "", v.size_bytes, "its samples", opt.memory_limit);
}

volume crop(const std::string& path, volume v, const std::array<std::int64_t, 3>& whole_begin,
            const std::array<std::int64_t, 3>& b, const std::array<std::int64_t, 3>& e) {
  const auto inc = v.view.effective_increments();
  std::int64_t shift = 0;
  for (int a = 0; a < 3; ++a) {
    const std::int64_t lo = whole_begin[a] + b[a] - v.view.extent_begin[a];
    if (lo < 0 || lo + (e[a] - b[a]) > v.view.dims[a])
      fail(path, "the reader returned samples that do not cover the requested box");
    shift += lo * inc[a];
    v.view.dims[a] = e[a] - b[a];
    v.view.extent_begin[a] += lo;
  }
  v.view.increments = inc;
  v.view.data = static_cast<const std::byte*>(v.view.data) +
                shift * std::int64_t(scalar_type_size(v.view.type));
  return v;
}

}  // namespace fleet::io::detail
