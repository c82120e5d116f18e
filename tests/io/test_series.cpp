// Series of volumes (src/io/series.h): every format read back against what wrote it — VTK's own
// writers (vtkXMLImageDataWriter for .pvd and pattern steps, vtkNIFTIImageWriter for a 4D NIfTI,
// compared with vtkNIFTIImageReader reading every time point as a component) and hand-written raw
// files — and every bad series refused with an error that names the step.
#include <gtest/gtest.h>

#include <sys/mman.h>
#include <unistd.h>

#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNIFTIImageReader.h>
#include <vtkNIFTIImageWriter.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkShortArray.h>
#include <vtkXMLImageDataWriter.h>

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/series.h"

namespace {

namespace fs = std::filesystem;

/// Step t's value at sample n: distinct for every step and sample.
float sample_value(int t, std::int64_t n) { return float(std::sin(0.01 * double(n) + t) * 100 + t); }

class Series : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("fleet_series_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& n) const { return (dir_ / n).string(); }

  /// A .vti of step t written by VTK's writer: dims d, spacing 0.5,1,2, origin 1,2,3.
  void write_vti(const std::string& file, int t, std::array<int, 3> d = {6, 5, 4}) {
    vtkNew<vtkImageData> img;
    img->SetDimensions(d.data());
    img->SetSpacing(0.5, 1, 2);
    img->SetOrigin(1, 2, 3);
    vtkNew<vtkFloatArray> a;
    a->SetName("f");
    a->SetNumberOfTuples(vtkIdType(d[0]) * d[1] * d[2]);
    for (vtkIdType n = 0; n < a->GetNumberOfTuples(); ++n) a->SetValue(n, sample_value(t, n));
    img->GetPointData()->SetScalars(a);
    vtkNew<vtkXMLImageDataWriter> w;
    w->SetInputData(img);
    w->SetFileName(file.c_str());
    ASSERT_EQ(w->Write(), 1);
  }
  void write_text(const std::string& file, const std::string& text) {
    std::ofstream(file, std::ios::binary) << text;
  }
  std::string pvd(const std::vector<std::pair<double, std::string>>& sets) {
    std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n"
                    "<!-- a comment -->\n  <Collection>\n";
    for (const auto& [t, f] : sets)
      s += "    <DataSet timestep=\"" + std::to_string(t) + "\" group=\"\" part=\"0\" file=\"" + f +
           "\"/>\n";
    return s + "  </Collection>\n</VTKFile>\n";
  }
  /// The step's samples equal what wrote step t.
  void expect_step(const fleet::io::volume& v, int t) {
    ASSERT_EQ(v.view.type, fleet::scalar_type::float32);
    const float* f = static_cast<const float*>(v.view.data);
    for (std::int64_t n = 0; n < v.view.sample_count(); ++n)
      ASSERT_EQ(f[n], sample_value(t, n)) << "step " << t << " sample " << n;
  }
  /// read_step_into of step t equals what wrote step t (float32 series).
  void expect_step_into(const fleet::io::series& s, int t) {
    std::vector<float> got(std::size_t(s.layout.sample_count()), -1.0f);
    fleet::io::read_step_into(s, t, got.data(), got.size() * sizeof(float));
    for (std::size_t n = 0; n < got.size(); ++n)
      ASSERT_EQ(got[n], sample_value(t, std::int64_t(n))) << "step " << t << " sample " << n;
  }
  /// read_step_into of @p step into a buffer of @p samples floats throws, saying @p text.
  void expect_into_error(const fleet::io::series& s, int step, std::int64_t samples,
                         const std::string& text) {
    std::vector<float> buf(static_cast<std::size_t>(samples));
    try {
      fleet::io::read_step_into(s, step, buf.data(), buf.size() * sizeof(float));
      ADD_FAILURE() << "step " << step << " was read into " << samples << " samples";
    } catch (const fleet::error& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  }
  void expect_error(const std::string& p, const std::vector<std::string>& texts, int step = -1) {
    try {
      const auto s = fleet::io::open_series(p);
      for (std::int64_t t = 0; t < s.steps(); ++t) (void)fleet::io::read_step(s, t);
      FAIL() << "no error for " << p;
    } catch (const fleet::error& e) {
      for (const auto& t : texts) EXPECT_NE(std::string(e.what()).find(t), std::string::npos) << e.what();
      if (step >= 0) {
        EXPECT_NE(std::string(e.what()).find("step " + std::to_string(step)), std::string::npos)
            << e.what();
      }
    }
  }
  fs::path dir_;
};

TEST_F(Series, PvdReadsEveryStepInTimestepOrder) {
  for (int t = 0; t < 4; ++t) write_vti(path("s_" + std::to_string(t) + ".vti"), t);
  // Listed out of order: ParaView plays a collection by timestep.
  write_text(path("s.pvd"), pvd({{0.5, "s_1.vti"}, {0.0, "s_0.vti"}, {1.5, "s_3.vti"}, {1.0, "s_2.vti"}}));
  ASSERT_TRUE(fleet::io::is_series_path(path("s.pvd")));
  const auto s = fleet::io::open_series(path("s.pvd"));
  ASSERT_EQ(s.steps(), 4);
  EXPECT_TRUE(s.times_from_file);
  EXPECT_EQ(s.layout.dims, (std::array<std::int64_t, 3>{6, 5, 4}));
  EXPECT_EQ(s.layout.spacing, (std::array<double, 3>{0.5, 1, 2}));
  EXPECT_EQ(s.layout.origin, (std::array<double, 3>{1, 2, 3}));
  for (int t = 0; t < 4; ++t) {
    EXPECT_DOUBLE_EQ(s.times[std::size_t(t)], 0.5 * t);
    expect_step(fleet::io::read_step(s, t), t);
    expect_step_into(s, t);  // a file a step: read, then copied into the caller's buffer
  }
}

TEST_F(Series, PrintfPatternAndGlobInNaturalOrder) {
  for (int t = 0; t < 12; ++t) {
    char n[32];
    std::snprintf(n, sizeof n, "ct_%03d.vti", t);
    write_vti(path(n), t);
    write_vti(path("step_" + std::to_string(t) + ".vti"), t);
  }
  for (const std::string& p : {path("ct_%03d.vti"), path("step_*.vti")}) {
    ASSERT_TRUE(fleet::io::is_series_path(p)) << p;
    const auto s = fleet::io::open_series(p);
    ASSERT_EQ(s.steps(), 12) << p;
    EXPECT_FALSE(s.times_from_file);
    // step_10 after step_9, not after step_1.
    for (int t = 0; t < 12; ++t) expect_step(fleet::io::read_step(s, t), t);
  }
  EXPECT_TRUE(fleet::io::detail::natural_less("a_2.vti", "a_10.vti"));
  EXPECT_FALSE(fleet::io::detail::natural_less("a_10.vti", "a_2.vti"));
  EXPECT_TRUE(fleet::io::detail::natural_less("a_01", "a_001"));
  EXPECT_TRUE(fleet::io::detail::natural_less("a", "a_1"));
}

TEST_F(Series, PatternWithAMissingNumberNamesTheStep) {
  for (int t : {0, 1, 2, 4}) {
    char n[32];
    std::snprintf(n, sizeof n, "ct_%03d.vti", t);
    write_vti(path(n), t);
  }
  expect_error(path("ct_%03d.vti"), {"ct_003.vti", "missing"}, 3);
  expect_error(path("none_*.vti"), {"no file matches"});
}

TEST_F(Series, StepsThatDifferAreRefusedByName) {
  write_vti(path("a_0.vti"), 0);
  write_vti(path("a_1.vti"), 1);
  write_vti(path("a_2.vti"), 2, {6, 5, 3});
  expect_error(path("a_*.vti"), {"dims 6x5x3", "the first step has 6x5x4", "a_2.vti"}, 2);
  // A missing file of a collection, named before any step is read.
  write_text(path("m.pvd"), pvd({{0, "a_0.vti"}, {1, "gone.vti"}}));
  expect_error(path("m.pvd"), {"gone.vti", "does not exist"}, 1);
  // A step cut short.
  write_vti(path("b_0.vti"), 0);
  write_vti(path("b_1.vti"), 1);
  fs::resize_file(path("b_1.vti"), fs::file_size(path("b_1.vti")) / 2);
  expect_error(path("b_*.vti"), {"b_1.vti"}, 1);
}

TEST_F(Series, PvdGrammarIsStrict) {
  write_vti(path("x_0.vti"), 0);
  const std::string good = pvd({{0, "x_0.vti"}});
  struct bad_case {
    std::string text, expect;
  };
  const std::vector<bad_case> cases = {
      {"<?xml version=\"1.0\"?><!DOCTYPE x [<!ENTITY a \"b\">]>" + good.substr(22), "DOCTYPE"},
      {"<VTKFile type=\"PolyData\"><Collection/></VTKFile>", "not of type \"Collection\""},
      {"<VTKFile type=\"Collection\"><Collection><DataSet timestep=\"0\"/></Collection></VTKFile>",
       "without a file"},
      {"<VTKFile type=\"Collection\"><Collection><DataSet file=\"x_0.vti\" file=\"y\"/></Collection></VTKFile>",
       "given twice"},
      {"<VTKFile type=\"Collection\"><Collection><DataSet file=\"x_0&foo;.vti\"/></Collection></VTKFile>",
       "&foo;"},
      {"<VTKFile type=\"Collection\"><Collection><Block/></Collection></VTKFile>", "<Block>"},
      {"<VTKFile type=\"Collection\"><Collection>text<DataSet file=\"x_0.vti\"/></Collection></VTKFile>",
       "text outside a tag"},
      {"<VTKFile type=\"Collection\"><Collection><DataSet file=\"x_0.vti\" timestep=\"nan\"/></Collection></VTKFile>",
       "not a finite number"},
      {"<VTKFile type=\"Collection\"><Collection><DataSet file=\"x_0.vti\"/>", "ends early"},
      {"<VTKFile type=\"Collection\"><Collection></Collection></VTKFile>", "no <DataSet>"},
      {"<VTKFile type=\"Collection\"><Collection><DataSet file=\"x_0.vti\" part=\"1\"/></Collection></VTKFile>",
       "several parts"},
      {good + "<extra/>", "after the </VTKFile>"},
  };
  for (const auto& c : cases) {
    write_text(path("bad.pvd"), c.text);
    expect_error(path("bad.pvd"), {c.expect});
  }
  // Entities and character references that XML defines are decoded.
  write_text(path("ok.pvd"),
             "<VTKFile type='Collection'><Collection><DataSet file='x&#95;0.vti'/></Collection></VTKFile>");
  EXPECT_EQ(fleet::io::open_series(path("ok.pvd")).steps(), 1);
}

TEST_F(Series, NiftiWithATimeAxisAgainstVtksReader) {
  // vtkNIFTIImageWriter writes the components as time points (SetTimeDimension); its reader with
  // TimeAsVector gives every time point back as a component: the independent reference.
  const int T = 5, nx = 7, ny = 6, nz = 5;
  vtkNew<vtkImageData> img;
  img->SetDimensions(nx, ny, nz);
  img->SetSpacing(0.5, 1.5, 2);
  img->SetOrigin(10, 20, 30);
  vtkNew<vtkShortArray> a;
  a->SetNumberOfComponents(T);
  a->SetNumberOfTuples(nx * ny * nz);
  for (vtkIdType n = 0; n < a->GetNumberOfTuples(); ++n)
    for (int t = 0; t < T; ++t) a->SetComponent(n, t, double((n * 7 + t * 1000) % 30000));
  img->GetPointData()->SetScalars(a);
  for (const std::string& ext : {std::string(".nii"), std::string(".nii.gz")}) {
    const std::string file = path("t4d" + ext);
    vtkNew<vtkNIFTIImageWriter> w;
    w->SetInputData(img);
    w->SetTimeDimension(T);
    w->SetTimeSpacing(0.25);
    w->SetFileName(file.c_str());
    w->Write();
    ASSERT_TRUE(fleet::io::is_series_path(file));
    const auto s = fleet::io::open_series(file);
    ASSERT_EQ(s.steps(), T);
    EXPECT_EQ(s.layout.type, fleet::scalar_type::int16);
    EXPECT_EQ(s.layout.dims, (std::array<std::int64_t, 3>{nx, ny, nz}));
    EXPECT_DOUBLE_EQ(s.times[3], 0.75);
    // The placement is the one read_volume gives the file (VTK's reader, the qform applied).
    const auto whole = fleet::io::read_volume(file);
    EXPECT_EQ(s.layout.origin, whole.view.origin);
    EXPECT_EQ(s.layout.spacing, whole.view.spacing);
    vtkNew<vtkNIFTIImageReader> r;
    r->SetFileName(file.c_str());
    r->TimeAsVectorOn();
    r->Update();
    vtkDataArray* ref = r->GetOutput()->GetPointData()->GetScalars();
    ASSERT_EQ(ref->GetNumberOfComponents(), T);
    // Backwards, then forwards: a .nii.gz stream is restarted for a step behind.
    for (int t : {4, 1, 2, 0, 3}) {
      const auto v = fleet::io::read_step(s, t);
      const auto* p = static_cast<const std::int16_t*>(v.view.data);
      for (vtkIdType n = 0; n < ref->GetNumberOfTuples(); ++n)
        ASSERT_EQ(double(p[n]), ref->GetComponent(n, t)) << ext << " step " << t << " sample " << n;
    }
    // Straight into the caller's buffer (a .nii by reads at the step's offset, a .nii.gz by the
    // stream): the same values, in any order.
    std::vector<std::int16_t> into(std::size_t(nx * ny * nz));
    for (int t : {3, 0, 4, 2, 1}) {
      std::fill(into.begin(), into.end(), std::int16_t(-1));
      fleet::io::read_step_into(s, t, into.data(), into.size() * 2);
      for (vtkIdType n = 0; n < ref->GetNumberOfTuples(); ++n)
        ASSERT_EQ(double(into[std::size_t(n)]), ref->GetComponent(n, t))
            << ext << " step " << t << " sample " << n << " (read_step_into)";
    }
    EXPECT_THROW(fleet::io::read_step_into(s, 0, into.data(), into.size()), fleet::error);
    EXPECT_THROW(fleet::io::read_step_into(s, T, into.data(), into.size() * 2), fleet::error);
  }
}

TEST_F(Series, NiftiCutShortNamesTheStep) {
  vtkNew<vtkImageData> img;
  img->SetDimensions(8, 8, 8);
  vtkNew<vtkFloatArray> a;
  a->SetNumberOfComponents(4);
  a->SetNumberOfTuples(512);
  a->Fill(1.0);
  img->GetPointData()->SetScalars(a);
  vtkNew<vtkNIFTIImageWriter> w;
  w->SetInputData(img);
  w->SetTimeDimension(4);
  w->SetFileName(path("cut.nii").c_str());
  w->Write();
  fs::resize_file(path("cut.nii"), 352 + 512 * 4 * 2 + 100);  // two steps and a bit
  expect_error(path("cut.nii"), {"truncated", "step 2 is the first cut short"});
}

TEST_F(Series, RawWithASidecarThatNamesTheSteps) {
  const int T = 3;
  const std::int64_t n = 4 * 3 * 2;
  {
    std::ofstream f(path("r.raw"), std::ios::binary);
    for (int t = 0; t < T; ++t)
      for (std::int64_t i = 0; i < n; ++i) {
        const float v = sample_value(t, i);
        f.write(reinterpret_cast<const char*>(&v), 4);
      }
  }
  write_text(path("r.raw.json"),
             R"({"dims": [4, 3, 2], "type": "float32", "spacing": [1, 2, 3], "steps": 3, "times": [0, 0.1, 0.3]})");
  ASSERT_TRUE(fleet::io::is_series_path(path("r.raw")));
  const auto s = fleet::io::open_series(path("r.raw"));
  ASSERT_EQ(s.steps(), T);
  EXPECT_DOUBLE_EQ(s.times[2], 0.3);
  for (int t : {2, 0, 1}) expect_step(fleet::io::read_step(s, t), t);
  for (int t : {1, 2, 0}) expect_step_into(s, t);
  expect_into_error(s, 0, n - 1, "the buffer 92");  // one sample short
  // The file cut short after opening: the step that cannot be read is named.
  fs::resize_file(path("r.raw"), std::uintmax_t(n * 4 * 2 + 8));
  expect_into_error(s, 2, n, "step 2");
  // Opened again one step short: refused, naming the first step cut short.
  expect_error(path("r.raw"), {"truncated: step 2 is the first cut short"});
  write_text(path("r.raw.json"), R"({"dims": [4, 3, 2], "type": "float32", "steps": -1})");
  expect_error(path("r.raw"), {"'steps' must be an integer"});
  // Without "steps" it is one volume, not a series.
  write_text(path("r.raw.json"), R"({"dims": [4, 3, 2], "type": "float32"})");
  EXPECT_FALSE(fleet::io::is_series_path(path("r.raw")));
}

TEST_F(Series, BigEndianRawIntoTheCallersBufferIsSwapped) {
  const std::int64_t n = 5 * 4 * 3;
  {
    std::ofstream f(path("b.raw"), std::ios::binary);
    for (int t = 0; t < 2; ++t)
      for (std::int64_t i = 0; i < n; ++i) {
        const float v = sample_value(t, i);
        unsigned char b[4];
        std::memcpy(b, &v, 4);
        const unsigned char big[4] = {b[3], b[2], b[1], b[0]};
        f.write(reinterpret_cast<const char*>(big), 4);
      }
  }
  write_text(path("b.raw.json"),
             R"({"dims": [5, 4, 3], "type": "float32", "byte_order": "big", "steps": 2})");
  const auto s = fleet::io::open_series(path("b.raw"));
  ASSERT_EQ(s.steps(), 2);
  for (int t : {1, 0}) {
    expect_step(fleet::io::read_step(s, t), t);
    expect_step_into(s, t);
  }
}

#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__) && defined(__GLIBC__)
// The sanitizers bring their own allocators, which mallopt does not steer.
TEST(SeriesMemory, AFreedStepsPagesServeTheNextStep) {
  // What a series player does a step at a time: a step's samples allocated, written, freed,
  // and the next step's allocated. Under glibc's defaults a block this large is a fresh mmap
  // each time, none of its pages in memory; kept warm, the next step's are all resident.
  fleet::io::keep_step_memory_warm();
  const std::size_t bytes = std::size_t(64) << 20;
  auto* first = static_cast<unsigned char*>(std::malloc(bytes));
  ASSERT_NE(first, nullptr);
  volatile unsigned char* touch = first;  // a store the compiler keeps before the free
  for (std::size_t i = 0; i < bytes; i += 4096) touch[i] = 1;
  std::free(first);
  auto* next = static_cast<unsigned char*>(std::malloc(bytes));
  ASSERT_NE(next, nullptr);
  const std::uintptr_t page = std::uintptr_t(::sysconf(_SC_PAGESIZE));
  const std::uintptr_t lo = (reinterpret_cast<std::uintptr_t>(next) + page - 1) / page * page;
  const std::uintptr_t hi = (reinterpret_cast<std::uintptr_t>(next) + bytes) / page * page;
  std::vector<unsigned char> in((hi - lo) / page);
  ASSERT_EQ(::mincore(reinterpret_cast<void*>(lo), hi - lo, in.data()), 0);
  std::size_t resident = 0;
  for (unsigned char r : in) resident += r & 1u;
  EXPECT_EQ(resident, in.size());
  std::free(next);
}
#endif

}  // namespace
