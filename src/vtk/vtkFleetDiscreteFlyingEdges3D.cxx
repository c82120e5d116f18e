// vtkFleetDiscreteFlyingEdges3D: translates VTK's request into a call of fleet::label_surfaces.
// The checks, the array and component and the error handling are the ones every Fleet filter
// shares (filter_common.h); here are only the label options.
#include "fleet/vtk/vtkFleetDiscreteFlyingEdges3D.h"

#include <vtkContourValues.h>
#include <vtkObjectFactory.h>

#include "fleet/flying_edges.h"
#include "fleet/label_surfaces.h"
#include "vtk/filter_common.h"
#include "vtk/polydata_sink.h"

namespace va = fleet::vtk_adapter;

vtkStandardNewMacro(vtkFleetDiscreteFlyingEdges3D);

struct vtkFleetDiscreteFlyingEdges3D::Internals {
  va::polydata_arrays arrays;
  fleet::label_workspace workspace;
  bool warned_interpolate = false;

  void release() {
    arrays.clear();
    workspace.release();
  }
};

vtkFleetDiscreteFlyingEdges3D::vtkFleetDiscreteFlyingEdges3D() : Impl(std::make_unique<Internals>()) {
  // The SMP backend's threads start, and the first extraction's memory is faulted in, now,
  // while the pipeline reads its input.
  fleet::prepare_first_extraction();
}
vtkFleetDiscreteFlyingEdges3D::~vtkFleetDiscreteFlyingEdges3D() = default;

void vtkFleetDiscreteFlyingEdges3D::SetBackend(const char* name) {
  va::set_backend(this, this->Backend, name);
}

void vtkFleetDiscreteFlyingEdges3D::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  va::print_settings(os, indent, this->Backend, this->NumberOfThreads, this->ReuseBuffers);
  os << indent << "SharedBoundaries: " << (this->SharedBoundaries ? "On" : "Off") << "\n";
}

int vtkFleetDiscreteFlyingEdges3D::RequestData(vtkInformation*,
                                               vtkInformationVector** inputVector,
                                               vtkInformationVector* outputVector) {
  Internals& in = *this->Impl;
  if (this->InterpolateAttributes && this->SharedBoundaries) {
    if (!in.warned_interpolate)
      vtkWarningMacro(<< "InterpolateAttributes is ignored with SharedBoundaries on");
    in.warned_interpolate = true;
  }
  const auto find_scalars = [&] { return this->GetInputArrayToProcess(0, inputVector); };
  const auto contour = [this, &in](const va::contour_request& req) {
    fleet::label_options opt;
    opt.select = fleet::label_selection::list;
    opt.labels = req.values;
    opt.compute_normals = this->ComputeNormals != 0;
    opt.compute_gradients = this->ComputeGradients != 0;
    opt.compute_scalars = this->ComputeScalars != 0;
    opt.shared_boundaries = this->SharedBoundaries;
    opt.progress = req.progress;  // VTK's progress events and abort flag, between passes
    std::vector<vtkSmartPointer<vtkDataArray>> holders;  // AOS copies of the arrays
    if (this->InterpolateAttributes && !this->SharedBoundaries)
      opt.interpolate = va::interpolated_arrays(req.input, req.scalars, nullptr, holders);
    const auto scope = va::filter_smp_scope(this->Backend, this->NumberOfThreads);
    va::polydata_sink sink = req.sink(in.arrays);
    const fleet::label_surfaces_result res =
        fleet::label_surfaces(req.view, opt, sink, &in.workspace);
    sink.finish();
    if (!this->ReuseBuffers) in.release();
    this->LastExecutionTime = res.stats.seconds_total;
  };
  return va::run_request(this, inputVector, outputVector, this->ContourValues,
                         this->ArrayComponent, find_scalars, contour);
}
