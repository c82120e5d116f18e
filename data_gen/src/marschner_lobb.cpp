// marschner_lobb: the test signal of Marschner and Lobb, "An evaluation of reconstruction filters
// for volume rendering" (IEEE Visualization 1994), with f_M = 6 and alpha = 0.25 on [-1, 1]^3:
//   f = (1 - sin(pi z / 2) + alpha (1 + rho(r))) / (2 (1 + alpha)),
//   rho(r) = cos(2 pi f_M cos(pi r / 2)),  r = sqrt(x^2 + y^2).
#include <cmath>

#include "field_internal.h"

namespace fleet::data_gen::detail {

namespace {

constexpr double f_m = 6.0;
constexpr double alpha = 0.25;

class marschner_lobb final : public row_evaluator {
public:
  explicit marschner_lobb(const field_params& p) {
    x2_ = axis_coordinates(p.dims[0], -1.0, 1.0);
    for (double& x : x2_) x = x * x;
    y2_ = axis_coordinates(p.dims[1], -1.0, 1.0);
    for (double& y : y2_) y = y * y;
    zterm_ = axis_coordinates(p.dims[2], -1.0, 1.0);
    for (double& z : zterm_) z = 1.0 - std::sin(pi * z / 2.0);
  }

  void row(std::int64_t j, std::int64_t k, double* out) const override {
    const double y2 = y2_[static_cast<std::size_t>(j)];
    const double zt = zterm_[static_cast<std::size_t>(k)];
    const double norm = 1.0 / (2.0 * (1.0 + alpha));
    for (std::size_t i = 0, n = x2_.size(); i < n; ++i) {
      const double r = std::sqrt(x2_[i] + y2);
      const double rho = std::cos(2.0 * pi * f_m * std::cos(pi * r / 2.0));
      out[i] = (zt + alpha * (1.0 + rho)) * norm;
    }
  }

private:
  std::vector<double> x2_, y2_, zterm_;
};

}  // namespace

std::unique_ptr<row_evaluator> make_marschner_lobb(const field_params& p) {
  return std::make_unique<marschner_lobb>(p);
}

}  // namespace fleet::data_gen::detail
