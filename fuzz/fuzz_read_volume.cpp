// Fuzz target for the volume readers (src/io/volume_reader.h): the first input byte picks a
// format (.vti, legacy .vtk, .mha, .nrrd, .nii, raw with its JSON sidecar), the rest is
// the file (for raw: two bytes of sidecar length, the sidecar, then the samples). The file goes to
// a private temporary folder and read_volume() must either return a volume whose view is valid
// and whose samples can all be read, or throw fleet::error; anything else (a crash, another
// exception, a hang) is a finding.
//
// .vdb is left out: OpenVDB 10's reader loops for minutes on a file with one bit flipped
// (fuzz/known/openvdb-hang-*.vdbfuzz, found by this target); until Fleet validates a .vdb stream
// before OpenVDB reads it, fuzzing it only rediscovers that.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "fleet/volume.h"
#include "io/volume_reader.h"

namespace {

const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    char tmpl[] = "/tmp/fleet-fuzz-read-XXXXXX";
    const char* d = ::mkdtemp(tmpl);
    if (!d) std::abort();
    return std::filesystem::path(d);
  }();
  return dir;
}

void put(const std::filesystem::path& p, const std::uint8_t* data, std::size_t n) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(n));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* kExt[] = {".vti", ".vtk", ".mha", ".nrrd", ".nii", ".raw"};
  const int f = data[0] % 6;
  const std::filesystem::path file = scratch() / (std::string("input") + kExt[f]);
  std::filesystem::remove(file);
  std::filesystem::remove(file.string() + ".json");
  if (f == 5) {  // raw: a sidecar, then the samples
    if (size < 3) return 0;
    const std::size_t json = std::min<std::size_t>(size - 3, std::size_t(data[1]) | (std::size_t(data[2]) << 8));
    put(file.string() + ".json", data + 3, json);
    put(file, data + 3 + json, size - 3 - json);
  } else {
    put(file, data + 1, size - 1);
  }
  try {
    const fleet::io::volume v = fleet::io::read_volume(file.string());
    v.view.validate();  // a volume the reader returns must be one the core accepts
    // Touch every value: a view that promises more samples than the reader allocated is a bug.
    const auto range = fleet::io::value_range(v.view);
    (void)range;
  } catch (const fleet::error&) {
    // a clear refusal is the expected outcome for most inputs
  }
  return 0;
}
