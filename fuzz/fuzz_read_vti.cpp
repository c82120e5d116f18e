// Fuzz target for reading VTK XML image data (src/io/read_vti.cpp: Fleet's compression-header
// check, vtkXMLImageDataReader, then Fleet's check that the file is complete): the input is the
// file, written as input.vti and read by fleet::io::read_volume() under the checks of
// read_harness.h.
#include <cstddef>
#include <cstdint>

#include "read_harness.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fleet::fuzz::fuzz_file(data, size, "input.vti");
}
