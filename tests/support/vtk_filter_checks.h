// What the tests of Fleet's VTK filters share: the grid transform of a vtkImageData (for
// compare_surfaces), a catcher of a VTK object's error and warning messages, and the real MRI
// volume when one is installed.
#pragma once

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkNIFTIImageReader.h>
#include <vtkNew.h>
#include <vtkObject.h>
#include <vtkSmartPointer.h>

#include <string>

#include "fleet/data_gen.h"
#include "support/mesh_compare.h"

namespace fleet::test {

/// Index to world of @p img's points: direction times spacing, from the extent's first index.
inline grid_transform transform_of(vtkImageData* img) {
  grid_transform g;
  const double* d = img->GetDirectionMatrix()->GetData();
  const double* sp = img->GetSpacing();
  const double* o = img->GetOrigin();
  int ext[6];
  img->GetExtent(ext);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) g.A[3 * r + c] = d[3 * r + c] * sp[c];
  for (int r = 0; r < 3; ++r) {
    g.offset[r] = o[r];
    for (int c = 0; c < 3; ++c) g.offset[r] += g.A[3 * r + c] * ext[2 * c];
  }
  return g;
}

/// Counts the error and warning events of a VTK object (vtkErrorMacro, vtkWarningMacro) instead
/// of printing them, and keeps the last message of each kind.
struct error_catcher {
  int errors = 0, warnings = 0;
  std::string last;  ///< the last error message
  std::string last_warning;
  vtkNew<vtkCallbackCommand> cb;

  explicit error_catcher(vtkObject* o) {
    cb->SetClientData(this);
    cb->SetCallback([](vtkObject*, unsigned long event, void* self, void* msg) {
      auto* me = static_cast<error_catcher*>(self);
      const std::string text = msg ? static_cast<const char*>(msg) : "";
      if (event == vtkCommand::ErrorEvent) {
        ++me->errors;
        me->last = text;
      } else {
        ++me->warnings;
        me->last_warning = text;
      }
    });
    o->AddObserver(vtkCommand::ErrorEvent, cb);
    o->AddObserver(vtkCommand::WarningEvent, cb);
  }
};

/// A reader that has read the real MRI volume (fleet::data_gen::find_mri_volume()), or null when
/// no NIfTI volume is installed (the test then skips).
inline vtkSmartPointer<vtkNIFTIImageReader> read_mri_volume() {
  const std::string path = fleet::data_gen::find_mri_volume();
  if (path.empty() || path.find(".nii") == std::string::npos) return nullptr;
  auto reader = vtkSmartPointer<vtkNIFTIImageReader>::New();
  reader->SetFileName(path.c_str());
  reader->Update();
  return reader;
}

}  // namespace fleet::test
