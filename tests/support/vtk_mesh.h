// Converts a vtkPolyData of triangles into the tests' plain_mesh.
#pragma once

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <stdexcept>

#include "support/mesh_compare.h"

namespace fleet::test {

inline plain_mesh to_plain(vtkPolyData* pd, const char* scalars = nullptr) {
  plain_mesh out;
  const vtkIdType np = pd->GetNumberOfPoints();
  out.points.resize(np);
  for (vtkIdType i = 0; i < np; ++i) pd->GetPoint(i, out.points[i].data());
  auto copy3 = [np](vtkDataArray* a, std::vector<std::array<double, 3>>& dst) {
    if (!a) return;
    dst.resize(np);
    for (vtkIdType i = 0; i < np; ++i) a->GetTuple(i, dst[i].data());
  };
  copy3(pd->GetPointData()->GetArray("Normals"), out.normals);
  copy3(pd->GetPointData()->GetArray("Gradients"), out.gradients);
  vtkDataArray* s = scalars ? pd->GetPointData()->GetArray(scalars) : nullptr;
  if (s) {
    out.scalars.resize(np);
    for (vtkIdType i = 0; i < np; ++i) out.scalars[i] = s->GetComponent(i, 0);
  }
  vtkPointData* pdata = pd->GetPointData();
  for (int n = 0; n < pdata->GetNumberOfArrays(); ++n) {
    vtkDataArray* a = pdata->GetArray(n);
    if (!a || !a->GetName()) continue;
    plain_mesh::array& dst = out.arrays[a->GetName()];
    dst.components = a->GetNumberOfComponents();
    dst.values.resize(static_cast<std::size_t>(np * dst.components));
    for (vtkIdType i = 0; i < np; ++i)
      for (int c = 0; c < dst.components; ++c)
        dst.values[static_cast<std::size_t>(i * dst.components + c)] = a->GetComponent(i, c);
  }
  vtkCellArray* polys = pd->GetPolys();
  const vtkIdType* ids;
  vtkIdType n;
  for (polys->InitTraversal(); polys->GetNextCell(n, ids);) {
    if (n != 3) throw std::runtime_error("to_plain: a polygon that is not a triangle");
    out.triangles.push_back({ids[0], ids[1], ids[2]});
  }
  return out;
}

}  // namespace fleet::test
