// vtkFleetSurfacePicker: translates VTK's pick requests (a display position through the camera,
// a 3D ray from a pose) into fleet::pick_surface calls on a vtkFleetFlyingEdges3D's input, and
// maps the hit back to the filter's output triangle.
#include "fleet/vtk/vtkFleetSurfacePicker.h"

#include <vtkCamera.h>
#include <vtkCommand.h>
#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkDataObject.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkRenderer.h>
#include <vtkTransform.h>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <vector>

#include "fleet/interactive.h"
#include "fleet/pick.h"
#include "fleet/vtk/vtkFleetFlyingEdges3D.h"
#include "pick/pick_cells.h"
#include "pick/pick_geometry.h"
#include "vtk/image_view.h"

namespace va = fleet::vtk_adapter;

vtkStandardNewMacro(vtkFleetSurfacePicker);
vtkCxxSetObjectMacro(vtkFleetSurfacePicker, SurfaceFilter, vtkFleetFlyingEdges3D);

struct vtkFleetSurfacePicker::Internals {
  // Row ranges of the last input (UseRowRanges), and what they were built from.
  std::unique_ptr<fleet::row_minmax> ranges;
  vtkMTimeType ranges_time = 0;
};

vtkFleetSurfacePicker::vtkFleetSurfacePicker() : Impl(std::make_unique<Internals>()) {}

vtkFleetSurfacePicker::~vtkFleetSurfacePicker() { this->SetSurfaceFilter(nullptr); }

void vtkFleetSurfacePicker::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  os << indent << "SurfaceFilter: " << static_cast<void*>(this->SurfaceFilter) << "\n";
  os << indent << "UseRowRanges: " << this->UseRowRanges << "\n";
  os << indent << "PickNormal: " << this->PickNormal[0] << ", " << this->PickNormal[1] << ", "
     << this->PickNormal[2] << "\n";
  os << indent << "CellId: " << this->CellId << "\n";
  os << indent << "PickedValue: " << this->PickedValue << "\n";
}

void vtkFleetSurfacePicker::Initialize() {
  this->Superclass::Initialize();
  for (int a = 0; a < 3; ++a) {
    this->PickNormal[a] = 0.0;
    this->CellIJK[a] = 0;
  }
  this->CellId = -1;
  this->PickedValue = 0.0;
  this->PickDistance = 0.0;
}

namespace {

/// The filter's array to process: the named one it was told (SetInputArrayToProcess), or the
/// point scalars. (vtkAlgorithm::GetInputArrayToProcess is protected.)
vtkDataArray* filter_array(vtkFleetFlyingEdges3D* f, vtkImageData* image) {
  vtkPointData* pd = image->GetPointData();
  vtkInformation* info = f->GetInputArrayInformation(0);
  if (info && info->Has(vtkDataObject::FIELD_NAME())) {
    if (vtkDataArray* a = pd->GetArray(info->Get(vtkDataObject::FIELD_NAME()))) return a;
  }
  if (info && info->Has(vtkDataObject::FIELD_ATTRIBUTE_TYPE())) {
    if (vtkDataArray* a = pd->GetAttribute(info->Get(vtkDataObject::FIELD_ATTRIBUTE_TYPE())))
      return a;
  }
  return pd->GetScalars();
}

using key = std::array<std::int64_t, 4>;  // (value index, k, j, i): the output's triangle order

/// Finds the hit's triangle in the filter's output (see the class comment), or -1.
class output_search {
public:
  output_search(vtkPolyData* out, const fleet::volume_view& view, const std::vector<double>& values)
      : out_(out), view_(view), values_(values), pg_(fleet::detail::make_pick_geometry(view)) {}

  vtkIdType find(std::size_t value_index, const fleet::surface_hit& h) {
    if (!out_ || !out_->GetPolys() || out_->GetNumberOfPolys() != out_->GetNumberOfCells())
      return -1;
    vtkPoints* pts = out_->GetPoints();
    if (!pts || pts->GetDataType() != VTK_FLOAT) return -1;
    points_ = static_cast<const float*>(pts->GetVoidPointer(0));
    npoints_ = pts->GetNumberOfPoints();
    if (values_.size() > 1) {
      scalars_ = out_->GetPointData()->GetScalars();
      if (!scalars_) return -1;
    }
    const key target = {static_cast<std::int64_t>(value_index), h.cell[2] - view_.extent_begin[2],
                        h.cell[1] - view_.extent_begin[1], h.cell[0] - view_.extent_begin[0]};
    // Lower bound of target among the triangles.
    vtkIdType lo = 0, hi = out_->GetNumberOfPolys();
    while (lo < hi) {
      const vtkIdType mid = lo + (hi - lo) / 2;
      // A probe whose cell is ambiguous (a degenerate triangle that two cells both make) is
      // replaced by the next one that is not.
      vtkIdType p = mid;
      std::optional<key> k;
      bool ambiguous = true;
      for (; p < hi; ++p) {
        k = key_of(p, ambiguous);
        if (!k) return -1;
        if (!ambiguous) break;
      }
      if (ambiguous) hi = mid;
      else if (*k < target) lo = p + 1;
      else hi = p;
    }
    // The triangle itself, checked bitwise; near it when a degenerate triangle on a cell face
    // misled a probe.
    const vtkIdType guess = lo + h.triangle;
    for (vtkIdType d = 0; d <= 64; ++d)
      for (const vtkIdType c : {guess - d, guess + d})
        if (c >= 0 && c < out_->GetNumberOfPolys() && same_points(c, h.vertices)) return c;
    return -1;
  }

private:
  bool triangle_points(vtkIdType t, std::array<std::array<float, 3>, 3>& p, vtkIdType ids[3]) {
    out_->GetPolys()->GetCellAtId(t, idl_);
    if (idl_->GetNumberOfIds() != 3) return false;
    for (int q = 0; q < 3; ++q) {
      ids[q] = idl_->GetId(q);
      if (ids[q] < 0 || ids[q] >= npoints_) return false;
      for (int a = 0; a < 3; ++a) p[q][a] = points_[3 * ids[q] + a];
    }
    return true;
  }

  bool same_points(vtkIdType t, const std::array<std::array<float, 3>, 3>& v) {
    std::array<std::array<float, 3>, 3> p;
    vtkIdType ids[3];
    return triangle_points(t, p, ids) && std::memcmp(p.data(), v.data(), sizeof p) == 0;
  }

  /// The (value, cell) of output triangle @p t: its value from its first point's scalar, its cell
  /// from its points' index-space box; where the box lies on a cell face, the candidate cell
  /// whose own triangles hold it (when several do, @p ambiguous is set).
  std::optional<key> key_of(vtkIdType t, bool& ambiguous) {
    ambiguous = false;
    std::array<std::array<float, 3>, 3> p;
    vtkIdType ids[3];
    if (!triangle_points(t, p, ids)) return std::nullopt;
    std::int64_t vi = 0;
    if (values_.size() > 1) {
      const double s = scalars_->GetComponent(ids[0], 0);
      vi = -1;
      for (std::size_t n = 0; n < values_.size(); ++n)
        if (stored(values_[n]) == s) {
          if (vi >= 0) return std::nullopt;  // two values store alike: no telling them apart
          vi = static_cast<std::int64_t>(n);
        }
      if (vi < 0) return std::nullopt;
    }
    std::int64_t cand[3][2];
    int ncand[3];
    for (int a = 0; a < 3; ++a) {
      double lo = 1e300, hi = -1e300;
      for (int q = 0; q < 3; ++q) {
        const auto u = fleet::detail::world_to_local_index(
            pg_, {double(p[q][0]), double(p[q][1]), double(p[q][2])});
        lo = std::min(lo, u[a]);
        hi = std::max(hi, u[a]);
      }
      const double mid = 0.5 * (lo + hi), tol = 1e-3;
      const double r = std::round(mid);
      const std::int64_t last = view_.dims[a] - 2;
      ncand[a] = 0;
      auto add = [&](double c) {
        const std::int64_t ci = static_cast<std::int64_t>(c);
        if (ci >= 0 && ci <= last) cand[a][ncand[a]++] = ci;
      };
      if (hi - lo < tol && std::fabs(mid - r) < tol) {  // flat on the face at r
        add(r - 1);
        add(r);
      } else {
        add(std::floor(mid));
      }
      if (ncand[a] == 0) add(std::clamp(std::floor(mid), 0.0, double(last)));
      if (ncand[a] == 0) return std::nullopt;
    }
    std::optional<key> best;
    const bool single = ncand[0] == 1 && ncand[1] == 1 && ncand[2] == 1;
    for (int z = 0; z < ncand[2]; ++z)
      for (int y = 0; y < ncand[1]; ++y)
        for (int x = 0; x < ncand[0]; ++x) {
          const key k = {vi, cand[2][z], cand[1][y], cand[0][x]};
          if (single) return k;
          const std::int64_t cell[3] = {cand[0][x], cand[1][y], cand[2][z]};
          std::array<std::array<float, 3>, 3> tris[5];
          const int n = fleet::detail::cell_triangles(view_, values_[static_cast<std::size_t>(vi)],
                                                      cell, tris);
          for (int m = 0; m < n; ++m)
            if (std::memcmp(tris[m].data(), p.data(), sizeof p) == 0) {
              if (best && *best != k) ambiguous = true;
              if (!best || k < *best) best = k;
              break;
            }
        }
    if (!best) best = key{vi, cand[2][0], cand[1][0], cand[0][0]};
    return best;
  }

  /// The per-point scalar the filter writes for contour value @p v (the input's type).
  double stored(double v) const {
    switch (view_.type) {
      case fleet::scalar_type::float32: return double(float(v));
      case fleet::scalar_type::float64: return v;
      default: return std::trunc(v);  // integer types: the cast truncates
    }
  }

  vtkPolyData* out_;
  const fleet::volume_view& view_;
  const std::vector<double>& values_;
  fleet::detail::pick_geometry pg_;
  const float* points_ = nullptr;
  vtkIdType npoints_ = 0;
  vtkDataArray* scalars_ = nullptr;
  vtkNew<vtkIdList> idl_;
};

}  // namespace

int vtkFleetSurfacePicker::PickRay(const double origin[3], const double direction[3],
                                   double max_distance) {
  vtkFleetFlyingEdges3D* f = this->SurfaceFilter;
  if (!f) {
    vtkErrorMacro(<< "no surface filter to pick on (SetSurfaceFilter)");
    return 0;
  }
  vtkImageData* image = vtkImageData::SafeDownCast(f->GetInputDataObject(0, 0));
  if (!image) {
    vtkErrorMacro(<< "the surface filter has no image input");
    return 0;
  }
  vtkDataArray* array = filter_array(f, image);
  if (!array) {
    vtkErrorMacro(<< "the surface filter's input has no scalars to pick on");
    return 0;
  }
  const int nv = f->GetNumberOfContours();
  if (nv < 1) return 0;
  try {
    vtkSmartPointer<vtkDataArray> holder;
    fleet::volume_view view = va::make_volume_view(image, array, f->GetArrayComponent(), holder);
    for (int a = 0; a < 3; ++a)
      if (view.dims[a] < 2) return 0;  // a slice has contour lines, no surface to pick
    const int* rate = f->GetSampleRate();
    const bool strided = (rate[0] > 1 || rate[1] > 1 || rate[2] > 1) &&
                         f->GetSampleMode() == VTK_FLEET_SAMPLE_STRIDED;
    const bool averaged = (rate[0] > 1 || rate[1] > 1 || rate[2] > 1) && !strided;
    if (strided) view = fleet::strided_view(view, {rate[0], rate[1], rate[2]});

    fleet::pick_options opt;
    if (this->UseRowRanges && !holder) {
      Internals& in = *this->Impl;
      if (!in.ranges || !in.ranges->matches(view) || in.ranges_time != array->GetMTime()) {
        in.ranges = std::make_unique<fleet::row_minmax>(view);
        in.ranges_time = array->GetMTime();
      }
      opt.ranges = in.ranges.get();
    }
    fleet::pick_ray ray;
    for (int a = 0; a < 3; ++a) {
      ray.origin[a] = origin[a];
      ray.direction[a] = direction[a];
    }
    ray.max_distance = max_distance;

    std::vector<double> values(static_cast<std::size_t>(nv));
    for (int n = 0; n < nv; ++n) values[static_cast<std::size_t>(n)] = f->GetValue(n);
    std::optional<fleet::surface_hit> best;
    std::size_t best_n = 0;
    for (std::size_t n = 0; n < values.size(); ++n) {
      const auto h = fleet::pick_surface(view, values[n], ray, opt);
      if (h && (!best || h->distance < best->distance)) {
        best = h;
        best_n = n;
      }
    }
    if (!best) return 0;
    for (int a = 0; a < 3; ++a) {
      this->PickPosition[a] = best->position[a];
      this->MapperPosition[a] = best->position[a];
      this->PickNormal[a] = best->normal[a];
      this->CellIJK[a] = static_cast<int>(best->cell[a]);
    }
    this->PickedValue = values[best_n];
    this->PickDistance = best->distance;
    this->DataSet = image;  // not reference counted by vtkPicker
    if (!averaged) {
      output_search search(f->GetOutput(), view, values);
      this->CellId = search.find(best_n, *best);
    }
  } catch (const std::exception& e) {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  return 1;
}

int vtkFleetSurfacePicker::Pick(double selectionX, double selectionY, double selectionZ,
                                vtkRenderer* renderer) {
  this->Initialize();
  this->Renderer = renderer;
  this->SelectionPoint[0] = selectionX;
  this->SelectionPoint[1] = selectionY;
  this->SelectionPoint[2] = selectionZ;
  this->InvokeEvent(vtkCommand::StartPickEvent, nullptr);
  int picked = 0;
  if (!renderer) {
    vtkErrorMacro(<< "Pick needs a renderer");
  } else {
    // The view ray through the pixel: its points on the near (depth 0) and far (depth 1)
    // clipping planes.
    double p[2][3];
    for (int e = 0; e < 2; ++e) {
      renderer->SetDisplayPoint(selectionX, selectionY, double(e));
      renderer->DisplayToWorld();
      const double* w = renderer->GetWorldPoint();
      for (int a = 0; a < 3; ++a) p[e][a] = w[3] != 0.0 ? w[a] / w[3] : w[a];
    }
    const double d[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
    picked = this->PickRay(p[0], d, std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
  }
  if (picked) this->InvokeEvent(vtkCommand::PickEvent, nullptr);
  this->InvokeEvent(vtkCommand::EndPickEvent, nullptr);
  return picked;
}

int vtkFleetSurfacePicker::Pick3DRay(double pos[3], double wori[4], vtkRenderer* ren) {
  this->Initialize();
  this->Renderer = ren;
  this->InvokeEvent(vtkCommand::StartPickEvent, nullptr);
  vtkNew<vtkTransform> rot;
  rot->RotateWXYZ(wori[0], wori[1], wori[2], wori[3]);
  double dir[3];
  const double view_dir[3] = {0.0, 0.0, -1.0};
  rot->TransformVector(view_dir, dir);
  const double length = ren && ren->GetActiveCamera()
                            ? ren->GetActiveCamera()->GetClippingRange()[1]
                            : std::numeric_limits<double>::infinity();
  const int picked = this->PickRay(pos, dir, length);
  if (picked) this->InvokeEvent(vtkCommand::PickEvent, nullptr);
  this->InvokeEvent(vtkCommand::EndPickEvent, nullptr);
  return picked;
}

int vtkFleetSurfacePicker::Pick3DRay(const double origin[3], const double direction[3]) {
  this->Initialize();
  this->InvokeEvent(vtkCommand::StartPickEvent, nullptr);
  const int picked =
      this->PickRay(origin, direction, std::numeric_limits<double>::infinity());
  if (picked) this->InvokeEvent(vtkCommand::PickEvent, nullptr);
  this->InvokeEvent(vtkCommand::EndPickEvent, nullptr);
  return picked;
}
