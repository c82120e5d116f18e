// volume_view: validation and defaults.
#include "fleet/volume.h"

#include <cmath>
#include <limits>
#include <string>

namespace fleet {

const char* scalar_type_name(scalar_type t) noexcept {
  switch (t) {
    case scalar_type::int8: return "int8";
    case scalar_type::uint8: return "uint8";
    case scalar_type::int16: return "int16";
    case scalar_type::uint16: return "uint16";
    case scalar_type::int32: return "int32";
    case scalar_type::uint32: return "uint32";
    case scalar_type::int64: return "int64";
    case scalar_type::uint64: return "uint64";
    case scalar_type::float32: return "float32";
    case scalar_type::float64: return "float64";
  }
  return "unknown";
}

std::size_t scalar_type_size(scalar_type t) noexcept {
  switch (t) {
    case scalar_type::int8:
    case scalar_type::uint8: return 1;
    case scalar_type::int16:
    case scalar_type::uint16: return 2;
    case scalar_type::int32:
    case scalar_type::uint32:
    case scalar_type::float32: return 4;
    case scalar_type::int64:
    case scalar_type::uint64:
    case scalar_type::float64: return 8;
  }
  return 0;
}

std::array<std::int64_t, 3> volume_view::effective_increments() const noexcept {
  if (increments[0] != 0 || increments[1] != 0 || increments[2] != 0) return increments;
  const std::int64_t c = components;
  return {c, c * dims[0], c * dims[0] * dims[1]};
}

bool volume_view::axis_aligned() const noexcept {
  static constexpr std::array<double, 9> identity{1, 0, 0, 0, 1, 0, 0, 0, 1};
  return direction == identity;
}

void volume_view::validate() const {
  if (!data) throw error("fleet: volume has no scalar data (null pointer)");
  for (int a = 0; a < 3; ++a)
    if (dims[a] < 1)
      throw error("fleet: volume dimension " + std::to_string(a) + " is " +
                  std::to_string(dims[a]) + "; every dimension must be >= 1");
  constexpr std::int64_t max = std::numeric_limits<std::int64_t>::max();
  if (dims[0] > max / dims[1] || dims[0] * dims[1] > max / dims[2])
    throw error("fleet: volume dimensions " + std::to_string(dims[0]) + "x" +
                std::to_string(dims[1]) + "x" + std::to_string(dims[2]) +
                " overflow a 64-bit sample count");
  if (components < 1)
    throw error("fleet: volume has " + std::to_string(components) + " components; need >= 1");
  if (component < 0 || component >= components)
    throw error("fleet: component " + std::to_string(component) + " is out of range [0, " +
                std::to_string(components) + ")");
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(spacing[a]) || spacing[a] == 0.0)
      throw error("fleet: spacing along axis " + std::to_string(a) +
                  " must be finite and non-zero");
    if (!std::isfinite(origin[a])) throw error("fleet: origin must be finite");
  }
  for (double d : direction)
    if (!std::isfinite(d)) throw error("fleet: direction matrix must be finite");
  const auto& m = direction;
  const double det = m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
                     m[2] * (m[3] * m[7] - m[4] * m[6]);
  if (!(std::abs(det) > 1e-12)) throw error("fleet: direction matrix is singular");
}

}  // namespace fleet
