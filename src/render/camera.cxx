// Host view and projection matrices to a vtkCamera.
#include <vtkCamera.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>

#include <cmath>
#include <string>

#include "fleet/render/external_renderer.h"

namespace fleet::render {
namespace {

double at(const mat4& m, int row, int col) { return m[col * 4 + row]; }

void check_finite(const mat4& m, const char* what) {
  for (double v : m) {
    if (!std::isfinite(v)) {
      throw error(std::string("fleet::render: the ") + what + " matrix holds a non-finite value");
    }
  }
}

}  // namespace

camera_pose pose_from_matrices(const mat4& view, const mat4& projection, double focal_distance) {
  check_finite(view, "view");
  check_finite(projection, "projection");
  if (!std::isfinite(focal_distance) || focal_distance <= 0) {
    throw error("fleet::render: the focal distance must be finite and > 0");
  }
  constexpr double kTol = 1e-6;
  if (std::abs(at(view, 3, 0)) > kTol || std::abs(at(view, 3, 1)) > kTol ||
      std::abs(at(view, 3, 2)) > kTol || std::abs(at(view, 3, 3) - 1) > kTol) {
    throw error("fleet::render: the view matrix's bottom row must be 0 0 0 1");
  }
  // The rows of the rotation R are the eye's axes in world coordinates: x right, y up, z back.
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      double dot = 0;
      for (int c = 0; c < 3; ++c) dot += at(view, a, c) * at(view, b, c);
      if (std::abs(dot - (a == b ? 1.0 : 0.0)) > kTol) {
        throw error(
            "fleet::render: the view matrix must be rigid (its upper 3x3 a rotation, no scale "
            "or shear)");
      }
    }
  }
  const double det =
      at(view, 0, 0) * (at(view, 1, 1) * at(view, 2, 2) - at(view, 1, 2) * at(view, 2, 1)) -
      at(view, 0, 1) * (at(view, 1, 0) * at(view, 2, 2) - at(view, 1, 2) * at(view, 2, 0)) +
      at(view, 0, 2) * (at(view, 1, 0) * at(view, 2, 1) - at(view, 1, 1) * at(view, 2, 0));
  if (det < 0) {
    throw error("fleet::render: the view matrix must be a rotation, not a reflection");
  }
  camera_pose pose;
  // Eye position: the world point that the view maps to the origin, -R^T t.
  for (int c = 0; c < 3; ++c) {
    double p = 0;
    for (int r = 0; r < 3; ++r) p -= at(view, r, c) * at(view, r, 3);
    pose.position[c] = p;
  }
  for (int c = 0; c < 3; ++c) {
    pose.view_up[c] = at(view, 1, c);
    pose.focal_point[c] = pose.position[c] - focal_distance * at(view, 2, c);
  }
  // A perspective projection has bottom row 0 0 -1 0; then z_clip = A z + B, w = -z with
  // A = P(2,2), B = P(2,3), and the near and far planes are where z_ndc = -1 and +1.
  if (at(projection, 3, 0) == 0 && at(projection, 3, 1) == 0 && at(projection, 3, 2) == -1 &&
      at(projection, 3, 3) == 0) {
    const double a = at(projection, 2, 2);
    const double b = at(projection, 2, 3);
    if (a != 1 && a != -1) {
      const double n = b / (a - 1);
      const double f = b / (a + 1);
      if (n > 0 && f > n && std::isfinite(f)) {
        pose.clipping_range = {n, f};
      }
    }
    // P(1,1) = 2n / (top - bottom) = cot(half angle) for a symmetric frustum.
    const double p11 = at(projection, 1, 1);
    if (p11 > 0) {
      pose.view_angle = 2 * std::atan(1 / p11) * 180 / 3.14159265358979323846;
    }
  }
  return pose;
}

void apply_eye(vtkCamera* camera, const eye& e, double focal_distance) {
  if (camera == nullptr) {
    throw error("fleet::render::apply_eye: null camera");
  }
  const camera_pose pose = pose_from_matrices(e.view, e.projection, focal_distance);
  camera->SetPosition(pose.position.data());
  camera->SetFocalPoint(pose.focal_point.data());
  camera->SetViewUp(pose.view_up.data());
  if (pose.clipping_range[1] > 0) {
    camera->SetClippingRange(pose.clipping_range[0], pose.clipping_range[1]);
  }
  if (pose.view_angle > 0) {
    camera->SetViewAngle(pose.view_angle);
  }
  // VTK's matrices are row-major; the host's column-major.
  vtkNew<vtkMatrix4x4> p;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      p->SetElement(r, c, e.projection[c * 4 + r]);
    }
  }
  // The camera keeps its own reference; an explicit projection is used as is, whatever the
  // viewport's aspect ratio and the clipping range.
  camera->SetExplicitProjectionTransformMatrix(p);
  camera->UseExplicitProjectionTransformMatrixOn();
}

}  // namespace fleet::render
