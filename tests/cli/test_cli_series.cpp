// fleet gen --steps, fleet info and fleet contour on series, run as processes: each step's mesh
// against vtkFlyingEdges3D on that step's file read by VTK's own reader (vtkXMLImageDataReader;
// vtkNIFTIImageReader with every time point as a component), the .pvd parsed by VTK's own XML
// parser (vtkXMLDataParser) for its time values, and a bad step: a clear error naming it and no
// file left behind.
#include <gtest/gtest.h>

#include "cli_fixture.h"

#include <sys/wait.h>
#include <unistd.h>

#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkImageExtractComponents.h>
#include <vtkMassProperties.h>
#include <vtkNIFTIImageReader.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLPolyDataReader.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

using result = fleet::test::cli_result;
using fleet::test::slurp;

class CliSeries : public fleet::test::cli_fixture {
protected:
  /// Files in the folder whose name starts with @p prefix.
  int count_files(const std::string& prefix) const {
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir_))
      n += e.path().filename().string().rfind(prefix, 0) == 0;
    return n;
  }
};

/// The DataSet entries of a .pvd, by VTK's own XML parser: {timestep, file}.
std::vector<std::pair<double, std::string>> pvd_entries(const std::string& file) {
  vtkNew<vtkXMLDataParser> p;
  p->SetFileName(file.c_str());
  EXPECT_EQ(p->Parse(), 1);
  vtkXMLDataElement* root = p->GetRootElement();
  EXPECT_STREQ(root->GetName(), "VTKFile");
  EXPECT_STREQ(root->GetAttribute("type"), "Collection");
  vtkXMLDataElement* c = root->FindNestedElementWithName("Collection");
  std::vector<std::pair<double, std::string>> out;
  for (int n = 0; c && n < c->GetNumberOfNestedElements(); ++n) {
    vtkXMLDataElement* d = c->GetNestedElement(n);
    out.emplace_back(std::stod(d->GetAttribute("timestep")), d->GetAttribute("file"));
  }
  return out;
}

double area(vtkPolyData* p) {
  vtkNew<vtkMassProperties> m;
  m->SetInputData(p);
  m->Update();
  return m->GetSurfaceArea();
}

/// vtkFlyingEdges3D's surface of @p image at @p value.
vtkSmartPointer<vtkPolyData> vtk_surface(vtkImageData* image, double value) {
  vtkNew<vtkFlyingEdges3D> fe;
  fe->SetInputData(image);
  fe->SetValue(0, value);
  fe->Update();
  return fe->GetOutput();
}

/// The mesh Fleet wrote to @p vtp against vtkFlyingEdges3D on the image in @p vti, both read by
/// VTK's readers: the same triangle and point counts, the same area.
void expect_as_vtk_contours(const std::string& vti, const std::string& vtp, double value,
                            std::size_t step) {
  vtkNew<vtkXMLImageDataReader> ri;
  ri->SetFileName(vti.c_str());
  ri->Update();
  vtkNew<vtkXMLPolyDataReader> rm;
  rm->SetFileName(vtp.c_str());
  rm->Update();
  const auto ref = vtk_surface(ri->GetOutput(), value);
  ASSERT_GT(ref->GetNumberOfPolys(), 0) << "step " << step;
  EXPECT_EQ(rm->GetOutput()->GetNumberOfPolys(), ref->GetNumberOfPolys()) << "step " << step;
  EXPECT_EQ(rm->GetOutput()->GetNumberOfPoints(), ref->GetNumberOfPoints()) << "step " << step;
  EXPECT_NEAR(area(rm->GetOutput()), area(ref), 1e-6 * area(ref)) << "step " << step;
}

TEST_F(CliSeries, PvdOfVtiInOnePvdOfMeshesOutEachStepAsVtkContoursIt) {
  const result g = run("gen gyroid --steps 5 --dt 0.5 --dims 20,18,16 -o " + path("g.pvd"));
  ASSERT_EQ(g.status, 0) << g.err;
  const result info = run("info " + path("g.pvd"));
  ASSERT_EQ(info.status, 0) << info.err;
  EXPECT_NE(info.out.find("series (pvd), 5 steps"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("time values: from the file"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("step 4     time 2"), std::string::npos) << info.out;
  const result c = run("contour " + path("g.pvd") + " -v 0.2 --verbose -o " + path("out.pvd"));
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_NE(c.out.find("5 steps"), std::string::npos) << c.out;
  const auto in = pvd_entries(path("g.pvd")), out = pvd_entries(path("out.pvd"));
  ASSERT_EQ(out.size(), 5u);
  for (std::size_t t = 0; t < 5; ++t) {
    EXPECT_DOUBLE_EQ(out[t].first, 0.5 * double(t));  // the time values carried over
    EXPECT_EQ(out[t].second, "out_000" + std::to_string(t) + ".vtp");
    expect_as_vtk_contours(path(in[t].second), path(out[t].second), 0.2, t);
  }
  // The phase moves: the steps differ.
  vtkNew<vtkXMLPolyDataReader> a, b;
  a->SetFileName(path("out_0000.vtp").c_str());
  b->SetFileName(path("out_0002.vtp").c_str());
  a->Update();
  b->Update();
  EXPECT_NE(area(a->GetOutput()), area(b->GetOutput()));
}

TEST_F(CliSeries, AFrontThroughAStillVolumeComesFromTheChangedRowsWithTheSameFiles) {
  // A front moving through a still volume: each step after the first is extracted from the rows
  // that changed; its .vtp is byte for byte the file `fleet contour` writes for that step's
  // volume alone (a whole extraction), and matches vtkFlyingEdges3D on it. At 1.2 the surface
  // lies in the still region beyond the front too (the gyroid / 3 + 1 there), so rows of cells
  // with triangles are copied from the step before.
  ASSERT_EQ(run("gen front --steps 6 --change 0.15 --dims 26,22,40 -o " + path("f.pvd")).status, 0);
  const result c = run("contour " + path("f.pvd") + " -v 1.2 --verbose -o " + path("out.pvd"));
  ASSERT_EQ(c.status, 0) << c.err;
  const auto in = pvd_entries(path("f.pvd")), out = pvd_entries(path("out.pvd"));
  ASSERT_EQ(out.size(), 6u);
  for (std::size_t t = 0; t < 6; ++t) {
    const std::string alone = path("alone_" + std::to_string(t) + ".vtp");
    ASSERT_EQ(run("contour " + path(in[t].second) + " -v 1.2 -q -o " + alone).status, 0);
    EXPECT_EQ(slurp(path(out[t].second)), slurp(alone)) << "step " << t;
    expect_as_vtk_contours(path(in[t].second), path(out[t].second), 1.2, t);
  }
  // Steps 1 to 5 reused rows of cells of the step before (the verbose lines say how many).
  int reusing = 0;
  std::istringstream lines(c.err);
  for (std::string line; std::getline(lines, line);)
    if (line.find("rows of cells reused") != std::string::npos && line.find("(0 rows") == std::string::npos)
      ++reusing;
  EXPECT_EQ(reusing, 5) << c.err;
}

TEST_F(CliSeries, FourDNiftiAndNumberedFilesAndRaw) {
  ASSERT_EQ(run("gen sphere --steps 4 --dims 16,16,16 --type int16 -o " + path("s.nii.gz")).status, 0);
  const result info = run("info " + path("s.nii.gz"));
  ASSERT_EQ(info.status, 0) << info.err;
  EXPECT_NE(info.out.find("series (nifti4d), 4 steps"), std::string::npos) << info.out;
  ASSERT_EQ(run("contour " + path("s.nii.gz") + " -v 5000 -o " + path("s.pvd")).status, 0);
  vtkNew<vtkNIFTIImageReader> r;
  r->SetFileName(path("s.nii.gz").c_str());
  r->TimeAsVectorOn();
  r->Update();
  for (int t = 0; t < 4; ++t) {
    vtkNew<vtkImageExtractComponents> x;
    x->SetInputConnection(r->GetOutputPort());
    x->SetComponents(t);
    x->Update();
    const auto ref = vtk_surface(x->GetOutput(), 5000);
    vtkNew<vtkXMLPolyDataReader> m;
    m->SetFileName(path("s_000" + std::to_string(t) + ".vtp").c_str());
    m->Update();
    ASSERT_GT(ref->GetNumberOfPolys(), 0);
    EXPECT_EQ(m->GetOutput()->GetNumberOfPolys(), ref->GetNumberOfPolys()) << "step " << t;
    EXPECT_NEAR(area(m->GetOutput()), area(ref), 1e-6 * area(ref)) << "step " << t;
  }
  ASSERT_EQ(run("gen front --steps 3 --change 0.2 --dims 12,12,12 -o " + path("f_%02d.nii")).status, 0);
  EXPECT_EQ(count_files("f_0"), 3);
  const result fi = run("info " + path("f_%02d.nii"));
  EXPECT_NE(fi.out.find("series (pattern), 3 steps"), std::string::npos) << fi.out;
  ASSERT_EQ(run("gen front --steps 3 --dims 12,12,12 -o " + path("f.raw")).status, 0);
  const result ri = run("info " + path("f.raw"));
  EXPECT_NE(ri.out.find("series (raw), 3 steps"), std::string::npos) << ri.out;
  EXPECT_EQ(run("contour " + path("f.raw") + " -v 0 -q -o " + path("f.pvd")).status, 0);
  EXPECT_EQ(count_files("f_0"), 3 + 3);  // three .nii and three .vtp
}

TEST_F(CliSeries, ABadStepFailsNamingItAndLeavesNothing) {
  ASSERT_EQ(run("gen gyroid --steps 4 --dims 12,12,12 -o " + path("b.pvd")).status, 0);
  // Step 2 of another size.
  ASSERT_EQ(run("gen gyroid --dims 12,12,10 -o " + path("b_0002.vti")).status, 0);
  result c = run("contour " + path("b.pvd") + " -v 0 -o " + path("out.pvd"));
  EXPECT_EQ(c.status, 1);
  EXPECT_NE(c.err.find("step 2"), std::string::npos) << c.err;
  EXPECT_NE(c.err.find("dims 12x12x10, the first step has 12x12x12"), std::string::npos) << c.err;
  EXPECT_EQ(count_files("out"), 0);  // steps 0 and 1 were written, then removed
  // A step missing.
  fs::remove(path("b_0003.vti"));
  c = run("contour " + path("b.pvd") + " -v 0 -o " + path("out.pvd"));
  EXPECT_EQ(c.status, 1);
  EXPECT_NE(c.err.find("step 3"), std::string::npos) << c.err;
  EXPECT_NE(c.err.find("does not exist"), std::string::npos) << c.err;
  EXPECT_EQ(count_files("out"), 0);
  // A truncated 4D NIfTI.
  ASSERT_EQ(run("gen gyroid --steps 4 --dims 12,12,12 -o " + path("t.nii")).status, 0);
  fs::resize_file(path("t.nii"), 352 + 12 * 12 * 12 * 4 * 3 - 10);
  c = run("contour " + path("t.nii") + " -v 0 -o " + path("out.pvd"));
  EXPECT_EQ(c.status, 1);
  EXPECT_NE(c.err.find("step 2 is the first cut short"), std::string::npos) << c.err;
  EXPECT_EQ(count_files("out"), 0);
  // The output of a series is a .pvd.
  c = run("contour " + path("b.pvd") + " -v 0 -o " + path("out.ply"));
  EXPECT_EQ(c.status, 2);
  EXPECT_NE(c.err.find("-o OUT.pvd"), std::string::npos) << c.err;
}

}  // namespace
