// The host's own scene, drawn with plain core-profile OpenGL: a floor grid and a box standing in
// for a VR controller. Nothing here knows about VTK.
#pragma once

#include <GL/glew.h>

#include <array>

#include "fleet/render/external_renderer.h"

namespace fleet::host {

class host_scene {
public:
  /// Compiles the shaders and uploads the geometry. @pre a 3.2 core context is current.
  /// @throw fleet::error if a shader does not compile or link.
  /// @param floor_y height of the floor; @param extent half the floor's side; @param cell grid
  /// step.
  host_scene(float floor_y, float extent, float cell);
  ~host_scene();
  host_scene(const host_scene&) = delete;
  host_scene& operator=(const host_scene&) = delete;

  /// Places the controller stand-in: its centre and its size (edge length).
  void set_marker(const std::array<float, 3>& centre, float size, float yaw_radians);
  /// The direction the scene is lit from (world; the same light is handed to VTK).
  void set_light_direction(const std::array<float, 3>& towards_light);
  /// Draws the grid and the marker with @p view_projection (column-major) into the current
  /// framebuffer and viewport, with depth testing.
  void draw(const fleet::render::mat4& view_projection) const;

private:
  GLuint program_ = 0;
  GLuint vao_[2] = {0, 0}, vbo_[2] = {0, 0};
  int grid_vertices_ = 0, marker_vertices_ = 0;
  std::array<float, 16> marker_model_{};
  std::array<float, 3> light_{0.3f, 1.0f, 0.6f};
};

}  // namespace fleet::host
