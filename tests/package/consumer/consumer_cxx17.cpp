// A C++17 VTK filter author's file: it includes vtkSMPTools.h (which VTK 9.1 does not let
// compile as C++20) beside Fleet's VTK filters and core API, and uses all three. Built with
// CMAKE_CXX_STANDARD 17: the installed package must not ask for more.
#include <cmath>
#include <cstdio>
#include <vector>

#include <vtkDataArray.h>
#include <vtkFlyingEdges2D.h>
#include <vtkFlyingEdges3D.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkRTAnalyticSource.h>
#include <vtkSMPTools.h>

#include "sphere_field.h"
#include <fleet/flying_edges.h>
#include <fleet/flying_edges_2d.h>
#include <fleet/interactive.h>
#include <fleet/smp.h>
#include <fleet/vtk/vtkFleetFlyingEdges2D.h>
#include <fleet/vtk/vtkFleetFlyingEdges3D.h>
#include <fleet/vtk/vtkFleetLowResInteraction.h>

static_assert(__cplusplus == 201703L, "this consumer must build as C++17");

namespace {

/// The largest distance of a point of @p pd from the origin, with vtkSMPTools.
double farthest_point(vtkPolyData* pd) {
  vtkDataArray* p = pd->GetPoints()->GetData();
  std::vector<double> worst(std::size_t(pd->GetNumberOfPoints()), 0.0);
  vtkSMPTools::For(0, pd->GetNumberOfPoints(), [&](vtkIdType b, vtkIdType e) {
    for (vtkIdType i = b; i < e; ++i) {
      double x[3];
      p->GetTuple(i, x);
      worst[std::size_t(i)] = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    }
  });
  double m = 0;
  for (double w : worst) m = std::fmax(m, w);
  return m;
}

template <class Ours, class Theirs>
bool same_counts(vtkAlgorithm* source, const char* what) {
  vtkNew<Ours> ours;
  vtkNew<Theirs> theirs;
  for (Theirs* f : {static_cast<Theirs*>(ours.Get()), theirs.Get()}) {
    f->SetInputConnection(source->GetOutputPort());
    f->SetValue(0, 150.0);
    f->Update();
  }
  const long a = long(ours->GetOutput()->GetNumberOfCells());
  const long b = long(theirs->GetOutput()->GetNumberOfCells());
  const double ra = farthest_point(ours->GetOutput()), rb = farthest_point(theirs->GetOutput());
  std::printf("consumer_cxx17: %s %ld cells (VTK %ld), farthest point %.4f (VTK %.4f)\n", what, a,
              b, ra, rb);
  return a > 0 && a == b && std::fabs(ra - rb) < 1e-4;
}

}  // namespace

int main() {
  bool ok = true;
  vtkNew<vtkRTAnalyticSource> volume;
  volume->SetWholeExtent(-16, 16, -16, 16, -16, 16);
  ok &= same_counts<vtkFleetFlyingEdges3D, vtkFlyingEdges3D>(volume, "3D");
  vtkNew<vtkRTAnalyticSource> slice;
  slice->SetWholeExtent(-16, 16, -16, 16, 0, 0);
  ok &= same_counts<vtkFleetFlyingEdges2D, vtkFlyingEdges2D>(slice, "2D");

  vtkNew<vtkFleetLowResInteraction> lowres;
  vtkNew<vtkFleetFlyingEdges3D> filter;
  lowres->SetFilter(filter);
  lowres->StartInteraction();
  ok &= filter->GetSampleRate()[0] == lowres->GetInteractiveSampleRate();

  // The core on a raw array: a sphere of radius 10, and its low-resolution view.
  const long n = 24;
  std::vector<float> s = sphere_distance(n);
  fleet::volume_view v;
  v.data = s.data();
  v.dims = {n, n, n};
  fleet::contour_options o;
  o.values = {10.0};
  fleet::triangle_mesh m;
  fleet::flying_edges_3d(v, o, m);
  fleet::triangle_mesh coarse;
  fleet::flying_edges_3d(fleet::strided_view(v, fleet::sample_rate{2, 2, 2}), o, coarse);
  std::printf("consumer_cxx17: core %ld triangles, at half resolution %ld, backend %s\n",
              long(m.cell_count()), long(coarse.cell_count()),
              fleet::smp::backend_name(fleet::smp::current_backend()));
  ok &= m.cell_count() > 500 && coarse.cell_count() > 0 && coarse.cell_count() < m.cell_count();
  return ok ? 0 : 1;
}
