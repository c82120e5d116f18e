// tangle: the tangle cube x^4 - 5x^2 + y^4 - 5y^2 + z^4 - 5z^2 + 11.8 on [-3, 3]^3.
#include "field_internal.h"

namespace fleet::data_gen::detail {

namespace {

class tangle final : public row_evaluator {
public:
  explicit tangle(const field_params& p) {
    // The polynomial is a sum of one term per axis, so each axis is tabulated once.
    for (int a = 0; a < 3; ++a) {
      const auto c = axis_coordinates(p.dims[a], -3.0, 3.0);
      term_[a].resize(c.size());
      for (std::size_t i = 0; i < c.size(); ++i) {
        const double x2 = c[i] * c[i];
        term_[a][i] = x2 * x2 - 5.0 * x2;
      }
    }
  }

  void row(std::int64_t j, std::int64_t k, double* out) const override {
    const double yz = term_[1][static_cast<std::size_t>(j)] + term_[2][static_cast<std::size_t>(k)];
    const double* tx = term_[0].data();
    for (std::size_t i = 0, n = term_[0].size(); i < n; ++i) out[i] = (tx[i] + yz) + 11.8;
  }

private:
  std::vector<double> term_[3];
};

}  // namespace

std::unique_ptr<row_evaluator> make_tangle(const field_params& p) {
  return std::make_unique<tangle>(p);
}

}  // namespace fleet::data_gen::detail
