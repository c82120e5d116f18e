// Where a contour crosses an edge: shared by the 2D and 3D cores. Internal.
#pragma once

namespace fleet::detail {

/// Interpolation parameter of the crossing between samples a (t = 0) and b (t = 1), computed in
/// double so that integer differences never wrap; clamped, and the midpoint when undefined (NaN
/// or infinite samples).
inline double crossing_t(double value, double a, double b) noexcept {
  const double t = (value - a) / (b - a);
  if (!(t >= 0.0)) return t < 0.0 ? 0.0 : 0.5;  // NaN -> midpoint
  return t > 1.0 ? 1.0 : t;
}

}  // namespace fleet::detail
