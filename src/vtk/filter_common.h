// What Fleet's VTK filters share: the SMP backend setting and the progress/abort bridge.
// Internal to fleet::vtk.
#pragma once

#include <vtkAlgorithm.h>

#include <functional>
#include <optional>
#include <string>

#include "fleet/smp.h"

namespace fleet::vtk_adapter {

/// Empty when @p name is "" or a backend compiled in; otherwise the error message (which lists
/// the available backends).
std::string backend_name_error(const std::string& name);

/// The backend and thread count a filter asked for, in force until the result is destroyed;
/// nothing when the filter keeps the process-wide defaults (empty name, 0 threads).
/// @pre backend_name_error(backend) is empty.
std::optional<smp::scoped_backend> filter_smp_scope(const std::string& backend, int threads);

/// A core progress callback that sends @p filter's progress events and stops (returns false)
/// once the filter's abort flag is set.
std::function<bool(double)> progress_bridge(vtkAlgorithm* filter);

}  // namespace fleet::vtk_adapter
