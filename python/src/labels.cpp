// fleet._fleet.label_surfaces and pick_label: the core's label_surfaces and pick_labels on an
// array read in place, as extract() and pick() do for contour values (placement, winding, GIL,
// Ctrl-C, progress).
#include "labels.h"

#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <optional>

#include "cut_and_pick.h"
#include "fleet/flying_edges_2d.h"
#include "fleet/label_surfaces.h"
#include "fleet/pick.h"

namespace fleet::python {

namespace {

/// The request's selection (select, labels, range, background) as label_options.
label_options selection_options(const label_request& r) {
  label_options o;
  if (r.select == "all") {
    o.select = label_selection::all;
  } else if (r.select == "list") {
    o.select = label_selection::list;
    o.labels = r.labels;
  } else if (r.select == "range") {
    o.select = label_selection::range;
    o.range_first = r.range[0];
    o.range_last = r.range[1];
  } else {
    throw py::value_error("fleet: select must be 'all', 'list' or 'range', not '" + r.select + "'");
  }
  o.background = r.background;
  return o;
}

}  // namespace

py::dict label_surfaces(const array_volume& av, const label_request& r) {
  refuse_broadcast(av, "label_surfaces");
  const volume_view v = placed_view(av, r.matrix, r.offset);
  label_options o = selection_options(r);
  o.compute_normals = r.normals;
  o.compute_gradients = r.gradients;
  o.compute_scalars = r.scalars && !r.shared;  // the shared form has no point scalars
  o.shared_boundaries = r.shared;
  o.memory_limit = r.memory_limit;
  // A 2D label image (one sample thick) gets every label's contour lines, as contour() gives an
  // image's lines.
  const bool image = image_normal_axis(v) >= 0;
  auto mesh = std::make_unique<triangle_mesh>();
  label_surfaces_result result;
  run_core_call(r.call,
                [&](const std::function<bool(double)>& progress, const std::atomic<bool>* cancel) {
                  o.progress = progress;
                  o.cancel = cancel;
                  if (image) {
                    result = fleet::label_contours_2d(v, o, *mesh);
                    return;
                  }
                  result = fleet::label_surfaces(v, o, *mesh);
                  // Each label's triangles face out of its region in the core's index space.
                  if (mirrored(av, r.matrix)) reverse_winding(*mesh);
                });
  triangle_mesh* m = mesh.get();
  py::dict out = mesh_dict(std::move(mesh), av.array.dtype(), result.stats);
  if (r.shared) {
    // A view of the mesh's pair array, kept alive by the points array's owner (the mesh).
    const py::array points = out["points"];
    const auto cells = py::ssize_t(m->layout.cells);
    out["cell_labels"] = cells == 0
                             ? py::array(av.array.dtype(), std::vector<py::ssize_t>{0, 2})
                             : py::array(av.array.dtype(), std::vector<py::ssize_t>{cells, 2},
                                         m->cell_labels.data(), points.base());
  } else {
    out["cell_labels"] = py::none();
  }
  out["labels"] = result.labels;
  out["point_offsets"] = result.point_offsets;
  out["cell_offsets"] = result.cell_offsets;
  return out;
}

py::object pick_label(const array_volume& av, const label_request& r,
                      const std::array<double, 3>& origin, const std::array<double, 3>& direction,
                      double max_distance) {
  refuse_broadcast(av, "pick_label");
  const volume_view v = placed_view(av, r.matrix, r.offset);
  const label_options o = selection_options(r);
  pick_ray ray;
  ray.origin = origin;
  ray.direction = direction;
  ray.max_distance = max_distance;
  std::optional<label_hit> hit;
  {
    py::gil_scoped_release nogil;  // one walk along the ray: sequential, no progress
    hit = pick_labels(v, ray, o);
  }
  if (!hit) return py::none();
  py::dict d = triangle_hit_dict(av, v, r.matrix, hit->position, hit->distance, hit->cell,
                                 hit->face_normal, hit->barycentric, hit->front_face);
  d["label"] = hit->label;
  d["entering"] = hit->entering;  // a fact of the regions, whatever the winding
  return d;
}

}  // namespace fleet::python