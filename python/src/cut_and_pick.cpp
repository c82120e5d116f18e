#include "cut_and_pick.h"

#include <pybind11/stl.h>

#include <memory>

#include "fleet/interactive.h"
#include "fleet/pick.h"
#include "fleet/plane_cut.h"

namespace fleet::python {

py::dict cut_plane(const array_volume& av, const cut_request& r) {
  refuse_broadcast(av, "cut_plane");
  volume_view v = placed_view(av, r.matrix, r.offset);
  sample_rate rate{};
  for (int f = 0; f < 3; ++f) rate[f] = r.sample_rate[av.perm[f]];
  if (rate != sample_rate{1, 1, 1}) v = strided_view(v, rate);
  plane_cut_options o;
  o.origin = r.point;
  o.normal = r.normal;
  o.compute_normals = r.normals;
  o.compute_scalars = r.scalars;
  o.memory_limit = r.memory_limit;
  // The core's triangles face -normal in its index space; a mirrored placement mirrors them.
  o.reverse_winding = mirrored(av, r.matrix);
  auto mesh = std::make_unique<triangle_mesh>();
  plane_cut_stats st;
  run_core_call(r.call,
                [&](const std::function<bool(double)>& progress, const std::atomic<bool>* cancel) {
                  o.progress = progress;
                  o.cancel = cancel;
                  st = fleet::cut_plane(v, o, *mesh);
                });
  contour_stats cs;
  cs.points = st.points;
  cs.cells = st.cells;
  cs.seconds_classify = st.seconds_classify;
  cs.seconds_count = st.seconds_count;
  cs.seconds_allocate = st.seconds_allocate;
  cs.seconds_generate = st.seconds_generate;
  cs.seconds_total = st.seconds_total;
  py::dict out = mesh_dict(std::move(mesh), av.array.dtype(), cs);
  out["stats"]["cut_cells"] = st.cut_cells;
  out["stats"]["row_axis"] = av.perm[std::size_t(st.row_axis)];  // the array's axis
  return out;
}

py::object pick(const array_volume& av, double value, const std::array<double, 3>& origin,
                const std::array<double, 3>& direction, double max_distance,
                const std::array<double, 9>& matrix, const std::array<double, 3>& offset) {
  refuse_broadcast(av, "pick");
  const volume_view v = placed_view(av, matrix, offset);
  pick_ray ray;
  ray.origin = origin;
  ray.direction = direction;
  ray.max_distance = max_distance;
  std::optional<surface_hit> hit;
  {
    py::gil_scoped_release nogil;  // one walk along the ray: sequential, no progress
    hit = pick_surface(v, value, ray);
  }
  if (!hit) return py::none();
  py::dict d = triangle_hit_dict(av, v, matrix, hit->position, hit->distance, hit->cell,
                                 hit->face_normal, hit->barycentric, hit->front_face);
  d["normal"] = hit->normal;
  return d;
}

py::dict triangle_hit_dict(const array_volume& av, const volume_view& v,
                           const std::array<double, 9>& matrix, const std::array<double, 3>& point,
                           double distance, const std::array<std::int64_t, 3>& core_cell,
                           const std::array<double, 3>& face_normal,
                           const std::array<double, 3>& barycentric, bool front_face) {
  // The cell's structured index, from Fleet's axes back to the array's.
  std::array<std::int64_t, 3> cell{};
  for (int f = 0; f < 3; ++f) cell[av.perm[f]] = core_cell[f] - v.extent_begin[f];
  py::dict d;
  d["point"] = point;
  d["distance"] = distance;
  // The array's triangles are wound as the core's, reversed where the placement mirrors the
  // core's (extract(), label_surfaces()): the face normal and side follow.
  const bool flip = mirrored(av, matrix);
  std::array<double, 3> face = face_normal;
  if (flip)
    for (double& c : face) c = -c;
  d["face_normal"] = face;
  d["cell"] = cell;
  d["barycentric"] = barycentric;
  d["front_face"] = flip ? !front_face : front_face;
  return d;
}

}  // namespace fleet::python
