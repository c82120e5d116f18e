#include "io/vtk_image_volume.h"

#include <vtkAlgorithm.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <memory>
#include <string>

#include "vtk/image_view.h"

namespace fleet::io::detail {
namespace {

/// What a VTK-read volume keeps alive.
struct vtk_owner {
  vtkSmartPointer<vtkImageData> image;
  vtkSmartPointer<vtkDataArray> holder;  // a contiguous copy of a non-AOS array
};

bool numeric(vtkDataArray* a) {
  return a && vtk_adapter::to_fleet_type(a->GetDataType()).has_value();
}

}  // namespace

volume volume_from_image(const std::string& path, vtkImageData* image, const read_options& opt,
                         input_format format) {
  if (!image || image->GetNumberOfPoints() == 0)
    fail(path,
         "the file holds no image data (empty, truncated or not in the format its name says)");
  vtkPointData* pd = image->GetPointData();
  volume out;
  out.format = format;
  for (int n = 0; n < pd->GetNumberOfArrays(); ++n)
    if (vtkDataArray* a = pd->GetArray(n); a && a->GetName())
      out.available_arrays.push_back(a->GetName());
  vtkDataArray* array = nullptr;
  if (!opt.array.empty()) {
    array = pd->GetArray(opt.array.c_str());
    if (!array) {
      std::string names;
      for (const auto& n : out.available_arrays) names += (names.empty() ? "" : ", ") + n;
      fail(path, "no point array named '" + opt.array +
                     "' (the file has: " + (names.empty() ? "none" : names) + ")");
    }
  } else {
    array = pd->GetScalars();
    for (int n = 0; !array && n < pd->GetNumberOfArrays(); ++n)
      if (pd->GetArray(n)) array = pd->GetArray(n);
    if (!array) fail(path, "the image has no point data array to contour");
  }
  if (!numeric(array))
    fail(path, std::string("array '") + (array->GetName() ? array->GetName() : "") +
                   "' has unsupported type " + array->GetDataTypeAsString() +
                   " (Fleet reads int8 ... uint64, float and double)");
  auto owner = std::make_shared<vtk_owner>();
  owner->image = image;
  try {
    out.view = vtk_adapter::make_volume_view(image, array, 0, owner->holder);
    // VTK reads any spacing and direction matrix; the core takes only a placement it can
    // invert, so a file with another is refused here, naming what is wrong.
    out.view.validate();
  } catch (const error& e) {
    std::string why = e.what();
    if (why.rfind("fleet: ", 0) == 0) why.erase(0, 7);  // fail() names Fleet and the file
    fail(path, why);
  }
  out.array_name = array->GetName() ? array->GetName() : "";
  out.size_bytes = std::size_t(array->GetNumberOfValues()) * std::size_t(array->GetDataTypeSize());
  out.owner = owner;
  return out;
}

std::array<int, 6> whole_extent(const std::string& path, vtkAlgorithm* reader) {
  update_information(path, reader);
  std::array<int, 6> w{0, -1, 0, -1, 0, -1};
  vtkInformation* info = reader->GetOutputInformation(0);
  if (!info || !info->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
    fail(path, "the reader gives no extent (not an image file?)");
  info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), w.data());
  for (int a = 0; a < 3; ++a)
    if (w[2 * a + 1] < w[2 * a]) fail(path, "the file holds no samples");
  return w;
}

volume_info probe_extent(const std::string& path, vtkAlgorithm* reader, input_format format,
                         bool partial_reads) {
  const auto w = whole_extent(path, reader);
  volume_info info;
  info.format = format;
  info.partial_reads = partial_reads;
  for (int a = 0; a < 3; ++a) {
    info.dims[a] = std::int64_t(w[2 * a + 1]) - w[2 * a] + 1;
    info.extent_begin[a] = w[2 * a];
  }
  return info;
}

volume read_extent(const std::string& path, vtkAlgorithm* reader, const read_options& opt,
                   const volume_info& info, const std::array<std::int64_t, 3>& b,
                   const std::array<std::int64_t, 3>& e) {
  int ext[6];
  for (int a = 0; a < 3; ++a) {
    ext[2 * a] = static_cast<int>(info.extent_begin[a] + b[a]);
    ext[2 * a + 1] = static_cast<int>(info.extent_begin[a] + e[a] - 1);
  }
  {
    capture_vtk_output capture;
    reader->UpdateExtent(ext);
    if (capture.had_error()) fail(path, capture.first_error());
  }
  auto* image = vtkImageData::SafeDownCast(reader->GetOutputDataObject(0));
  return crop(path, volume_from_image(path, image, opt, info.format), info.extent_begin, b, e);
}

}  // namespace fleet::io::detail
