// shepp_logan: a 3D Shepp-Logan head phantom on [-1, 1]^3. The ellipsoids are the commonly
// published 3D extension of the phantom (L. A. Shepp and B. F. Logan, "The Fourier reconstruction
// of a head section", IEEE Trans. Nucl. Sci. 1974) with the higher-contrast densities of P. Toft,
// "The Radon transform: theory and implementation" (1996), as tabulated in M. Schabel's phantom3d.
// A sample's value is the sum of the densities of the ellipsoids that contain it; a point p is in
// an ellipsoid when R p, with R its z-x-z Euler rotation, lies in the axis-aligned ellipsoid with
// that centre and those semi-axes (the table's convention).
#include <cmath>

#include "field_internal.h"

namespace fleet::data_gen::detail {

namespace {

struct ellipsoid {
  int density;             ///< in tenths, so that sums are exact
  double a, b, c;          ///< semi-axes
  double x0, y0, z0;       ///< centre (in the rotated frame)
  double phi, theta, psi;  ///< z-x-z Euler angles, degrees
};

constexpr ellipsoid phantom[] = {
    {10, 0.6900, 0.920, 0.810, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {-8, 0.6624, 0.874, 0.780, 0.0, -0.0184, 0.0, 0.0, 0.0, 0.0},
    {-2, 0.1100, 0.310, 0.220, 0.22, 0.0, 0.0, -18.0, 0.0, 10.0},
    {-2, 0.1600, 0.410, 0.280, -0.22, 0.0, 0.0, 18.0, 0.0, 10.0},
    {1, 0.2100, 0.250, 0.410, 0.0, 0.35, -0.15, 0.0, 0.0, 0.0},
    {1, 0.0460, 0.046, 0.050, 0.0, 0.1, 0.25, 0.0, 0.0, 0.0},
    {1, 0.0460, 0.046, 0.050, 0.0, -0.1, 0.25, 0.0, 0.0, 0.0},
    {1, 0.0460, 0.023, 0.050, -0.08, -0.605, 0.0, 0.0, 0.0, 0.0},
    {1, 0.0230, 0.023, 0.020, 0.0, -0.606, 0.0, 0.0, 0.0, 0.0},
    {1, 0.0230, 0.046, 0.020, 0.06, -0.605, 0.0, 0.0, 0.0, 0.0},
};
constexpr int ellipsoid_count = static_cast<int>(sizeof(phantom) / sizeof(phantom[0]));

using mat3 = std::array<std::array<double, 3>, 3>;

mat3 multiply(const mat3& l, const mat3& r) {
  mat3 m{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) m[i][j] += l[i][k] * r[k][j];
  return m;
}

/// The frame rotation (coordinates of a fixed point in axes turned by @p angle radians).
mat3 about_z(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {{{c, s, 0.0}, {-s, c, 0.0}, {0.0, 0.0, 1.0}}};
}
mat3 about_x(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {{{1.0, 0.0, 0.0}, {0.0, c, s}, {0.0, -s, c}}};
}

/// One ellipsoid ready for testing: rotation, centre and inverse squared semi-axes.
struct prepared {
  mat3 r;
  double centre[3];
  double inv_sq[3];
  int density;  ///< tenths
};

class shepp_logan final : public row_evaluator {
public:
  explicit shepp_logan(const field_params& p) {
    x_ = axis_coordinates(p.dims[0], -1.0, 1.0);
    y_ = axis_coordinates(p.dims[1], -1.0, 1.0);
    z_ = axis_coordinates(p.dims[2], -1.0, 1.0);
    constexpr double deg = pi / 180.0;
    for (int n = 0; n < ellipsoid_count; ++n) {
      const ellipsoid& e = phantom[n];
      prepared q{};
      // First phi about z, then theta about the new x, then psi about the new z.
      q.r = multiply(about_z(e.psi * deg), multiply(about_x(e.theta * deg), about_z(e.phi * deg)));
      q.centre[0] = e.x0;
      q.centre[1] = e.y0;
      q.centre[2] = e.z0;
      q.inv_sq[0] = 1.0 / (e.a * e.a);
      q.inv_sq[1] = 1.0 / (e.b * e.b);
      q.inv_sq[2] = 1.0 / (e.c * e.c);
      q.density = e.density;
      e_[n] = q;
    }
  }

  void row(std::int64_t j, std::int64_t k, double* out) const override {
    const double y = y_[static_cast<std::size_t>(j)];
    const double z = z_[static_cast<std::size_t>(k)];
    // The y, z part of each ellipsoid's rotated, centred coordinates is constant along the row.
    double base[ellipsoid_count][3];
    for (int n = 0; n < ellipsoid_count; ++n)
      for (int a = 0; a < 3; ++a)
        base[n][a] = e_[n].r[a][1] * y + e_[n].r[a][2] * z - e_[n].centre[a];
    for (std::size_t i = 0, nx = x_.size(); i < nx; ++i) {
      const double x = x_[i];
      int tenths = 0;
      for (int n = 0; n < ellipsoid_count; ++n) {
        const prepared& q = e_[n];
        const double u0 = q.r[0][0] * x + base[n][0];
        const double u1 = q.r[1][0] * x + base[n][1];
        const double u2 = q.r[2][0] * x + base[n][2];
        if (u0 * u0 * q.inv_sq[0] + u1 * u1 * q.inv_sq[1] + u2 * u2 * q.inv_sq[2] <= 1.0)
          tenths += q.density;
      }
      out[i] = tenths / 10.0;
    }
  }

private:
  std::vector<double> x_, y_, z_;
  prepared e_[ellipsoid_count];
};

}  // namespace

std::unique_ptr<row_evaluator> make_shepp_logan(const field_params& p) {
  return std::make_unique<shepp_logan>(p);
}

}  // namespace fleet::data_gen::detail
