// External rendering: VTK draws Fleet's surfaces into an OpenGL context and framebuffer that a
// host application owns (a VR runtime, a game engine, a GLFW program), between the host's own
// draw calls, with the host's view and projection matrices for each eye.
//
// How it works. VTK 9.1 always renders into a framebuffer object of its own. For each eye,
// external_renderer copies the host's pixels and depth in the eye's viewport into that
// framebuffer, lets VTK draw on top of them without clearing either (so host and VTK geometry
// are depth-tested against each other, and VTK's depth peeling sees the host's opaque depth), and
// copies colour and depth back into the host's framebuffer. VTK's cached OpenGL state is
// re-read from the context before each eye and restored after it, so the host's state survives.
// This follows the design in "VTK in immersive environments" and "VTK inside Unity": the host
// owns the context and the frame loop, VTK is a guest.
//
// This header includes no VTK header; VTK types appear only as forward declarations.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "fleet/volume.h"  // fleet::error, fleet::volume_view

class vtkCamera;
class vtkProp;
class vtkRenderer;

namespace fleet::render {

/// A column-major 4x4 matrix, as OpenGL and VR runtimes hand them over: element (row r, column
/// c) is m[c * 4 + r].
using mat4 = std::array<double, 16>;

/// One eye of one frame, as the host sees it.
struct eye {
  /// World to eye transform (rigid: a rotation and a translation). The eye looks down its -z
  /// axis with +y up, as in OpenGL.
  mat4 view{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  /// Eye to clip transform with OpenGL's conventions (normalized device z in [-1, 1]); any
  /// invertible matrix, symmetric or not (VR runtimes hand over off-axis frusta).
  mat4 projection{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  /// Where the eye's image goes in the host's framebuffer: x, y (lower left, in pixels), width,
  /// height (each >= 1).
  std::array<int, 4> viewport{0, 0, 1, 1};
};

/// Position, focal point and view-up of a camera whose view transform is a given rigid view
/// matrix, and the clipping range and vertical view angle that a projection matrix implies.
struct camera_pose {
  std::array<double, 3> position{0, 0, 0};
  std::array<double, 3> focal_point{0, 0, -1};
  std::array<double, 3> view_up{0, 1, 0};
  /// Near and far distances of a perspective projection (0 and 0 for a parallel one).
  std::array<double, 2> clipping_range{0, 0};
  /// Vertical field of view in degrees of a perspective projection (0 for a parallel one).
  double view_angle = 0;
};

/// The camera pose of @p view: position = -R^T t, the looking direction the eye's -z axis in
/// world coordinates, view-up its +y axis. The focal point is @p focal_distance along the looking
/// direction (VTK uses it for headlights and for picking, not for the image).
/// @param projection fills clipping_range and view_angle when it is a perspective matrix
///        (bottom row 0 0 -1 0); a parallel projection leaves them 0.
/// @throw fleet::error if a matrix holds a non-finite value, if the upper 3x3 of @p view is not
///        a rotation (orthonormal with determinant +1, within 1e-6), if its bottom row is not
///        0 0 0 1, or if @p focal_distance is not finite and > 0.
camera_pose pose_from_matrices(const mat4& view, const mat4& projection,
                               double focal_distance = 1.0);

/// Sets @p camera from @p e: position, focal point and view-up from the view matrix (so that
/// VTK's view transform equals it, and headlights and lighting follow the eye), the projection
/// matrix as VTK's explicit projection transform (used as is, whatever the viewport's aspect),
/// and the clipping range and view angle it implies.
/// @throw fleet::error as pose_from_matrices(), or if @p camera is null.
void apply_eye(vtkCamera* camera, const eye& e, double focal_distance = 1.0);

/// A light given by the host, in world coordinates.
struct host_light {
  /// Positional: a point light at position. Directional: position is the direction towards the
  /// light (the light travels along -position), like an OpenGL light with w = 0.
  bool positional = false;
  std::array<double, 3> position{0, 1, 1};
  std::array<double, 3> color{1, 1, 1};
  double intensity = 1.0;
};

/// A plane through the volume (a slice), world coordinates: a point of it and its normal (any
/// length, not zero).
struct pick_plane_spec {
  std::array<double, 3> origin{0, 0, 0};
  std::array<double, 3> normal{0, 0, 1};
};

/// What the controller's ray points at (external_renderer::last_hit()).
struct controller_hit {
  /// Whether the ray met the isosurface (fleet::pick_surface) or the slice plane
  /// (fleet::pick_plane); when both are picked, the nearer hit.
  enum class target { surface, plane };
  target what = target::surface;
  /// World position of the hit and its distance from the controller along the ray.
  std::array<double, 3> position{};
  double distance = 0;
  /// The surface's shading normal there (surface_hit::normal), or the plane's unit normal
  /// turned towards the controller.
  std::array<double, 3> normal{};
  /// The data there: the iso value on the surface (the surface is where the data takes it); on
  /// the plane, the trilinearly interpolated sample value (plane_hit::value).
  double value = 0;
  /// The ray it was found along (world): the pose's translation and its unit -z axis.
  std::array<double, 3> ray_origin{}, ray_direction{};
};

/// How the controller's ray and the marker at its hit look.
struct pointer_style {
  std::array<double, 3> ray_color{1.0, 0.9, 0.1};
  std::array<double, 3> marker_color{1.0, 0.1, 0.1};
  /// The marker's radius in world units; 0: 1.5% of the pick volume's diagonal.
  double marker_radius = 0;
  /// The ray's length when it hits nothing, in world units; 0: twice the volume's diagonal.
  double miss_length = 0;
};

/// Renders VTK props into the host's current OpenGL context and framebuffer.
///
/// Threading: every call must come from the thread on which the host's context is current,
/// like any OpenGL call. One external_renderer per context.
class external_renderer {
public:
  /// Creates the VTK objects; makes no OpenGL call (the context need not exist yet).
  external_renderer();
  /// Releases VTK's OpenGL resources. @pre the host's context is current if initialize()
  /// succeeded (the resources live in it); destroy the renderer before the context.
  ~external_renderer();
  external_renderer(const external_renderer&) = delete;
  external_renderer& operator=(const external_renderer&) = delete;

  /// Binds VTK to the host's context, which must be current: loads VTK's OpenGL entry points
  /// and checks the version.
  /// @pre an OpenGL 3.2 (or later) core- or compatibility-profile context is current.
  /// @throw fleet::error if no context is current or it is older than 3.2.
  void initialize();
  bool initialized() const noexcept;

  /// The VTK renderer the props are drawn with: add actors to it, set their properties. Its
  /// camera, lights, background and buffer flags are managed by external_renderer.
  vtkRenderer* renderer() const noexcept;
  /// Adds @p prop to renderer() (convenience).
  void add_prop(vtkProp* prop);

  /// Draws translucent props with VTK's (dual) depth peeling, at most @p max_peels peels (or
  /// until fewer than @p occlusion_ratio of the pixels change). Off: plain alpha blending, which
  /// is order-dependent. On by default with 8 peels and ratio 0.
  void set_depth_peeling(bool on, int max_peels = 8, double occlusion_ratio = 0.0);

  /// Replaces the lights. Empty (the default): one headlight that follows each eye.
  void set_lights(const std::vector<host_light>& lights);

  /// Renders the props for one eye into the framebuffer bound to GL_DRAW_FRAMEBUFFER now, in
  /// e.viewport, on top of what the host drew there: nothing is cleared; VTK's fragments are
  /// depth-tested against the host's depth and write colour and depth.
  /// After the call the draw and read framebuffer bindings, viewport, scissor, blend, depth and
  /// colour-mask state are as before; the host must rebind its own program, vertex array,
  /// buffers and textures before drawing again (VTK binds its own).
  /// @pre initialize() succeeded and the context is current; the framebuffer has a depth
  ///      buffer of 24 bits with 8 bits of stencil (GL_DEPTH24_STENCIL8, what GLFW, GLX and
  ///      most toolkits give by default) and no multisampling.
  /// Parts of the viewport outside the framebuffer are clipped away, as OpenGL does.
  /// @throw fleet::error if not initialized, the viewport has a negative corner, is empty or
  ///        exceeds GL_MAX_VIEWPORT_DIMS, a matrix is invalid (see pose_from_matrices()), or
  ///        OpenGL reports an error while the host's pixels are copied in or out (for example a
  ///        depth format other than GL_DEPTH24_STENCIL8, or a multisampled framebuffer).
  void render(const eye& e);
  /// Renders every eye in turn (two for stereo: usually side-by-side viewports).
  void render(std::span<const eye> eyes);

  // --- The controller: a ray from its pose, a marker where it hits ----------------------------
  // The pick runs on the CPU when the pose, the volume, the iso value or the plane changes (a
  // ray walk through the cells it crosses: well under a millisecond), not in render(); the ray
  // and the marker are two props of the renderer, drawn unlit in their colours, that do not
  // count in the bounds the headlight aims at.

  /// The volume the controller picks on, as drawn (the view's samples must stay alive and
  /// unchanged until it is replaced or cleared by clear_pick_volume()).
  /// @throw fleet::error for an invalid view or a dimension < 2.
  void set_pick_volume(const volume_view& volume);
  void clear_pick_volume() noexcept;
  /// The iso value of the surface shown (its hits: fleet::pick_surface on exactly the triangles
  /// flying_edges_3d makes at that value), or std::nullopt for no surface to pick.
  /// @throw fleet::error for a non-finite value.
  void set_pick_surface(std::optional<double> iso_value);
  /// The slice plane shown (its hits: fleet::pick_plane), or std::nullopt for none.
  /// @throw fleet::error for a non-finite origin or a non-finite or zero normal.
  void set_pick_plane(const std::optional<pick_plane_spec>& plane);
  /// The controller's pose, a rigid world matrix (column-major, as mat4): the ray starts at its
  /// translation and points along its -z axis, as VR controllers do. std::nullopt hides the ray
  /// and the marker and clears last_hit().
  /// @throw fleet::error for a non-finite matrix or one whose -z axis is zero.
  void set_controller_pose(const std::optional<mat4>& pose);
  /// What the ray hits now: the nearer of the surface's and the plane's hits, std::nullopt when
  /// it hits neither, no pose or no volume is set.
  std::optional<controller_hit> last_hit() const;
  /// The ray's and marker's colours and sizes.
  void set_pointer_style(const pointer_style& style);

private:
  struct impl;
  std::unique_ptr<impl> impl_;
};

}  // namespace fleet::render
