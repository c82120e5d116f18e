// Fuzz target for reading raw samples with their JSON sidecar (src/io/read_raw.cpp: the sidecar on
// nlohmann-json, Fleet's layout and size checks): the input is two bytes of sidecar length
// (little-endian), the sidecar, then the samples (split_input()), written as input.raw.json and
// input.raw and read by fleet::io::read_volume() under the checks of read_harness.h.
#include <cstddef>
#include <cstdint>

#include "read_harness.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto [sidecar, samples] = fleet::fuzz::split_input(data, size);
  const auto file = fleet::fuzz::scratch() / "input.raw";
  fleet::fuzz::write_file(file.string() + ".json", sidecar);
  fleet::fuzz::write_file(file, samples);
  return fleet::fuzz::read_and_check(file.string());
}
