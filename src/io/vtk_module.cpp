// The entry of fleet_io_vtk_objects: the table fleet_io's vtk() hands out (vtk_module.h).
#include <vtkBase64Utilities.h>

#include "io/vtk_module.h"

namespace fleet::io::detail {

#if FLEET_HAVE_VOLUME_READERS
// Defined beside their formats' readers and writers (vtk_image_writer.cpp).
bool write_vtk_image(const std::string& tmp, const volume_view& v,
                     const std::vector<std::byte>& data, volume_format f);
#endif

namespace {

const format_reader& vtk_reader(input_format f) {
  switch (f) {
#if FLEET_HAVE_VOLUME_READERS
    case input_format::vti: return vti_reader;
    case input_format::pvti: return pvti_reader;
    case input_format::vtk_legacy: return vtk_legacy_reader;
    case input_format::nifti: return nifti_reader;
    case input_format::dicom: return dicom_reader;
#endif
    default: throw error("fleet: this build does not read this format through VTK");
  }
}

#if !FLEET_HAVE_VOLUME_READERS
bool write_vtk_image(const std::string&, const volume_view&, const std::vector<std::byte>&,
                     volume_format) {
  throw error("fleet: this build writes no volumes");
}
#endif

std::size_t base64(const unsigned char* in, std::size_t n, unsigned char* out) {
  return vtkBase64Utilities::Encode(in, static_cast<unsigned long>(n), out);
}

}  // namespace
}  // namespace fleet::io::detail

const fleet::io::detail::vtk_functions* fleet_io_vtk_functions() {
  namespace d = fleet::io::detail;
  static constexpr d::vtk_functions functions{d::vtk_reader, d::write_vtk_mesh, d::write_vtk_image,
                                              d::base64};
  return &functions;
}
