// make_field(): parameter checks, the field-to-stored-value map, and the parallel driver that
// evaluates a field row by row and converts it to the requested scalar type.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "field_internal.h"
#include "fleet/smp.h"

namespace fleet::data_gen {

namespace detail {

std::vector<double> axis_coordinates(std::int64_t n, double lo, double hi) {
  std::vector<double> c(static_cast<std::size_t>(n));
  if (n == 1) {
    c[0] = lo + (hi - lo) * 0.5;
    return c;
  }
  const double last = static_cast<double>(n - 1);
  for (std::int64_t i = 0; i < n; ++i)
    c[static_cast<std::size_t>(i)] = lo + (hi - lo) * (static_cast<double>(i) / last);
  return c;
}

std::unique_ptr<row_evaluator> make_evaluator(const field_params& p) {
  switch (p.kind) {
    case field_kind::sphere: return make_sphere(p);
    case field_kind::gyroid: return make_gyroid(p);
    case field_kind::tangle: return make_tangle(p);
    case field_kind::wavelet: return make_wavelet(p);
    case field_kind::marschner_lobb: return make_marschner_lobb(p);
    case field_kind::noise: return make_noise(p);
    case field_kind::shepp_logan: return make_shepp_logan(p);
  }
  throw error("data_gen: unknown field kind");
}

std::array<double, 2> field_range_unchecked(const field_params& p) {
  switch (p.kind) {
    case field_kind::sphere: {
      const double hi = sphere_max_distance(p);
      return {0.0, hi > 0.0 ? hi : 1.0};
    }
    case field_kind::gyroid: return {-1.5, 1.5};
    case field_kind::tangle: return {-6.95, 119.8};
    case field_kind::wavelet: return {-33.0, 288.0};
    case field_kind::marschner_lobb: return {0.0, 1.0};
    case field_kind::noise: return {-1.0, 1.0};
    case field_kind::shepp_logan: return {0.0, 1.0};
  }
  return {0.0, 1.0};
}

linear_map stored_map(const field_params& p) {
  linear_map m;
  if (p.type == scalar_type::float32 || p.type == scalar_type::float64) return m;
  const auto f = field_range_unchecked(p);
  const auto t = stored_range(p.type);
  m.identity = false;
  m.lo_f = f[0];
  m.width_f = f[1] - f[0];
  m.lo_t = t[0];
  m.span_t = t[1] - t[0];
  m.hi_t = t[1];
  return m;
}

}  // namespace detail

namespace {

template <class T>
void store_row(const double* in, std::int64_t n, T* out, const detail::linear_map& m) {
  if constexpr (std::is_floating_point_v<T>) {
    for (std::int64_t i = 0; i < n; ++i) out[i] = static_cast<T>(in[i]);
  } else {
    for (std::int64_t i = 0; i < n; ++i) {
      double s = std::round(m.apply(in[i]));
      // Written so that a NaN lands on lo_t rather than in an undefined conversion.
      s = s >= m.lo_t ? s : m.lo_t;
      s = s <= m.hi_t ? s : m.hi_t;
      out[i] = static_cast<T>(s);
    }
  }
}

/// Fills the samples [b, e) of the field (counted from its first sample) into @p out, x fastest.
template <class T>
void fill(const detail::row_evaluator& ev, const field_params& p, T* out,
          const std::array<std::int64_t, 3>& b, const std::array<std::int64_t, 3>& e) {
  const std::int64_t nx = e[0] - b[0];
  const std::int64_t ny = e[1] - b[1];
  const std::int64_t rows = ny * (e[2] - b[2]);
  const detail::linear_map m = detail::stored_map(p);
  // Rows rather than z-slices, so that thin volumes (one slice) still split; ~16K samples a task.
  const std::int64_t grain = std::max<std::int64_t>(1, 16384 / nx);
  smp::parallel_for(0, rows, grain, [&](std::int64_t rb, std::int64_t re) {
    // Evaluators make whole rows of the field; a box narrower in x keeps its part.
    std::vector<double> row(static_cast<std::size_t>(p.dims[0]));
    for (std::int64_t r = rb; r < re; ++r) {
      ev.row(b[1] + r % ny, b[2] + r / ny, row.data());
      store_row(row.data() + b[0], nx, out + r * nx, m);
    }
  });
}

}  // namespace

std::array<std::int64_t, 3> field_params::effective_extent_begin() const noexcept {
  if (extent_begin) return *extent_begin;
  if (kind == field_kind::wavelet) return {-(dims[0] / 2), -(dims[1] / 2), -(dims[2] / 2)};
  return {0, 0, 0};
}

void field_params::validate() const {
  detail::checked_volume_bytes(dims, type, spacing, origin);
  const auto eb = effective_extent_begin();
  for (int a = 0; a < 3; ++a)
    if (eb[a] > std::numeric_limits<std::int64_t>::max() - dims[a] ||
        eb[a] < -(std::int64_t{1} << 53) || eb[a] + dims[a] > (std::int64_t{1} << 53))
      throw error("data_gen: extent_begin + dims must stay within +-2^53");
  switch (kind) {
    case field_kind::sphere:
      if (!std::isfinite(radius_fraction) || radius_fraction < 0.0)
        throw error("data_gen: sphere radius_fraction must be finite and >= 0");
      break;
    case field_kind::gyroid:
      if (!std::isfinite(periods) || periods <= 0.0)
        throw error("data_gen: gyroid periods must be finite and > 0");
      break;
    case field_kind::noise:
      if (octaves < 1 || octaves > 16)
        throw error("data_gen: noise octaves must be in [1, 16] (got " + std::to_string(octaves) +
                    ")");
      if (!std::isfinite(frequency) || frequency <= 0.0 || frequency > 1e9)
        throw error("data_gen: noise frequency must be in (0, 1e9]");
      break;
    case field_kind::tangle:
    case field_kind::wavelet:
    case field_kind::marschner_lobb:
    case field_kind::shepp_logan: break;
    default: throw error("data_gen: unknown field kind");
  }
}

field_params vtk_wavelet_params(const std::array<std::int64_t, 6>& whole_extent, scalar_type type) {
  field_params p;
  p.kind = field_kind::wavelet;
  p.type = type;
  std::array<std::int64_t, 3> eb{};
  for (int a = 0; a < 3; ++a) {
    if (whole_extent[2 * a + 1] < whole_extent[2 * a])
      throw error("vtk_wavelet_params: extent maximum below its minimum on axis " +
                  std::to_string(a));
    p.dims[a] = whole_extent[2 * a + 1] - whole_extent[2 * a] + 1;
    eb[a] = whole_extent[2 * a];
  }
  p.extent_begin = eb;
  return p;
}

std::array<double, 2> field_range(const field_params& p) {
  p.validate();
  return detail::field_range_unchecked(p);
}

std::array<double, 2> stored_range(scalar_type t) noexcept {
  switch (t) {
    case scalar_type::int8: return {-127.0, 127.0};
    case scalar_type::uint8: return {0.0, 255.0};
    case scalar_type::int16: return {-30000.0, 30000.0};
    case scalar_type::uint16: return {0.0, 60000.0};
    case scalar_type::int32: return {-2e9, 2e9};
    case scalar_type::uint32: return {0.0, 4e9};
    case scalar_type::int64: return {-1e15, 1e15};
    case scalar_type::uint64: return {0.0, 2e15};
    case scalar_type::float32:
    case scalar_type::float64: break;
  }
  constexpr double inf = std::numeric_limits<double>::infinity();
  return {-inf, inf};
}

double to_stored_value(const field_params& p, double v) {
  p.validate();
  return detail::stored_map(p).apply(v);
}

double suggested_iso_value(const field_params& p) {
  p.validate();
  switch (p.kind) {
    case field_kind::sphere: {
      double shortest = std::numeric_limits<double>::infinity();
      for (int a = 0; a < 3; ++a)
        if (p.dims[a] > 1)
          shortest =
              std::min(shortest, static_cast<double>(p.dims[a] - 1) * std::abs(p.spacing[a]));
      return std::isfinite(shortest) ? p.radius_fraction * 0.5 * shortest : 0.0;
    }
    case field_kind::gyroid:
    case field_kind::tangle:
    case field_kind::noise: return 0.0;
    case field_kind::wavelet: return 157.09;
    case field_kind::marschner_lobb: return 0.5;
    case field_kind::shepp_logan: return 0.25;
  }
  return 0.0;
}

double evaluate_field(const field_params& p, std::int64_t i, std::int64_t j, std::int64_t k) {
  p.validate();
  if (i < 0 || j < 0 || k < 0 || i >= p.dims[0] || j >= p.dims[1] || k >= p.dims[2])
    throw error("evaluate_field: sample (" + std::to_string(i) + ", " + std::to_string(j) + ", " +
                std::to_string(k) + ") is outside the dims");
  const auto ev = detail::make_evaluator(p);
  std::vector<double> row(static_cast<std::size_t>(p.dims[0]));
  ev->row(j, k, row.data());
  return row[static_cast<std::size_t>(i)];
}

volume make_field(const field_params& p) { return make_field_box(p, {0, 0, 0}, p.dims); }

volume make_field_box(const field_params& p, const std::array<std::int64_t, 3>& begin,
                      const std::array<std::int64_t, 3>& end) {
  p.validate();
  for (int a = 0; a < 3; ++a)
    if (begin[a] < 0 || end[a] > p.dims[a] || begin[a] >= end[a])
      throw error("data_gen: the box [" + std::to_string(begin[a]) + ", " +
                  std::to_string(end[a]) + ") on axis " + std::to_string(a) +
                  " is outside the field's " + std::to_string(p.dims[a]) + " samples");
  const auto ev = detail::make_evaluator(p);
  auto eb = p.effective_extent_begin();
  for (int a = 0; a < 3; ++a) eb[a] += begin[a];
  volume v({end[0] - begin[0], end[1] - begin[1], end[2] - begin[2]}, p.type, p.spacing,
           p.origin, eb);
  void* d = v.data();
  switch (p.type) {
    case scalar_type::int8: fill(*ev, p, static_cast<std::int8_t*>(d), begin, end); break;
    case scalar_type::uint8: fill(*ev, p, static_cast<std::uint8_t*>(d), begin, end); break;
    case scalar_type::int16: fill(*ev, p, static_cast<std::int16_t*>(d), begin, end); break;
    case scalar_type::uint16: fill(*ev, p, static_cast<std::uint16_t*>(d), begin, end); break;
    case scalar_type::int32: fill(*ev, p, static_cast<std::int32_t*>(d), begin, end); break;
    case scalar_type::uint32: fill(*ev, p, static_cast<std::uint32_t*>(d), begin, end); break;
    case scalar_type::int64: fill(*ev, p, static_cast<std::int64_t*>(d), begin, end); break;
    case scalar_type::uint64: fill(*ev, p, static_cast<std::uint64_t*>(d), begin, end); break;
    case scalar_type::float32: fill(*ev, p, static_cast<float*>(d), begin, end); break;
    case scalar_type::float64: fill(*ev, p, static_cast<double*>(d), begin, end); break;
  }
  return v;
}

}  // namespace fleet::data_gen
