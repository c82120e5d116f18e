#include "fleet/render/external_renderer.h"

#include <vtkCamera.h>
#include <vtkLight.h>
#include <vtkLightCollection.h>
#include <vtkMath.h>
#include <vtkNew.h>
#include <vtkOpenGLRenderer.h>
#include <vtkOpenGLState.h>
#include <vtkProp.h>
#include <vtkSmartPointer.h>
#include <vtk_glew.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "controller_pointer.h"
#include "external_render_window.h"

namespace fleet::render {

struct external_renderer::impl {
  vtkNew<detail::vtkFleetExternalRenderWindow> window;
  vtkNew<vtkOpenGLRenderer> renderer;
  vtkNew<vtkCamera> camera;
  detail::controller_pointer pointer;
  std::vector<host_light> lights;
  bool lights_dirty = true;
  bool initialized = false;
};

external_renderer::external_renderer() : impl_(std::make_unique<impl>()) {
  impl& d = *impl_;
  d.window->AddRenderer(d.renderer);
  d.renderer->SetActiveCamera(d.camera);
  // The host owns the pixels: VTK clears neither colour nor depth, and draws over the host's
  // image with the host's depth in the depth buffer.
  d.renderer->PreserveColorBufferOn();
  d.renderer->PreserveDepthBufferOn();
  d.renderer->EraseOff();
  d.window->EraseOff();
  // The host draws its own background.
  d.renderer->GradientBackgroundOff();
  d.renderer->TexturedBackgroundOff();
  d.renderer->SetUseDepthPeeling(1);
  d.renderer->SetMaximumNumberOfPeels(8);
  d.renderer->SetOcclusionRatio(0.0);
  d.pointer.attach(d.renderer);
}

external_renderer::~external_renderer() {
  impl& d = *impl_;
  if (d.initialized) {
    // The GL objects VTK made live in the host's context, which is current (documented).
    d.window->SetIsCurrent(true);
    d.window->Finalize();
  }
}

void external_renderer::initialize() {
  impl& d = *impl_;
  if (d.initialized) {
    return;
  }
  // glGetString is an OpenGL 1.0 entry point that libGL exports directly: it answers null when no
  // context is current, before VTK (which would only print an error) is involved.
  const GLubyte* version = glGetString(GL_VERSION);
  if (version == nullptr) {
    throw error(
        "fleet::render: no OpenGL context is current (make the host's context current "
        "before initialize())");
  }
  d.window->SetOwnContext(0);
  d.window->SetMapped(1);
  d.window->SetIsDirect(1);
  d.window->SetSupportsOpenGL(1);
  d.window->SetIsCurrent(true);
  d.window->SetReadyForRendering(true);
  if (!d.window->InitializeFromCurrentContext()) {
    throw error("fleet::render: VTK could not use the current OpenGL context (version " +
                std::string(reinterpret_cast<const char*>(version)) + ")");
  }
  GLint major = 0, minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  if (major * 10 + minor < 32) {
    throw error("fleet::render: VTK needs OpenGL 3.2 or later; the current context has " +
                std::string(reinterpret_cast<const char*>(version)));
  }
  d.initialized = true;
}

bool external_renderer::initialized() const noexcept { return impl_->initialized; }

vtkRenderer* external_renderer::renderer() const noexcept { return impl_->renderer; }

void external_renderer::add_prop(vtkProp* prop) { impl_->renderer->AddViewProp(prop); }

void external_renderer::set_depth_peeling(bool on, int max_peels, double occlusion_ratio) {
  impl& d = *impl_;
  d.renderer->SetUseDepthPeeling(on ? 1 : 0);
  d.renderer->SetMaximumNumberOfPeels(max_peels < 1 ? 1 : max_peels);
  d.renderer->SetOcclusionRatio(occlusion_ratio < 0 ? 0 : occlusion_ratio);
}

void external_renderer::set_lights(const std::vector<host_light>& lights) {
  impl_->lights = lights;
  impl_->lights_dirty = true;
}

namespace {

// The distance along the looking direction to the centre of what is drawn (1 when nothing is, or
// the centre is behind the eye): VTK's focal point, used for headlights, never for the image.
double focal_distance(vtkRenderer* ren, const mat4& view) {
  double b[6];
  ren->ComputeVisiblePropBounds(b);
  if (!vtkMath::AreBoundsInitialized(b)) {
    return 1.0;
  }
  const double c[3] = {(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2};
  // Eye-space z of the centre: row 2 of the view matrix; in front of the eye when negative.
  const double z = view[2] * c[0] + view[6] * c[1] + view[10] * c[2] + view[14];
  return (std::isfinite(z) && z < 0) ? -z : 1.0;
}

}  // namespace

void external_renderer::render(const eye& e) {
  impl& d = *impl_;
  if (!d.initialized) {
    throw error("fleet::render::external_renderer::render: initialize() was not called");
  }
  const auto& vp = e.viewport;
  if (vp[2] < 1 || vp[3] < 1 || vp[0] < 0 || vp[1] < 0) {
    throw error("fleet::render: the eye's viewport must have x, y >= 0 and width, height >= 1");
  }
  GLint max_dims[2] = {0, 0};
  glGetIntegerv(GL_MAX_VIEWPORT_DIMS, max_dims);
  if (vp[0] + vp[2] > max_dims[0] || vp[1] + vp[3] > max_dims[1]) {
    throw error("fleet::render: the eye's viewport is larger than OpenGL allows");
  }
  // Validates both matrices before VTK is touched.
  apply_eye(d.camera, e, focal_distance(d.renderer, e.view));

  if (d.lights_dirty) {
    d.renderer->RemoveAllLights();
    if (d.lights.empty()) {
      // One headlight, created by the renderer, that follows the camera and so each eye.
      d.renderer->AutomaticLightCreationOn();
      d.renderer->LightFollowCameraOn();
    } else {
      d.renderer->AutomaticLightCreationOff();
      for (const host_light& hl : d.lights) {
        vtkNew<vtkLight> light;
        light->SetLightTypeToSceneLight();
        light->SetPositional(hl.positional ? 1 : 0);
        light->SetPosition(hl.position.data());
        light->SetFocalPoint(0, 0, 0);
        if (hl.positional) {
          light->SetConeAngle(180);  // a point light, not a spot
        }
        light->SetColor(hl.color.data());
        light->SetIntensity(hl.intensity);
        d.renderer->AddLight(light);
      }
    }
    d.lights_dirty = false;
  }

  GLint draw_fbo = 0, read_fbo = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw_fbo);
  glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read_fbo);
  // Our window's pixels map one to one onto the eye's viewport.
  d.window->SetHostTarget(static_cast<unsigned>(draw_fbo), static_cast<unsigned>(draw_fbo), vp);
  d.window->SetSize(vp[2], vp[3]);
  d.renderer->SetViewport(0, 0, 1, 1);
  d.window->SetIsCurrent(true);
  // The host changed OpenGL state since VTK last looked: VTK's cache of it is re-read from the
  // context and saved, and restored when VTK is done, so the host finds its state as it left it.
  vtkOpenGLState* state = d.window->GetState();
  state->Reset();
  state->Push();
  // VTK enables depth testing when it clears, which it does not do here: without this, a host
  // that left it off would get VTK's props in drawing order rather than by depth.
  state->vtkglEnable(GL_DEPTH_TEST);
  d.window->Render();
  state->Pop();
  // Rebind exactly what the host had bound (VTK's cache may know only one of the two).
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(draw_fbo));
  glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(read_fbo));
  if (d.window->GetLastCopyError() != GL_NO_ERROR) {
    throw error("fleet::render: OpenGL error 0x" +
                [](unsigned v) {
                  char buf[16];
                  std::snprintf(buf, sizeof buf, "%04x", v);
                  return std::string(buf);
                }(d.window->GetLastCopyError()) +
                " while " + d.window->GetLastCopyErrorWhere() +
                " (the host framebuffer needs GL_DEPTH24_STENCIL8 depth and no multisampling)");
  }
}

void external_renderer::render(std::span<const eye> eyes) {
  for (const eye& e : eyes) {
    render(e);
  }
}

void external_renderer::set_pick_volume(const volume_view& volume) {
  impl_->pointer.set_volume(volume);
}

void external_renderer::clear_pick_volume() noexcept { impl_->pointer.clear_volume(); }

void external_renderer::set_pick_surface(std::optional<double> iso_value) {
  impl_->pointer.set_surface(iso_value);
}

void external_renderer::set_pick_plane(const std::optional<pick_plane_spec>& plane) {
  impl_->pointer.set_plane(plane);
}

void external_renderer::set_controller_pose(const std::optional<mat4>& pose) {
  impl_->pointer.set_pose(pose);
}

std::optional<controller_hit> external_renderer::last_hit() const { return impl_->pointer.hit(); }

void external_renderer::set_pointer_style(const pointer_style& style) {
  impl_->pointer.set_style(style);
}

}  // namespace fleet::render
