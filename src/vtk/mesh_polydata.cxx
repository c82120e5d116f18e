#include "fleet/vtk/mesh_polydata.h"

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkFloatArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkTypeInt32Array.h>
#include <vtkTypeInt64Array.h>

#include <cstdint>
#include <mutex>
#include <unordered_map>
#include <utility>

#include "vtk/cell_offsets.h"
#include "vtk/vtk_types.h"

namespace fleet::vtk {
namespace {

// VTK frees an array's memory through a plain function pointer, given only the pointer, so the
// references that arrays hold on their meshes live here, keyed by the array's data pointer (one
// entry per array: several arrays of one mesh point into different buffers of it).
std::mutex& owners_mutex() {
  static auto* m = new std::mutex;  // never destroyed either, for the same reason
  return *m;
}
std::unordered_multimap<const void*, std::shared_ptr<const triangle_mesh>>& owners() {
  // Never destroyed: arrays may be freed during static destruction.
  static auto* map = new std::unordered_multimap<const void*, std::shared_ptr<const triangle_mesh>>;
  return *map;
}

/// The free function of every array that points into a mesh: drops that array's reference.
void release(void* p) {
  std::shared_ptr<const triangle_mesh> last;
  {
    std::lock_guard<std::mutex> lock(owners_mutex());
    auto& map = owners();
    if (auto it = map.find(p); it != map.end()) {
      last = std::move(it->second);
      map.erase(it);
    }
  }
  // `last` goes out of scope here, outside the lock: a session's pool takes its own lock when
  // the last reference to a mesh goes.
}

/// Points @p array at @p values values at @p data (inside @p mesh), holding a reference to it.
void alias(vtkDataArray* array, const void* data, vtkIdType values,
           const std::shared_ptr<const triangle_mesh>& mesh) {
  if (values == 0) return;  // an empty array owns nothing
  {
    std::lock_guard<std::mutex> lock(owners_mutex());
    owners().emplace(data, mesh);
  }
  // VTK's arrays are not const; see the header on treating these as read-only.
  array->SetVoidArray(const_cast<void*>(data), values, 0,
                      vtkAbstractArray::VTK_DATA_ARRAY_USER_DEFINED);
  array->SetArrayFreeFunction(&release);
}

template <class A>
vtkSmartPointer<A> aliased(const char* name, int comps, const void* data, vtkIdType tuples,
                           const std::shared_ptr<const triangle_mesh>& mesh) {
  auto a = vtkSmartPointer<A>::New();
  if (name) a->SetName(name);
  a->SetNumberOfComponents(comps);
  alias(a, data, tuples * comps, mesh);
  return a;
}

vtkSmartPointer<vtkDataArray> aliased_typed(int vtk_type, const char* name, int comps,
                                            const void* data, vtkIdType tuples,
                                            const std::shared_ptr<const triangle_mesh>& mesh) {
  vtkSmartPointer<vtkDataArray> a =
      vtkSmartPointer<vtkDataArray>::Take(vtkDataArray::CreateDataArray(vtk_type));
  if (name) a->SetName(name);
  a->SetNumberOfComponents(comps);
  alias(a, data, tuples * comps, mesh);
  return a;
}

/// Throws unless buffer @p b holds at least @p need elements.
template <class B>
void check_size(const B& b, std::int64_t need, const char* what) {
  if (need < 0 || b.size() < static_cast<std::size_t>(need))
    throw fleet::error(std::string("fleet::vtk::to_polydata: the mesh's ") + what +
                       " buffer is smaller than its layout says");
}

}  // namespace

vtkSmartPointer<vtkPolyData> to_polydata(std::shared_ptr<const triangle_mesh> mesh,
                                         const std::string& scalars_name) {
  if (!mesh) throw fleet::error("fleet::vtk::to_polydata: null mesh");
  const triangle_mesh& m = *mesh;
  const mesh_layout& l = m.layout;
  const vtkIdType n = l.points;
  const int k = l.vertices_per_cell;
  if (k != 2 && k != 3) throw fleet::error("fleet::vtk::to_polydata: cells of 2 or 3 vertices only");
  check_size(m.points, 3 * n, "points");
  if (l.normals) check_size(m.normals, 3 * n, "normals");
  if (l.gradients) check_size(m.gradients, 3 * n, "gradients");
  if (l.scalars) {
    check_size(m.scalars, n * static_cast<std::int64_t>(scalar_type_size(l.scalars_type)),
               "scalars");
  }
  if (l.edge_ids) check_size(m.edge_ids, n, "edge id");
  if (m.attributes.size() < l.attributes.size())
    throw fleet::error("fleet::vtk::to_polydata: the mesh has fewer attribute buffers than its "
                       "layout says");
  for (std::size_t i = 0; i < l.attributes.size(); ++i) {
    const auto& a = l.attributes[i];
    check_size(m.attributes[i],
               n * a.components * static_cast<std::int64_t>(scalar_type_size(a.type)),
               "attribute");
  }
  const std::int64_t ids = l.cells * k;
  if (m.use_64bit_ids) check_size(m.cells64, ids, "connectivity");
  else check_size(m.cells, ids, "connectivity");

  auto pd = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  points->SetData(aliased<vtkFloatArray>(nullptr, 3, m.points.data(), n, mesh));
  pd->SetPoints(points);

  vtkNew<vtkCellArray> cells;
  if (m.use_64bit_ids) {
    cells->SetData(vtk_adapter::cell_offsets<vtkTypeInt64Array>(l.cells, k),
                   aliased<vtkTypeInt64Array>(nullptr, 1, m.cells64.data(), ids, mesh));
  } else {
    cells->SetData(vtk_adapter::cell_offsets<vtkTypeInt32Array>(l.cells, k),
                   aliased<vtkTypeInt32Array>(nullptr, 1, m.cells.data(), ids, mesh));
  }
  if (k == 3) pd->SetPolys(cells);
  else pd->SetLines(cells);

  vtkPointData* pt = pd->GetPointData();
  if (l.normals) pt->SetNormals(aliased<vtkFloatArray>("Normals", 3, m.normals.data(), n, mesh));
  if (l.gradients) pt->AddArray(aliased<vtkFloatArray>("Gradients", 3, m.gradients.data(), n, mesh));
  if (l.scalars) {
    pt->SetScalars(aliased_typed(vtk_adapter::to_vtk_type(l.scalars_type), scalars_name.c_str(),
                                 1, m.scalars.data(), n, mesh));
  }
  if (l.edge_ids) pt->AddArray(aliased<vtkTypeInt64Array>("EdgeIds", 1, m.edge_ids.data(), n, mesh));
  for (std::size_t i = 0; i < l.attributes.size(); ++i) {
    const auto& a = l.attributes[i];
    pt->AddArray(aliased_typed(vtk_adapter::to_vtk_type(a.type), a.name.c_str(), a.components,
                               m.attributes[i].data(), n, mesh));
  }
  return pd;
}

}  // namespace fleet::vtk
