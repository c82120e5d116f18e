// Fuzz target for reading a legacy VTK file (src/io/read_vtk.cpp: Fleet's FIELD block check,
// vtkDataSetReader on STRUCTURED_POINTS, then Fleet's truncation check): the input is the file,
// written as input.vtk and read by fleet::io::read_volume() under the checks of read_harness.h.
#include <cstddef>
#include <cstdint>

#include "read_harness.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fleet::fuzz::fuzz_file(data, size, "input.vtk");
}
