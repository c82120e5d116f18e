// Volume files written by fleet::io::write_volume, read back with VTK's own readers (and
// OpenVDB's): the same samples, dimensions and placement. And failures leave no file behind.
#include <gtest/gtest.h>

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkMetaImageReader.h>
#include <vtkNIFTIImageReader.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkXMLImageDataReader.h>

#include <nlohmann/json.hpp>
#include <openvdb/openvdb.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fleet/data_gen.h"
#include "io_test_files.h"
#include "io/volume_writer.h"

namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) { return fleet::test::fresh_dir("io", name); }

fleet::data_gen::volume make(fleet::scalar_type t) {
  fleet::data_gen::field_params p;
  p.kind = fleet::data_gen::field_kind::wavelet;
  p.dims = {13, 11, 9};
  p.type = t;
  p.spacing = {0.5, 1.5, 2.0};
  p.origin = {1.0, -2.0, 3.5};
  return fleet::data_gen::make_field(p);
}

template <class Reader>
void expect_vtk_round_trip(const fleet::data_gen::volume& vol, const fs::path& file,
                           bool placement) {
  vtkNew<Reader> r;
  r->SetFileName(file.c_str());
  r->Update();
  vtkImageData* img = r->GetOutput();
  int dims[3];
  img->GetDimensions(dims);
  const fleet::volume_view v = vol.view();
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(dims[a], v.dims[a]) << file;
    EXPECT_DOUBLE_EQ(img->GetSpacing()[a], v.spacing[a]) << file;
  }
  if (placement) {
    int ext[6];
    img->GetExtent(ext);
    for (int a = 0; a < 3; ++a) {
      // World position of the first sample: origin + spacing * extent start.
      EXPECT_NEAR(img->GetOrigin()[a] + img->GetSpacing()[a] * ext[2 * a],
                  v.origin[a] + v.spacing[a] * double(v.extent_begin[a]), 1e-9) << file;
    }
  }
  vtkDataArray* s = img->GetPointData()->GetScalars();
  ASSERT_NE(s, nullptr) << file;
  ASSERT_EQ(s->GetNumberOfTuples(), v.sample_count()) << file;
  std::int64_t n = 0;
  for (std::int64_t k = 0; k < v.dims[2]; ++k)
    for (std::int64_t j = 0; j < v.dims[1]; ++j)
      for (std::int64_t i = 0; i < v.dims[0]; ++i, ++n)
        ASSERT_EQ(s->GetComponent(n, 0), vol.value(i, j, k)) << file << " sample " << n;
}

TEST(VolumeWriter, VtiNiftiAndMetaImageReadBackThroughVtk) {
  const fs::path d = fresh_dir("vtk");
  for (fleet::scalar_type t : {fleet::scalar_type::float32, fleet::scalar_type::int16,
                               fleet::scalar_type::uint8}) {
    const auto vol = make(t);
    const std::string tag = fleet::scalar_type_name(t);
    fleet::io::write_volume((d / (tag + ".vti")).string(), vol.view());
    expect_vtk_round_trip<vtkXMLImageDataReader>(vol, d / (tag + ".vti"), true);
    fleet::io::write_volume((d / (tag + ".mha")).string(), vol.view());
    expect_vtk_round_trip<vtkMetaImageReader>(vol, d / (tag + ".mha"), true);
    fleet::io::write_volume((d / (tag + ".nii")).string(), vol.view());
    expect_vtk_round_trip<vtkNIFTIImageReader>(vol, d / (tag + ".nii"), false);
    fleet::io::write_volume((d / (tag + ".nii.gz")).string(), vol.view());
    expect_vtk_round_trip<vtkNIFTIImageReader>(vol, d / (tag + ".nii.gz"), false);
  }
  // Only the finished files are there: no temporary names left behind.
  for (const auto& e : fs::directory_iterator(d))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  fs::remove_all(d);
}

TEST(VolumeWriter, RawWithJsonSidecar) {
  const fs::path d = fresh_dir("raw");
  const auto vol = make(fleet::scalar_type::float32);
  const fs::path f = d / "v.raw";
  fleet::io::write_volume(f.string(), vol.view());
  std::ifstream in(f, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_EQ(bytes.size(), vol.size_bytes());
  EXPECT_EQ(0, std::memcmp(bytes.data(), vol.view().data, bytes.size()));
  // The sidecar, read with nlohmann-json: the layout the view has.
  std::ifstream js(d / "v.raw.json");
  const nlohmann::json j = nlohmann::json::parse(js);
  const fleet::volume_view v = vol.view();
  EXPECT_EQ(j.at("dims").get<std::vector<std::int64_t>>(), std::vector<std::int64_t>({13, 11, 9})) << j;
  EXPECT_EQ(j.at("type"), "float32") << j;
  EXPECT_EQ(j.at("byte_order"), "little") << j;
  EXPECT_EQ(j.at("spacing").get<std::vector<double>>(), std::vector<double>({0.5, 1.5, 2.0})) << j;
  EXPECT_EQ(j.at("origin").get<std::vector<double>>(), std::vector<double>(v.origin.begin(), v.origin.end())) << j;
  EXPECT_EQ(j.at("extent_begin").get<std::vector<std::int64_t>>(),
            std::vector<std::int64_t>(v.extent_begin.begin(), v.extent_begin.end())) << j;
  fs::remove_all(d);
}

TEST(VolumeWriter, OpenVdbGridHoldsTheSamplesAndTheTransform) {
#if defined(__SANITIZE_THREAD__)
  // OpenVDB drives TBB algorithms and mutexes that are inlined into this instrumented binary but
  // scheduled by Debian's uninstrumented libtbb and libopenvdb: TSan reports false races and
  // mutex misuse there, none of which involves Fleet's code. The normal and ASan builds run it.
  GTEST_SKIP() << "OpenVDB and oneTBB are not built with ThreadSanitizer";
#endif
  const fs::path d = fresh_dir("vdb");
  const auto vol = make(fleet::scalar_type::float32);
  const fs::path f = d / "v.vdb";
  fleet::io::write_volume(f.string(), vol.view());
  openvdb::initialize();
  openvdb::io::File file(f.string());
  file.open();
  auto base = file.readGrid("density");
  file.close();
  auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
  ASSERT_TRUE(grid);
  auto acc = grid->getConstAccessor();
  const fleet::volume_view v = vol.view();
  for (std::int64_t k = 0; k < v.dims[2]; ++k)
    for (std::int64_t j = 0; j < v.dims[1]; ++j)
      for (std::int64_t i = 0; i < v.dims[0]; ++i)
        ASSERT_EQ(acc.getValue(openvdb::Coord(int(i), int(j), int(k))), float(vol.value(i, j, k)));
  const openvdb::Vec3d w = grid->transform().indexToWorld(openvdb::Vec3d(2, 3, 4));
  for (int a = 0; a < 3; ++a)
    EXPECT_NEAR(w[a], v.origin[a] + v.spacing[a] * (double(v.extent_begin[a]) + 2 + a), 1e-9);
  fs::remove_all(d);
}

TEST(VolumeWriter, FailuresAreClearAndLeaveNoFile) {
  const fs::path d = fresh_dir("bad");
  const auto vol = make(fleet::scalar_type::float32);
  EXPECT_THROW(fleet::io::write_volume((d / "v.xyz").string(), vol.view()), fleet::error);
  EXPECT_THROW(fleet::io::write_volume((d / "missing" / "v.vti").string(), vol.view()), fleet::error);
  fleet::volume_view rotated = vol.view();
  rotated.direction = {0, -1, 0, 1, 0, 0, 0, 0, 1};
  EXPECT_THROW(fleet::io::write_volume((d / "r.vti").string(), rotated), fleet::error);
  EXPECT_TRUE(fs::is_empty(d));
  fs::remove_all(d);
}

}  // namespace
