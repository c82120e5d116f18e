// vtkFleetFlyingEdges2D: translates VTK's request into a call of Fleet's 2D core. Checks input,
// picks the array and component, and fills the output through a zero-copy sink.
#include "fleet/vtk/vtkFleetFlyingEdges2D.h"

#include <vtkContourValues.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

#include <exception>

#include "fleet/flying_edges_2d.h"
#include "vtk/filter_common.h"
#include "vtk/image_view.h"
#include "vtk/polydata_sink.h"

vtkStandardNewMacro(vtkFleetFlyingEdges2D);

struct vtkFleetFlyingEdges2D::Internals {
  fleet::contour_workspace workspace;
  fleet::vtk_adapter::polydata_arrays arrays;
};

vtkFleetFlyingEdges2D::vtkFleetFlyingEdges2D() : Impl(std::make_unique<Internals>()) {}
vtkFleetFlyingEdges2D::~vtkFleetFlyingEdges2D() = default;

void vtkFleetFlyingEdges2D::SetBackend(const char* name) {
  const std::string value = name ? name : "";
  if (const std::string problem = fleet::vtk_adapter::backend_name_error(value); !problem.empty()) {
    vtkErrorMacro(<< problem);
    return;
  }
  if (value != this->Backend) {
    this->Backend = value;
    this->Modified();
  }
}

int vtkFleetFlyingEdges2D::RequestData(vtkInformation*, vtkInformationVector** inputVector,
                                       vtkInformationVector* outputVector) {
  vtkImageData* input = vtkImageData::GetData(inputVector[0]);
  vtkPolyData* output = vtkPolyData::GetData(outputVector);
  if (!output) {
    vtkErrorMacro(<< "no output poly data");
    return 0;
  }
  if (!input) {
    vtkErrorMacro(<< "input is not a vtkImageData");
    return 0;
  }
  if (input->GetNumberOfPoints() == 0) {
    vtkWarningMacro(<< "input image is empty");
    return 1;
  }
  vtkDataArray* scalars = this->GetInputArrayToProcess(0, inputVector);
  if (!scalars) {
    vtkErrorMacro(<< "no scalar array to contour (see SetInputArrayToProcess)");
    return 0;
  }
  const vtkIdType nvalues = this->ContourValues->GetNumberOfContours();
  if (nvalues < 1) {
    vtkDebugMacro(<< "no contour values");
    return 1;
  }
  try {
    vtkSmartPointer<vtkDataArray> holder;
    const fleet::volume_view view =
        fleet::vtk_adapter::make_volume_view(input, scalars, this->ArrayComponent, holder);
    fleet::contour_2d_options opt;
    opt.values.assign(this->ContourValues->GetValues(),
                      this->ContourValues->GetValues() + nvalues);
    opt.compute_scalars = this->ComputeScalars != 0;
    opt.progress = fleet::vtk_adapter::progress_bridge(this);
    const auto scope = fleet::vtk_adapter::filter_smp_scope(this->Backend, this->NumberOfThreads);
    fleet::vtk_adapter::polydata_sink sink(output, this->Impl->arrays,
                                           scalars->GetName() ? scalars->GetName() : "values",
                                           scalars->GetDataType());
    const fleet::contour_stats st =
        fleet::flying_edges_2d(view, opt, sink, &this->Impl->workspace);
    sink.finish();
    this->LastExecutionTime = st.seconds_total;
  } catch (const fleet::cancelled&) {
    output->Initialize();
    vtkDebugMacro(<< "aborted");
    return 1;
  } catch (const std::exception& e) {
    output->Initialize();
    vtkErrorMacro(<< e.what());
    return 0;
  }
  if (!this->ReuseBuffers) {
    this->Impl->workspace.release();
    this->Impl->arrays.clear();
  }
  return 1;
}

void vtkFleetFlyingEdges2D::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Backend: " << (this->Backend.empty() ? "(default)" : this->Backend) << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "ReuseBuffers: " << (this->ReuseBuffers ? "On" : "Off") << "\n";
}
