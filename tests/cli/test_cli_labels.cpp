// `fleet gen voronoi`, `fleet info --labels` and `fleet contour --labels`, run as a user runs
// them: the label counts against a count of the file's samples, each label's surface against
// vtkDiscreteFlyingEdges3D on the same file (read by VTK's own reader), one file per label, one
// glTF primitive per label, and the errors (a message, a non-zero exit, nothing left behind).
#include <gtest/gtest.h>

#include "cli_fixture.h"

#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDiscreteFlyingEdges2D.h>
#include <vtkDiscreteFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkNIFTIImageReader.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSTLReader.h>
#include <vtkXMLPolyDataReader.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

using result = fleet::test::cli_result;
using fleet::test::slurp;

class CliLabels : public fleet::test::cli_fixture {
protected:
  /// A 40x36x30 Voronoi label map with 25 labels, written by fleet gen as NIfTI.
  std::string label_map() {
    const std::string f = path("seg.nii");
    const result g = run("gen voronoi --dims 40,36,30 --cells 25 --seed 7 --spacing 0.5,1,1.5 -o " + f);
    EXPECT_EQ(g.status, 0) << g.err;
    return f;
  }
  /// The file read by VTK's own reader.
  vtkSmartPointer<vtkImageData> vtk_image(const std::string& f) {
    vtkNew<vtkNIFTIImageReader> r;
    r->SetFileName(f.c_str());
    r->Update();
    return r->GetOutput();
  }
};

/// Voxel count of every value of the image's scalars.
std::map<double, long long> count_values(vtkImageData* img) {
  std::map<double, long long> c;
  vtkDataArray* a = img->GetPointData()->GetScalars();
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i) ++c[a->GetTuple1(i)];
  return c;
}

/// vtkDiscreteFlyingEdges3D's triangle count for one label.
vtkIdType vtk_label_triangles(vtkImageData* img, double label) {
  vtkNew<vtkDiscreteFlyingEdges3D> f;
  f->SetInputData(img);
  f->SetValue(0, label);
  f->Update();
  return f->GetOutput()->GetNumberOfPolys();
}

TEST_F(CliLabels, InfoListsEveryLabelWithItsVoxelCount) {
  const std::string f = label_map();
  const result r = run("info --labels " + f);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto counts = count_values(vtk_image(f));
  EXPECT_NE(r.out.find("labels:      " + std::to_string(counts.size()) + " distinct values"),
            std::string::npos)
      << r.out;
  for (const auto& [label, n] : counts) {
    std::ostringstream line;
    line << "  " << static_cast<long long>(label);
    const std::string key = line.str();
    const auto at = r.out.find("\n" + key + " ");
    ASSERT_NE(at, std::string::npos) << key << "\n" << r.out;
    const std::string rest = r.out.substr(at + 1 + key.size());
    EXPECT_EQ(std::stoll(rest), n) << key;
  }
}

TEST_F(CliLabels, OneFileWithEveryLabelMatchesVtkPerLabel) {
  const std::string f = label_map();
  const std::string out = path("seg.vtp");
  const result r = run("contour " + f + " --labels all -o " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(out.c_str());
  reader->Update();
  vtkPolyData* pd = reader->GetOutput();
  vtkDataArray* scalars = pd->GetPointData()->GetScalars();
  ASSERT_NE(scalars, nullptr);
  // Each triangle's label is its points' scalar; the count per label is VTK's.
  std::map<double, vtkIdType> per_label;
  const vtkIdType n = pd->GetNumberOfCells();
  for (vtkIdType c = 0; c < n; ++c) ++per_label[scalars->GetTuple1(pd->GetCell(c)->GetPointId(0))];
  auto img = vtk_image(f);
  const auto counts = count_values(img);
  EXPECT_EQ(per_label.size(), counts.size() - counts.count(0.0));  // not the background
  for (const auto& [label, voxels] : counts) {
    if (label == 0) continue;
    EXPECT_EQ(per_label[label], vtk_label_triangles(img, label)) << "label " << label;
  }
}

TEST_F(CliLabels, OneFilePerLabelAndOneGltfPrimitivePerLabel) {
  const std::string f = label_map();
  const result r = run("contour " + f + " --labels 3,9,12 -o " + path("organ_{label}.stl"));
  ASSERT_EQ(r.status, 0) << r.err;
  auto img = vtk_image(f);
  for (int label : {3, 9, 12}) {
    const std::string one = path("organ_" + std::to_string(label) + ".stl");
    ASSERT_TRUE(fs::exists(one)) << one;
    vtkNew<vtkSTLReader> stl;
    stl->SetFileName(one.c_str());
    stl->Update();
    EXPECT_EQ(stl->GetOutput()->GetNumberOfPolys(), vtk_label_triangles(img, label));
  }
  EXPECT_FALSE(fs::exists(path("organ_4.stl")));

  const std::string glb = path("seg.gltf");
  ASSERT_EQ(run("contour " + f + " --labels 2:5 -o " + glb).status, 0);
  const auto doc = nlohmann::json::parse(slurp(glb));
  const auto& prims = doc["meshes"][0]["primitives"];
  ASSERT_EQ(prims.size(), 4u);
  for (std::size_t p = 0; p < 4; ++p) {
    const double label = prims[p]["extras"]["label"].get<double>();
    EXPECT_EQ(label, double(2 + p));
    const auto& acc = doc["accessors"][prims[p]["indices"].get<std::size_t>()];
    EXPECT_EQ(acc["count"].get<long long>(), 3 * vtk_label_triangles(img, label));
  }
}

TEST_F(CliLabels, SharedBoundariesWriteEachBoundaryOnceWithItsLabelPair) {
  const std::string f = label_map();
  const std::string out = path("shared.vtp");
  const result r = run("contour " + f + " --labels all --shared-boundaries -o " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(out.c_str());
  reader->Update();
  vtkPolyData* pd = reader->GetOutput();
  vtkDataArray* pairs = pd->GetCellData()->GetArray("BoundaryLabels");
  ASSERT_NE(pairs, nullptr);
  ASSERT_EQ(pairs->GetNumberOfComponents(), 2);
  ASSERT_EQ(pairs->GetNumberOfTuples(), pd->GetNumberOfCells());
  // Every pair is two labels that are neighbours along a grid edge of the file's image.
  auto img = vtk_image(f);
  int dims[3];
  img->GetDimensions(dims);
  vtkDataArray* s = img->GetPointData()->GetScalars();
  std::set<std::pair<double, double>> neighbours;
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i) {
        const vtkIdType id = i + dims[0] * (j + vtkIdType(dims[1]) * k);
        const vtkIdType next[3] = {i + 1 < dims[0] ? id + 1 : -1,
                                   j + 1 < dims[1] ? id + dims[0] : -1,
                                   k + 1 < dims[2] ? id + vtkIdType(dims[0]) * dims[1] : -1};
        for (vtkIdType n : next) {
          if (n < 0) continue;
          const double a = s->GetTuple1(id), b = s->GetTuple1(n);
          if (a != b) neighbours.insert({std::max(a, b), std::min(a, b)});
        }
      }
  std::set<std::pair<double, double>> seen;
  for (vtkIdType c = 0; c < pairs->GetNumberOfTuples(); ++c) {
    const double a = pairs->GetComponent(c, 0), b = pairs->GetComponent(c, 1);
    ASSERT_GT(a, b);
    seen.insert({a, b});
  }
  EXPECT_EQ(seen, neighbours);
  EXPECT_EQ(run("contour " + f + " -v 3 --shared-boundaries -o " + out).status, 2);
  EXPECT_EQ(run("contour " + f + " --labels all --shared-boundaries -o " + path("x_{label}.vtp")).status, 2);
}

TEST_F(CliLabels, ALabelWithNoSurfaceIsNamedInAWarning) {
  const std::string f = label_map();  // labels 1..25
  const result r = run("contour " + f + " --labels 3,999 -o " + path("two.vtp"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("warning: label 999 has an empty surface"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("label 3 "), std::string::npos) << r.err;
  // The file still holds label 3's surface, as VTK makes it.
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(path("two.vtp").c_str());
  reader->Update();
  EXPECT_EQ(reader->GetOutput()->GetNumberOfPolys(), vtk_label_triangles(vtk_image(f), 3));
  const result many = run("contour " + f +
                          " --labels 1001,1002,1003,1004,1005,1006,1007,1008,1009,1010,1011,1012 -o " +
                          path("none.vtp"));
  ASSERT_EQ(many.status, 0) << many.err;
  EXPECT_NE(many.err.find("labels 1001, 1002"), std::string::npos) << many.err;
  EXPECT_NE(many.err.find("and 2 more"), std::string::npos) << many.err;
  // Every label of the map has a surface: no warning.
  const result all = run("contour " + f + " --labels all -o " + path("all.vtp"));
  ASSERT_EQ(all.status, 0) << all.err;
  EXPECT_EQ(all.err.find("warning"), std::string::npos) << all.err;
}

// A label image one sample thick: every label's contour lines, label by label as
// vtkDiscreteFlyingEdges2D makes them on the same file (read by VTK's reader): the same segment
// count and the same points per label; one file of lines per label; the shared form refused.
TEST_F(CliLabels, ALabelImageGetsEveryLabelsContourLinesAsVtkMakesThem) {
  const std::string f = path("slice.nii");
  const result g = run("gen voronoi --dims 60,45,1 --cells 12 --seed 3 --spacing 0.5,2,1 -o " + f);
  ASSERT_EQ(g.status, 0) << g.err;
  const std::string out = path("slice.vtp");
  const result r = run("contour " + f + " --labels all -o " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("segments"), std::string::npos) << r.out;
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(out.c_str());
  reader->Update();
  vtkPolyData* pd = reader->GetOutput();
  ASSERT_GT(pd->GetNumberOfLines(), 0);
  EXPECT_EQ(pd->GetNumberOfPolys(), 0);
  vtkDataArray* scalars = pd->GetPointData()->GetScalars();
  ASSERT_NE(scalars, nullptr);
  std::map<double, vtkIdType> lines;
  std::map<double, std::set<std::array<float, 3>>> points;
  for (vtkIdType c = 0; c < pd->GetNumberOfCells(); ++c) ++lines[scalars->GetTuple1(pd->GetCell(c)->GetPointId(0))];
  for (vtkIdType i = 0; i < pd->GetNumberOfPoints(); ++i) {
    double x[3];
    pd->GetPoint(i, x);
    points[scalars->GetTuple1(i)].insert({float(x[0]), float(x[1]), float(x[2])});
  }
  auto img = vtk_image(f);
  const auto counts = count_values(img);
  ASSERT_GE(counts.size(), 10u);
  for (const auto& [label, pixels] : counts) {
    if (label == 0) continue;
    vtkNew<vtkDiscreteFlyingEdges2D> vf;
    vf->SetInputData(img);
    vf->SetValue(0, label);
    vf->Update();
    vtkPolyData* want = vf->GetOutput();
    EXPECT_EQ(lines[label], want->GetNumberOfLines()) << "label " << label;
    std::set<std::array<float, 3>> vp;
    for (vtkIdType i = 0; i < want->GetNumberOfPoints(); ++i) {
      double x[3];
      want->GetPoint(i, x);
      vp.insert({float(x[0]), float(x[1]), float(x[2])});
    }
    EXPECT_EQ(points[label], vp) << "label " << label;
  }
  // One file of lines per label (PLY's edge element); STL holds no lines; no shared form here.
  const result per = run("contour " + f + " --labels 2,5 -o " + path("region_{label}.ply"));
  ASSERT_EQ(per.status, 0) << per.err;
  EXPECT_TRUE(fs::exists(path("region_2.ply")));
  EXPECT_TRUE(fs::exists(path("region_5.ply")));
  EXPECT_NE(run("contour " + f + " --labels all -o " + path("lines.stl")).status, 0);
  const result shared = run("contour " + f + " --labels all --shared-boundaries -o " + path("s.vtp"));
  EXPECT_NE(shared.status, 0);
  EXPECT_NE(shared.err.find("one sample thick"), std::string::npos) << shared.err;
  EXPECT_FALSE(fs::exists(path("s.vtp")));
  EXPECT_FALSE(fs::exists(path("lines.stl")));
}

TEST_F(CliLabels, BadSelectionsAreRefusedAndLeaveNothing) {
  const std::string f = label_map();
  for (const std::string bad : {"--labels 3,,4", "--labels x", "--labels 9:2", "--labels 1,nan"}) {
    const result r = run("contour " + f + " " + bad + " -o " + path("bad.vtp"));
    EXPECT_EQ(r.status, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("--labels"), std::string::npos) << r.err;
  }
  EXPECT_NE(run("contour " + f + " -v 3 --labels all -o " + path("bad.vtp")).status, 0);
  EXPECT_NE(run("contour " + f + " -v 3 -o " + path("bad_{label}.vtp")).status, 0);
  // A folder that does not exist: refused before anything is read or written.
  EXPECT_NE(run("contour " + f + " --labels all -o " + path("nowhere/x_{label}.stl")).status, 0);
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().extension(), ".nii") << e.path();
}

}  // namespace
