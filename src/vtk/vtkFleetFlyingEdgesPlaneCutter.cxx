// vtkFleetFlyingEdgesPlaneCutter: translates VTK's request into a call of fleet::cut_plane. The
// checks, the array and component, the interpolated arrays and the error handling are the ones
// every Fleet filter shares (filter_common.h); here are the plane and the sampling.
#include "fleet/vtk/vtkFleetFlyingEdgesPlaneCutter.h"

#include <vtkImageData.h>
#include <vtkObjectFactory.h>
#include <vtkPlane.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <string>
#include <vector>

#include "fleet/interactive.h"
#include "fleet/plane_cut.h"
#include "vtk/filter_common.h"
#include "vtk/polydata_sink.h"

namespace va = fleet::vtk_adapter;

vtkStandardNewMacro(vtkFleetFlyingEdgesPlaneCutter);

struct vtkFleetFlyingEdgesPlaneCutter::Internals {
  fleet::plane_cut_workspace workspace;
  va::polydata_arrays arrays;
};

vtkFleetFlyingEdgesPlaneCutter::vtkFleetFlyingEdgesPlaneCutter() : Impl(std::make_unique<Internals>()) {
  // The SMP backend's threads start now, while the pipeline reads its input.
  fleet::smp::warm_up();
}
vtkFleetFlyingEdgesPlaneCutter::~vtkFleetFlyingEdgesPlaneCutter() = default;

void vtkFleetFlyingEdgesPlaneCutter::SetBackend(const char* name) {
  va::set_backend(this, this->Backend, name);
}

void vtkFleetFlyingEdgesPlaneCutter::SetSampleRate(int i, int j, int k) {
  const int r[3] = {std::max(1, i), std::max(1, j), std::max(1, k)};
  if (r[0] != this->SampleRate[0] || r[1] != this->SampleRate[1] || r[2] != this->SampleRate[2]) {
    for (int a = 0; a < 3; ++a) this->SampleRate[a] = r[a];
    this->Modified();
  }
}

void vtkFleetFlyingEdgesPlaneCutter::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  va::print_settings(os, indent, this->Backend, this->NumberOfThreads, this->ReuseBuffers);
  os << indent << "SampleRate: " << this->SampleRate[0] << ", " << this->SampleRate[1] << ", "
     << this->SampleRate[2] << "\n";
}

int vtkFleetFlyingEdgesPlaneCutter::RequestData(vtkInformation*, vtkInformationVector** inputVector,
                                                vtkInformationVector* outputVector) {
  const auto find_scalars = [&] { return this->GetInputArrayToProcess(0, inputVector); };
  const auto cut = [this](const va::contour_request& req) {
    if (!this->Plane) throw fleet::error("cutting requires a vtkPlane (SetPlane)");
    const fleet::volume_view& full = req.view;
    for (int a = 0; a < 3; ++a)
      if (full.dims[a] < 2)
        throw fleet::error("cutting requires 3D data: the input image is " +
                           std::to_string(full.dims[0]) + " x " + std::to_string(full.dims[1]) +
                           " x " + std::to_string(full.dims[2]));
    const fleet::sample_rate rate{this->SampleRate[0], this->SampleRate[1], this->SampleRate[2]};
    const bool lowres = rate != fleet::sample_rate{1, 1, 1};
    fleet::volume_view view = full;
    if (lowres) {
      view = fleet::strided_view(full, rate);
      for (int a = 0; a < 3; ++a)
        if (view.dims[a] < 2)
          throw fleet::error("sample rate " + std::to_string(rate[a]) + " leaves axis " +
                             std::to_string(a) + " with fewer than 2 samples");
    }

    fleet::plane_cut_options opt;
    this->Plane->GetOrigin(opt.origin.data());
    this->Plane->GetNormal(opt.normal.data());
    opt.compute_normals = this->ComputeNormals != 0;
    opt.compute_scalars = true;  // VTK's cutter always interpolates the scalars
    std::vector<vtkSmartPointer<vtkDataArray>> holders;
    if (this->InterpolateAttributes)
      opt.interpolate = va::interpolated_arrays(req.input, req.scalars, lowres ? &rate : nullptr, holders);
    const auto scope = va::filter_smp_scope(this->Backend, this->NumberOfThreads);
    opt.progress = req.progress;

    Internals& in = *this->Impl;
    va::polydata_sink sink = req.sink(in.arrays);
    const fleet::plane_cut_stats st = fleet::cut_plane(view, opt, sink, &in.workspace);
    sink.finish();
    if (!this->ReuseBuffers) {
      in.workspace.release();
      in.arrays.clear();
    }
    this->LastExecutionTime = st.seconds_total;
    this->LastCutCells = st.cut_cells;
  };
  return va::run_request(this, inputVector, outputVector, nullptr, this->ArrayComponent,
                         find_scalars, cut);
}
