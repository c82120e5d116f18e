// make_field(wavelet) against VTK's own vtkRTAnalyticSource, on the default 21^3 extent, on
// non-cubic extents, and through the dims-only default extent.
#include <gtest/gtest.h>

#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkRTAnalyticSource.h>

#include <algorithm>
#include <cmath>

#include "fleet/data_gen.h"

namespace dg = fleet::data_gen;

namespace {

/// Runs vtkRTAnalyticSource on @p extent and compares every sample and the geometry with
/// make_field() for @p p; returns the largest absolute difference.
double compare_with_vtk(const dg::field_params& p, const std::array<int, 6>& extent) {
  vtkNew<vtkRTAnalyticSource> source;
  source->SetWholeExtent(extent[0], extent[1], extent[2], extent[3], extent[4], extent[5]);
  source->Update();
  vtkImageData* image = source->GetOutput();
  int ext[6];
  image->GetExtent(ext);
  double origin[3], spacing[3];
  image->GetOrigin(origin);
  image->GetSpacing(spacing);
  auto* scalars = vtkFloatArray::SafeDownCast(image->GetPointData()->GetScalars());
  EXPECT_NE(scalars, nullptr);
  if (!scalars) return INFINITY;

  const dg::volume v = dg::make_field(p);
  const fleet::volume_view view = v.view();
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(view.extent_begin[a], ext[2 * a]) << "axis " << a;
    EXPECT_EQ(view.dims[a], ext[2 * a + 1] - ext[2 * a] + 1) << "axis " << a;
    EXPECT_EQ(view.origin[a], origin[a]) << "axis " << a;
    EXPECT_EQ(view.spacing[a], spacing[a]) << "axis " << a;
  }
  EXPECT_EQ(scalars->GetNumberOfTuples(), v.sample_count());
  if (scalars->GetNumberOfTuples() != v.sample_count()) return INFINITY;
  double max_diff = 0.0;
  for (vtkIdType n = 0; n < scalars->GetNumberOfTuples(); ++n) {
    // vtkImageData stores x fastest, like data_gen::volume.
    const auto i = static_cast<std::int64_t>(n % view.dims[0]);
    const auto j = static_cast<std::int64_t>((n / view.dims[0]) % view.dims[1]);
    const auto k = static_cast<std::int64_t>(n / (view.dims[0] * view.dims[1]));
    max_diff = std::max(max_diff, std::abs(v.value(i, j, k) - scalars->GetValue(n)));
  }
  return max_diff;
}

}  // namespace

TEST(DataGenWaveletVtk, Default21Cube) {
  // dims 21 maps to VTK's default whole extent -10..10 on each axis.
  dg::field_params p;
  p.kind = dg::field_kind::wavelet;
  p.dims = {21, 21, 21};
  EXPECT_LE(compare_with_vtk(p, {-10, 10, -10, 10, -10, 10}), 1e-4);
}

TEST(DataGenWaveletVtk, NonCubicExtents) {
  const std::array<int, 6> extents[] = {
      {-5, 7, -3, 2, 0, 4}, {0, 30, 0, 10, 0, 5}, {-16, 15, -8, 7, -4, 3}, {3, 3, -2, 9, 0, 0}};
  for (const auto& e : extents) {
    const dg::field_params p = dg::vtk_wavelet_params({e[0], e[1], e[2], e[3], e[4], e[5]});
    EXPECT_LE(compare_with_vtk(p, e), 1e-4)
        << e[0] << " " << e[1] << " " << e[2] << " " << e[3] << " " << e[4] << " " << e[5];
  }
}

TEST(DataGenWaveletVtk, DimsGiveCentredExtent) {
  // Even and odd dims: extent [-(d/2), d - 1 - d/2] on each axis.
  dg::field_params p;
  p.kind = dg::field_kind::wavelet;
  p.dims = {20, 13, 6};
  EXPECT_LE(compare_with_vtk(p, {-10, 9, -6, 6, -3, 2}), 1e-4);
}

TEST(DataGenWaveletVtk, DoubleAndIntegerTypes) {
  // float64 holds the double value VTK rounds to float; uint8 maps [-33, 288] onto 0..255.
  dg::field_params p;
  p.kind = dg::field_kind::wavelet;
  p.dims = {21, 21, 21};
  p.type = fleet::scalar_type::float64;
  EXPECT_LE(compare_with_vtk(p, {-10, 10, -10, 10, -10, 10}), 1e-4);
  p.type = fleet::scalar_type::uint8;
  const dg::volume v = dg::make_field(p);
  EXPECT_EQ(v.value(10, 10, 10), std::round((260.0 + 33.0) / 321.0 * 255.0));
}
