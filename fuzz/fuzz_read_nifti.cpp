// Fuzz target for reading NIfTI (src/io/read_nifti.cpp: Fleet's header check, then
// vtkNIFTIImageReader): the input is the file, written as input.nii.gz when it starts with the gzip
// magic (1f 8b), else as input.nii, so that one corpus covers both paths; read by
// fleet::io::read_volume() under the checks of read_harness.h.
#include <cstddef>
#include <cstdint>

#include "read_harness.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const bool gz = size >= 2 && data[0] == 0x1f && data[1] == 0x8b;
  return fleet::fuzz::fuzz_file(data, size, gz ? "input.nii.gz" : "input.nii");
}
