#include "host_surface.h"

#include "fleet/interactive.h"

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkFloatArray.h>
#include <vtkMatrix3x3.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkTypeInt32Array.h>
#include <vtkTypeInt64Array.h>
#include <vtkXMLImageDataReader.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>

namespace fleet::host {

loaded_volume load_generated(const std::string& field, int size) {
  if (size < 2) {
    throw fleet::error("--size must be >= 2");
  }
  fleet::data_gen::field_params p;
  p.kind = fleet::data_gen::parse_field_kind(field);
  p.dims = {size, size, size};
  const double h = 1.0 / (size - 1);
  p.spacing = {h, h, h};
  p.origin = {-0.5, -0.5, -0.5};
  loaded_volume v;
  v.generated = fleet::data_gen::make_field(p);
  v.view = v.generated.view();
  v.iso = fleet::data_gen::suggested_iso_value(p);
  const auto range = fleet::data_gen::field_range(p);
  v.lo = range[0];
  v.hi = range[1];
  v.description =
      std::string(fleet::data_gen::field_kind_name(p.kind)) + " " + std::to_string(size) + "^3";
  return v;
}

namespace {

std::optional<fleet::scalar_type> fleet_type(int vtk_type) {
  switch (vtk_type) {
    case VTK_SIGNED_CHAR: return fleet::scalar_type::int8;
    case VTK_CHAR:  // plain char is signed on x86-64, the only platform the core builds for
      return fleet::scalar_type::int8;
    case VTK_UNSIGNED_CHAR: return fleet::scalar_type::uint8;
    case VTK_SHORT: return fleet::scalar_type::int16;
    case VTK_UNSIGNED_SHORT: return fleet::scalar_type::uint16;
    case VTK_INT: return fleet::scalar_type::int32;
    case VTK_UNSIGNED_INT: return fleet::scalar_type::uint32;
    case VTK_LONG:
    case VTK_LONG_LONG:
    case VTK_ID_TYPE: return fleet::scalar_type::int64;
    case VTK_UNSIGNED_LONG:
    case VTK_UNSIGNED_LONG_LONG: return fleet::scalar_type::uint64;
    case VTK_FLOAT: return fleet::scalar_type::float32;
    case VTK_DOUBLE: return fleet::scalar_type::float64;
    default: return std::nullopt;
  }
}

}  // namespace

loaded_volume load_vti(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) {
    throw fleet::error("cannot read '" + path + "': no such file");
  }
  vtkNew<vtkXMLImageDataReader> reader;
  if (!reader->CanReadFile(path.c_str())) {
    throw fleet::error("cannot read '" + path + "': not a VTK XML image data (.vti) file");
  }
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  if (reader->GetErrorCode() != 0 || image == nullptr || image->GetNumberOfPoints() == 0) {
    throw fleet::error("cannot read '" + path + "': the reader failed or the image is empty");
  }
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  if (scalars == nullptr && image->GetPointData()->GetNumberOfArrays() > 0) {
    scalars = image->GetPointData()->GetArray(0);
  }
  if (scalars == nullptr) {
    throw fleet::error("'" + path + "' has no point scalars to contour");
  }
  const auto type = fleet_type(scalars->GetDataType());
  if (!type || scalars->HasStandardMemoryLayout() == 0) {
    throw fleet::error("'" + path + "': scalar array '" +
                       std::string(scalars->GetName() ? scalars->GetName() : "") +
                       "' has a type or layout Fleet does not read (" +
                       scalars->GetDataTypeAsString() + ")");
  }
  if (scalars->GetNumberOfTuples() != image->GetNumberOfPoints()) {
    throw fleet::error("'" + path + "': the scalars do not match the image's points");
  }
  loaded_volume v;
  v.image = image;
  int dims[3];
  image->GetDimensions(dims);
  int extent[6];
  image->GetExtent(extent);
  fleet::volume_view& view = v.view;
  view.data = scalars->GetVoidPointer(0);
  view.type = *type;
  view.components = scalars->GetNumberOfComponents();
  view.component = 0;
  view.dims = {dims[0], dims[1], dims[2]};
  view.extent_begin = {extent[0], extent[2], extent[4]};
  image->GetOrigin(view.origin.data());
  image->GetSpacing(view.spacing.data());
  vtkMatrix3x3* dir = image->GetDirectionMatrix();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) view.direction[r * 3 + c] = dir->GetElement(r, c);
  view.validate();
  if (dims[0] < 2 || dims[1] < 2 || dims[2] < 2) {
    throw fleet::error("'" + path + "' is not a 3D volume (needs >= 2 samples on every axis)");
  }
  double range[2];
  scalars->GetRange(range, 0);
  v.lo = range[0];
  v.hi = range[1];
  v.iso = (range[0] + range[1]) / 2;
  v.description = path + " (" + std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" +
                  std::to_string(dims[2]) + " " + fleet::scalar_type_name(*type) + ")";
  return v;
}

fleet::volume_view strided_view(const fleet::volume_view& volume, int stride) {
  if (stride <= 1) return volume;
  // Fleet's interactive mode does the striding (fleet/interactive.h); an axis too short for the
  // stride takes the largest one it allows, so that it keeps two samples.
  fleet::sample_rate rate{};
  for (int a = 0; a < 3; ++a)
    rate[a] = static_cast<int>(
        std::max<std::int64_t>(1, std::min<std::int64_t>(stride, volume.dims[a] - 1)));
  return fleet::strided_view(volume, rate);
}

namespace {

// Writes the core's output straight into the arrays of a vtkPolyData, keeping them between calls.
class polydata_sink final : public fleet::mesh_sink {
public:
  explicit polydata_sink(vtkPolyData* out) : out_(out) {}

  fleet::mesh_buffers allocate(const fleet::mesh_layout& layout) override {
    layout_ = layout;
    vtkPoints* pts = out_->GetPoints();
    if (pts == nullptr || pts->GetDataType() != VTK_FLOAT) {
      vtkNew<vtkPoints> fresh;
      fresh->SetDataTypeToFloat();
      out_->SetPoints(fresh);
      pts = fresh;
    }
    pts->SetNumberOfPoints(layout.points);
    points_ = vtkFloatArray::SafeDownCast(pts->GetData());
    normals_ = vtkFloatArray::SafeDownCast(out_->GetPointData()->GetNormals());
    if (normals_ == nullptr) {
      normals_ = vtkSmartPointer<vtkFloatArray>::New();
      normals_->SetName("Normals");
      normals_->SetNumberOfComponents(3);
    }
    normals_->SetNumberOfTuples(layout.normals ? layout.points : 0);
    fleet::mesh_buffers b;
    b.points = points_->GetPointer(0);
    b.normals = layout.normals ? normals_->GetPointer(0) : nullptr;
    const vtkIdType ids = vtkIdType(layout.cells) * layout.vertices_per_cell;
    if (layout.points <= std::numeric_limits<std::int32_t>::max()) {
      auto conn = vtkSmartPointer<vtkTypeInt32Array>::New();
      conn->SetNumberOfValues(ids);
      b.cells32 = conn->GetPointer(0);
      connectivity_ = conn;
    } else {
      auto conn = vtkSmartPointer<vtkTypeInt64Array>::New();
      conn->SetNumberOfValues(ids);
      b.cells64 =
          reinterpret_cast<std::int64_t*>(conn->GetPointer(0));  // long long vs long: both 64-bit
      connectivity_ = conn;
    }
    return b;
  }

  void finish() {
    const vtkIdType n = layout_.cells;
    const int k = layout_.vertices_per_cell;
    vtkNew<vtkCellArray> polys;
    if (auto* c32 = vtkTypeInt32Array::SafeDownCast(connectivity_)) {
      vtkNew<vtkTypeInt32Array> offsets;
      offsets->SetNumberOfValues(n + 1);
      for (vtkIdType i = 0; i <= n; ++i) offsets->SetValue(i, std::int32_t(i * k));
      polys->SetData(offsets, c32);
    } else {
      vtkNew<vtkTypeInt64Array> offsets;
      offsets->SetNumberOfValues(n + 1);
      for (vtkIdType i = 0; i <= n; ++i) offsets->SetValue(i, std::int64_t(i) * k);
      polys->SetData(offsets, vtkTypeInt64Array::SafeDownCast(connectivity_));
    }
    out_->SetPolys(polys);
    if (layout_.normals) {
      out_->GetPointData()->SetNormals(normals_);
    }
    points_->Modified();
    normals_->Modified();
    out_->GetPoints()->Modified();
    out_->Modified();
  }

private:
  vtkPolyData* out_;
  fleet::mesh_layout layout_;
  vtkFloatArray* points_ = nullptr;
  vtkSmartPointer<vtkFloatArray> normals_;
  vtkSmartPointer<vtkDataArray> connectivity_;
};

}  // namespace

fleet::contour_stats contour_into(const fleet::volume_view& volume, double iso, vtkPolyData* out,
                                  fleet::contour_workspace& workspace) {
  fleet::contour_options opt;
  opt.values = {iso};
  opt.compute_normals = true;
  opt.compute_scalars = false;
  polydata_sink sink(out);
  const fleet::contour_stats st = fleet::flying_edges_3d(volume, opt, sink, &workspace);
  sink.finish();
  return st;
}

}  // namespace fleet::host
