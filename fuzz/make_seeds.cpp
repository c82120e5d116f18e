// Writes the seed inputs of the reader fuzz targets that cannot be typed by hand: a two-slice
// DICOM series (fuzz_read_dicom, in its split_input() layout), a Fleet-written .vdb
// (fuzz_read_vdb) and a gzip-compressed NIfTI file (fuzz_read_nifti). The committed seeds in
// fuzz/corpus/ came from this program; run it again after a change of format:
//
//   fuzz_make_seeds fuzz/corpus
//
// Exits 0 when every seed was written, 1 with a message otherwise.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "fleet/data_gen.h"
#include "io/volume_writer.h"
#include "read_harness.h"
#include "support/dicom_slice.h"

namespace {

namespace fs = std::filesystem;

fleet::data_gen::volume small(fleet::data_gen::field_kind kind, fleet::scalar_type type,
                              std::array<std::int64_t, 3> dims) {
  fleet::data_gen::field_params p;
  p.kind = kind;
  p.type = type;
  p.dims = dims;
  p.periods = 1;
  p.spacing = {0.5, 0.75, 1.25};
  return fleet::data_gen::make_field(p);
}

/// The bytes write_volume() puts in a file of name @p name (the extension picks the format).
std::string written(const fleet::volume_view& v, const std::string& name) {
  const fs::path p = fleet::fuzz::scratch() / name;
  fleet::io::write_volume(p.string(), v);
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_make_seeds CORPUS_DIR\n");
    return 1;
  }
  const fs::path out = argv[1];
  try {
    using fleet::data_gen::field_kind;
    const auto ct = small(field_kind::gyroid, fleet::scalar_type::int16, {5, 4, 2});
    const std::string s0 = fleet::test::dicom_slice(ct.view(), 0),
                      s1 = fleet::test::dicom_slice(ct.view(), 1);
    const char len[2] = {char(s0.size() & 0xff), char(s0.size() >> 8)};
    fs::create_directories(out / "fuzz_read_dicom");
    fleet::fuzz::write_file(out / "fuzz_read_dicom" / "seed-two-slices",
                            std::string(len, 2) + s0 + s1);

    const auto sphere = small(field_kind::sphere, fleet::scalar_type::float32, {4, 4, 4});
    fs::create_directories(out / "fuzz_read_vdb");
    fleet::fuzz::write_file(out / "fuzz_read_vdb" / "seed-sphere",
                            written(sphere.view(), "seed.vdb"));

    fs::create_directories(out / "fuzz_read_nifti");
    fleet::fuzz::write_file(out / "fuzz_read_nifti" / "seed-nii-gz",
                            written(ct.view(), "seed.nii.gz"));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_make_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
