// Fuzz target for reading a DICOM series (src/io/read_dicom.cpp: Fleet's checks of every slice,
// then vtkDICOMImageReader on the directory): the input is two files, split as split_input() does
// (two bytes of length of the first, the first, the second), written as the only files of a fresh
// directory (a two-slice series; one file when the second part is empty) and read by
// fleet::io::read_volume() on that directory under the checks of read_harness.h.
#include <cstddef>
#include <cstdint>
#include <filesystem>

#include "read_harness.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto [first, second] = fleet::fuzz::split_input(data, size);
  const auto dir = fleet::fuzz::scratch() / "series";
  std::filesystem::remove_all(dir);  // no slice of an earlier input may join this series
  std::filesystem::create_directory(dir);
  fleet::fuzz::write_file(dir / "slice1.dcm", first);
  if (!second.empty()) fleet::fuzz::write_file(dir / "slice2.dcm", second);
  return fleet::fuzz::read_and_check(dir.string());
}
