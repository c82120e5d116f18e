#include "vtk/polydata_sink.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkPointData.h>
#include <vtkPoints.h>

#include <limits>

#include "fleet/smp.h"
#include "vtk/vtk_types.h"

namespace fleet::vtk_adapter {
namespace {

// Room to grow: dragging an iso-value slider changes the output size a little at a time, and
// every reallocation costs fresh pages.
vtkIdType with_headroom(vtkIdType values) { return values + values / 4 + 64; }

/// Makes block @p mem (@p usable bytes, from allocate_bytes or regrow_bytes) the memory of @p a,
/// all of it as room (large blocks are whole huge pages); VTK hands it back to Fleet's cache of
/// large blocks when the array dies, so that the next filter's output reuses its pages.
void adopt_block(vtkDataArray* a, void* mem, std::size_t usable) {
  const int comps = a->GetNumberOfComponents();
  const auto size = static_cast<std::size_t>(a->GetDataTypeSize());
  const auto values = static_cast<vtkIdType>(usable / size);
  a->SetVoidArray(mem, values / comps * comps, 0, vtkAbstractArray::VTK_DATA_ARRAY_USER_DEFINED);
  a->SetArrayFreeFunction(&fleet::detail::free_block);
}

/// Bytes for @p values values of @p a's type, with room to grow.
std::size_t block_bytes(vtkDataArray* a, vtkIdType values) {
  return static_cast<std::size_t>(with_headroom(values)) *
         static_cast<std::size_t>(a->GetDataTypeSize());
}

}  // namespace

vtkDataArray* polydata_arrays::get(const std::string& key, int vtk_type, vtkIdType tuples,
                                   int comps, vtkDataArray* (*make)(int)) {
  const vtkIdType values = tuples * comps;
  auto it = cache_.find(key);
  if (it != cache_.end()) {
    vtkDataArray* a = it->second;
    if (a->GetReferenceCount() == 1 && a->GetDataType() == vtk_type &&
        a->GetNumberOfComponents() == comps) {
      if (a->GetSize() < values) {
        // Too small (the surface grew past the room it had): the same array in a block grown
        // from its own, which keeps the pages it has (what it gains comes from Fleet's cache of
        // freed blocks first; only the rest faults in).
        std::size_t usable = 0;
        void* mem =
            fleet::detail::regrow_bytes(a->GetVoidPointer(0), block_bytes(a, values), &usable);
        // The old block is regrow_bytes' now (grown in place, or replaced and freed): VTK must
        // not free it too.
        a->SetArrayFreeFunction(nullptr);
        // The values about to be written, not the headroom: their pages in one call, not a trap each.
        fleet::detail::prefault_bytes(
            mem, static_cast<std::size_t>(values) * static_cast<std::size_t>(a->GetDataTypeSize()));
        adopt_block(a, mem, usable);
        filled_.erase(key);  // the contents need not have been kept
      }
      // Within capacity VTK only moves MaxId: no allocation, no page faults.
      a->SetNumberOfTuples(tuples);
      return a;
    }
    cache_.erase(it);  // someone else still holds it: leave it to them
    filled_.erase(key);
  }
  vtkSmartPointer<vtkDataArray> a;
  a.TakeReference(make(vtk_type));
  a->SetNumberOfComponents(comps);
  std::size_t usable = 0;
  void* mem = fleet::detail::allocate_bytes(block_bytes(a, values), &usable);
  fleet::detail::prefault_bytes(
      mem, static_cast<std::size_t>(values) * static_cast<std::size_t>(a->GetDataTypeSize()));
  adopt_block(a, mem, usable);
  a->SetNumberOfTuples(tuples);
  cache_[key] = a;
  return a;
}

namespace {
vtkDataArray* make_typed(int vtk_type) { return vtkDataArray::CreateDataArray(vtk_type); }
vtkDataArray* make_ids32(int) { return vtkTypeInt32Array::New(); }
vtkDataArray* make_ids64(int) { return vtkTypeInt64Array::New(); }
}  // namespace

vtkFloatArray* polydata_arrays::floats(const std::string& key, vtkIdType tuples, int comps) {
  return vtkFloatArray::SafeDownCast(get(key, VTK_FLOAT, tuples, comps, make_typed));
}
vtkDataArray* polydata_arrays::typed(const std::string& key, int vtk_type, vtkIdType tuples,
                                     int comps) {
  return get(key, vtk_type, tuples, comps, make_typed);
}
vtkTypeInt32Array* polydata_arrays::ids32(const std::string& key, vtkIdType values) {
  return vtkTypeInt32Array::SafeDownCast(get(key, VTK_TYPE_INT32, values, 1, make_ids32));
}
vtkTypeInt64Array* polydata_arrays::ids64(const std::string& key, vtkIdType values) {
  return vtkTypeInt64Array::SafeDownCast(get(key, VTK_TYPE_INT64, values, 1, make_ids64));
}

polydata_sink::polydata_sink(vtkPolyData* output, polydata_arrays& cache,
                             const char* scalars_name, int scalars_vtk_type)
    : output_(output),
      cache_(cache),
      scalars_name_(scalars_name ? scalars_name : ""),
      scalars_named_(scalars_name != nullptr),
      scalars_type_(scalars_vtk_type) {}

mesh_buffers polydata_sink::allocate(const mesh_layout& l) {
  layout_ = l;
  mesh_buffers b;
  const vtkIdType np = l.points;
  points_ = cache_.floats("points", np, 3);
  b.points = points_->GetPointer(0);
  if (l.normals) {
    normals_ = cache_.floats("normals", np, 3);
    normals_->SetName("Normals");
    b.normals = normals_->GetPointer(0);
  }
  if (l.gradients) {
    gradients_ = cache_.floats("gradients", np, 3);
    gradients_->SetName("Gradients");
    b.gradients = gradients_->GetPointer(0);
  }
  if (l.scalars) {
    scalars_ = cache_.typed("scalars", scalars_type_, np, 1);
    scalars_->SetName(scalars_named_ ? scalars_name_.c_str() : nullptr);
    b.scalars = scalars_->GetVoidPointer(0);
  }
  for (std::size_t n = 0; n < l.attributes.size(); ++n) {
    const auto& a = l.attributes[n];
    // Keyed by position too: several unnamed input arrays each keep their own array.
    vtkDataArray* arr = cache_.typed("attr:" + std::to_string(n) + ":" + a.name,
                                     to_vtk_type(a.type), np, a.components);
    arr->SetName(a.name.empty() ? nullptr : a.name.c_str());  // unnamed stays unnamed, as in VTK
    attributes_.emplace_back(arr);
    b.attributes.push_back(arr->GetVoidPointer(0));
  }
  if (l.cell_labels) {
    cell_labels_ = cache_.typed("cell_labels", to_vtk_type(l.cell_labels_type), l.cells, 2);
    cell_labels_->SetName("BoundaryLabels");
    b.cell_labels = cell_labels_->GetVoidPointer(0);
  }
  const vtkIdType nconn = l.cells * l.vertices_per_cell;
  ids64_ = np > std::numeric_limits<std::int32_t>::max() ||
           nconn > std::numeric_limits<std::int32_t>::max();
  if (ids64_) {
    auto* c = cache_.ids64("connectivity64", nconn);
    connectivity_ = c;
    b.cells64 = reinterpret_cast<std::int64_t*>(c->GetPointer(0));
  } else {
    auto* c = cache_.ids32("connectivity32", nconn);
    connectivity_ = c;
    b.cells32 = c->GetPointer(0);
  }
  return b;
}

void polydata_sink::finish() {
  const vtkIdType nc = layout_.cells;
  const int k = layout_.vertices_per_cell;
  // Offsets are 0, k, 2k, ...: the same for every execution, so a reused array only needs the
  // entries past what an earlier execution already wrote.
  auto fill = [&](auto* arr, const char* key) {
    vtkIdType& filled = cache_.filled_offsets(key);
    auto* p = arr->GetPointer(0);
    if (filled < nc + 1) {
      const vtkIdType from = filled;
      smp::parallel_for(from, nc + 1, 65536, [p, k](std::int64_t b, std::int64_t e) {
        for (std::int64_t i = b; i < e; ++i) p[i] = static_cast<std::remove_reference_t<decltype(*p)>>(i * k);
      });
      filled = nc + 1;
    }
    offsets_ = arr;
  };
  const std::string key = k == 3 ? "offsets3" : "offsets2";
  if (ids64_) {
    auto* off = cache_.ids64(key + "_64", nc + 1);
    fill(off, (key + "_64").c_str());
  } else {
    auto* off = cache_.ids32(key + "_32", nc + 1);
    fill(off, (key + "_32").c_str());
  }

  // The core wrote into these arrays behind VTK's back, and a reused array is the same object
  // as last time: without a new modification time, GetRange(), the XML writers and the mappers'
  // buffers would keep what they cached from the previous execution.
  const auto touch = [](vtkDataArray* a) {
    if (a) a->Modified();
  };
  touch(points_);
  touch(normals_);
  touch(gradients_);
  touch(scalars_);
  touch(connectivity_);
  touch(cell_labels_);
  touch(offsets_);
  for (auto& a : attributes_) touch(a);

  vtkNew<vtkPoints> pts;
  pts->SetData(points_);
  output_->SetPoints(pts);
  vtkNew<vtkCellArray> cells;
  if (ids64_)
    cells->SetData(vtkTypeInt64Array::SafeDownCast(offsets_),
                   vtkTypeInt64Array::SafeDownCast(connectivity_));
  else
    cells->SetData(vtkTypeInt32Array::SafeDownCast(offsets_),
                   vtkTypeInt32Array::SafeDownCast(connectivity_));
  if (k == 3)
    output_->SetPolys(cells);
  else
    output_->SetLines(cells);
  vtkPointData* pd = output_->GetPointData();
  for (auto& a : attributes_) pd->AddArray(a);
  if (scalars_) pd->SetScalars(scalars_);
  if (normals_) pd->SetNormals(normals_);
  if (gradients_) pd->SetVectors(gradients_);
  if (cell_labels_) output_->GetCellData()->SetScalars(cell_labels_);
}

}  // namespace fleet::vtk_adapter
