// Running one of VTK's writers. Internal to fleet_io (the VTK volume and mesh formats).
#pragma once

#include <vtkNew.h>

#include <string>

class vtkDataObject;

namespace fleet::io::detail {

/// Writes @p data to @p file with a new @p Writer, once @p setup(writer) has set its options;
/// returns what Write() returns (1 on success for the writers that report it; nothing for the
/// image writers, which do not).
template <class Writer, class Setup>
auto write_with(const std::string& file, vtkDataObject* data, Setup&& setup) {
  vtkNew<Writer> w;
  w->SetFileName(file.c_str());
  w->SetInputData(data);
  setup(w.Get());
  return w->Write();
}

}  // namespace fleet::io::detail
