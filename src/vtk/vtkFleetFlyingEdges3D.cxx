// vtkFleetFlyingEdges3D: translates VTK's request into a call of Fleet's core. The checks, the
// array and component and the error handling are the ones every Fleet filter shares
// (filter_common.h); here are the sampling, the interpolated arrays and the row metadata.
#include "fleet/vtk/vtkFleetFlyingEdges3D.h"

#include <vtkContourValues.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <array>

#include "fleet/flying_edges.h"
#include "fleet/flying_edges_2d.h"
#include "fleet/interactive.h"
#include "vtk/filter_common.h"
#include "vtk/image_view.h"
#include "vtk/polydata_sink.h"

namespace va = fleet::vtk_adapter;

vtkStandardNewMacro(vtkFleetFlyingEdges3D);

struct vtkFleetFlyingEdges3D::Internals {
  va::filter_buffers buffers;

  // What the last execution read: the same array, unmodified, at the same rate and mode means
  // only the contour value changed, so the per-row min/max and the averaged level pay off.
  const void* data = nullptr;
  vtkMTimeType array_mtime = 0;
  std::array<std::int64_t, 3> dims{0, 0, 0};
  int component = -1;
  fleet::sample_rate rate{1, 1, 1};
  int mode = 0;
  int repeats = 0;
  std::unique_ptr<fleet::volume_pyramid> pyramid;
  std::unique_ptr<fleet::row_minmax> ranges;

  /// Forgets the metadata when the input or the sampling changed; counts repeats otherwise.
  void track(const fleet::volume_view& full, vtkMTimeType mtime, fleet::sample_rate r, int m) {
    if (full.data != data || mtime != array_mtime || full.dims != dims ||
        full.component != component) {
      pyramid.reset();
      ranges.reset();
      repeats = 0;
    } else if (r != rate || m != mode) {
      ranges.reset();
      repeats = 0;
    } else {
      ++repeats;
    }
    data = full.data;
    array_mtime = mtime;
    dims = full.dims;
    component = full.component;
    rate = r;
    mode = m;
  }

  /// Frees the buffers and the metadata (ReuseBuffers off).
  void release() {
    buffers.release();
    ranges.reset();
    pyramid.reset();
    data = nullptr;
  }
};

void vtkFleetFlyingEdges3D::SetSampleRate(int i, int j, int k) {
  const int r[3] = {std::max(1, i), std::max(1, j), std::max(1, k)};
  if (r[0] != this->SampleRate[0] || r[1] != this->SampleRate[1] || r[2] != this->SampleRate[2]) {
    for (int a = 0; a < 3; ++a) this->SampleRate[a] = r[a];
    this->Modified();
  }
}

vtkFleetFlyingEdges3D::vtkFleetFlyingEdges3D() : Impl(std::make_unique<Internals>()) {
  // The SMP backend's threads start, and the first extraction's memory is faulted in, now,
  // while the pipeline reads its input.
  fleet::prepare_first_extraction();
}
vtkFleetFlyingEdges3D::~vtkFleetFlyingEdges3D() = default;

void vtkFleetFlyingEdges3D::SetBackend(const char* name) {
  va::set_backend(this, this->Backend, name);
}

void vtkFleetFlyingEdges3D::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  va::print_settings(os, indent, this->Backend, this->NumberOfThreads, this->ReuseBuffers);
  os << indent << "SampleRate: " << this->SampleRate[0] << ", " << this->SampleRate[1] << ", "
     << this->SampleRate[2] << "\n";
  os << indent << "SampleMode: " << (this->SampleMode ? "Averaged" : "Strided") << "\n";
}

int vtkFleetFlyingEdges3D::RequestData(vtkInformation*, vtkInformationVector** inputVector,
                                       vtkInformationVector* outputVector) {
  const auto find_scalars = [&] { return this->GetInputArrayToProcess(0, inputVector); };
  const auto contour = [this](const va::contour_request& req) {
    vtkImageData* input = req.input;
    vtkDataArray* scalars = req.scalars;
    const fleet::volume_view& full = req.view;
    // A single slice gives its contour lines (as vtkContourFilter does); fewer than two axes of
    // two samples or more hold no cell at all.
    const bool slice = fleet::image_normal_axis(full) >= 0;
    int thick_axes = 0;
    for (int a = 0; a < 3; ++a) thick_axes += full.dims[a] >= 2;
    if (thick_axes < 2) {
      vtkWarningMacro(<< "input image " << full.dims[0] << " x " << full.dims[1] << " x "
                      << full.dims[2] << " has no cells to contour");
      return;
    }

    // Downsampling: a strided view of the same samples, or the averaged level.
    const fleet::sample_rate rate{this->SampleRate[0], this->SampleRate[1], this->SampleRate[2]};
    const bool lowres = rate != fleet::sample_rate{1, 1, 1};
    bool averaged = lowres && this->SampleMode == VTK_FLEET_SAMPLE_AVERAGED;
    if (averaged && slice) {
      vtkWarningMacro(<< "averaged sample mode needs a volume; a single slice is sampled strided");
      averaged = false;
    }
    Internals& in = *this->Impl;
    // A copied (non-AOS) array is new memory on every execution: never "unchanged".
    in.track(full, req.copy ? 0 : scalars->GetMTime(), rate, averaged ? 1 : 0);
    if (req.copy) in.data = nullptr;
    fleet::volume_view view = full;
    if (averaged) {
      if (!in.pyramid) in.pyramid = std::make_unique<fleet::volume_pyramid>(full);
      view = in.pyramid->level(rate);
    } else if (lowres) {
      view = fleet::strided_view(full, rate);
      for (int a = 0; a < 3; ++a)
        if (full.dims[a] >= 2 && view.dims[a] < 2)
          throw fleet::error("sample rate " + std::to_string(rate[a]) + " leaves axis " +
                             std::to_string(a) + " with fewer than 2 samples");
    }

    fleet::contour_options opt;
    opt.values = req.values;
    opt.compute_normals = this->ComputeNormals != 0;
    opt.compute_gradients = this->ComputeGradients != 0;
    opt.compute_scalars = this->ComputeScalars != 0;
    std::vector<vtkSmartPointer<vtkDataArray>> holders;
    if (this->InterpolateAttributes) {
      opt.interpolate = va::interpolated_arrays(input, scalars, lowres ? &rate : nullptr, holders);
      if (averaged && !opt.interpolate.empty()) {
        vtkWarningMacro(<< "point arrays are not interpolated in averaged sample mode");
        opt.interpolate.clear();
      }
    }

    const auto scope = va::filter_smp_scope(this->Backend, this->NumberOfThreads);
    // VTK's progress events and abort flag, checked between the core's passes.
    opt.progress = req.progress;

    va::polydata_sink sink = req.sink(in.buffers.arrays);
    fleet::contour_stats st;
    if (slice) {
      fleet::contour_2d_options lines;
      lines.values = opt.values;
      lines.compute_scalars = opt.compute_scalars;
      lines.progress = opt.progress;
      st = fleet::flying_edges_2d(view, lines, sink, &in.buffers.workspace);
    } else {
      // From the second execution on an unchanged input: per-row min/max, computed by that
      // execution's first pass from the samples it reads anyway, used by every later one.
      if (in.data && in.repeats >= 1) {
        if (in.ranges && in.ranges->matches(view)) {
          opt.ranges = in.ranges.get();
        } else {
          if (!in.ranges) in.ranges = std::make_unique<fleet::row_minmax>();
          opt.build_ranges = in.ranges.get();
        }
      }
      st = fleet::flying_edges_3d(view, opt, sink, &in.buffers.workspace);
    }
    sink.finish();
    if (!this->ReuseBuffers) in.release();
    this->LastExecutionTime = st.seconds_total;
    this->LastRowsSkipped = st.rows_skipped;
  };
  return va::run_request(this, inputVector, outputVector, this->ContourValues, this->ArrayComponent,
                         find_scalars, contour);
}
