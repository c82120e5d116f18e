// What Fleet's VTK filters share, so that each filter's RequestData holds only what is its own:
// the Fleet settings (SMP backend, threads, buffer reuse), the memory kept between executions,
// the request's preamble (input checks, the array, the contour values), the progress/abort
// bridge and the translation of the core's errors into a failed request. Internal to fleet::vtk.
//
// The Set/Get methods themselves stay declared in each class header (vtkSetMacro style): VTK's
// wrapping tools read the methods, their documentation and their value ranges from there.
#pragma once

#include <vtkAlgorithm.h>
#include <vtkContourValues.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkIndent.h>
#include <vtkInformationVector.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "fleet/flying_edges.h"
#include "fleet/interactive.h"  // fleet::sample_rate
#include "fleet/smp.h"
#include "fleet/volume.h"
#include "vtk/polydata_sink.h"

namespace fleet::vtk_adapter {

// --- The Fleet settings: SetBackend, SetNumberOfThreads, SetReuseBuffers -----------------------

/// A filter's SetBackend(@p name): stores @p name (nullptr and "default" as "") in @p backend and calls
/// @p filter's Modified() when it changes. A name that is neither "" nor a backend compiled in
/// is reported with vtkErrorMacro on @p filter (the message lists the available backends) and
/// leaves @p backend unchanged.
void set_backend(vtkObject* filter, std::string& backend, const char* name);

/// The backend and thread count a filter asked for, in force until the result is destroyed;
/// nothing when the filter keeps the process-wide defaults (empty name, 0 threads).
/// @pre @p backend is "" or a backend compiled in (as set_backend keeps it).
std::optional<smp::scoped_backend> filter_smp_scope(const std::string& backend, int threads);

/// The PrintSelf lines of those settings.
void print_settings(std::ostream& os, vtkIndent indent, const std::string& backend, int threads,
                    bool reuse_buffers);

/// The memory a filter keeps between executions while ReuseBuffers is on: the core's scratch
/// and the output arrays (polydata_arrays).
struct filter_buffers {
  contour_workspace workspace;
  polydata_arrays arrays;

  /// Frees both (ReuseBuffers off).
  void release() {
    workspace.release();
    arrays.clear();
  }
};

// --- The request ---------------------------------------------------------------------------------

/// What a filter's RequestData contours, once the checks that every Fleet filter makes passed.
struct contour_request {
  vtkImageData* input = nullptr;
  vtkPolyData* output = nullptr;
  vtkDataArray* scalars = nullptr;
  /// The contour values (at least one).
  std::vector<double> values;
  /// The chosen component of scalars, placed as input is placed.
  volume_view view;
  /// The contiguous copy that view reads when scalars does not store its tuples as one array
  /// (VTK's AOS layout); null when view reads scalars itself.
  vtkSmartPointer<vtkDataArray> copy;
  /// The core's progress callback: the filter's progress events and abort flag.
  std::function<bool(double)> progress;

  /// A sink that fills output from @p cache, the per-point values named (or unnamed) and typed
  /// as scalars.
  polydata_sink sink(polydata_arrays& cache) const;
};

/// A Fleet filter's RequestData. First the checks, in this order: a vtkPolyData output and a
/// vtkImageData input (else an error and 0), a non-empty image (else a warning and 1), the
/// scalar array that @p find_scalars returns (the filter's GetInputArrayToProcess(0, ...),
/// protected in vtkAlgorithm; else an error and 0), one contour value in @p values at least
/// (else 1; @p values null: none needed, the request's values are empty). Then @p contour runs on the request, its view made of component @p component, and
/// the request succeeds (1), except for the core's exceptions: fleet::cancelled (the abort flag)
/// leaves an empty output and succeeds; any other exception (a bad component or array type, a
/// core error) is reported with vtkErrorMacro, leaves an empty output and fails (0).
/// Everything is reported on @p filter with VTK's macros.
int run_request(vtkAlgorithm* filter, vtkInformationVector** inputs, vtkInformationVector* outputs,
                vtkContourValues* values, int component,
                const std::function<vtkDataArray*()>& find_scalars,
                const std::function<void(const contour_request&)>& contour);

/// The point arrays of @p input that VTK's filters interpolate with InterpolateAttributes (every
/// numeric array but @p scalars), as views for the core, every (*rate)-th sample when @p rate is
/// not null (a strided view, as the scalars'); @p holders keeps the contiguous copies of arrays
/// not stored as one block (VTK's AOS layout) alive.
/// @throw fleet::error as make_volume_view.
std::vector<point_array_view> interpolated_arrays(vtkImageData* input, vtkDataArray* scalars,
                                                 const sample_rate* rate,
                                                 std::vector<vtkSmartPointer<vtkDataArray>>& holders);

}  // namespace fleet::vtk_adapter
