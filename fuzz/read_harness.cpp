#include "read_harness.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>

#include "fleet/volume.h"
#include "io/volume_reader.h"

namespace fleet::fuzz {

namespace {
/// The folder, removed with everything in it when the process exits normally (libFuzzer's
/// -runs and -max_total_time end that way; a crash leaves it for a look).
struct scratch_folder {
  std::filesystem::path path;
  ~scratch_folder() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};
}  // namespace

const std::filesystem::path& scratch() {
  static const scratch_folder dir = [] {
    // A seeded run (scripts/fuzz.sh with FLEET_FUZZ_SEED) names the folder itself: the path
    // reaches the readers' string comparisons, which libFuzzer turns into mutations, so a
    // random name would make the same seed try different inputs on different machines.
    if (const char* fixed = std::getenv("FLEET_FUZZ_SCRATCH"); fixed && *fixed) {
      std::error_code ec;
      std::filesystem::remove_all(fixed, ec);
      if (!std::filesystem::create_directories(fixed, ec) || ec) std::abort();
      return scratch_folder{std::filesystem::path(fixed)};
    }
    char tmpl[] = "/tmp/fleet-fuzz-XXXXXX";
    const char* d = ::mkdtemp(tmpl);
    if (!d) std::abort();
    return scratch_folder{std::filesystem::path(d)};
  }();
  return dir.path;
}

void write_file(const std::filesystem::path& path, std::string_view bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

two_parts split_input(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return {};
  const std::size_t n =
      std::min<std::size_t>(size - 2, std::size_t(data[0]) | (std::size_t(data[1]) << 8));
  const char* p = reinterpret_cast<const char*>(data) + 2;
  return {std::string_view(p, n), std::string_view(p + n, size - 2 - n)};
}

int read_and_check(const std::string& path) {
  fleet::io::volume v;
  try {
    // Read under a memory limit: a valid 15 KB sparse .vdb, or a compressed stream, can claim
    // gigabytes, which would take seconds to fill and say nothing new; refused at once, they
    // drive the limit's checks instead.
    fleet::io::read_options options;
    options.memory_limit = kReadMemoryLimit;
    v = fleet::io::read_volume(path, options);
  } catch (const fleet::error&) {
    return 0;  // a clear refusal: the expected outcome for most inputs
  }
  // A volume the reader returns must be one the core accepts: a refusal here escapes (uncaught,
  // a finding), as the test suite's HostileDoors would fail on it.
  v.view.validate();
  // Touch every value: a view that promises more samples than the reader allocated is a bug
  // that AddressSanitizer reports here.
  (void)fleet::io::value_range(v.view);
  return 0;
}

int fuzz_file(const std::uint8_t* data, std::size_t size, const std::string& file_name) {
  const std::filesystem::path file = scratch() / file_name;
  write_file(file, std::string_view(reinterpret_cast<const char*>(data), size));
  return read_and_check(file.string());
}

}  // namespace fleet::fuzz
