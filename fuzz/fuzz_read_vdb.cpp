// Fuzz target for reading an OpenVDB file (src/io/read_vdb.cpp: Fleet's stream check,
// io/vdb_check.h, then OpenVDB's io::File and the dense copy): the input is the file, written as
// input.vdb and read by fleet::io::read_volume() under the checks of read_harness.h.
#include <cstddef>
#include <cstdint>

#include "read_harness.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fleet::fuzz::fuzz_file(data, size, "input.vdb");
}
