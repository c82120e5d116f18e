// vtkFleetDiscreteFlyingEdges2D: translates VTK's request into a call of
// fleet::label_contours_2d, after the checks every Fleet filter shares (filter_common.h).
#include "fleet/vtk/vtkFleetDiscreteFlyingEdges2D.h"

#include <vtkContourValues.h>
#include <vtkObjectFactory.h>

#include "fleet/label_surfaces.h"
#include "vtk/filter_common.h"
#include "vtk/polydata_sink.h"

namespace va = fleet::vtk_adapter;

vtkStandardNewMacro(vtkFleetDiscreteFlyingEdges2D);

struct vtkFleetDiscreteFlyingEdges2D::Internals {
  va::polydata_arrays arrays;
  fleet::label_workspace workspace;
};

vtkFleetDiscreteFlyingEdges2D::vtkFleetDiscreteFlyingEdges2D() : Impl(std::make_unique<Internals>()) {
  // The SMP backend's threads start now, while the pipeline reads its input.
  fleet::smp::warm_up();
}
vtkFleetDiscreteFlyingEdges2D::~vtkFleetDiscreteFlyingEdges2D() = default;

void vtkFleetDiscreteFlyingEdges2D::SetBackend(const char* name) {
  va::set_backend(this, this->Backend, name);
}

void vtkFleetDiscreteFlyingEdges2D::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  va::print_settings(os, indent, this->Backend, this->NumberOfThreads, this->ReuseBuffers);
}

int vtkFleetDiscreteFlyingEdges2D::RequestData(vtkInformation*, vtkInformationVector** inputVector,
                                               vtkInformationVector* outputVector) {
  Internals& in = *this->Impl;
  const auto find_scalars = [&] { return this->GetInputArrayToProcess(0, inputVector); };
  const auto contour = [this, &in](const va::contour_request& req) {
    fleet::label_options opt;
    opt.select = fleet::label_selection::list;
    opt.labels = req.values;
    opt.compute_scalars = this->ComputeScalars != 0;
    opt.progress = req.progress;
    const auto scope = va::filter_smp_scope(this->Backend, this->NumberOfThreads);
    va::polydata_sink sink = req.sink(in.arrays);
    const fleet::label_surfaces_result res =
        fleet::label_contours_2d(req.view, opt, sink, &in.workspace);
    sink.finish();
    if (!this->ReuseBuffers) {
      in.arrays.clear();
      in.workspace.release();
    }
    this->LastExecutionTime = res.stats.seconds_total;
  };
  return va::run_request(this, inputVector, outputVector, this->ContourValues,
                         this->ArrayComponent, find_scalars, contour);
}
