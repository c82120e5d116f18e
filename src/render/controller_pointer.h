// The controller's ray and the marker at its hit, behind fleet::render::external_renderer's
// set_controller_pose() and last_hit(). Internal to fleet::render.
#pragma once

#include <vtkActor.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>

#include <optional>

#include "fleet/render/external_renderer.h"

class vtkRenderer;

namespace fleet::render::detail {

/// Picks along the pose's ray (fleet::pick_surface, fleet::pick_plane) whenever an input
/// changes, and keeps two unlit actors in step: a line from the controller to the hit (or
/// miss_length long) and a small sphere at the hit.
class controller_pointer {
public:
  controller_pointer();
  /// Adds the two actors to @p renderer (hidden until a pose is set).
  void attach(vtkRenderer* renderer);

  void set_volume(const volume_view& volume);
  void clear_volume() noexcept;
  void set_surface(std::optional<double> iso_value);
  void set_plane(const std::optional<pick_plane_spec>& plane);
  void set_pose(const std::optional<mat4>& pose);
  void set_style(const pointer_style& style);
  const std::optional<controller_hit>& hit() const noexcept { return hit_; }

private:
  void update();
  double diagonal() const noexcept;

  std::optional<volume_view> volume_;
  std::optional<double> iso_;
  std::optional<pick_plane_spec> plane_;
  std::optional<mat4> pose_;
  pointer_style style_;
  std::optional<controller_hit> hit_;
  vtkNew<vtkPolyData> ray_, marker_;
  vtkNew<vtkPolyDataMapper> ray_mapper_, marker_mapper_;
  vtkNew<vtkActor> ray_actor_, marker_actor_;
};

}  // namespace fleet::render::detail
