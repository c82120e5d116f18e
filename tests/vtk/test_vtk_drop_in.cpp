// What a VTK pipeline relies on beyond the geometry, for vtkFleetFlyingEdges3D and
// vtkFleetFlyingEdges2D: arrays that the core refilled in place on a re-execution say they
// changed (GetRange, vtkXMLPolyDataWriter's RangeMin/RangeMax and the bounds follow the new
// values), and unnamed input scalars give an unnamed output array, active as in VTK's filters.
#include <gtest/gtest.h>

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkFlyingEdges2D.h>
#include <vtkFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUtilities.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "fleet/data_gen.h"
#include "fleet/vtk/vtkFleetFlyingEdges2D.h"
#include "fleet/vtk/vtkFleetFlyingEdges3D.h"
#include "support/vtk_image.h"

namespace {

using fleet::test::to_image;

struct range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
};

/// The range of component @p c of @p a (-1: of the tuples' magnitude), from the values
/// themselves rather than from VTK's cache.
range true_range(vtkDataArray* a, int c) {
  range r;
  const int nc = a->GetNumberOfComponents();
  for (vtkIdType t = 0; t < a->GetNumberOfTuples(); ++t) {
    if (c >= 0) {
      r.add(a->GetComponent(t, c));
      continue;
    }
    double s = 0;
    for (int k = 0; k < nc; ++k) s += a->GetComponent(t, k) * a->GetComponent(t, k);
    r.add(std::sqrt(s));
  }
  return r;
}

void expect_range(double got_lo, double got_hi, const range& want, const std::string& what) {
  const double tol = 1e-6 * std::max(1.0, std::max(std::abs(want.lo), std::abs(want.hi)));
  EXPECT_NEAR(got_lo, want.lo, tol) << what << " (minimum)";
  EXPECT_NEAR(got_hi, want.hi, tol) << what << " (maximum)";
}

/// Every array of @p out (point arrays, points, cells' connectivity and offsets): GetRange of
/// each component and of the magnitude, and the bounds, against the values.
void expect_ranges_current(vtkPolyData* out, const std::string& what) {
  std::vector<std::pair<std::string, vtkDataArray*>> arrays;
  vtkPointData* pd = out->GetPointData();
  for (int n = 0; n < pd->GetNumberOfArrays(); ++n)
    arrays.emplace_back(pd->GetArrayName(n) ? pd->GetArrayName(n) : "(unnamed)", pd->GetArray(n));
  arrays.emplace_back("points", out->GetPoints()->GetData());
  for (vtkCellArray* cells : {out->GetPolys(), out->GetLines()})
    if (cells->GetNumberOfCells() > 0) {
      arrays.emplace_back("connectivity", cells->GetConnectivityArray());
      arrays.emplace_back("offsets", cells->GetOffsetsArray());
    }
  ASSERT_GE(arrays.size(), 3u) << what;
  for (const auto& [name, a] : arrays) {
    ASSERT_GT(a->GetNumberOfTuples(), 0) << what << ": " << name;
    const int nc = a->GetNumberOfComponents();
    for (int c = nc > 1 ? -1 : 0; c < nc; ++c) {
      double r[2];
      a->GetRange(r, c);
      expect_range(r[0], r[1], true_range(a, c),
                   what + ": " + name + " component " + std::to_string(c) + " GetRange");
    }
  }
  double b[6];
  out->GetBounds(b);
  vtkDataArray* p = out->GetPoints()->GetData();
  for (int c = 0; c < 3; ++c)
    expect_range(b[2 * c], b[2 * c + 1], true_range(p, c), what + ": bounds axis " + std::to_string(c));
}

/// RangeMin / RangeMax of every DataArray that vtkXMLPolyDataWriter writes for @p out, by name
/// ("Points" for the points, the cells' arrays by theirs).
std::map<std::string, std::pair<double, double>> written_ranges(vtkPolyData* out) {
  vtkNew<vtkXMLPolyDataWriter> w;
  w->SetInputData(out);
  w->SetDataModeToAscii();
  w->WriteToOutputStringOn();
  EXPECT_EQ(w->Write(), 1);
  std::map<std::string, std::pair<double, double>> ranges;
  std::unique_ptr<vtkXMLDataElement, void (*)(vtkXMLDataElement*)> root(
      vtkXMLUtilities::ReadElementFromString(w->GetOutputString().c_str()),
      [](vtkXMLDataElement* e) { e->Delete(); });
  EXPECT_TRUE(root) << "the writer's output is not XML";
  if (!root) return ranges;
  std::vector<vtkXMLDataElement*> todo{root.get()};
  while (!todo.empty()) {
    vtkXMLDataElement* e = todo.back();
    todo.pop_back();
    for (int n = 0; n < e->GetNumberOfNestedElements(); ++n) todo.push_back(e->GetNestedElement(n));
    double lo = 0, hi = 0;
    if (std::string(e->GetName()) == "DataArray" && e->GetAttribute("Name") &&
        e->GetScalarAttribute("RangeMin", lo) && e->GetScalarAttribute("RangeMax", hi))
      ranges[e->GetAttribute("Name")] = {lo, hi};
  }
  return ranges;
}

/// The written ranges of @p out's point arrays and points against their values (the writer
/// records the magnitude's range for arrays of several components).
void expect_written_ranges_current(vtkPolyData* out, const std::string& what) {
  const auto ranges = written_ranges(out);
  std::vector<std::pair<std::string, vtkDataArray*>> arrays{{"Points", out->GetPoints()->GetData()}};
  vtkPointData* pd = out->GetPointData();
  for (int n = 0; n < pd->GetNumberOfArrays(); ++n)
    if (pd->GetArrayName(n)) arrays.emplace_back(pd->GetArrayName(n), pd->GetArray(n));
  for (const auto& [name, a] : arrays) {
    const auto it = ranges.find(name);
    ASSERT_NE(it, ranges.end()) << what << ": no written range for " << name;
    expect_range(it->second.first, it->second.second,
                 true_range(a, a->GetNumberOfComponents() > 1 ? -1 : 0),
                 what + ": written " + name);
  }
}

/// A wavelet volume (float scalars "scalars") with a second, two-component array "extra" to
/// interpolate.
vtkSmartPointer<vtkImageData> wavelet_with_extra(std::array<std::int64_t, 3> dims) {
  fleet::data_gen::field_params p;
  p.kind = fleet::data_gen::field_kind::wavelet;
  p.dims = dims;
  auto img = to_image(fleet::data_gen::make_field(p));
  vtkNew<vtkFloatArray> extra;
  extra->SetName("extra");
  extra->SetNumberOfComponents(2);
  extra->SetNumberOfTuples(img->GetNumberOfPoints());
  for (vtkIdType i = 0; i < extra->GetNumberOfTuples(); ++i) {
    double xyz[3];
    img->GetPoint(i, xyz);
    extra->SetTuple2(i, xyz[0] * xyz[1], std::sin(xyz[2]));
  }
  img->GetPointData()->AddArray(extra);
  return img;
}

double fraction_of_range(vtkImageData* img, double f) {
  double r[2];
  img->GetPointData()->GetScalars()->GetRange(r);
  return r[0] + f * (r[1] - r[0]);
}

// --- Re-execution marks what it wrote modified -----------------------------------------------

TEST(VtkDropIn, ReExecutionMarksEveryArrayModified3D) {
  auto img = wavelet_with_extra({30, 26, 22});
  vtkNew<vtkFleetFlyingEdges3D> f;
  f->SetInputData(img);
  f->ComputeNormalsOn();
  f->ComputeGradientsOn();
  f->ComputeScalarsOn();
  f->InterpolateAttributesOn();
  const double first = fraction_of_range(img, 0.35), second = fraction_of_range(img, 0.6);
  f->SetValue(0, first);
  f->Update();
  // Ranges and a written file cached from the first execution.
  expect_ranges_current(f->GetOutput(), "first execution");
  expect_written_ranges_current(f->GetOutput(), "first execution");
  const void* points_before = f->GetOutput()->GetPoints()->GetData()->GetVoidPointer(0);
  const void* scalars_before = f->GetOutput()->GetPointData()->GetArray("scalars")->GetVoidPointer(0);

  f->SetValue(0, second);
  f->Update();
  vtkPolyData* out = f->GetOutput();
  // The arrays were reused in place (what makes the check meaningful)...
  EXPECT_EQ(out->GetPoints()->GetData()->GetVoidPointer(0), points_before);
  EXPECT_EQ(out->GetPointData()->GetArray("scalars")->GetVoidPointer(0), scalars_before);
  // ...and report the new values: the contour value itself, then every array.
  double r[2];
  out->GetPointData()->GetArray("scalars")->GetRange(r);
  EXPECT_FLOAT_EQ(float(r[0]), float(second));
  EXPECT_FLOAT_EQ(float(r[1]), float(second));
  for (const char* name : {"Normals", "Gradients", "extra"})
    EXPECT_NE(out->GetPointData()->GetArray(name), nullptr) << name;
  expect_ranges_current(out, "re-executed");
  expect_written_ranges_current(out, "re-executed");
}

TEST(VtkDropIn, ReExecutionMarksEveryArrayModified2D) {
  fleet::data_gen::field_params p;
  p.kind = fleet::data_gen::field_kind::gyroid;
  p.dims = {61, 47, 1};
  p.periods = 2;
  auto img = to_image(fleet::data_gen::make_field(p));
  for (auto make : {+[]() -> vtkSmartPointer<vtkAlgorithm> {
                      auto f = vtkSmartPointer<vtkFleetFlyingEdges2D>::New();
                      f->ComputeScalarsOn();
                      return f;
                    },
                    +[]() -> vtkSmartPointer<vtkAlgorithm> {
                      // A single slice through the 3D filter: the 2D core behind the same sink.
                      auto f = vtkSmartPointer<vtkFleetFlyingEdges3D>::New();
                      f->ComputeScalarsOn();
                      return f;
                    }}) {
    vtkSmartPointer<vtkAlgorithm> f = make();
    f->SetInputDataObject(img);
    const std::string what = f->GetClassName();
    auto set_value = [&](double v) {
      if (auto* f2 = vtkFlyingEdges2D::SafeDownCast(f)) f2->SetValue(0, v);
      if (auto* f3 = vtkFlyingEdges3D::SafeDownCast(f)) f3->SetValue(0, v);
    };
    set_value(fraction_of_range(img, 0.3));
    f->Update();
    auto* out = vtkPolyData::SafeDownCast(f->GetOutputDataObject(0));
    expect_ranges_current(out, what + " first execution");
    expect_written_ranges_current(out, what + " first execution");
    const double second = fraction_of_range(img, 0.7);
    set_value(second);
    f->Update();
    out = vtkPolyData::SafeDownCast(f->GetOutputDataObject(0));
    ASSERT_GT(out->GetNumberOfLines(), 0) << what;
    double r[2];
    out->GetPointData()->GetScalars()->GetRange(r);
    EXPECT_FLOAT_EQ(float(r[0]), float(second)) << what;
    EXPECT_FLOAT_EQ(float(r[1]), float(second)) << what;
    expect_ranges_current(out, what + " re-executed");
    expect_written_ranges_current(out, what + " re-executed");
  }
}

// --- Unnamed scalars ---------------------------------------------------------------------------

/// The names of @p pd's arrays ("" for none) and the index of the active scalars (-1: none).
std::pair<std::vector<std::string>, int> array_layout(vtkPointData* pd) {
  std::vector<std::string> names;
  int active = -1;
  for (int n = 0; n < pd->GetNumberOfArrays(); ++n) {
    names.push_back(pd->GetArrayName(n) ? pd->GetArrayName(n) : "");
    if (pd->GetArray(n) == pd->GetScalars()) active = n;
  }
  return {names, active};
}

template <class Filter>
vtkSmartPointer<vtkPolyData> contour_unnamed(vtkImageData* img, double value, bool normals) {
  vtkNew<Filter> f;
  f->SetInputData(img);
  f->SetValue(0, value);
  f->ComputeScalarsOn();
  if constexpr (std::is_base_of_v<vtkFlyingEdges3D, Filter>) f->SetComputeNormals(normals);
  f->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->ShallowCopy(f->GetOutput());
  return out;
}

TEST(VtkDropIn, UnnamedScalarsGiveAnUnnamedArrayAsVtkDoes) {
  fleet::data_gen::field_params p;
  p.kind = fleet::data_gen::field_kind::sphere;
  p.dims = {20, 18, 16};
  auto img = to_image(fleet::data_gen::make_field(p));
  img->GetPointData()->GetScalars()->SetName(nullptr);
  const double v = fraction_of_range(img, 0.4);
  for (bool normals : {false, true}) {
    auto ours = contour_unnamed<vtkFleetFlyingEdges3D>(img, v, normals);
    auto ref = contour_unnamed<vtkFlyingEdges3D>(img, v, normals);
    ASSERT_GT(ours->GetNumberOfPoints(), 0);
    EXPECT_EQ(array_layout(ours->GetPointData()), array_layout(ref->GetPointData()))
        << "normals " << normals;
    ASSERT_NE(ours->GetPointData()->GetScalars(), nullptr);
    EXPECT_EQ(ours->GetPointData()->GetScalars()->GetName(), nullptr);
    EXPECT_EQ(ours->GetPointData()->GetArray("values"), nullptr);
  }

  p.dims = {30, 24, 1};
  auto slice = to_image(fleet::data_gen::make_field(p));
  slice->GetPointData()->GetScalars()->SetName(nullptr);
  const double v2 = fraction_of_range(slice, 0.4);
  auto ours = contour_unnamed<vtkFleetFlyingEdges2D>(slice, v2, false);
  auto ref = contour_unnamed<vtkFlyingEdges2D>(slice, v2, false);
  ASSERT_GT(ours->GetNumberOfLines(), 0);
  EXPECT_EQ(array_layout(ours->GetPointData()), array_layout(ref->GetPointData()));
  ASSERT_NE(ours->GetPointData()->GetScalars(), nullptr);
  EXPECT_EQ(ours->GetPointData()->GetScalars()->GetName(), nullptr);
}

TEST(VtkDropIn, UnnamedInterpolatedArraysStayUnnamed) {
  auto img = wavelet_with_extra({16, 14, 12});
  img->GetPointData()->GetArray("extra")->SetName(nullptr);
  const double v = fraction_of_range(img, 0.5);
  auto run = [&](auto* f) {
    f->SetInputData(img);
    f->SetValue(0, v);
    f->InterpolateAttributesOn();
    f->ComputeNormalsOff();
    f->Update();
    return array_layout(f->GetOutput()->GetPointData());
  };
  vtkNew<vtkFleetFlyingEdges3D> ours;
  vtkNew<vtkFlyingEdges3D> ref;
  const auto a = run(ours.Get());
  const auto b = run(ref.Get());
  EXPECT_EQ(a.first.size(), b.first.size());
  EXPECT_EQ(std::count(a.first.begin(), a.first.end(), ""), std::count(b.first.begin(), b.first.end(), ""));
  EXPECT_EQ(a.second >= 0, b.second >= 0);
}

}  // namespace
