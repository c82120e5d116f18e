// The volume writers on VTK's own (.vti, NIfTI, MetaImage), for write_volume (volume_writer.cpp)
// through the VTK module (vtk_module.h).
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkMetaImageWriter.h>
#include <vtkNIFTIImageWriter.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLImageDataWriter.h>

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "io/vtk_module.h"
#include "io/vtk_write.h"
#include "vtk/vtk_types.h"

namespace fleet::io::detail {
namespace {

/// A vtkImageData placed as @p v (extent, origin, spacing) whose point array "scalars" is @p data,
/// not copied.
vtkSmartPointer<vtkImageData> image_of(const volume_view& v, const std::vector<std::byte>& data) {
  int extent[6];
  for (int a = 0; a < 3; ++a) {
    extent[2 * a] = int(v.extent_begin[a]);
    extent[2 * a + 1] = int(v.extent_begin[a] + v.dims[a] - 1);
  }
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetExtent(extent);
  img->SetSpacing(v.spacing.data());
  img->SetOrigin(v.origin.data());
  vtkSmartPointer<vtkDataArray> a;
  a.TakeReference(vtkDataArray::CreateDataArray(vtk_adapter::to_vtk_type(v.type)));
  a->SetName("scalars");
  a->SetVoidArray(const_cast<std::byte*>(data.data()), v.sample_count(), 1);
  img->GetPointData()->SetScalars(a);
  return img;
}

}  // namespace

bool write_vtk_image(const std::string& tmp, const volume_view& v,
                     const std::vector<std::byte>& data, volume_format f) {
  const vtkSmartPointer<vtkImageData> img = image_of(v, data);
  if (f == volume_format::vti)
    return write_with<vtkXMLImageDataWriter>(
               tmp, img, [](vtkXMLImageDataWriter* w) { w->SetDataModeToAppended(); }) != 0;
  // The MetaImage and NIfTI writers do not report failure: the file is there or not.
  if (f == volume_format::metaimage)
    write_with<vtkMetaImageWriter>(tmp, img, [](vtkMetaImageWriter*) {});
  else
    write_with<vtkNIFTIImageWriter>(tmp, img, [](vtkNIFTIImageWriter*) {});
  return std::filesystem::exists(tmp);
}

}  // namespace fleet::io::detail
