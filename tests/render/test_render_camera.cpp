// fleet::render's camera from host matrices, against plain matrix arithmetic: VTK's composite
// projection * view transform must map world points exactly as the host's P * V does, and the
// camera's position, direction and view-up must be those the view matrix was built from.
// Needs no OpenGL context.
#include <gtest/gtest.h>

#include <vtkCamera.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>

#include <cmath>
#include <limits>

#include "fleet/render/external_renderer.h"

namespace {

using fleet::render::mat4;
using vec3 = std::array<double, 3>;

vec3 sub(vec3 a, vec3 b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
vec3 cross(vec3 a, vec3 b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(vec3 a, vec3 b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
vec3 unit(vec3 a) {
  const double n = std::sqrt(dot(a, a));
  return {a[0] / n, a[1] / n, a[2] / n};
}

// gluLookAt, written out, column-major.
mat4 look_at(vec3 eye, vec3 target, vec3 up) {
  const vec3 f = unit(sub(target, eye));
  const vec3 s = unit(cross(f, up));
  const vec3 u = cross(s, f);
  return {s[0], u[0], -f[0], 0, s[1],         u[1],         -f[1],       0,
          s[2], u[2], -f[2], 0, -dot(s, eye), -dot(u, eye), dot(f, eye), 1};
}

// glFrustum, column-major (off-axis when left != -right).
mat4 frustum(double l, double r, double b, double t, double n, double f) {
  return {2 * n / (r - l),
          0,
          0,
          0,
          0,
          2 * n / (t - b),
          0,
          0,
          (r + l) / (r - l),
          (t + b) / (t - b),
          -(f + n) / (f - n),
          -1,
          0,
          0,
          -2 * f * n / (f - n),
          0};
}

std::array<double, 4> mul(const mat4& m, std::array<double, 4> v) {
  std::array<double, 4> out{0, 0, 0, 0};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out[r] += m[c * 4 + r] * v[c];
  return out;
}

TEST(RenderCamera, PoseFromLookAt) {
  const vec3 eye{1.5, -2.0, 4.0}, target{0.2, 0.3, -0.1}, up{0.1, 1.0, 0.2};
  const mat4 view = look_at(eye, target, up);
  const mat4 proj = frustum(-0.12, 0.08, -0.1, 0.1, 0.1, 50.0);
  const auto pose = fleet::render::pose_from_matrices(view, proj, 2.5);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(pose.position[a], eye[a], 1e-12);
  const vec3 dir = unit(sub(pose.focal_point, pose.position));
  const vec3 want = unit(sub(target, eye));
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(dir[a], want[a], 1e-12);
  EXPECT_NEAR(
      std::sqrt(dot(sub(pose.focal_point, pose.position), sub(pose.focal_point, pose.position))),
      2.5, 1e-12);
  // View-up: the component of up orthogonal to the looking direction.
  EXPECT_NEAR(dot(pose.view_up, want), 0.0, 1e-12);
  EXPECT_GT(dot(pose.view_up, up), 0.9);
  EXPECT_NEAR(pose.clipping_range[0], 0.1, 1e-9);
  EXPECT_NEAR(pose.clipping_range[1], 50.0, 1e-7);
  EXPECT_NEAR(pose.view_angle, 2 * std::atan(0.1 / 0.1) * 180 / M_PI, 1e-9);
}

TEST(RenderCamera, VtkTransformsEqualHostMatrices) {
  const mat4 view = look_at({-3, 1, 2}, {0, 0, 0}, {0, 0, 1});
  const mat4 proj = frustum(-0.07, 0.05, -0.04, 0.06, 0.05, 20.0);  // off-axis, as a VR eye
  vtkNew<vtkCamera> cam;
  fleet::render::eye e;
  e.view = view;
  e.projection = proj;
  fleet::render::apply_eye(cam, e);
  // Whatever aspect VTK's renderer passes, the explicit projection is used as is.
  for (double aspect : {0.5, 1.0, 1.7}) {
    vtkMatrix4x4* m = cam->GetCompositeProjectionTransformMatrix(aspect, -1, 1);
    for (const vec3& p : {vec3{0, 0, 0}, vec3{0.3, -0.7, 0.2}, vec3{-1, 2, 0.5}}) {
      const auto host = mul(proj, mul(view, {p[0], p[1], p[2], 1}));
      const double in[4] = {p[0], p[1], p[2], 1};
      double out[4];
      m->MultiplyPoint(in, out);
      for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(out[a] / out[3], host[a] / host[3], 1e-9) << "aspect " << aspect;
      }
    }
  }
  // VTK's own view transform (from position, focal point, view-up) is the host's view matrix.
  vtkMatrix4x4* v = cam->GetViewTransformMatrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(v->GetElement(r, c), view[c * 4 + r], 1e-12);
}

TEST(RenderCamera, RejectsBadMatrices) {
  fleet::render::eye e;
  e.view = look_at({0, 0, 5}, {0, 0, 0}, {0, 1, 0});
  vtkNew<vtkCamera> cam;
  fleet::render::eye scaled = e;
  for (int i = 0; i < 3; ++i) scaled.view[i] *= 2;  // a scale in the view matrix
  EXPECT_THROW(fleet::render::apply_eye(cam, scaled), fleet::error);
  fleet::render::eye mirrored = e;
  for (int i = 0; i < 3; ++i) mirrored.view[i] = -mirrored.view[i];  // flips the x axis
  EXPECT_THROW(fleet::render::apply_eye(cam, mirrored), fleet::error);
  fleet::render::eye nan = e;
  nan.projection[5] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(fleet::render::apply_eye(cam, nan), fleet::error);
  fleet::render::eye projective = e;
  projective.view[3] = 0.5;  // bottom row not 0 0 0 1
  EXPECT_THROW(fleet::render::apply_eye(cam, projective), fleet::error);
  EXPECT_THROW(fleet::render::apply_eye(nullptr, e), fleet::error);
  EXPECT_THROW(fleet::render::pose_from_matrices(e.view, e.projection, 0.0), fleet::error);
}

}  // namespace
