#include "io/vtk_capture.h"

#include <vtkAlgorithm.h>
#include <vtkObjectFactory.h>

#include <cctype>
#include <exception>

namespace fleet::io::detail {

/// The output window installed while capturing: it keeps what VTK prints.
class capture_window : public vtkOutputWindow {
public:
  static capture_window* New();
  vtkTypeMacro(capture_window, vtkOutputWindow);
  void DisplayText(const char* t) override { other += t ? t : ""; }
  void DisplayErrorText(const char* t) override { errors += t ? t : ""; }
  void DisplayWarningText(const char* t) override { warnings += t ? t : ""; }
  void DisplayGenericWarningText(const char* t) override { warnings += t ? t : ""; }
  void DisplayDebugText(const char*) override {}
  std::string errors, warnings, other;
};
vtkStandardNewMacro(capture_window);

namespace {
std::mutex& capture_mutex() {
  static std::mutex m;
  return m;
}
}  // namespace

capture_vtk_output::capture_vtk_output()
    : lock_(capture_mutex()), window_(vtkSmartPointer<capture_window>::New()) {
  previous_ = vtkOutputWindow::GetInstance();
  vtkOutputWindow::SetInstance(window_);
  // VTK 9 also logs errors to stderr through vtkLogger, beside the output window: silence it
  // while capturing (the message comes back in the exception).
  previous_verbosity_ = vtkLogger::GetCurrentVerbosityCutoff();
  vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
}

capture_vtk_output::~capture_vtk_output() {
  vtkLogger::SetStderrVerbosity(previous_verbosity_);
  vtkOutputWindow::SetInstance(previous_);
}

std::string capture_vtk_output::first_error() const {
  std::string e = window_->errors;
  // VTK's messages look like "ERROR: In /path/x.cxx, line 12\nvtkFoo (0x...): the message".
  const auto paren = e.find("): ");
  if (paren != std::string::npos) e = e.substr(paren + 3);
  while (!e.empty() && std::isspace(static_cast<unsigned char>(e.back()))) e.pop_back();
  const auto nl = e.find('\n');
  if (nl != std::string::npos) e = e.substr(0, nl);
  return e;
}

bool capture_vtk_output::had_error() const { return !window_->errors.empty(); }

void update_reader(const std::string& path, vtkAlgorithm* reader) {
  capture_vtk_output capture;
  try {
    reader->Update();
  } catch (const std::exception& e) {
    fail(path, std::string("the reader failed: ") + e.what());
  }
  if (capture.had_error()) fail(path, capture.first_error());
}

void update_information(const std::string& path, vtkAlgorithm* reader) {
  capture_vtk_output capture;
  reader->UpdateInformation();
  if (capture.had_error()) fail(path, capture.first_error());
}

}  // namespace fleet::io::detail
