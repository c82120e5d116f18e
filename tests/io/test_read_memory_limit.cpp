// read_options::memory_limit through every reader: a file reads under a limit of exactly its
// samples' bytes (dims x components x the type's size, from the volume it was written from) and
// is refused, naming the limit, one byte under it; files whose headers claim far more than they
// hold are refused by the claim, before a library allocates it.
#include <gtest/gtest.h>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkShortArray.h>
#include <vtkStructuredPointsWriter.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "fleet/data_gen.h"
#include "io/volume_reader.h"
#include "io/volume_writer.h"
#include "io_test_files.h"
#include "support/dicom_slice.h"

namespace {

namespace fs = std::filesystem;
using fleet::io::read_options;
using fleet::io::read_volume;

fleet::data_gen::volume make() {
  fleet::data_gen::field_params p;
  p.kind = fleet::data_gen::field_kind::gyroid;
  p.dims = {13, 11, 9};
  p.type = fleet::scalar_type::int16;
  return fleet::data_gen::make_field(p);
}

/// The message of the fleet::error that reading @p f under @p limit bytes throws ("" if none).
std::string refusal(const fs::path& f, std::uint64_t limit) {
  read_options o;
  o.memory_limit = limit;
  try {
    read_volume(f.string(), o);
  } catch (const fleet::error& e) {
    return e.what();
  }
  return "";
}

/// @p f holds @p ref's samples as @p type: it reads under exactly their bytes, not one fewer.
void expect_limit_holds(const fs::path& f, const fleet::data_gen::volume& ref,
                        fleet::scalar_type type) {
  const std::uint64_t bytes = std::uint64_t(ref.view().sample_count()) * scalar_type_size(type);
  read_options o;
  o.memory_limit = bytes;
  const fleet::io::volume v = read_volume(f.string(), o);
  EXPECT_EQ(v.size_bytes, bytes) << f;
  EXPECT_EQ(v.view.type, type) << f;
  const std::string e = refusal(f, bytes - 1);
  EXPECT_NE(e.find("read_options::memory_limit"), std::string::npos) << f << ": " << e;
  EXPECT_NE(e.find(f.string()), std::string::npos) << f << ": " << e;
}

TEST(ReadMemoryLimit, EveryFormatReadsUnderItsSamplesBytesAndNotOneFewer) {
  const fs::path d = fleet::test::fresh_dir("memory_limit", "formats");
  const auto ref = make();
  const fleet::volume_view v = ref.view();
  for (const char* name : {"a.vti", "a.mha", "a.nii", "a.nii.gz", "a.raw"}) {
    fleet::io::write_volume((d / name).string(), v);
    expect_limit_holds(d / name, ref, fleet::scalar_type::int16);
  }
  fleet::io::write_volume((d / "a.vdb").string(), v);  // a float grid
  expect_limit_holds(d / "a.vdb", ref, fleet::scalar_type::float32);
  {
    std::ofstream o(d / "a.nrrd", std::ios::binary);
    o << "NRRD0004\ntype: short\ndimension: 3\nsizes: 13 11 9\nencoding: raw\nendian: little\n\n";
    o.write(static_cast<const char*>(v.data), std::streamsize(v.sample_count() * 2));
  }
  expect_limit_holds(d / "a.nrrd", ref, fleet::scalar_type::int16);
  {
    vtkNew<vtkImageData> img;
    img->SetDimensions(13, 11, 9);
    vtkNew<vtkShortArray> a;
    a->SetName("density");
    a->SetNumberOfTuples(v.sample_count());
    std::memcpy(a->GetPointer(0), v.data, std::size_t(v.sample_count()) * 2);
    img->GetPointData()->SetScalars(a);
    vtkNew<vtkStructuredPointsWriter> w;
    w->SetFileName((d / "a.vtk").c_str());
    w->SetInputData(img);
    w->SetFileTypeToBinary();
    ASSERT_EQ(w->Write(), 1);
  }
  expect_limit_holds(d / "a.vtk", ref, fleet::scalar_type::int16);
  const fs::path dicom = d / "dicom";
  fs::create_directories(dicom);
  for (int k = 0; k < 9; ++k) {
    std::ofstream f(dicom / ("slice" + std::to_string(100 + k) + ".dcm"), std::ios::binary);
    f << fleet::test::dicom_slice(v, k);
  }
  expect_limit_holds(dicom, ref, fleet::scalar_type::int16);
  fs::remove_all(d);
}

TEST(ReadMemoryLimit, AHeaderClaimingMoreIsRefusedByItsClaim) {
  const fs::path d = fleet::test::fresh_dir("memory_limit", "claims");
  const auto ref = make();
  // A NIfTI-1 header claiming 2000^3 int16 samples (16 GB), the file holding 2.5 KB: refused by
  // the header's claim (not as a truncated file, nor by VTK's allocation).
  fleet::io::write_volume((d / "a.nii").string(), ref.view());
  std::string nii = fleet::test::file_bytes(d / "a.nii");
  ASSERT_GT(nii.size(), 348u);
  for (int a = 1; a <= 3; ++a) {
    const std::int16_t n = 2000;
    std::memcpy(nii.data() + 40 + 2 * a, &n, 2);
  }
  std::ofstream(d / "big.nii", std::ios::binary) << nii;
  const std::string e = refusal(d / "big.nii", std::uint64_t(1) << 30);
  EXPECT_NE(e.find("the image its header describes"), std::string::npos) << e;
  EXPECT_NE(e.find("read_options::memory_limit"), std::string::npos) << e;
  // A .vti whose extent claims 1000^3 float32 points: refused by the claim before VTK's reader
  // allocates the array.
  {
    std::ofstream o(d / "big.vti");
    o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"0.1\">\n"
         "<ImageData WholeExtent=\"0 999 0 999 0 999\" Origin=\"0 0 0\" Spacing=\"1 1 1\">\n"
         "<Piece Extent=\"0 999 0 999 0 999\"><PointData Scalars=\"s\">\n"
         "<DataArray type=\"Float32\" Name=\"s\" format=\"ascii\">0 1 2</DataArray>\n"
         "</PointData><CellData></CellData></Piece></ImageData></VTKFile>\n";
  }
  const std::string v = refusal(d / "big.vti", std::uint64_t(1) << 30);
  EXPECT_NE(v.find("its arrays"), std::string::npos) << v;
  EXPECT_NE(v.find("read_options::memory_limit"), std::string::npos) << v;
  fs::remove_all(d);
}

TEST(ReadMemoryLimit, ASparseGridWhoseDenseBoxIsLargerIsRefusedBeforeTheCopy) {
  // A valid 15 KB .vdb of the 2026-12-24 fuzz campaign whose active tiles span 195 M voxels
  // (780 MB dense): under a 256 MiB limit it is refused by the dense copy's size.
  const fs::path f = fs::path(FLEET_FUZZ_DIR) / "regressions" / "fuzz_read_vdb" /
                     "vdb-15kb-file-describing-a-780mb-dense-box";
  ASSERT_TRUE(fs::exists(f)) << f;
  const fs::path d = fleet::test::fresh_dir("memory_limit", "vdb");
  fs::copy_file(f, d / "sparse.vdb");
  const std::string e = refusal(d / "sparse.vdb", std::uint64_t(256) << 20);
  EXPECT_NE(e.find("the dense copy of grid"), std::string::npos) << e;
  EXPECT_NE(e.find("read_options::memory_limit"), std::string::npos) << e;
  fs::remove_all(d);
}

}  // namespace
