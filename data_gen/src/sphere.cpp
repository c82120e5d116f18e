// sphere: Euclidean distance, in world units, from the centre of the volume's bounds.
#include <algorithm>
#include <cmath>

#include "field_internal.h"

namespace fleet::data_gen::detail {

namespace {

/// Squared offset, along axis @p a, of sample @p i from the centre of the bounds. The world
/// positions of the sample and of the centre are computed the same way, so that the middle sample
/// of an odd axis is at distance exactly 0.
double offset_sq(const field_params& p, int a, std::int64_t i) {
  const std::int64_t eb = p.effective_extent_begin()[a];
  const double centre =
      p.origin[a] +
      (static_cast<double>(eb) + 0.5 * static_cast<double>(p.dims[a] - 1)) * p.spacing[a];
  const double d = p.origin[a] + static_cast<double>(eb + i) * p.spacing[a] - centre;
  return d * d;
}

/// The same sum, in the same order, as sphere::row().
double distance(double x2, double y2, double z2) { return std::sqrt((z2 + y2) + x2); }

class sphere final : public row_evaluator {
public:
  explicit sphere(const field_params& p) {
    for (int a = 0; a < 3; ++a) {
      sq_[a].resize(static_cast<std::size_t>(p.dims[a]));
      for (std::int64_t i = 0; i < p.dims[a]; ++i)
        sq_[a][static_cast<std::size_t>(i)] = offset_sq(p, a, i);
    }
  }

  void row(std::int64_t j, std::int64_t k, double* out) const override {
    const double z2 = sq_[2][static_cast<std::size_t>(k)];
    const double y2 = sq_[1][static_cast<std::size_t>(j)];
    const double* x2 = sq_[0].data();
    for (std::size_t i = 0, n = sq_[0].size(); i < n; ++i) out[i] = distance(x2[i], y2, z2);
  }

private:
  std::vector<double> sq_[3];  ///< squared offset from the centre, per axis
};

}  // namespace

std::unique_ptr<row_evaluator> make_sphere(const field_params& p) {
  return std::make_unique<sphere>(p);
}

double sphere_max_distance(const field_params& p) {
  // The distance grows with each squared offset, so the farthest sample is the corner with the
  // largest offset on every axis (first or last sample).
  double m[3];
  for (int a = 0; a < 3; ++a) m[a] = std::max(offset_sq(p, a, 0), offset_sq(p, a, p.dims[a] - 1));
  return distance(m[0], m[1], m[2]);
}

}  // namespace fleet::data_gen::detail
