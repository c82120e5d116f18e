// The controller's ray and hit marker (controller_pointer.h).
#include "controller_pointer.h"

#include <vtkCellArray.h>
#include <vtkPoints.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>

#include <cmath>

#include "fleet/pick.h"

namespace fleet::render::detail {
namespace {

using vec3 = std::array<double, 3>;

double length(const vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

/// A unit sphere of triangles (12 bands of 16), for the marker: scaled and moved by its actor.
void make_unit_sphere(vtkPolyData* out) {
  constexpr int bands = 12, sectors = 16;
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> tris;
  pts->InsertNextPoint(0, 0, 1);
  for (int b = 1; b < bands; ++b) {
    const double th = M_PI * b / bands;
    for (int s = 0; s < sectors; ++s) {
      const double ph = 2 * M_PI * s / sectors;
      pts->InsertNextPoint(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
    }
  }
  const vtkIdType south = pts->InsertNextPoint(0, 0, -1);
  auto ring = [&](int b, int s) { return vtkIdType(1 + (b - 1) * sectors + (s % sectors)); };
  for (int s = 0; s < sectors; ++s) {
    const vtkIdType top[3] = {0, ring(1, s), ring(1, s + 1)};
    tris->InsertNextCell(3, top);
    const vtkIdType bottom[3] = {south, ring(bands - 1, s + 1), ring(bands - 1, s)};
    tris->InsertNextCell(3, bottom);
    for (int b = 1; b + 1 < bands; ++b) {
      const vtkIdType q0[3] = {ring(b, s), ring(b + 1, s), ring(b + 1, s + 1)};
      const vtkIdType q1[3] = {ring(b, s), ring(b + 1, s + 1), ring(b, s + 1)};
      tris->InsertNextCell(3, q0);
      tris->InsertNextCell(3, q1);
    }
  }
  out->SetPoints(pts);
  out->SetPolys(tris);
}

void unlit(vtkActor* a, const vec3& color) {
  vtkProperty* p = a->GetProperty();
  p->SetColor(color[0], color[1], color[2]);
  p->LightingOff();
  p->SetAmbient(1.0);
  p->SetDiffuse(0.0);
  p->SetSpecular(0.0);
}

}  // namespace

controller_pointer::controller_pointer() {
  make_unit_sphere(marker_);
  vtkNew<vtkPoints> pts;
  pts->SetNumberOfPoints(2);
  pts->SetPoint(0, 0, 0, 0);
  pts->SetPoint(1, 0, 0, -1);
  vtkNew<vtkCellArray> line;
  const vtkIdType ids[2] = {0, 1};
  line->InsertNextCell(2, ids);
  ray_->SetPoints(pts);
  ray_->SetLines(line);
  ray_mapper_->SetInputData(ray_);
  marker_mapper_->SetInputData(marker_);
  ray_mapper_->ScalarVisibilityOff();
  marker_mapper_->ScalarVisibilityOff();
  ray_actor_->SetMapper(ray_mapper_);
  marker_actor_->SetMapper(marker_mapper_);
  ray_actor_->GetProperty()->SetLineWidth(2.0f);
  for (vtkActor* a : {ray_actor_.Get(), marker_actor_.Get()}) {
    // The headlight aims at the centre of what is drawn: the pointer is not part of it.
    a->SetUseBounds(false);
    a->PickableOff();
    a->VisibilityOff();
  }
  set_style(style_);
}

void controller_pointer::attach(vtkRenderer* renderer) {
  renderer->AddActor(ray_actor_);
  renderer->AddActor(marker_actor_);
}

void controller_pointer::set_volume(const volume_view& volume) {
  volume.validate();
  for (int a = 0; a < 3; ++a)
    if (volume.dims[a] < 2)
      throw error("fleet::render: the pick volume needs at least 2 samples along every axis");
  volume_ = volume;
  update();
}

void controller_pointer::clear_volume() noexcept {
  volume_.reset();
  hit_.reset();
  ray_actor_->VisibilityOff();
  marker_actor_->VisibilityOff();
}

void controller_pointer::set_surface(std::optional<double> iso_value) {
  if (iso_value && !std::isfinite(*iso_value))
    throw error("fleet::render: the pick surface's iso value must be finite");
  if (iso_value == iso_) return;  // a host that sets it every frame picks once
  iso_ = iso_value;
  update();
}

void controller_pointer::set_plane(const std::optional<pick_plane_spec>& plane) {
  if (plane) {
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(plane->origin[a]) || !std::isfinite(plane->normal[a]))
        throw error("fleet::render: the pick plane's origin and normal must be finite");
    if (!(length(plane->normal) > 0))
      throw error("fleet::render: the pick plane's normal must not be zero");
  }
  const bool same = plane.has_value() == plane_.has_value() &&
                    (!plane || (plane->origin == plane_->origin && plane->normal == plane_->normal));
  if (same) return;
  plane_ = plane;
  update();
}

void controller_pointer::set_pose(const std::optional<mat4>& pose) {
  if (pose) {
    for (double v : *pose)
      if (!std::isfinite(v)) throw error("fleet::render: the controller pose must be finite");
    const vec3 z{(*pose)[8], (*pose)[9], (*pose)[10]};
    if (!(length(z) > 0)) throw error("fleet::render: the controller pose's z axis is zero");
  }
  if (pose == pose_) return;
  pose_ = pose;
  update();
}

void controller_pointer::set_style(const pointer_style& style) {
  style_ = style;
  unlit(ray_actor_, style_.ray_color);
  unlit(marker_actor_, style_.marker_color);
  update();
}

double controller_pointer::diagonal() const noexcept {
  if (!volume_) return 1.0;
  double d2 = 0;
  for (int a = 0; a < 3; ++a) {
    const double e = double(volume_->dims[a] - 1) * volume_->spacing[a];
    d2 += e * e;
  }
  return d2 > 0 ? std::sqrt(d2) : 1.0;
}

void controller_pointer::update() {
  hit_.reset();
  if (!pose_) {
    ray_actor_->VisibilityOff();
    marker_actor_->VisibilityOff();
    return;
  }
  const mat4& m = *pose_;
  const vec3 o{m[12], m[13], m[14]};
  vec3 dir{-m[8], -m[9], -m[10]};
  const double dl = length(dir);
  for (double& c : dir) c /= dl;
  if (volume_) {
    pick_ray ray;
    ray.origin = o;
    ray.direction = dir;
    if (iso_) {
      if (const auto h = pick_surface(*volume_, *iso_, ray)) {
        controller_hit c;
        c.what = controller_hit::target::surface;
        c.position = h->position;
        c.distance = h->distance;
        c.normal = h->normal;
        c.value = *iso_;
        hit_ = c;
      }
    }
    if (plane_) {
      if (const auto h = pick_plane(*volume_, plane_->origin, plane_->normal, ray)) {
        if (!hit_ || h->distance < hit_->distance) {
          controller_hit c;
          c.what = controller_hit::target::plane;
          c.position = h->position;
          c.distance = h->distance;
          const double nl = length(plane_->normal);
          const double facing = plane_->normal[0] * dir[0] + plane_->normal[1] * dir[1] +
                                plane_->normal[2] * dir[2];
          for (int a = 0; a < 3; ++a) c.normal[a] = (facing > 0 ? -1 : 1) * plane_->normal[a] / nl;
          c.value = h->value;
          hit_ = c;
        }
      }
    }
    if (hit_) {
      hit_->ray_origin = o;
      hit_->ray_direction = dir;
    }
  }
  const double len = hit_ ? hit_->distance
                          : (style_.miss_length > 0 ? style_.miss_length : 2.0 * diagonal());
  vtkPoints* pts = ray_->GetPoints();
  pts->SetPoint(0, o.data());
  pts->SetPoint(1, o[0] + len * dir[0], o[1] + len * dir[1], o[2] + len * dir[2]);
  pts->Modified();
  ray_->Modified();
  ray_actor_->VisibilityOn();
  if (hit_) {
    const double r = style_.marker_radius > 0 ? style_.marker_radius : 0.015 * diagonal();
    marker_actor_->SetScale(r);
    marker_actor_->SetPosition(hit_->position.data());
    marker_actor_->VisibilityOn();
  } else {
    marker_actor_->VisibilityOff();
  }
}

}  // namespace fleet::render::detail
