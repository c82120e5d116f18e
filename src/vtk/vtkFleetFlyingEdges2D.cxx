// vtkFleetFlyingEdges2D: translates VTK's request into a call of Fleet's 2D core, after the
// checks every Fleet filter shares (filter_common.h), and fills the output through a zero-copy
// sink.
#include "fleet/vtk/vtkFleetFlyingEdges2D.h"

#include <vtkContourValues.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

#include "fleet/flying_edges_2d.h"
#include "vtk/filter_common.h"
#include "vtk/image_view.h"
#include "vtk/polydata_sink.h"

namespace va = fleet::vtk_adapter;

vtkStandardNewMacro(vtkFleetFlyingEdges2D);

struct vtkFleetFlyingEdges2D::Internals {
  va::filter_buffers buffers;
};

vtkFleetFlyingEdges2D::vtkFleetFlyingEdges2D() : Impl(std::make_unique<Internals>()) {
  // The SMP backend's threads start now, while the pipeline reads its input.
  fleet::smp::warm_up();
}
vtkFleetFlyingEdges2D::~vtkFleetFlyingEdges2D() = default;

void vtkFleetFlyingEdges2D::SetBackend(const char* name) {
  va::set_backend(this, this->Backend, name);
}

int vtkFleetFlyingEdges2D::RequestData(vtkInformation*, vtkInformationVector** inputVector,
                                       vtkInformationVector* outputVector) {
  const auto find_scalars = [&] { return this->GetInputArrayToProcess(0, inputVector); };
  const auto contour = [this](const va::contour_request& req) {
    fleet::contour_2d_options opt;
    opt.values = req.values;
    opt.compute_scalars = this->ComputeScalars != 0;
    opt.progress = req.progress;
    const auto scope = va::filter_smp_scope(this->Backend, this->NumberOfThreads);
    va::filter_buffers& buffers = this->Impl->buffers;
    va::polydata_sink sink = req.sink(buffers.arrays);
    const fleet::contour_stats st = fleet::flying_edges_2d(req.view, opt, sink, &buffers.workspace);
    sink.finish();
    if (!this->ReuseBuffers) buffers.release();
    this->LastExecutionTime = st.seconds_total;
  };
  return va::run_request(this, inputVector, outputVector, this->ContourValues, this->ArrayComponent,
                         find_scalars, contour);
}

void vtkFleetFlyingEdges2D::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  va::print_settings(os, indent, this->Backend, this->NumberOfThreads, this->ReuseBuffers);
}
