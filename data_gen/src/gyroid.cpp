// gyroid: sin x cos y + sin y cos z + sin z cos x, `periods` periods across each axis.
#include <cmath>

#include "field_internal.h"

namespace fleet::data_gen::detail {

namespace {

class gyroid final : public row_evaluator {
public:
  explicit gyroid(const field_params& p) {
    for (int a = 0; a < 3; ++a) {
      const auto c = axis_coordinates(p.dims[a], 0.0, 2.0 * pi * p.periods);
      sin_[a].resize(c.size());
      cos_[a].resize(c.size());
      for (std::size_t i = 0; i < c.size(); ++i) {
        sin_[a][i] = std::sin(c[i]);
        cos_[a][i] = std::cos(c[i]);
      }
    }
  }

  void row(std::int64_t j, std::int64_t k, double* out) const override {
    const double sy = sin_[1][static_cast<std::size_t>(j)];
    const double cy = cos_[1][static_cast<std::size_t>(j)];
    const double sz = sin_[2][static_cast<std::size_t>(k)];
    const double cz = cos_[2][static_cast<std::size_t>(k)];
    const double sycz = sy * cz;
    const double* sx = sin_[0].data();
    const double* cx = cos_[0].data();
    for (std::size_t i = 0, n = sin_[0].size(); i < n; ++i) out[i] = sx[i] * cy + sycz + sz * cx[i];
  }

private:
  std::vector<double> sin_[3], cos_[3];
};

}  // namespace

std::unique_ptr<row_evaluator> make_gyroid(const field_params& p) {
  return std::make_unique<gyroid>(p);
}

}  // namespace fleet::data_gen::detail
