// The .vtp and .vtk mesh writers, on VTK's own writers. The mesh's arrays are handed to VTK
// without copying (the writers only read them).
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkCellTypes.h>
#include <vtkDataArray.h>
#include <vtkDataSetAttributes.h>
#include <vtkIdTypeArray.h>
#include <vtkUnsignedCharArray.h>
#include <vtkFloatArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataWriter.h>
#include <vtkSmartPointer.h>
#include <vtkTypeInt32Array.h>
#include <vtkTypeInt64Array.h>
#include <vtkXMLPolyDataWriter.h>

#include "io/mesh_writer.h"
#include "io/vtk_write.h"
#include "vtk/cell_offsets.h"
#include "vtk/vtk_types.h"

namespace fleet::io::detail {
namespace {

/// A vtkPolyData whose cells are all of one type (a mesh's triangles, or its contour lines): it
/// answers GetCellTypes() without asking each cell its type, which builds VTK's map of every
/// cell in fresh memory (vtkDataSet's way; VTK's XML writers ask, to look for polyhedra).
class uniform_polydata : public vtkPolyData {
public:
  static uniform_polydata* New();
  vtkTypeMacro(uniform_polydata, vtkPolyData);
  void GetCellTypes(vtkCellTypes* types) override {
    types->Reset();
    if (this->GetNumberOfCells() > 0) types->InsertNextType(static_cast<unsigned char>(cell_type));
  }
  int cell_type = VTK_TRIANGLE;

protected:
  uniform_polydata() = default;
};
vtkStandardNewMacro(uniform_polydata);

vtkSmartPointer<vtkFloatArray> float3(const char* name, const float* p, std::int64_t n) {
  auto a = vtkSmartPointer<vtkFloatArray>::New();
  a->SetNumberOfComponents(3);
  if (name) a->SetName(name);
  // save = 1: VTK must not free the mesh's memory.
  a->SetArray(const_cast<float*>(p), n * 3, 1);
  return a;
}

}  // namespace

void write_vtk_mesh(const std::string& tmp, const std::string& path, const triangle_mesh& m,
                    mesh_format format, const mesh_write_options& options) {
  const std::int64_t np = m.point_count(), nt = m.cell_count();
  vtkNew<uniform_polydata> pd;
  vtkNew<vtkPoints> points;
  points->SetData(float3(nullptr, m.points.data(), np));
  pd->SetPoints(points);
  // VTK 9's cell array is offsets + connectivity; the offsets are made here (k per cell: 3 for
  // triangles, 2 for contour lines), the connectivity is the mesh's own.
  const int k = m.layout.vertices_per_cell;
  vtkNew<vtkCellArray> cells;
  if (m.use_64bit_ids) {
    vtkNew<vtkTypeInt64Array> conn;
    conn->SetArray(reinterpret_cast<vtkTypeInt64*>(const_cast<std::int64_t*>(m.cells64.data())), k * nt, 1);
    cells->SetData(vtk_adapter::cell_offsets<vtkTypeInt64Array>(nt, k), conn);
  } else {
    vtkNew<vtkTypeInt32Array> conn;
    conn->SetArray(const_cast<std::int32_t*>(m.cells.data()), k * nt, 1);
    cells->SetData(vtk_adapter::cell_offsets<vtkTypeInt32Array>(nt, k), conn);
  }
  if (k == 3) {
    pd->SetPolys(cells);
  } else {
    pd->SetLines(cells);
    pd->cell_type = VTK_LINE;
  }
  if (m.layout.normals) pd->GetPointData()->SetNormals(float3("Normals", m.normals.data(), np));
  if (m.layout.gradients)
    pd->GetPointData()->SetVectors(float3("Gradients", m.gradients.data(), np));
  if (m.layout.scalars) {
    vtkSmartPointer<vtkDataArray> s;
    s.TakeReference(vtkDataArray::CreateDataArray(vtk_adapter::to_vtk_type(m.layout.scalars_type)));
    s->SetName(options.scalars_name.c_str());
    s->SetVoidArray(const_cast<std::byte*>(m.scalars.data()), np, 1);
    pd->GetPointData()->SetScalars(s);
  }
  if (m.layout.cell_labels) {
    // The shared-boundary form's label pairs, as VTK's sink (and vtkSurfaceNets3D) names them.
    vtkSmartPointer<vtkDataArray> pairs;
    pairs.TakeReference(
        vtkDataArray::CreateDataArray(vtk_adapter::to_vtk_type(m.layout.cell_labels_type)));
    pairs->SetName("BoundaryLabels");
    pairs->SetNumberOfComponents(2);
    pairs->SetVoidArray(const_cast<std::byte*>(m.cell_labels.data()), 2 * nt, 1);
    pd->GetCellData()->SetScalars(pairs);
  }
  if (options.ghost) {
    vtkNew<vtkUnsignedCharArray> g;
    g->SetName(vtkDataSetAttributes::GhostArrayName());
    g->SetArray(const_cast<std::uint8_t*>(options.ghost), np, 1);
    pd->GetPointData()->AddArray(g);
  }
  if (options.global_ids) {
    static_assert(sizeof(vtkIdType) == sizeof(std::int64_t), "VTK built with 64-bit ids");
    vtkNew<vtkIdTypeArray> ids;
    ids->SetName("GlobalPointIds");
    ids->SetArray(reinterpret_cast<vtkIdType*>(const_cast<std::int64_t*>(options.global_ids)), np,
                  1);
    pd->GetPointData()->SetGlobalIds(ids);
  }
  int ok = 0;
  if (format == mesh_format::vtp) {
    ok = write_with<vtkXMLPolyDataWriter>(tmp, pd, [](vtkXMLPolyDataWriter* w) {
      w->SetDataModeToAppended();
      w->EncodeAppendedDataOff();  // raw binary: smaller and faster than base64
      // No compression: zlib takes many times as long as writing the other formats, for a file
      // half the size.
      w->SetCompressorTypeToNone();
    });
  } else {
    ok = write_with<vtkPolyDataWriter>(tmp, pd,
                                       [](vtkPolyDataWriter* w) { w->SetFileTypeToBinary(); });
  }
  if (!ok) throw error("fleet: VTK could not write '" + path + "' (disk full or not writable?)");
}

}  // namespace fleet::io::detail
