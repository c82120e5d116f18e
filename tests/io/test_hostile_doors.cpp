// Every hostile file the reader fuzz targets keep (fuzz/regressions/<target>: the findings; and
// fuzz/corpus/<target>: the seeds and what campaigns kept) through the library's doors:
// read_volume() gives a volume whose every sample reads, or a fleet::error, never a crash; and a
// volume it gives, made into a vtkImageData, goes through vtkFleetFlyingEdges3D, which contours
// it or fails the request, never crashes. (The command line gets the same files: tests/hostile.)
#include <gtest/gtest.h>

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "fleet/vtk/vtkFleetFlyingEdges3D.h"
#include "io/volume_reader.h"
#include "io_test_files.h"
#include "support/vtk_image.h"

namespace {

namespace fs = std::filesystem;

/// A copy of @p v's samples (all components) as a vtkImageData placed as @p v is.
vtkSmartPointer<vtkImageData> to_image(const fleet::volume_view& v) {
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetExtent(int(v.extent_begin[0]), int(v.extent_begin[0] + v.dims[0] - 1),
                 int(v.extent_begin[1]), int(v.extent_begin[1] + v.dims[1] - 1),
                 int(v.extent_begin[2]), int(v.extent_begin[2] + v.dims[2] - 1));
  img->SetSpacing(v.spacing.data());
  img->SetOrigin(v.origin.data());
  img->SetDirectionMatrix(v.direction.data());
  vtkSmartPointer<vtkDataArray> a;
  a.TakeReference(vtkDataArray::CreateDataArray(fleet::test::vtk_type(v.type)));
  a->SetName("hostile");
  a->SetNumberOfComponents(v.components);
  a->SetNumberOfTuples(v.sample_count());
  const auto inc = v.effective_increments();
  const std::size_t size = fleet::scalar_type_size(v.type), tuple = size * std::size_t(v.components);
  auto* out = static_cast<unsigned char*>(a->GetVoidPointer(0));
  const auto* in = static_cast<const unsigned char*>(v.data);
  for (std::int64_t k = 0, n = 0; k < v.dims[2]; ++k)
    for (std::int64_t j = 0; j < v.dims[1]; ++j)
      for (std::int64_t i = 0; i < v.dims[0]; ++i, ++n)
        std::memcpy(out + std::size_t(n) * tuple,
                    in + std::size_t(i * inc[0] + j * inc[1] + k * inc[2]) * size, tuple);
  img->GetPointData()->SetScalars(a);
  return img;
}

/// The fuzz targets' read limit (fuzz/read_harness.h, 256 MiB). Under ThreadSanitizer, 32 MiB:
/// OpenVDB's dense copy is template code compiled into Fleet's reader, so TSan instruments it,
/// and the corpus's sparse grids with dense boxes near 256 MiB made its .vdb case take over an
/// hour there; the release and ASan builds read every input under the full limit.
#if defined(__SANITIZE_THREAD__)
constexpr std::uint64_t kDoorReadLimit = std::uint64_t(32) << 20;
#else
constexpr std::uint64_t kDoorReadLimit = std::uint64_t(256) << 20;
#endif

struct door_counts {
  int files = 0, refused = 0, read = 0;
};

/// Every file of @p target's corpus and regressions, as a file named @p name, through the doors.
door_counts run_doors(const std::string& target, const std::string& name) {
  door_counts c;
  const fs::path d = fleet::test::fresh_dir("hostile", target);
  for (const char* kind : {"corpus", "regressions"}) {
    const fs::path dir = fs::path(FLEET_FUZZ_DIR) / kind / target;
    if (!fs::is_directory(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir)) {
      if (!e.is_regular_file()) continue;
      const std::string bytes = fleet::test::file_bytes(e.path());
      // NIfTI inputs that start with the gzip magic are .nii.gz (as fuzz_read_nifti names them).
      const bool gz = bytes.size() > 2 && bytes[0] == '\x1f' && bytes[1] == '\x8b';
      const fs::path f = d / (gz ? name + ".gz" : name);
      fs::copy_file(e.path(), f, fs::copy_options::overwrite_existing);
      ++c.files;
      SCOPED_TRACE(e.path().string());
      fleet::io::volume v;
      try {
        // Under the fuzz targets' limit, as a service reading files it did not write would:
        // the valid sparse .vdb files whose dense boxes take gigabytes are refused.
        fleet::io::read_options o;
        o.memory_limit = kDoorReadLimit;
        v = fleet::io::read_volume(f.string(), o);
      } catch (const fleet::error& err) {
        EXPECT_EQ(std::string(err.what()).rfind("fleet: ", 0), 0u) << err.what();
        ++c.refused;
        continue;
      }
      ++c.read;
      EXPECT_NO_THROW(v.view.validate());
      const auto range = fleet::io::value_range(v.view);
      const double iso = std::isfinite(range[0]) ? 0.5 * (range[0] + range[1]) : 0.0;
      vtkNew<vtkFleetFlyingEdges3D> fe;
      fe->SetInputData(to_image(v.view));
      fe->SetValue(0, iso);
      fe->Update();  // contours, or reports an error and fails the request
      EXPECT_NE(fe->GetOutput(), nullptr);
    }
  }
  fs::remove_all(d);
  return c;
}

class HostileDoors : public ::testing::TestWithParam<std::pair<const char*, const char*>> {};

TEST_P(HostileDoors, ReaderAndVtkFilterRefuseOrContourEveryFuzzInput) {
  vtkObject::GlobalWarningDisplayOff();  // the filter's refusals are expected here
  const auto [target, name] = GetParam();
  const door_counts c = run_doors(target, name);
  vtkObject::GlobalWarningDisplayOn();
  EXPECT_GT(c.files, 0) << target;
  RecordProperty("files", c.files);
  RecordProperty("refused", c.refused);
}

INSTANTIATE_TEST_SUITE_P(
    SingleFileReaders, HostileDoors,
    ::testing::Values(std::pair{"fuzz_read_mha", "input.mha"},
                      std::pair{"fuzz_read_nrrd", "input.nrrd"},
                      std::pair{"fuzz_read_vti", "input.vti"},
                      std::pair{"fuzz_read_vtk", "input.vtk"},
                      std::pair{"fuzz_read_nifti", "input.nii"},
                      std::pair{"fuzz_read_vdb", "input.vdb"}),
    [](const auto& p) { return std::string(p.param.first).substr(10); });

}  // namespace
