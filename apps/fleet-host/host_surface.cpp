#include "host_surface.h"

#include "fleet/interactive.h"
#include "fleet/vtk/mesh_polydata.h"

#include <vtkDataArray.h>
#include <vtkMatrix3x3.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkXMLImageDataReader.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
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

fleet::sample_rate host_rate(const fleet::volume_view& volume, int stride) {
  fleet::sample_rate rate{};
  for (int a = 0; a < 3; ++a)
    rate[a] = static_cast<int>(
        std::max<std::int64_t>(1, std::min<std::int64_t>(stride, volume.dims[a] - 1)));
  return rate;
}

std::unique_ptr<fleet::progressive_contour> make_session(const fleet::volume_view& volume,
                                                         int stride, double budget_seconds) {
  fleet::interactive_options io;
  io.mode = fleet::downsample_mode::strided;  // no copy of the volume, no build
  io.preview_rate = host_rate(volume, std::max(1, stride));
  io.frame_budget = budget_seconds;
  io.refine = true;
  io.compute_normals = true;
  io.compute_scalars = false;
  return std::make_unique<fleet::progressive_contour>(volume, io);
}

std::unique_ptr<fleet::slice_session> make_slice_session(const fleet::volume_view& volume,
                                                         int stride, double budget_seconds) {
  fleet::slice_options so;
  so.preview_rate = host_rate(volume, std::max(1, stride));
  so.frame_budget = budget_seconds;
  so.refine = true;
  so.compute_scalars = true;  // the data on the cut, coloured by the lookup table
  so.compute_normals = false;
  return std::make_unique<fleet::slice_session>(volume, so);
}

void show(vtkPolyData* surface, std::shared_ptr<const fleet::triangle_mesh> mesh) {
  // The shallow copy takes the new arrays and lets go of the old ones, whose meshes go back to
  // the session once nothing else holds them. The mapper sees the poly data modified.
  surface->ShallowCopy(fleet::vtk::to_polydata(std::move(mesh)));
}

}  // namespace fleet::host
