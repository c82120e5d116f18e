// The value range of a view (src/core/value_range.h: `fleet info`, the command line's warning and
// the interactive mode's budget) against a serial brute-force scan in double, on every scalar
// type, strided and multi-component views, non-finite samples, and every backend and thread
// count (the scan is cut into parallel chunks).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "core/value_range.h"
#include "fleet/smp.h"
#include "support/scalar_types.h"

namespace {

using fleet::scalar_type;

constexpr scalar_type all_types[] = {
    scalar_type::int8,   scalar_type::uint8,  scalar_type::int16,   scalar_type::uint16,
    scalar_type::int32,  scalar_type::uint32, scalar_type::int64,   scalar_type::uint64,
    scalar_type::float32, scalar_type::float64};

/// Smallest and largest finite value of component @p c of every sample, read by index.
template <class T>
std::array<double, 2> brute_range(const std::vector<T>& data, const fleet::volume_view& v) {
  const auto inc = v.effective_increments();
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::int64_t k = 0; k < v.dims[2]; ++k)
    for (std::int64_t j = 0; j < v.dims[1]; ++j)
      for (std::int64_t i = 0; i < v.dims[0]; ++i) {
        const double x = double(data[std::size_t(v.component + i * inc[0] + j * inc[1] + k * inc[2])]);
        if (!std::isfinite(x)) continue;
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
  return {lo, hi};
}

/// A 2-component volume of 70 x 33 x 29 samples of type T with values across the type's range,
/// the extremes of component 1 at its last sample (the last chunk's last row).
template <class T>
std::vector<T> make_values(std::int64_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::vector<T> out(std::size_t(2 * n));
  for (auto& x : out) {
    if constexpr (std::is_floating_point_v<T>)
      x = T(std::uniform_real_distribution<double>(-1e3, 1e3)(rng));
    else
      x = T(std::uniform_int_distribution<std::int64_t>(std::int64_t(std::numeric_limits<T>::lowest() / 2),
                                                        std::int64_t(std::numeric_limits<T>::max() / 2))(rng));
  }
  out[out.size() - 1] = std::numeric_limits<T>::lowest();
  out[out.size() - 3] = std::numeric_limits<T>::max();
  return out;
}

TEST(ValueRange, EveryTypeStridedAndMultiComponentOnEveryBackend) {
  for (scalar_type t : all_types) {
    fleet::test::with_scalar_type(t, [&](auto tag) {
      using T = typename decltype(tag)::type;
      SCOPED_TRACE(fleet::scalar_type_name(t));
      const std::int64_t nx = 70, ny = 33, nz = 29;
      const auto data = make_values<T>(nx * ny * nz, 7);
      fleet::volume_view v;
      v.data = data.data();
      v.type = t;
      v.components = 2;
      v.dims = {nx, ny, nz};
      fleet::volume_view strided = v;  // every 3rd sample along x, every 2nd row
      strided.dims = {nx / 3, ny / 2, nz};
      strided.increments = {2 * 3, 2 * nx * 2, 2 * nx * ny};
      for (auto b : fleet::smp::available_backends())
        for (int threads : {1, 2, 3}) {
          fleet::smp::scoped_backend scope(b, threads);
          for (int c = 0; c < 2; ++c) {
            v.component = strided.component = c;
            EXPECT_EQ(fleet::detail::value_range(v), brute_range(data, v));
            EXPECT_EQ(fleet::detail::value_range(strided), brute_range(data, strided));
          }
        }
    });
  }
}

TEST(ValueRange, NonFiniteSamplesAreSkipped) {
  for (scalar_type t : {scalar_type::float32, scalar_type::float64}) {
    fleet::test::with_scalar_type(t, [&](auto tag) {
      using T = typename decltype(tag)::type;
      std::vector<T> data(5 * 4 * 3, std::numeric_limits<T>::quiet_NaN());
      fleet::volume_view v;
      v.data = data.data();
      v.type = t;
      v.dims = {5, 4, 3};
      EXPECT_TRUE(std::isnan(fleet::detail::value_range(v)[0]));
      data[7] = std::numeric_limits<T>::infinity();
      data[8] = -std::numeric_limits<T>::infinity();
      EXPECT_TRUE(std::isnan(fleet::detail::value_range(v)[1]));
      data[40] = T(-2.5);
      data[59] = T(4);
      EXPECT_EQ(fleet::detail::value_range(v), (std::array<double, 2>{-2.5, 4.0}));
    });
  }
}

}  // namespace
