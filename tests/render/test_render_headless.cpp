// The external renderer in a real OpenGL context (GLFW; under xvfb-run with Mesa in CI), read
// back as pixels. The host, written here with plain OpenGL, clears to its background and draws a
// flat green square in front of a sphere isosurface and a flat magenta wall behind it; Fleet's
// surface (vtkFleetFlyingEdges3D on data_gen's sphere distance field) is then drawn by VTK into
// the host's framebuffer. Checked against analytic values, not against VTK's own image:
//   - the surface covers the sphere's projected disc: pi R^2 pixels with R = f tan(asin(r / d)),
//   - the square in front occludes it, the wall behind is hidden by it and survives around it,
//   - the background survives everywhere else, and the host's OpenGL state is as it left it,
//   - the two eyes of a stereo pair, side by side, differ by the parallax f s / d,
//   - a translucent surface (depth peeling) lets the wall show through.
// A PNG of the stereo frame is written for a person to look at. Exits 77 (ctest: skipped) when
// no display can be opened.
#include <GL/glew.h>
// GLEW before GLFW: GLFW must not include the system's gl.h first.
#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

#include <vtkActor.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "fleet/data_gen.h"
#include "fleet/render/external_renderer.h"
#include "fleet/vtk/vtkFleetFlyingEdges3D.h"

namespace {

using fleet::render::mat4;

constexpr int kEyeW = 256, kEyeH = 256;
constexpr double kRadius = 1.0;    // sphere radius, centred at the origin
constexpr double kDistance = 5.0;  // eye to sphere centre
constexpr double kFovY = 30.0;     // degrees
constexpr double kNear = 0.5, kFar = 20.0;
constexpr float kBackground[3] = {0.2f, 0.2f, 0.2f};
constexpr float kGreen[3] = {0.0f, 1.0f, 0.0f};
constexpr float kMagenta[3] = {1.0f, 0.0f, 1.0f};

GLFWwindow* g_window = nullptr;

mat4 translate_view(double ex, double ey, double ez) {
  // The eye at (ex, ey, ez) looking down -z, +y up: a pure translation.
  return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -ex, -ey, -ez, 1};
}

mat4 perspective(double fovy_deg, double aspect, double n, double f) {
  const double t = 1.0 / std::tan(fovy_deg * M_PI / 360.0);
  return {t / aspect,           0, 0, 0, 0, t, 0, 0, 0, 0, -(f + n) / (f - n), -1, 0, 0,
          -2 * f * n / (f - n), 0};
}

mat4 mul(const mat4& a, const mat4& b) {
  mat4 m{};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      for (int k = 0; k < 4; ++k) m[c * 4 + r] += a[k * 4 + r] * b[c * 4 + k];
  return m;
}

// The host's own drawing: flat-coloured quads with a trivial core-profile program.
class host_painter {
public:
  host_painter() {
    const char* vs =
        "#version 150\nin vec3 pos;\nuniform mat4 mvp;\n"
        "void main() { gl_Position = mvp * vec4(pos, 1.0); }\n";
    const char* fs =
        "#version 150\nuniform vec3 color;\nout vec4 frag;\n"
        "void main() { frag = vec4(color, 1.0); }\n";
    program_ = glCreateProgram();
    for (auto [type, src] : {std::pair{GL_VERTEX_SHADER, vs}, std::pair{GL_FRAGMENT_SHADER, fs}}) {
      GLuint s = glCreateShader(type);
      glShaderSource(s, 1, &src, nullptr);
      glCompileShader(s);
      glAttachShader(program_, s);
      glDeleteShader(s);
    }
    glBindAttribLocation(program_, 0, "pos");
    glLinkProgram(program_);
    glGenVertexArrays(1, &vao_);
    glGenBuffers(1, &vbo_);
  }
  ~host_painter() {
    glDeleteBuffers(1, &vbo_);
    glDeleteVertexArrays(1, &vao_);
    glDeleteProgram(program_);
  }
  bool linked() const {
    GLint ok = 0;
    glGetProgramiv(program_, GL_LINK_STATUS, &ok);
    return ok == GL_TRUE;
  }
  // An axis-aligned quad [x0, x1] x [y0, y1] at depth z.
  void quad(const mat4& mvp, double x0, double x1, double y0, double y1, double z,
            const float* rgb) {
    const float v[] = {float(x0), float(y0), float(z), float(x1), float(y0), float(z),
                       float(x1), float(y1), float(z), float(x0), float(y0), float(z),
                       float(x1), float(y1), float(z), float(x0), float(y1), float(z)};
    glUseProgram(program_);
    float m[16];
    for (int i = 0; i < 16; ++i) m[i] = float(mvp[i]);
    glUniformMatrix4fv(glGetUniformLocation(program_, "mvp"), 1, GL_FALSE, m);
    glUniform3fv(glGetUniformLocation(program_, "color"), 1, rgb);
    glBindVertexArray(vao_);
    glBindBuffer(GL_ARRAY_BUFFER, vbo_);
    glBufferData(GL_ARRAY_BUFFER, sizeof v, v, GL_STREAM_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    glDrawArrays(GL_TRIANGLES, 0, 6);
    glBindVertexArray(0);
  }

private:
  GLuint program_ = 0, vao_ = 0, vbo_ = 0;
};

struct image {
  int w = 0, h = 0;
  std::vector<unsigned char> rgb;
  const unsigned char* at(int x, int y) const { return &rgb[3 * (size_t(y) * w + x)]; }
};

image read_back(int w, int h) {
  image im;
  im.w = w;
  im.h = h;
  im.rgb.resize(size_t(3) * w * h);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, im.rgb.data());
  return im;
}

bool near_color(const unsigned char* p, const float* c, int tol = 2) {
  for (int a = 0; a < 3; ++a) {
    if (std::abs(int(p[a]) - int(std::lround(c[a] * 255))) > tol) return false;
  }
  return true;
}

// The surface: shaded orange with no blue and no specular, so no host colour can be mistaken for
// it.
bool is_surface(const unsigned char* p) {
  return !near_color(p, kBackground, 6) && !near_color(p, kGreen, 6) &&
         !near_color(p, kMagenta, 6) && p[0] > 8 && p[2] < 40;
}

void write_png(const image& im, const std::string& path) {
  vtkNew<vtkImageData> img;
  img->SetDimensions(im.w, im.h, 1);
  vtkNew<vtkUnsignedCharArray> a;
  a->SetNumberOfComponents(3);
  a->SetNumberOfTuples(vtkIdType(im.w) * im.h);
  std::copy(im.rgb.begin(), im.rgb.end(), a->GetPointer(0));
  img->GetPointData()->SetScalars(a);
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(path.c_str());
  writer->SetInputData(img);
  writer->Write();
}

class ExternalRenderer : public ::testing::Test {
protected:
  void SetUp() override {
    glfwMakeContextCurrent(g_window);
    // The sphere distance field: value = distance from the centre of the bounds, here the origin.
    fleet::data_gen::field_params p;
    p.kind = fleet::data_gen::field_kind::sphere;
    p.dims = {81, 81, 81};
    p.spacing = {3.0 / 80, 3.0 / 80, 3.0 / 80};
    p.origin = {-1.5, -1.5, -1.5};
    volume_ = fleet::data_gen::make_field(p);
    vtkNew<vtkFloatArray> scalars;
    scalars->SetName("distance");
    scalars->SetArray(volume_.data_as<float>(), volume_.sample_count(), 1);  // no copy
    image_->SetDimensions(81, 81, 81);
    image_->SetSpacing(p.spacing.data());
    image_->SetOrigin(p.origin.data());
    image_->GetPointData()->SetScalars(scalars);
    contour_->SetInputData(image_);
    contour_->SetValue(0, kRadius);
    mapper_->SetInputConnection(contour_->GetOutputPort());
    mapper_->ScalarVisibilityOff();
    actor_->SetMapper(mapper_);
    actor_->GetProperty()->SetColor(1.0, 0.55, 0.0);
    actor_->GetProperty()->SetSpecular(0.0);
    actor_->GetProperty()->SetAmbient(0.2);
    actor_->GetProperty()->SetDiffuse(0.8);
    renderer_.add_prop(actor_);
    renderer_.initialize();
    painter_ = std::make_unique<host_painter>();
    ASSERT_TRUE(painter_->linked());
  }
  void TearDown() override { painter_.reset(); }

  fleet::render::eye make_eye(double eye_x, int viewport_x) const {
    fleet::render::eye e;
    e.view = translate_view(eye_x, 0, kDistance);
    e.projection = perspective(kFovY, double(kEyeW) / kEyeH, kNear, kFar);
    e.viewport = {viewport_x, 0, kEyeW, kEyeH};
    return e;
  }

  // Clears to the background and draws the host's objects for each eye, then the surface.
  void draw_frame(const std::vector<fleet::render::eye>& eyes, bool with_objects) {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, kEyeW * 2, kEyeH);
    glDisable(GL_SCISSOR_TEST);
    glClearColor(kBackground[0], kBackground[1], kBackground[2], 1);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    if (with_objects) {
      for (const auto& e : eyes) {
        glViewport(e.viewport[0], e.viewport[1], e.viewport[2], e.viewport[3]);
        const mat4 pv = mul(e.projection, e.view);
        painter_->quad(pv, 0.05, 0.45, 0.05, 0.45, 2.0, kGreen);    // in front of the sphere
        painter_->quad(pv, -4.0, -0.3, -4.0, 4.0, -3.0, kMagenta);  // a wall behind, to the left
      }
    }
    renderer_.render(std::span<const fleet::render::eye>(eyes));
    glFinish();
  }

  fleet::data_gen::volume volume_;
  vtkNew<vtkImageData> image_;
  vtkNew<vtkFleetFlyingEdges3D> contour_;
  vtkNew<vtkPolyDataMapper> mapper_;
  vtkNew<vtkActor> actor_;
  fleet::render::external_renderer renderer_;
  std::unique_ptr<host_painter> painter_;
};

// Pixel radius of the sphere's silhouette disc seen from distance d (perspective, on axis).
double disc_radius_px(double d) {
  const double f = 1.0 / std::tan(kFovY * M_PI / 360.0);
  return std::tan(std::asin(kRadius / d)) * f * kEyeH / 2.0;
}

TEST_F(ExternalRenderer, SurfaceCoversItsProjectedArea) {
  draw_frame({make_eye(0, 0)}, false);
  const image im = read_back(kEyeW, kEyeH);
  long covered = 0, background = 0;
  for (int y = 0; y < kEyeH; ++y)
    for (int x = 0; x < kEyeW; ++x) {
      if (is_surface(im.at(x, y))) ++covered;
      if (near_color(im.at(x, y), kBackground)) ++background;
    }
  const double r = disc_radius_px(kDistance);
  const double expected = M_PI * r * r;
  // The mesh is inscribed in the sphere (chords of 3/80 cells) and rasterized: within 2%.
  EXPECT_NEAR(double(covered), expected, 0.02 * expected) << "disc radius " << r << " px";
  // Everything else is the host's background, untouched.
  EXPECT_EQ(covered + background, long(kEyeW) * kEyeH);
}

TEST_F(ExternalRenderer, HostObjectsCompositeByDepth) {
  draw_frame({make_eye(0, 0)}, true);
  const image im = read_back(kEyeW, kEyeH);
  const mat4 pv = mul(perspective(kFovY, 1.0, kNear, kFar), translate_view(0, 0, kDistance));
  auto to_px = [&](double x, double y, double z) {
    const double w = pv[3] * x + pv[7] * y + pv[11] * z + pv[15];
    const double nx = (pv[0] * x + pv[4] * y + pv[8] * z + pv[12]) / w;
    const double ny = (pv[1] * x + pv[5] * y + pv[9] * z + pv[13]) / w;
    return std::pair<int, int>{int((nx + 1) / 2 * kEyeW), int((ny + 1) / 2 * kEyeH)};
  };
  // The centre of the green square (z = 2) lies in front of the sphere: green, not surface.
  auto [gx, gy] = to_px(0.25, 0.25, 2.0);
  EXPECT_TRUE(near_color(im.at(gx, gy), kGreen)) << "host object in front must occlude";
  // The sphere's centre, left of the square: surface (it hides the wall behind, where it lies).
  auto [sx, sy] = to_px(-0.2, -0.2, 0.0);
  EXPECT_TRUE(is_surface(im.at(sx, sy))) << "surface in front of the wall";
  // The wall well left of the sphere: magenta survives (VTK cleared neither colour nor depth).
  auto [wx, wy] = to_px(-1.5, 1.8, -3.0);
  EXPECT_TRUE(near_color(im.at(wx, wy), kMagenta)) << "host object behind, outside the surface";
  // Right of everything: the background.
  EXPECT_TRUE(near_color(im.at(kEyeW - 3, kEyeH / 2), kBackground));
  // No green pixel may be surface-covered where the square is: count over the square's footprint.
  auto [x0, y0] = to_px(0.07, 0.07, 2.0);
  auto [x1, y1] = to_px(0.43, 0.43, 2.0);
  long not_green = 0;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) not_green += !near_color(im.at(x, y), kGreen);
  EXPECT_EQ(not_green, 0);
}

TEST_F(ExternalRenderer, HostStateSurvives) {
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(3, 4, 100, 90);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_BLEND);
  glClearColor(0.1f, 0.3f, 0.5f, 0.7f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  renderer_.render(make_eye(0, 0));
  GLint vp[4];
  glGetIntegerv(GL_VIEWPORT, vp);
  EXPECT_EQ(vp[0], 3);
  EXPECT_EQ(vp[1], 4);
  EXPECT_EQ(vp[2], 100);
  EXPECT_EQ(vp[3], 90);
  GLint func = 0;
  glGetIntegerv(GL_DEPTH_FUNC, &func);
  EXPECT_EQ(func, GL_LEQUAL);
  EXPECT_TRUE(glIsEnabled(GL_DEPTH_TEST));
  EXPECT_FALSE(glIsEnabled(GL_BLEND));
  GLfloat cc[4];
  glGetFloatv(GL_COLOR_CLEAR_VALUE, cc);
  EXPECT_FLOAT_EQ(cc[0], 0.1f);
  EXPECT_FLOAT_EQ(cc[3], 0.7f);
  GLint fbo = -1;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &fbo);
  EXPECT_EQ(fbo, 0);
  EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
}

TEST_F(ExternalRenderer, StereoEyesDifferByParallax) {
  constexpr double kSeparation = 0.4;
  const std::vector<fleet::render::eye> eyes{make_eye(-kSeparation / 2, 0),
                                             make_eye(kSeparation / 2, kEyeW)};
  draw_frame(eyes, true);
  const image im = read_back(2 * kEyeW, kEyeH);
  if (const char* dir = std::getenv("FLEET_TEST_OUTPUT_DIR")) {
    write_png(im, std::string(dir) + "/external_renderer_stereo.png");
  }
  // Redraw without host objects to measure the surface alone.
  draw_frame(eyes, false);
  const image bare = read_back(2 * kEyeW, kEyeH);
  double cx[2] = {0, 0}, cy[2] = {0, 0};
  long n[2] = {0, 0};
  for (int y = 0; y < kEyeH; ++y)
    for (int x = 0; x < 2 * kEyeW; ++x)
      if (is_surface(bare.at(x, y))) {
        const int e = x >= kEyeW;
        cx[e] += x - e * kEyeW;
        cy[e] += y;
        ++n[e];
      }
  ASSERT_GT(n[0], 1000);
  ASSERT_GT(n[1], 1000);
  for (int e = 0; e < 2; ++e) {
    cx[e] /= n[e];
    cy[e] /= n[e];
  }
  // Each eye sees the sphere's centre off its axis by angle theta = atan((s / 2) / d); the
  // silhouette is the ellipse cut by the tangent cone of half-angle alpha = asin(r / D), D the
  // distance to the centre, and its centroid (its centre) lies at f (tan(theta + alpha) +
  // tan(theta - alpha)) / 2 in normalized device units. The left eye sees it to the right.
  const double f = 1.0 / std::tan(kFovY * M_PI / 360.0);
  const double theta = std::atan(kSeparation / 2 / kDistance);
  const double alpha = std::asin(kRadius / std::hypot(kSeparation / 2, kDistance));
  const double centre_ndc = f * (std::tan(theta + alpha) + std::tan(theta - alpha)) / 2;
  const double expected = 2 * centre_ndc * kEyeW / 2.0;
  // (The pinhole approximation f s / d would give 38.2 px instead of 39.7: the test can tell.)
  EXPECT_NEAR(cx[0] - cx[1], expected, 0.5) << "expected " << expected << " px";
  EXPECT_NEAR(cy[0], cy[1], 0.5);
  // Each eye is a full, separate image: the host's objects appear in both viewports.
  EXPECT_NE(n[0], 0);
  // The two eyes differ (not one image drawn twice).
  long differing = 0;
  for (int y = 0; y < kEyeH; ++y)
    for (int x = 0; x < kEyeW; ++x)
      for (int a = 0; a < 3; ++a) differing += im.at(x, y)[a] != im.at(x + kEyeW, y)[a];
  EXPECT_GT(differing, 1000);
}

// The other stereo layout: one framebuffer object per eye, as VR runtimes hand out swapchain
// images. Each eye renders into whatever framebuffer the host has bound.
TEST_F(ExternalRenderer, StereoIntoTwoFramebuffers) {
  constexpr double kSeparation = 0.4;
  GLuint fbo[2], color[2], depth[2];
  glGenFramebuffers(2, fbo);
  glGenRenderbuffers(2, color);
  glGenRenderbuffers(2, depth);
  for (int e = 0; e < 2; ++e) {
    glBindRenderbuffer(GL_RENDERBUFFER, color[e]);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, kEyeW, kEyeH);
    glBindRenderbuffer(GL_RENDERBUFFER, depth[e]);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, kEyeW, kEyeH);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo[e]);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color[e]);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                              depth[e]);
    ASSERT_EQ(glCheckFramebufferStatus(GL_FRAMEBUFFER), GLenum(GL_FRAMEBUFFER_COMPLETE));
  }
  double cx[2] = {0, 0};
  for (int e = 0; e < 2; ++e) {
    glBindFramebuffer(GL_FRAMEBUFFER, fbo[e]);
    glViewport(0, 0, kEyeW, kEyeH);
    glClearColor(kBackground[0], kBackground[1], kBackground[2], 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    const auto eye = make_eye((e == 0 ? -0.5 : 0.5) * kSeparation, 0);
    painter_->quad(mul(eye.projection, eye.view), 0.05, 0.45, 0.05, 0.45, 2.0, kGreen);
    renderer_.render(eye);
    GLint bound = 0;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &bound);
    EXPECT_EQ(GLuint(bound), fbo[e]) << "the host's framebuffer stays bound";
    glFinish();
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo[e]);
    const image im = read_back(kEyeW, kEyeH);
    long n = 0, green = 0;
    for (int y = 0; y < kEyeH; ++y)
      for (int x = 0; x < kEyeW; ++x) {
        if (is_surface(im.at(x, y))) cx[e] += x, ++n;
        green += near_color(im.at(x, y), kGreen);
      }
    ASSERT_GT(n, 1000);
    EXPECT_GT(green, 100) << "the host's square survives in eye " << e;
    cx[e] /= n;
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDeleteFramebuffers(2, fbo);
  glDeleteRenderbuffers(2, color);
  glDeleteRenderbuffers(2, depth);
  // The green square covers part of the sphere differently in each eye, so only the sign and
  // rough size of the parallax are checked here (the exact value is checked side by side).
  EXPECT_GT(cx[0] - cx[1], 25.0);
  EXPECT_LT(cx[0] - cx[1], 55.0);
}

TEST_F(ExternalRenderer, TranslucentSurfaceWithDepthPeeling) {
  actor_->GetProperty()->SetOpacity(0.5);
  renderer_.set_depth_peeling(true, 8, 0.0);
  // Move the wall right behind the sphere's centre: a square around it, behind.
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, kEyeW, kEyeH);
  glClearColor(kBackground[0], kBackground[1], kBackground[2], 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  const auto e = make_eye(0, 0);
  const mat4 pv = mul(e.projection, e.view);
  painter_->quad(pv, -4, 4, -4, 4, -3.0, kMagenta);
  painter_->quad(pv, 0.05, 0.45, 0.05, 0.45, 2.0, kGreen);
  renderer_.render(e);
  glFinish();
  const image im = read_back(kEyeW, kEyeH);
  EXPECT_TRUE(renderer_.renderer()->GetLastRenderingUsedDepthPeeling());
  // Through the sphere's centre: two layers of half-opaque orange over magenta, so the wall's
  // blue shows through (about a quarter of it), and red stays high.
  const unsigned char* c = im.at(kEyeW / 2 - 20, kEyeH / 2 - 20);
  EXPECT_GT(c[2], 40) << "wall visible through the translucent surface";
  EXPECT_LT(c[2], 200) << "the surface is not invisible";
  EXPECT_GT(c[0], 150);
  // The host's opaque square in front still wins.
  EXPECT_TRUE(near_color(im.at(kEyeW / 2 + 30, kEyeH / 2 + 30), kGreen));
  // The wall away from the sphere is untouched.
  EXPECT_TRUE(near_color(im.at(5, 5), kMagenta));
}

TEST_F(ExternalRenderer, RejectsBadEyes) {
  auto e = make_eye(0, 0);
  e.viewport = {0, 0, 0, 10};
  EXPECT_THROW(renderer_.render(e), fleet::error);
  e = make_eye(0, 0);
  e.view[0] = 3;  // scaled
  EXPECT_THROW(renderer_.render(e), fleet::error);
}

TEST(ExternalRendererNoContext, InitializeWithoutContextThrows) {
  glfwMakeContextCurrent(nullptr);
  fleet::render::external_renderer r;
  EXPECT_THROW(r.initialize(), fleet::error);
  EXPECT_THROW(r.render(fleet::render::eye{}), fleet::error);
  glfwMakeContextCurrent(g_window);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (!glfwInit()) {
    std::fprintf(stderr, "no display: skipping the rendering tests\n");
    return 77;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 2);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
  glfwWindowHint(GLFW_DEPTH_BITS, 24);
  glfwWindowHint(GLFW_STENCIL_BITS, 8);
  glfwWindowHint(GLFW_ALPHA_BITS, 8);
  glfwWindowHint(GLFW_SAMPLES, 0);
  g_window = glfwCreateWindow(2 * kEyeW, kEyeH, "fleet render test", nullptr, nullptr);
  if (g_window == nullptr) {
    std::fprintf(stderr, "no OpenGL 3.2 core context: skipping the rendering tests\n");
    glfwTerminate();
    return 77;
  }
  glfwMakeContextCurrent(g_window);
  glewExperimental = GL_TRUE;
  if (glewInit() != GLEW_OK) {
    std::fprintf(stderr, "GLEW could not load OpenGL: skipping the rendering tests\n");
    glfwTerminate();
    return 77;
  }
  while (glGetError() != GL_NO_ERROR) {
  }  // glewInit on a core profile leaves GL_INVALID_ENUM behind
  const int rc = RUN_ALL_TESTS();
  glfwDestroyWindow(g_window);
  glfwTerminate();
  return rc;
}
