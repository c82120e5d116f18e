#include "external_render_window.h"

#include <vtkObjectFactory.h>
#include <vtkOpenGLFramebufferObject.h>
#include <vtkOpenGLState.h>
#include <vtk_glew.h>

namespace fleet::render::detail {

vtkStandardNewMacro(vtkFleetExternalRenderWindow);

vtkFleetExternalRenderWindow::vtkFleetExternalRenderWindow() {
  // The host presents the frame; VTK must neither swap nor blit to the hardware buffers.
  this->SetFrameBlitModeToNoBlit();
  this->SwapBuffersOff();
  // The copies between the host and VTK's framebuffer need single-sampled buffers on both sides.
  this->SetMultiSamples(0);
  // Depth and stencil as most hosts have them (GL_DEPTH24_STENCIL8): the copies between the
  // host and VTK blit depth, which OpenGL allows only between identical depth formats.
  this->SetStencilCapable(1);
  // Depth peeling needs destination alpha.
  this->SetAlphaBitPlanes(1);
}

void vtkFleetExternalRenderWindow::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  os << indent << "HostDrawFramebuffer: " << this->HostDrawFramebuffer << "\n"
     << indent << "HostReadFramebuffer: " << this->HostReadFramebuffer << "\n"
     << indent << "HostRegion: " << this->HostRegion[0] << " " << this->HostRegion[1] << " "
     << this->HostRegion[2] << " " << this->HostRegion[3] << "\n";
}

void vtkFleetExternalRenderWindow::SetHostTarget(unsigned int draw_fbo, unsigned int read_fbo,
                                                 const std::array<int, 4>& region) {
  this->HostDrawFramebuffer = draw_fbo;
  this->HostReadFramebuffer = read_fbo;
  this->HostRegion = region;
}

void vtkFleetExternalRenderWindow::Start() {
  this->LastCopyError = GL_NO_ERROR;
  this->LastCopyErrorWhere.clear();
  // Creates (or resizes) the render framebuffer and binds it for drawing and reading.
  this->Superclass::Start();
  this->CopyRegion(false);
}

void vtkFleetExternalRenderWindow::Frame() {
  this->CopyRegion(true);
  this->Superclass::Frame();
}

// One blit between the host's region and VTK's whole render framebuffer, colour and depth.
// Blits pass no fragment test except the scissor test, so the scissor box is opened to the
// destination for the copy. Bindings go through vtkOpenGLState so that its cache stays true.
void vtkFleetExternalRenderWindow::CopyRegion(bool to_host) {
  vtkOpenGLState* state = this->GetState();
  vtkOpenGLFramebufferObject* fbo = this->GetRenderFramebuffer();
  if (fbo == nullptr) {
    return;
  }
  const int* r = this->HostRegion.data();
  const int w = this->Size[0];
  const int h = this->Size[1];
  // Errors from before this copy are not ours; drain them so the check below is exact.
  while (glGetError() != GL_NO_ERROR) {
  }
  state->PushFramebufferBindings();
  vtkOpenGLState::ScopedglScissor saved_scissor(state);
  if (to_host) {
    fbo->Bind(GL_READ_FRAMEBUFFER);
    state->vtkglBindFramebuffer(GL_DRAW_FRAMEBUFFER, this->HostDrawFramebuffer);
    state->vtkglScissor(r[0], r[1], r[2], r[3]);
    glBlitFramebuffer(0, 0, w, h, r[0], r[1], r[0] + r[2], r[1] + r[3],
                      GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT, GL_NEAREST);
  } else {
    state->vtkglBindFramebuffer(GL_READ_FRAMEBUFFER, this->HostReadFramebuffer);
    fbo->Bind(GL_DRAW_FRAMEBUFFER);
    state->vtkglScissor(0, 0, w, h);
    glBlitFramebuffer(r[0], r[1], r[0] + r[2], r[1] + r[3], 0, 0, w, h,
                      GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT, GL_NEAREST);
  }
  const GLenum err = glGetError();
  if (err != GL_NO_ERROR && this->LastCopyError == GL_NO_ERROR) {
    this->LastCopyError = err;
    this->LastCopyErrorWhere = to_host ? "copying VTK's image into the host framebuffer"
                                       : "copying the host framebuffer into VTK's";
  }
  state->PopFramebufferBindings();
}

}  // namespace fleet::render::detail
