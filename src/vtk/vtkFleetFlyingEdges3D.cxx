// vtkFleetFlyingEdges3D: translates VTK's request into a call of Fleet's core. Checks input,
// picks the array and component, and fills the output through a zero-copy sink.
#include "fleet/vtk/vtkFleetFlyingEdges3D.h"

#include <vtkContourValues.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <exception>
#include <optional>

#include "fleet/flying_edges.h"
#include "fleet/flying_edges_2d.h"
#include "fleet/smp.h"
#include "vtk/filter_common.h"
#include "vtk/image_view.h"
#include "vtk/polydata_sink.h"

vtkStandardNewMacro(vtkFleetFlyingEdges3D);

struct vtkFleetFlyingEdges3D::Internals {
  fleet::contour_workspace workspace;
  fleet::vtk_adapter::polydata_arrays arrays;
};

vtkFleetFlyingEdges3D::vtkFleetFlyingEdges3D() : Impl(std::make_unique<Internals>()) {}
vtkFleetFlyingEdges3D::~vtkFleetFlyingEdges3D() = default;

void vtkFleetFlyingEdges3D::SetBackend(const char* name) {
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

int vtkFleetFlyingEdges3D::RequestData(vtkInformation*, vtkInformationVector** inputVector,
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
    // A single slice gives its contour lines (as vtkContourFilter does); fewer than two axes of
    // two samples or more hold no cell at all.
    const bool slice = fleet::image_normal_axis(view) >= 0;
    int thick_axes = 0;
    for (int a = 0; a < 3; ++a) thick_axes += view.dims[a] >= 2;
    if (thick_axes < 2) {
      vtkWarningMacro(<< "input image " << view.dims[0] << " x " << view.dims[1] << " x "
                      << view.dims[2] << " has no cells to contour");
      return 1;
    }

    fleet::contour_options opt;
    opt.values.assign(this->ContourValues->GetValues(),
                      this->ContourValues->GetValues() + nvalues);
    opt.compute_normals = this->ComputeNormals != 0;
    opt.compute_gradients = this->ComputeGradients != 0;
    opt.compute_scalars = this->ComputeScalars != 0;
    std::vector<vtkSmartPointer<vtkDataArray>> holders;
    if (this->InterpolateAttributes) {
      vtkPointData* pd = input->GetPointData();
      for (int n = 0; n < pd->GetNumberOfArrays(); ++n) {
        vtkDataArray* arr = pd->GetArray(n);
        if (!arr || arr == scalars || !fleet::vtk_adapter::to_fleet_type(arr->GetDataType()))
          continue;  // VTK's filter skips the contoured array and non-numeric arrays too
        vtkSmartPointer<vtkDataArray> h;
        const fleet::volume_view av = fleet::vtk_adapter::make_volume_view(input, arr, 0, h);
        holders.push_back(h);
        fleet::point_array_view pa;
        pa.name = arr->GetName() ? arr->GetName() : "";
        pa.data = av.data;
        pa.type = av.type;
        pa.components = av.components;
        opt.interpolate.push_back(pa);
      }
    }

    const auto scope = fleet::vtk_adapter::filter_smp_scope(this->Backend, this->NumberOfThreads);
    // VTK's progress events and abort flag, checked between the core's passes.
    opt.progress = fleet::vtk_adapter::progress_bridge(this);

    fleet::vtk_adapter::polydata_sink sink(output, this->Impl->arrays,
                                           scalars->GetName() ? scalars->GetName() : "values",
                                           scalars->GetDataType());
    fleet::contour_stats st;
    if (slice) {
      fleet::contour_2d_options lines;
      lines.values = opt.values;
      lines.compute_scalars = opt.compute_scalars;
      lines.progress = opt.progress;
      st = fleet::flying_edges_2d(view, lines, sink, &this->Impl->workspace);
    } else {
      st = fleet::flying_edges_3d(view, opt, sink, &this->Impl->workspace);
    }
    sink.finish();
    this->LastExecutionTime = st.seconds_total;
  } catch (const fleet::cancelled&) {
    output->Initialize();  // aborted (SetAbortExecute): an empty output, not an error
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

void vtkFleetFlyingEdges3D::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Backend: " << (this->Backend.empty() ? "(default)" : this->Backend) << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "ReuseBuffers: " << (this->ReuseBuffers ? "On" : "Off") << "\n";
}
