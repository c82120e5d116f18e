// Fuzz target for reading a MetaImage file (src/io/read_mha.cpp: Fleet's header check,
// vtkMetaImageReader, then Fleet's sample-size check): the input is the file, written as input.mha
// and read by fleet::io::read_volume() under the checks of read_harness.h.
#include <cstddef>
#include <cstdint>

#include "read_harness.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fleet::fuzz::fuzz_file(data, size, "input.mha");
}
