// The external renderer's controller (set_controller_pose, last_hit): the hit equals
// fleet::pick_surface / fleet::pick_plane called directly on the same ray (the pose's
// translation, its -z axis), and the ray and the marker are drawn where they project: a frame
// with the pose against the same frame without it differs exactly at the marker (its colour at
// the hit's pixel) and along the ray, and nowhere else. In a real OpenGL context (GLFW; under
// xvfb-run with Mesa in CI), as test_render_headless.cpp. Exits 77 (skipped) without a display.
#include <GL/glew.h>
// GLEW before GLFW: GLFW must not include the system's gl.h first.
#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

#include <vtkActor.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <limits>
#include <vector>

#include "fleet/data_gen.h"
#include "fleet/pick.h"
#include "fleet/render/external_renderer.h"
#include "fleet/vtk/vtkFleetFlyingEdges3D.h"

namespace {

using fleet::render::mat4;
using vec3 = std::array<double, 3>;

constexpr int kW = 256, kH = 256;
constexpr double kRadius = 1.0, kDistance = 5.0, kFovY = 30.0;
GLFWwindow* g_window = nullptr;

mat4 perspective(double fovy_deg, double aspect, double n, double f) {
  const double t = 1.0 / std::tan(fovy_deg * M_PI / 360.0);
  return {t / aspect,           0, 0, 0, 0, t, 0, 0, 0, 0, -(f + n) / (f - n), -1, 0, 0,
          -2 * f * n / (f - n), 0};
}

vec3 normalized(vec3 v) {
  const double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return {v[0] / l, v[1] / l, v[2] / l};
}

vec3 cross(const vec3& a, const vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

/// A controller at @p at pointing along @p dir: its -z axis is dir (column-major rigid matrix).
mat4 pose(const vec3& at, const vec3& dir) {
  const vec3 z = normalized({-dir[0], -dir[1], -dir[2]});
  const vec3 x = normalized(cross({0, 1, 0}, z));
  const vec3 y = cross(z, x);
  return {x[0], x[1], x[2], 0, y[0], y[1], y[2], 0, z[0], z[1], z[2], 0, at[0], at[1], at[2], 1};
}

struct image {
  std::vector<unsigned char> rgb;
  const unsigned char* at(int x, int y) const { return &rgb[3 * (size_t(y) * kW + x)]; }
};

class ControllerPick : public ::testing::Test {
protected:
  void SetUp() override {
    glfwMakeContextCurrent(g_window);
    fleet::data_gen::field_params p;
    p.kind = fleet::data_gen::field_kind::sphere;  // value = distance from the origin
    p.dims = {81, 81, 81};
    p.spacing = {3.0 / 80, 3.0 / 80, 3.0 / 80};
    p.origin = {-1.5, -1.5, -1.5};
    volume_ = fleet::data_gen::make_field(p);
    vtkNew<vtkFloatArray> scalars;
    scalars->SetName("distance");
    scalars->SetArray(volume_.data_as<float>(), volume_.sample_count(), 1);
    image_->SetDimensions(81, 81, 81);
    image_->SetSpacing(p.spacing.data());
    image_->SetOrigin(p.origin.data());
    image_->GetPointData()->SetScalars(scalars);
    contour_->SetInputData(image_);
    contour_->SetValue(0, kRadius);
    mapper_->SetInputConnection(contour_->GetOutputPort());
    mapper_->ScalarVisibilityOff();
    actor_->SetMapper(mapper_);
    actor_->GetProperty()->SetColor(0.2, 0.4, 1.0);  // no colour near the pointer's
    renderer_.add_prop(actor_);
    renderer_.initialize();
    renderer_.set_pick_volume(volume_.view());
    renderer_.set_pick_surface(kRadius);
    eye_.view = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, -kDistance, 1};
    eye_.projection = perspective(kFovY, double(kW) / kH, 0.5, 20.0);
    eye_.viewport = {0, 0, kW, kH};
  }

  image frame() {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, kW, kH);
    glClearColor(0.1f, 0.1f, 0.1f, 1);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDisable(GL_DEPTH_TEST);  // the renderer depth-tests its props whatever the host left
    renderer_.render(eye_);
    glFinish();
    image im;
    im.rgb.resize(size_t(3) * kW * kH);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, kW, kH, GL_RGB, GL_UNSIGNED_BYTE, im.rgb.data());
    return im;
  }

  /// Window pixel (x, y) of world point @p p through the eye (the view is a translation).
  std::array<double, 2> project(const vec3& p) const {
    const double f = 1.0 / std::tan(kFovY * M_PI / 360.0);
    const double ze = p[2] - kDistance;  // eye space
    return {(f * p[0] / -ze + 1) * kW / 2.0, (f * p[1] / -ze + 1) * kH / 2.0};
  }

  fleet::data_gen::volume volume_;
  vtkNew<vtkImageData> image_;
  vtkNew<vtkFleetFlyingEdges3D> contour_;
  vtkNew<vtkPolyDataMapper> mapper_;
  vtkNew<vtkActor> actor_;
  fleet::render::external_renderer renderer_;
  fleet::render::eye eye_;
};

bool near_rgb(const unsigned char* p, const vec3& c, int tol) {
  for (int a = 0; a < 3; ++a)
    if (std::abs(int(p[a]) - int(std::lround(c[a] * 255))) > tol) return false;
  return true;
}

/// Distance from pixel @p q to the segment @p a - @p b (pixels).
double to_segment(std::array<double, 2> q, std::array<double, 2> a, std::array<double, 2> b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double l2 = dx * dx + dy * dy;
  double t = l2 > 0 ? ((q[0] - a[0]) * dx + (q[1] - a[1]) * dy) / l2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(q[0] - a[0] - t * dx, q[1] - a[1] - t * dy);
}

TEST_F(ControllerPick, SurfaceHitEqualsPickSurfaceAndIsDrawnThere) {
  const image before = frame();
  EXPECT_FALSE(renderer_.last_hit().has_value());  // no pose yet
  const vec3 at{1.3, 0.4, 2.2}, target{0.1, 0.15, 0.4};
  const vec3 dir = normalized({target[0] - at[0], target[1] - at[1], target[2] - at[2]});
  renderer_.set_controller_pose(pose(at, dir));
  const auto hit = renderer_.last_hit();
  ASSERT_TRUE(hit.has_value());

  fleet::pick_ray ray;
  ray.origin = at;
  ray.direction = dir;
  const auto ref = fleet::pick_surface(volume_.view(), kRadius, ray);
  ASSERT_TRUE(ref.has_value());
  EXPECT_EQ(fleet::render::controller_hit::target::surface, hit->what);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(ref->position[a], hit->position[a], 1e-12);
    EXPECT_NEAR(ref->normal[a], hit->normal[a], 1e-12);
    EXPECT_NEAR(at[a], hit->ray_origin[a], 1e-12);
    EXPECT_NEAR(dir[a], hit->ray_direction[a], 1e-12);
  }
  EXPECT_NEAR(ref->distance, hit->distance, 1e-12);
  EXPECT_EQ(kRadius, hit->value);
  // On the sphere of radius 1 (within the sampling's error), on its front.
  const vec3& q = hit->position;
  EXPECT_NEAR(1.0, std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]), 0.01);

  const image after = frame();
  if (const char* out_dir = std::getenv("FLEET_TEST_OUTPUT_DIR")) {
    // For a person to look at: the frame with the pointer (binary PPM, bottom row first).
    if (FILE* f = std::fopen((std::string(out_dir) + "/controller_pick.ppm").c_str(), "wb")) {
      std::fprintf(f, "P6\n%d %d\n255\n", kW, kH);
      for (int y = kH - 1; y >= 0; --y) std::fwrite(after.at(0, y), 1, 3 * kW, f);
      std::fclose(f);
    }
  }
  // The marker at the hit's pixel, in its colour; there was the surface before.
  const fleet::render::pointer_style style;
  const auto hp = project(hit->position);
  const int hx = int(hp[0]), hy = int(hp[1]);
  EXPECT_TRUE(near_rgb(after.at(hx, hy), style.marker_color, 3))
      << int(after.at(hx, hy)[0]) << "," << int(after.at(hx, hy)[1]) << "," << int(after.at(hx, hy)[2]);
  EXPECT_FALSE(near_rgb(before.at(hx, hy), style.marker_color, 40));
  // The ray's colour near the projection of its middle.
  const vec3 mid{(at[0] + q[0]) / 2, (at[1] + q[1]) / 2, (at[2] + q[2]) / 2};
  const auto mp = project(mid);
  bool ray_seen = false;
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx)
      ray_seen |= near_rgb(after.at(int(mp[0]) + dx, int(mp[1]) + dy), style.ray_color, 3);
  EXPECT_TRUE(ray_seen);
  // Every changed pixel lies on the marker's disc or along the ray's segment.
  const double marker_px =
      0.015 * std::sqrt(3.0) * 3.0 / (kDistance - q[2]) / std::tan(kFovY * M_PI / 360.0) * kH / 2;
  const auto ap = project(at);
  long changed = 0, stray = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const unsigned char *p = after.at(x, y), *b = before.at(x, y);
      if (p[0] == b[0] && p[1] == b[1] && p[2] == b[2]) continue;
      ++changed;
      const std::array<double, 2> px{x + 0.5, y + 0.5};
      if (std::hypot(px[0] - hp[0], px[1] - hp[1]) > marker_px + 3 && to_segment(px, ap, hp) > 3)
        ++stray;
    }
  EXPECT_GT(changed, 20);
  EXPECT_EQ(0, stray) << "of " << changed << " changed pixels";

  // No pose: nothing drawn, no hit.
  renderer_.set_controller_pose(std::nullopt);
  EXPECT_FALSE(renderer_.last_hit().has_value());
  const image hidden = frame();
  EXPECT_EQ(before.rgb, hidden.rgb);
}

TEST_F(ControllerPick, PlaneHitEqualsPickPlaneAndTheNearerWins) {
  const vec3 at{0.2, -0.3, 3.0};
  const vec3 dir = normalized({-0.1, 0.05, -1.0});
  fleet::pick_ray ray;
  ray.origin = at;
  ray.direction = dir;
  // A plane behind the surface's hit, then one in front of it.
  for (double z : {0.2, 1.3}) {
    const fleet::render::pick_plane_spec plane{{0, 0, z}, {0, 0, 2}};  // any length
    renderer_.set_pick_plane(plane);
    renderer_.set_pick_surface(std::nullopt);
    renderer_.set_controller_pose(pose(at, dir));
    const auto on_plane = renderer_.last_hit();
    const auto ref = fleet::pick_plane(volume_.view(), plane.origin, plane.normal, ray);
    ASSERT_TRUE(ref.has_value());
    ASSERT_TRUE(on_plane.has_value());
    EXPECT_EQ(fleet::render::controller_hit::target::plane, on_plane->what);
    EXPECT_EQ(ref->value, on_plane->value);
    EXPECT_EQ(ref->distance, on_plane->distance);
    for (int a = 0; a < 3; ++a) EXPECT_EQ(ref->position[a], on_plane->position[a]);
    EXPECT_EQ((vec3{0, 0, 1}), on_plane->normal);  // towards the controller
    // The sphere's distance field at the hit: its distance from the origin (trilinear, close).
    const vec3& q = on_plane->position;
    EXPECT_NEAR(std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]), on_plane->value, 0.01);

    renderer_.set_pick_surface(kRadius);
    const auto both = renderer_.last_hit();
    const auto surf = fleet::pick_surface(volume_.view(), kRadius, ray);
    ASSERT_TRUE(surf.has_value());
    ASSERT_TRUE(both.has_value());
    const bool plane_nearer = ref->distance < surf->distance;
    EXPECT_EQ(z > 0.9, plane_nearer);  // the test's own geometry
    EXPECT_EQ(plane_nearer ? fleet::render::controller_hit::target::plane
                           : fleet::render::controller_hit::target::surface,
              both->what);
    EXPECT_EQ(std::min(ref->distance, surf->distance), both->distance);
  }
}

TEST_F(ControllerPick, MissesAndBadPoses) {
  const image before = frame();
  renderer_.set_controller_pose(pose({0.2, 0.5, 2.0}, {1, 0.1, 0}));  // past the sphere
  EXPECT_FALSE(renderer_.last_hit().has_value());
  const image after = frame();
  // The ray is drawn (it starts in view), but no pixel has the marker's colour.
  const fleet::render::pointer_style style;
  long marker = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) marker += near_rgb(after.at(x, y), style.marker_color, 3);
  EXPECT_EQ(0, marker);
  EXPECT_NE(before.rgb, after.rgb);

  mat4 bad = pose({0, 0, 3}, {0, 0, -1});
  bad[13] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(renderer_.set_controller_pose(bad), fleet::error);
  mat4 flat = pose({0, 0, 3}, {0, 0, -1});
  flat[8] = flat[9] = flat[10] = 0;
  EXPECT_THROW(renderer_.set_controller_pose(flat), fleet::error);
  EXPECT_THROW(renderer_.set_pick_surface(std::numeric_limits<double>::infinity()), fleet::error);
  EXPECT_THROW(renderer_.set_pick_plane(fleet::render::pick_plane_spec{{0, 0, 0}, {0, 0, 0}}),
               fleet::error);
  // Without a volume nothing is picked.
  renderer_.set_controller_pose(pose({0, 0, 3}, {0, 0, -1}));
  EXPECT_TRUE(renderer_.last_hit().has_value());
  renderer_.clear_pick_volume();
  EXPECT_FALSE(renderer_.last_hit().has_value());
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (!glfwInit()) {
    std::fprintf(stderr, "no display: skipped\n");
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
  g_window = glfwCreateWindow(kW, kH, "fleet pick test", nullptr, nullptr);
  if (!g_window) {
    std::fprintf(stderr, "no OpenGL 3.2 core context: skipped\n");
    glfwTerminate();
    return 77;
  }
  glfwMakeContextCurrent(g_window);
  glewExperimental = GL_TRUE;
  if (glewInit() != GLEW_OK) {
    glfwDestroyWindow(g_window);
    glfwTerminate();
    return 77;
  }
  while (glGetError() != GL_NO_ERROR) {
  }
  const int rc = RUN_ALL_TESTS();
  glfwDestroyWindow(g_window);
  glfwTerminate();
  return rc;
}
