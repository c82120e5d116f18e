// A volume from the vtkImageData a VTK reader gives: the point array asked for, checked as VTK
// does not, and kept alive with the image; and the readers that honour an update extent read as
// a box. Internal to fleet_io.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "io/reader_common.h"
#include "io/volume_reader.h"
#include "io/vtk_capture.h"

class vtkAlgorithm;
class vtkImageData;

namespace fleet::io::detail {

/// The volume of one point array of @p image (already read): opt.array, else the active scalars,
/// else the first array. @throw fleet::error for an empty image, a missing array (naming the
/// ones there are), or an unsupported array type.
volume volume_from_image(const std::string& path, vtkImageData* image, const read_options& opt,
                         input_format format);

/// Sets @p reader on @p path, runs it with VTK's messages captured and makes the volume of its
/// output (volume_from_image()).
template <class Reader>
volume read_image(Reader* reader, const std::string& path, const read_options& opt,
                  input_format format) {
  reader->SetFileName(path.c_str());
  update_reader(path, reader);
  return volume_from_image(path, reader->GetOutput(), opt, format);
}

/// The whole extent of @p reader's output (set on @p path), from its information pass alone.
/// @throw fleet::error when the reader fails or gives no samples.
std::array<int, 6> whole_extent(const std::string& path, vtkAlgorithm* reader);

/// volume_info from whole_extent().
volume_info probe_extent(const std::string& path, vtkAlgorithm* reader, input_format format,
                         bool partial_reads);

/// The samples [b, e) of @p info's volume, read by @p reader (its information pass done) through
/// its update extent and cropped to the box.
volume read_extent(const std::string& path, vtkAlgorithm* reader, const read_options& opt,
                   const volume_info& info, const std::array<std::int64_t, 3>& b,
                   const std::array<std::int64_t, 3>& e);

}  // namespace fleet::io::detail
