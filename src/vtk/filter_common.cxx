#include "vtk/filter_common.h"

#include <vtkSetGet.h>

#include <exception>

#include <vtkPointData.h>

#include "fleet/interactive.h"
#include "vtk/image_view.h"

namespace fleet::vtk_adapter {

namespace {

/// Empty when @p name is "" or a backend compiled in; otherwise the error message.
std::string backend_name_error(const std::string& name) {
  if (name.empty()) return {};
  try {
    smp::parse_backend(name);
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

/// A core progress callback that sends @p filter's progress events and stops (returns false)
/// once the filter's abort flag is set.
std::function<bool(double)> progress_bridge(vtkAlgorithm* filter) {
  return [filter](double fraction) {
    filter->UpdateProgress(fraction);
    return !filter->GetAbortExecute();
  };
}

}  // namespace

void set_backend(vtkObject* filter, std::string& backend, const char* name) {
  // "default" is the name ParaView's menu shows for the process-wide default.
  std::string value = name ? name : "";
  if (value == "default") value.clear();
  if (const std::string problem = backend_name_error(value); !problem.empty()) {
    vtkErrorWithObjectMacro(filter, << problem);
    return;
  }
  if (value != backend) {
    backend = value;
    filter->Modified();
  }
}

std::optional<smp::scoped_backend> filter_smp_scope(const std::string& backend, int threads) {
  if (backend.empty() && threads <= 0) return std::nullopt;
  return std::optional<smp::scoped_backend>(
      std::in_place, backend.empty() ? smp::current_backend() : smp::parse_backend(backend),
      threads);
}

void print_settings(std::ostream& os, vtkIndent indent, const std::string& backend, int threads,
                    bool reuse_buffers) {
  os << indent << "Backend: " << (backend.empty() ? "(default)" : backend) << "\n";
  os << indent << "NumberOfThreads: " << threads << "\n";
  os << indent << "ReuseBuffers: " << (reuse_buffers ? "On" : "Off") << "\n";
}

polydata_sink contour_request::sink(polydata_arrays& cache) const {
  return polydata_sink(output, cache, scalars->GetName(), scalars->GetDataType());
}

int run_request(vtkAlgorithm* filter, vtkInformationVector** inputs, vtkInformationVector* outputs,
                vtkContourValues* values, int component,
                const std::function<vtkDataArray*()>& find_scalars,
                const std::function<void(const contour_request&)>& contour) {
  contour_request r;
  r.input = vtkImageData::GetData(inputs[0]);
  r.output = vtkPolyData::GetData(outputs);
  if (!r.output) {
    vtkErrorWithObjectMacro(filter, << "no output poly data");
    return 0;
  }
  if (!r.input) {
    vtkErrorWithObjectMacro(filter, << "input is not a vtkImageData");
    return 0;
  }
  if (r.input->GetNumberOfPoints() == 0) {
    vtkWarningWithObjectMacro(filter, << "input image is empty");
    return 1;
  }
  r.scalars = find_scalars();
  if (!r.scalars) {
    vtkErrorWithObjectMacro(filter, << "no scalar array to contour (see SetInputArrayToProcess)");
    return 0;
  }
  if (values) {  // null for a filter that contours no value (the plane cutter)
    const vtkIdType n = values->GetNumberOfContours();
    if (n < 1) {
      vtkDebugWithObjectMacro(filter, << "no contour values");
      return 1;
    }
    r.values.assign(values->GetValues(), values->GetValues() + n);
  }
  try {
    r.view = make_volume_view(r.input, r.scalars, component, r.copy);
    r.progress = progress_bridge(filter);
    contour(r);
    return 1;
  } catch (const fleet::cancelled&) {
    r.output->Initialize();  // aborted (SetAbortExecute): an empty output, not an error
    vtkDebugWithObjectMacro(filter, << "aborted");
    return 1;
  } catch (const std::exception& e) {
    r.output->Initialize();
    vtkErrorWithObjectMacro(filter, << e.what());
    return 0;
  }
}

std::vector<point_array_view> interpolated_arrays(vtkImageData* input, vtkDataArray* scalars,
                                                 const sample_rate* rate,
                                                 std::vector<vtkSmartPointer<vtkDataArray>>& holders) {
  std::vector<point_array_view> out;
  vtkPointData* pd = input->GetPointData();
  for (int n = 0; n < pd->GetNumberOfArrays(); ++n) {
    vtkDataArray* arr = pd->GetArray(n);
    if (!arr || arr == scalars || !to_fleet_type(arr->GetDataType()))
      continue;  // VTK's filters skip the contoured array and non-numeric arrays too
    vtkSmartPointer<vtkDataArray> h;
    volume_view av = make_volume_view(input, arr, 0, h);
    if (rate) av = strided_view(av, *rate);  // the same samples as the scalars
    holders.push_back(h);
    point_array_view pa;
    pa.name = arr->GetName() ? arr->GetName() : "";
    pa.data = av.data;
    pa.type = av.type;
    pa.components = av.components;
    pa.increments = av.increments;
    out.push_back(pa);
  }
  return out;
}

}  // namespace fleet::vtk_adapter
