// VTK's readers report most problems by printing through vtkOutputWindow (and vtkLogger) and
// returning an empty or partly filled image. These pieces collect what they print while they run,
// so that it becomes the message of a fleet::error. Internal to fleet_io.
#pragma once

#include <mutex>
#include <string>

#include <vtkLogger.h>
#include <vtkOutputWindow.h>
#include <vtkSmartPointer.h>

#include "io/reader_common.h"

class vtkAlgorithm;

namespace fleet::io::detail {

class capture_window;

/// Collects VTK's messages for its lifetime. One at a time (the output window is process-wide):
/// a second one waits for the first to end.
class capture_vtk_output {
public:
  capture_vtk_output();
  ~capture_vtk_output();
  capture_vtk_output(const capture_vtk_output&) = delete;
  capture_vtk_output& operator=(const capture_vtk_output&) = delete;
  /// The first error VTK printed, without VTK's "ERROR: In file, line N\nclass (0x...): " prefix.
  std::string first_error() const;
  bool had_error() const;

private:
  std::lock_guard<std::mutex> lock_;
  vtkSmartPointer<vtkOutputWindow> previous_;
  vtkSmartPointer<capture_window> window_;
  vtkLogger::Verbosity previous_verbosity_ = vtkLogger::VERBOSITY_WARNING;
};

/// Runs @p reader->Update() with VTK's messages captured; any error it printed, and any exception
/// that escapes it (VTK's bundled parsers throw std::logic_error on some corrupt files), becomes a
/// fleet::error naming @p path.
void update_reader(const std::string& path, vtkAlgorithm* reader);

/// @p reader->UpdateInformation() likewise.
void update_information(const std::string& path, vtkAlgorithm* reader);

/// @throw fleet::error "not a <what> file" unless @p reader says it can read @p path (what it
///        prints meanwhile is dropped).
template <class Reader>
void check_can_read(Reader* reader, const std::string& path, const std::string& what) {
  capture_vtk_output capture;
  if (!reader->CanReadFile(path.c_str())) fail(path, "not a " + what + " file");
}

}  // namespace fleet::io::detail
