// Fuzz target for reading a NRRD file (src/io/read_nrrd.cpp: Fleet's own header parser,
// nrrd_header.cpp, and sample reading, sample_data.cpp): the input is the file, written as
// input.nrrd and read by fleet::io::read_volume() under the checks of read_harness.h.
#include <cstddef>
#include <cstdint>

#include "read_harness.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fleet::fuzz::fuzz_file(data, size, "input.nrrd");
}
