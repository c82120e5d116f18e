// What every reader fuzz target (fuzz_read_<format>.cpp) shares: the input becomes a file (or a
// folder of files) in a private temporary folder, and fleet::io::read_volume() must either return
// a volume whose view is valid and whose samples can all be read, or throw fleet::error. Anything
// else (a crash, a sanitizer report, another exception, a hang past libFuzzer's -timeout) is a
// finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace fleet::fuzz {

/// This process's scratch folder (/tmp/fleet-fuzz-XXXXXX, or $FLEET_FUZZ_SCRATCH emptied), made on
/// first use.
/// Aborts when it cannot be made (the target cannot run at all then).
const std::filesystem::path& scratch();

/// Writes @p bytes to @p path, replacing what was there.
void write_file(const std::filesystem::path& path, std::string_view bytes);

/// The input split in two at a 2-byte little-endian length prefix: the first part takes that
/// many bytes (at most what follows the prefix), the second the rest. An input shorter than the
/// prefix gives two empty parts.
struct two_parts {
  std::string_view first, second;
};
two_parts split_input(const std::uint8_t* data, std::size_t size);

/// The read_options::memory_limit the targets read with (256 MiB): above any seed's volume.
inline constexpr std::uint64_t kReadMemoryLimit = std::uint64_t(256) << 20;

/// Reads @p path with fleet::io::read_volume() under kReadMemoryLimit and checks the result
/// (see the file comment); a fleet::error is the expected refusal. Other exceptions propagate
/// (a finding). Returns 0.
int read_and_check(const std::string& path);

/// The whole of most targets: writes the input to scratch()/@p file_name and read_and_check()s it.
int fuzz_file(const std::uint8_t* data, std::size_t size, const std::string& file_name);

}  // namespace fleet::fuzz
