// The fleet command, run as a user runs it: `fleet contour` against vtkFlyingEdges3D on the same
// file (read by VTK's own reader), every output format, the flags, and every bad input: its
// message, a non-zero exit, and no output file left behind. And `fleet info`.
#include <gtest/gtest.h>

#include "cli_fixture.h"

#include <sys/wait.h>
#include <unistd.h>

#include <vtkDoubleArray.h>
#include <vtkExtractVOI.h>
#include <vtkCellArray.h>
#include <vtkFlyingEdges2D.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkImageExtractComponents.h>
#include <vtkMassProperties.h>
#include <vtkNew.h>
#include <vtkPLYReader.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLImageDataWriter.h>
#include <vtkXMLPolyDataReader.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>

#include "fleet/data_gen.h"
#include "io/volume_writer.h"

namespace {

namespace fs = std::filesystem;

using result = fleet::test::cli_result;
using fleet::test::slurp;

class CliContour : public fleet::test::cli_fixture {
protected:

  /// The input: a float tangle, not cubic, with spacing and origin.
  std::string make_input(const std::string& name = "in.vti") {
    fleet::data_gen::field_params p;
    p.kind = fleet::data_gen::field_kind::tangle;
    p.dims = {24, 20, 18};
    p.spacing = {0.5, 0.6, 0.7};
    p.origin = {1.0, -2.0, 3.0};
    const auto vol = fleet::data_gen::make_field(p);
    fleet::io::write_volume(path(name), vol.view());
    return path(name);
  }

  /// Only @p keep (and nothing with a temporary name) is in the test folder.
  void expect_only(std::initializer_list<std::string> keep) {
    for (const auto& e : fs::directory_iterator(dir_)) {
      const std::string n = e.path().filename().string();
      bool ok = false;
      for (const auto& k : keep) ok = ok || n == k;
      EXPECT_TRUE(ok) << "unexpected file " << n;
    }
  }

};

/// vtkFlyingEdges3D on @p image at @p values (component @p comp).
vtkSmartPointer<vtkPolyData> vtk_contour(vtkAlgorithmOutput* image, std::initializer_list<double> values,
                                         int comp = 0) {
  vtkNew<vtkFlyingEdges3D> fe;
  fe->SetInputConnection(image);
  int n = 0;
  for (double v : values) fe->SetValue(n++, v);
  fe->SetArrayComponent(comp);
  fe->ComputeNormalsOff();
  fe->Update();
  return fe->GetOutput();
}

void expect_same_surface(vtkPolyData* ours, vtkPolyData* ref) {
  ASSERT_EQ(ours->GetNumberOfPolys(), ref->GetNumberOfPolys());
  ASSERT_EQ(ours->GetNumberOfPoints(), ref->GetNumberOfPoints());
  ASSERT_GT(ref->GetNumberOfPolys(), 0);
  double a[6], b[6];
  ours->GetBounds(a);
  ref->GetBounds(b);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(a[i], b[i], 1e-5);
  vtkNew<vtkMassProperties> ma, mb;
  ma->SetInputData(ours);
  mb->SetInputData(ref);
  ma->Update();
  mb->Update();
  EXPECT_NEAR(ma->GetSurfaceArea(), mb->GetSurfaceArea(), 1e-5 * mb->GetSurfaceArea());
}

vtkSmartPointer<vtkPolyData> read_ply(const std::string& f) {
  vtkNew<vtkPLYReader> r;
  r->SetFileName(f.c_str());
  r->Update();
  return r->GetOutput();
}

TEST_F(CliContour, MatchesVtkFlyingEdges3DOnTheSameFile) {
  const std::string in = make_input();
  const result r = run("contour " + in + " -v 0 -o " + path("out.ply"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("triangles"), std::string::npos) << r.out;
  EXPECT_EQ(r.err, "");  // no progress bar when stderr is not a terminal
  vtkNew<vtkXMLImageDataReader> reader;
  reader->SetFileName(in.c_str());
  expect_same_surface(read_ply(path("out.ply")), vtk_contour(reader->GetOutputPort(), {0.0}));
  // Several values: both surfaces.
  ASSERT_EQ(run("contour " + in + " -v 0 -v 5 --value 20 -o " + path("three.ply")).status, 0);
  expect_same_surface(read_ply(path("three.ply")), vtk_contour(reader->GetOutputPort(), {0.0, 5.0, 20.0}));
}

TEST_F(CliContour, SampleRateMatchesVtkExtractVoi) {
  const std::string in = make_input();
  ASSERT_EQ(run("contour " + in + " -v 2 --sample-rate 3 -o " + path("low.ply")).status, 0);
  vtkNew<vtkXMLImageDataReader> reader;
  reader->SetFileName(in.c_str());
  vtkNew<vtkExtractVOI> voi;
  voi->SetInputConnection(reader->GetOutputPort());
  voi->SetSampleRate(3, 3, 3);
  expect_same_surface(read_ply(path("low.ply")), vtk_contour(voi->GetOutputPort(), {2.0}));
}

TEST_F(CliContour, ComponentArrayAndEveryOutputFormat) {
  // Two arrays, the second with two components.
  vtkNew<vtkImageData> img;
  img->SetDimensions(16, 14, 12);
  img->SetSpacing(0.5, 1, 1.5);
  vtkNew<vtkDoubleArray> a, b;
  a->SetName("a");
  b->SetName("b");
  b->SetNumberOfComponents(2);
  a->SetNumberOfValues(16 * 14 * 12);
  b->SetNumberOfTuples(16 * 14 * 12);
  for (int k = 0, n = 0; k < 12; ++k)
    for (int j = 0; j < 14; ++j)
      for (int i = 0; i < 16; ++i, ++n) {
        a->SetValue(n, i + j + k);
        b->SetComponent(n, 0, i * j);
        b->SetComponent(n, 1, std::hypot(i - 7.5, j - 6.5, k - 5.5));
      }
  img->GetPointData()->AddArray(a);
  img->GetPointData()->AddArray(b);
  vtkNew<vtkXMLImageDataWriter> w;
  w->SetFileName(path("two.vti").c_str());
  w->SetInputData(img);
  ASSERT_EQ(w->Write(), 1);
  const result r = run("contour " + path("two.vti") + " --array b --component 1 -v 4 --normals --scalars --gradients -o " +
                       path("c.vtp"));
  ASSERT_EQ(r.status, 0) << r.err;
  vtkNew<vtkXMLPolyDataReader> pr;
  pr->SetFileName(path("c.vtp").c_str());
  pr->Update();
  EXPECT_NE(pr->GetOutput()->GetPointData()->GetArray("Normals"), nullptr);
  EXPECT_NE(pr->GetOutput()->GetPointData()->GetArray("Gradients"), nullptr);
  EXPECT_NE(pr->GetOutput()->GetPointData()->GetArray("b"), nullptr);
  vtkNew<vtkXMLImageDataReader> reader;
  reader->SetFileName(path("two.vti").c_str());
  reader->Update();
  reader->GetOutput()->GetPointData()->SetActiveScalars("b");
  // The reference contours the component on its own: VTK 9.1's vtkFlyingEdges3D does not honour
  // ArrayComponent (see docs/vtk.md), so the component is extracted first.
  vtkNew<vtkImageExtractComponents> comp;
  comp->SetInputData(reader->GetOutput());
  comp->SetComponents(1);
  vtkNew<vtkFlyingEdges3D> fe;
  fe->SetInputConnection(comp->GetOutputPort());
  fe->SetValue(0, 4);
  fe->Update();
  expect_same_surface(pr->GetOutput(), fe->GetOutput());
  for (const char* ext : {"ply", "stl", "obj", "vtk", "gltf"}) {
    const result f = run("contour " + path("two.vti") + " --array b --component 1 -v 4 --normals -o " + path(std::string("c.") + ext));
    EXPECT_EQ(f.status, 0) << ext << ": " << f.err;
    EXPECT_GT(fs::file_size(path(std::string("c.") + ext)), 100u) << ext;
  }
  // --format overrides the extension.
  ASSERT_EQ(run("contour " + path("two.vti") + " -v 4 --array b --component 1 --format ply -o " + path("c.dat")).status, 0);
  EXPECT_EQ(read_ply(path("c.dat"))->GetNumberOfPolys(), fe->GetOutput()->GetNumberOfPolys());
  // Component out of range: an error, no file.
  const result bad = run("contour " + path("two.vti") + " --array b --component 2 -v 4 -o " + path("bad.ply"));
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("out of range"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(path("bad.ply")));
}

TEST_F(CliContour, RawWithOptionsAndMessages) {
  const std::string in = make_input("in.raw");  // and in.raw.json
  fs::rename(path("in.raw.json"), path("layout.json"));
  const result noLayout = run("contour " + in + " -v 0 -o " + path("o.ply"));
  EXPECT_EQ(noLayout.status, 1);
  EXPECT_NE(noLayout.err.find("--dims"), std::string::npos) << noLayout.err;
  const result r = run("contour " + in + " --dims 24,20,18 --type float32 --spacing 0.5,0.6,0.7 -v 0 --verbose -o " + path("o.ply"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("classify"), std::string::npos) << r.err;  // per-phase timings
  EXPECT_NE(r.err.find("write"), std::string::npos) << r.err;
  // Out of range: a warning, an empty mesh, success.
  const result w = run("contour " + in + " --dims 24,20,18 --type float32 -v 1e6 --quiet -o " + path("e.ply"));
  EXPECT_EQ(w.status, 0) << w.err;
  EXPECT_NE(w.err.find("outside the data range"), std::string::npos) << w.err;
  EXPECT_EQ(w.out, "");  // --quiet
  EXPECT_EQ(read_ply(path("e.ply"))->GetNumberOfPolys(), 0);
}

TEST_F(CliContour, ProgressBarOnlyOnATerminal) {
  const std::string in = make_input();
  // script(1) gives the command a terminal.
  const std::string cmd = "script -qec \"" + std::string(FLEET_CLI_PATH) + " contour " + in + " -v 0 -o " +
                          path("t.ply") + "\" /dev/null > " + path("tty.txt") + " 2>&1";
  if (std::system("script -qec true /dev/null >/dev/null 2>&1") != 0) GTEST_SKIP() << "no script(1)";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string tty = slurp(path("tty.txt"));
  EXPECT_NE(tty.find("contouring ["), std::string::npos) << tty;
  EXPECT_NE(tty.find("100%"), std::string::npos) << tty;
  const std::string quiet = "script -qec \"" + std::string(FLEET_CLI_PATH) + " contour " + in +
                            " -v 0 --quiet -o " + path("q.ply") + "\" /dev/null > " + path("q.txt") + " 2>&1";
  ASSERT_EQ(std::system(quiet.c_str()), 0);
  EXPECT_EQ(slurp(path("q.txt")).find("contouring ["), std::string::npos);
}

TEST_F(CliContour, BadInputsFailClearlyAndLeaveNoOutput) {
  const std::string in = make_input();
  struct bad_case {
    std::string args;
    int status;
    std::string words;
  };
  std::ofstream(path("garbage.vti")) << "not xml at all";
  std::ofstream(path("garbage.nii")) << "not a header";
  std::ofstream(path("in.xyz")) << "?";
  fs::copy_file(in, path("cut.vti"));
  fs::resize_file(path("cut.vti"), fs::file_size(in) * 2 / 3);
  {
    // One sample thick along two axes: no cells. A 2D image: contour lines, which STL cannot hold.
    fleet::data_gen::field_params p;
    p.kind = fleet::data_gen::field_kind::sphere;
    p.dims = {16, 1, 1};
    fleet::io::write_volume(path("line.vti"), fleet::data_gen::make_field(p).view());
    p.dims = {16, 16, 1};
    fleet::io::write_volume(path("flat.vti"), fleet::data_gen::make_field(p).view());
    // A string array only: unsupported type.
    vtkNew<vtkImageData> img;
    img->SetDimensions(3, 3, 3);
    vtkNew<vtkStringArray> s;
    s->SetName("names");
    s->SetNumberOfValues(27);
    img->GetPointData()->AddArray(s);
    vtkNew<vtkXMLImageDataWriter> w;
    w->SetFileName(path("strings.vti").c_str());
    w->SetInputData(img);
    w->Write();
  }
  const std::string out = path("out.ply");
  const bad_case cases[] = {
      {path("missing.vti") + " -v 0 -o " + out, 1, "does not exist"},
      {in + " -v 0 -o " + path("out.xyz"), 2, "cannot tell the mesh format"},
      {in + " -v 0 --format fbx -o " + out, 2, "unknown mesh format"},
      {path("in.xyz") + " -v 0 -o " + out, 1, "cannot tell the format"},
      {path("garbage.vti") + " -v 0 -o " + out, 1, "cannot read"},
      {path("garbage.nii") + " -v 0 -o " + out, 1, "cannot read"},
      {path("cut.vti") + " -v 0 -o " + out, 1, "cannot read"},
      {path("strings.vti") + " -v 0 -o " + out, 1, "no point data array"},
      {in + " --array nope -v 0 -o " + out, 1, "no point array named 'nope'"},
      {in + " -v 0 -o " + path("no/such/dir/out.ply"), 1, "does not exist"},
      {path("line.vti") + " -v 3 -o " + out, 1, "nothing to contour"},
      {path("flat.vti") + " -v 3 -o " + path("out.stl"), 1, "STL holds triangles only"},
      {in + " -v 0 --sample-rate 30 -o " + out, 1, "fewer than 2 samples"},
      {in + " -o " + out, 2, "no iso value"},
      {in + " -v abc -o " + out, 2, "needs a finite number"},
      {in + " -v 0", 2, "no output file"},
      {in + " -v 0 --backend nosuch -o " + out, 2, "nosuch"},
      {in + " -v 0 --bogus -o " + out, 2, "--bogus"},
  };
  for (const auto& c : cases) {
    const result r = run("contour " + c.args);
    EXPECT_EQ(r.status, c.status) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.words), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.args;
    EXPECT_FALSE(fs::exists(path("out.stl"))) << c.args;
  }
  expect_only({"in.vti", "garbage.vti", "garbage.nii", "in.xyz", "cut.vti", "line.vti", "flat.vti",
               "strings.vti"});
}

TEST_F(CliContour, ImagesGiveTheContourLinesOfVtkFlyingEdges2D) {
  // An XY image (where vtkFlyingEdges2D 9.1 places points right) through fleet contour into
  // .vtp, read back with VTK's reader: the same segments as vtkFlyingEdges2D on the same file.
  fleet::data_gen::field_params p;
  p.kind = fleet::data_gen::field_kind::gyroid;
  p.dims = {70, 50, 1};
  p.spacing = {0.5, 0.25, 1.0};
  p.periods = 3;
  const std::string in = path("image.vti");
  fleet::io::write_volume(in, fleet::data_gen::make_field(p).view());
  const std::string out = path("lines.vtp");
  const result r = run("contour " + in + " -v 0.2 -v -0.4 -o " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("line segments"), std::string::npos) << r.out;
  vtkNew<vtkXMLPolyDataReader> lines;
  lines->SetFileName(out.c_str());
  lines->Update();
  vtkNew<vtkXMLImageDataReader> image;
  image->SetFileName(in.c_str());
  vtkNew<vtkFlyingEdges2D> vtk;
  vtk->SetInputConnection(image->GetOutputPort());
  vtk->SetValue(0, 0.2);
  vtk->SetValue(1, -0.4);
  vtk->Update();
  vtkPolyData* ours = lines->GetOutput();
  vtkPolyData* ref = vtk->GetOutput();
  ASSERT_GT(ref->GetNumberOfLines(), 100);
  EXPECT_EQ(ours->GetNumberOfLines(), ref->GetNumberOfLines());
  EXPECT_EQ(ours->GetNumberOfPoints(), ref->GetNumberOfPoints());
  EXPECT_EQ(ours->GetNumberOfPolys(), 0);
  // Segments as unordered pairs of points, rounded: the same multiset.
  auto segments = [](vtkPolyData* pd) {
    std::multiset<std::array<long long, 6>> set;
    vtkCellArray* ca = pd->GetLines();
    vtkIdType n;
    const vtkIdType* ids;
    for (ca->InitTraversal(); ca->GetNextCell(n, ids);) {
      double a[3], b[3];
      pd->GetPoint(ids[0], a);
      pd->GetPoint(ids[1], b);
      std::array<long long, 3> pa, pb;
      for (int c = 0; c < 3; ++c) {
        pa[c] = std::llround(a[c] * 1e4);
        pb[c] = std::llround(b[c] * 1e4);
      }
      if (pb < pa) std::swap(pa, pb);
      set.insert({pa[0], pa[1], pa[2], pb[0], pb[1], pb[2]});
    }
    return set;
  };
  EXPECT_TRUE(segments(ours) == segments(ref));
  // .obj and .ply hold the lines too.
  for (const char* ext : {"obj", "ply", "gltf", "vtk"}) {
    const std::string o = path(std::string("lines.") + ext);
    const result w = run("contour " + in + " -v 0.2 -o " + o);
    EXPECT_EQ(w.status, 0) << ext << ": " << w.err;
    EXPECT_TRUE(fs::exists(o)) << ext;
  }
  std::ifstream obj(path("lines.obj"));
  std::string text((std::istreambuf_iterator<char>(obj)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\nl "), std::string::npos);
  EXPECT_EQ(text.find("\nf "), std::string::npos);
}

TEST_F(CliContour, InfoDescribesTheVolume) {
  const std::string in = make_input();
  const result r = run("info " + in);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("dims:        24 x 20 x 18"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("spacing:     0.5 0.6 0.7"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("origin:      1 -2 3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("type:        float32"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("components:  1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("memory:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("iso values:"), std::string::npos) << r.out;
  // The range against VTK's own.
  vtkNew<vtkXMLImageDataReader> reader;
  reader->SetFileName(in.c_str());
  reader->Update();
  double range[2];
  reader->GetOutput()->GetPointData()->GetScalars()->GetRange(range);
  char want[128];
  std::snprintf(want, sizeof want, "range:       [%.9g, %.9g]", range[0], range[1]);
  EXPECT_NE(r.out.find(want), std::string::npos) << r.out << "\nwant " << want;
  const result missing = run("info " + path("nope.vti"));
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("does not exist"), std::string::npos);
}

}  // namespace
