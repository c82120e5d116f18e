// Internals of the field generators: one row evaluator per field, each in its own file, and the
// linear map from field units to stored integer values that make_field() and to_stored_value()
// share.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "fleet/data_gen.h"

namespace fleet::data_gen::detail {

/// Evaluates one field a row at a time. Built once per call from validated parameters; row() is
/// const and is called concurrently from several threads, so an evaluator keeps no mutable state.
/// A row's values depend only on (j, k) and the parameters: that is what makes the output the same
/// on every backend and thread count.
class row_evaluator {
public:
  virtual ~row_evaluator() = default;
  /// Writes the dims[0] field values of row (j, k) (counted from the first sample) to @p out.
  virtual void row(std::int64_t j, std::int64_t k, double* out) const = 0;
};

/// Normalized coordinates of the n samples of an axis mapped onto [lo, hi]: lo + (hi - lo) * u,
/// u = i / (n - 1), or u = 0.5 when n == 1. The ends and (for odd n) the middle are exact when
/// lo, hi and their midpoint are representable.
std::vector<double> axis_coordinates(std::int64_t n, double lo, double hi);

std::unique_ptr<row_evaluator> make_sphere(const field_params& p);
/// The sphere's largest value: the distance of the farthest corner, computed exactly as the
/// evaluator computes it. @pre p is valid.
double sphere_max_distance(const field_params& p);
std::unique_ptr<row_evaluator> make_gyroid(const field_params& p);
std::unique_ptr<row_evaluator> make_tangle(const field_params& p);
std::unique_ptr<row_evaluator> make_wavelet(const field_params& p);
std::unique_ptr<row_evaluator> make_marschner_lobb(const field_params& p);
std::unique_ptr<row_evaluator> make_noise(const field_params& p);
std::unique_ptr<row_evaluator> make_shepp_logan(const field_params& p);

/// The evaluator for p.kind. @pre p is valid.
std::unique_ptr<row_evaluator> make_evaluator(const field_params& p);

/// stored = lo_t + ((v - lo_f) / width_f) * span_t, then rounded and clamped to [lo_t, hi_t]
/// (integer types). Written with a division so that both ends of the field range map exactly
/// onto the ends of the stored range.
struct linear_map {
  double lo_f = 0.0;
  double width_f = 1.0;  ///< hi_f - lo_f
  double lo_t = 0.0;
  double span_t = 0.0;  ///< hi_t - lo_t (exact: both are integers below 2^53)
  double hi_t = 0.0;
  bool identity = true;  ///< float types: stored as is
  double apply(double v) const noexcept {
    return identity ? v : lo_t + ((v - lo_f) / width_f) * span_t;
  }
};
/// @pre p is valid.
linear_map stored_map(const field_params& p);
/// The nominal range without validation. @pre p is valid.
std::array<double, 2> field_range_unchecked(const field_params& p);

/// Checks dims, spacing and origin as volume's constructor does; returns the size in bytes.
/// @throw fleet::error.
std::size_t checked_volume_bytes(const std::array<std::int64_t, 3>& dims, scalar_type type,
                                 const std::array<double, 3>& spacing,
                                 const std::array<double, 3>& origin);

constexpr double pi = 3.14159265358979323846;

}  // namespace fleet::data_gen::detail
