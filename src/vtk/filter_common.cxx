#include "vtk/filter_common.h"

#include <exception>

namespace fleet::vtk_adapter {

std::string backend_name_error(const std::string& name) {
  if (name.empty()) return {};
  try {
    smp::parse_backend(name);
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

std::optional<smp::scoped_backend> filter_smp_scope(const std::string& backend, int threads) {
  if (backend.empty() && threads <= 0) return std::nullopt;
  return std::optional<smp::scoped_backend>(
      std::in_place, backend.empty() ? smp::current_backend() : smp::parse_backend(backend),
      threads);
}

std::function<bool(double)> progress_bridge(vtkAlgorithm* filter) {
  return [filter](double fraction) {
    filter->UpdateProgress(fraction);
    return !filter->GetAbortExecute();
  };
}

}  // namespace fleet::vtk_adapter
