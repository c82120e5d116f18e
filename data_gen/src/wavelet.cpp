// wavelet: vtkRTAnalyticSource's RTData with its default parameters, written from its formula:
//   value = Maximum exp(-(x^2 + y^2 + z^2) / (2 sd^2)) + XMag sin(XFreq x) + YMag sin(YFreq y)
//           + ZMag cos(ZFreq z),
//   x = (Center_x - i) / (whole extent width in x),  likewise y and z.
// The operations follow VTK's order and precision (the three sinusoids rounded to float, the sum
// in double), so a float32 result equals VTK's bit for bit with the same libm.
#include <cmath>

#include "field_internal.h"

namespace fleet::data_gen::detail {

namespace {

constexpr double maximum = 255.0;
constexpr double standard_deviation = 0.5;
constexpr double centre[3] = {0.0, 0.0, 0.0};
constexpr double freq[3] = {60.0, 30.0, 40.0};
constexpr double mag[3] = {10.0, 18.0, 5.0};

class wavelet final : public row_evaluator {
public:
  explicit wavelet(const field_params& p) {
    const auto eb = p.effective_extent_begin();
    for (int a = 0; a < 3; ++a) {
      const std::int64_t n = p.dims[a];
      const double scale = n > 1 ? 1.0 / static_cast<double>(n - 1) : 1.0;
      sq_[a].resize(static_cast<std::size_t>(n));
      term_[a].resize(static_cast<std::size_t>(n));
      for (std::int64_t i = 0; i < n; ++i) {
        double x = centre[a] - static_cast<double>(eb[a] + i);
        x *= scale;
        sq_[a][static_cast<std::size_t>(i)] = x * x;
        // x and y use a sine, z a cosine.
        const double s = a < 2 ? std::sin(freq[a] * x) : std::cos(freq[a] * x);
        term_[a][static_cast<std::size_t>(i)] = static_cast<float>(mag[a] * s);
      }
    }
  }

  void row(std::int64_t j, std::int64_t k, double* out) const override {
    const double temp2 = 1.0 / (2.0 * standard_deviation * standard_deviation);
    const double zy = sq_[2][static_cast<std::size_t>(k)] + sq_[1][static_cast<std::size_t>(j)];
    const double yf = term_[1][static_cast<std::size_t>(j)];
    const double zf = term_[2][static_cast<std::size_t>(k)];
    for (std::size_t i = 0, n = sq_[0].size(); i < n; ++i) {
      const double sum = zy + sq_[0][i];
      out[i] = maximum * std::exp(-sum * temp2) + static_cast<double>(term_[0][i]) + yf + zf;
    }
  }

private:
  std::vector<double> sq_[3];   ///< squared normalized coordinate
  std::vector<float> term_[3];  ///< the axis's sinusoid, rounded to float as in VTK
};

}  // namespace

std::unique_ptr<row_evaluator> make_wavelet(const field_params& p) {
  return std::make_unique<wavelet>(p);
}

}  // namespace fleet::data_gen::detail
