// The render window behind fleet::render::external_renderer. Internal to fleet::render.
#pragma once

#include <vtkGenericOpenGLRenderWindow.h>

#include <array>
#include <string>

namespace fleet::render::detail {

/// A vtkGenericOpenGLRenderWindow that borrows the host's current context and draws into a
/// region of the host's framebuffer. VTK 9.1 renders into a framebuffer object of its own (the
/// "render framebuffer"); this window seeds it from the host before the renderers run (Start)
/// and hands the result back after them (Frame), colour and depth both, so that VTK's geometry
/// and the host's are depth-tested against each other in both directions.
class vtkFleetExternalRenderWindow : public vtkGenericOpenGLRenderWindow {
public:
  static vtkFleetExternalRenderWindow* New();
  vtkTypeMacro(vtkFleetExternalRenderWindow, vtkGenericOpenGLRenderWindow);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The host framebuffers (GL names; 0 is the default framebuffer) and the region, in host
  /// pixels, that this window's (0, 0, width, height) maps onto. Call before Render(); the
  /// window size must be set to the region's width and height.
  void SetHostTarget(unsigned int draw_fbo, unsigned int read_fbo,
                     const std::array<int, 4>& region);

  /// Copies the host region into the render framebuffer after binding it (Superclass::Start).
  void Start() override;
  /// Copies the render framebuffer back into the host region, then finishes as the superclass.
  void Frame() override;

  /// The first OpenGL error raised by a copy in the last Render() (GL_NO_ERROR when none), and
  /// which copy raised it.
  unsigned int GetLastCopyError() const { return this->LastCopyError; }
  const std::string& GetLastCopyErrorWhere() const { return this->LastCopyErrorWhere; }

protected:
  vtkFleetExternalRenderWindow();
  ~vtkFleetExternalRenderWindow() override = default;

private:
  vtkFleetExternalRenderWindow(const vtkFleetExternalRenderWindow&) = delete;
  void operator=(const vtkFleetExternalRenderWindow&) = delete;

  void CopyRegion(bool to_host);

  unsigned int HostDrawFramebuffer = 0;
  unsigned int HostReadFramebuffer = 0;
  std::array<int, 4> HostRegion{0, 0, 1, 1};
  unsigned int LastCopyError = 0;
  std::string LastCopyErrorWhere;
};

}  // namespace fleet::render::detail
