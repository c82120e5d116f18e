// data_gen::volume (an owning, contiguous volume) and the 256 marching-cubes cases.
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "fleet/data_gen.h"

namespace fleet::data_gen {

namespace {

/// Checks the shape and placement of a volume and returns its size in bytes.
std::size_t checked_bytes(const std::array<std::int64_t, 3>& dims, scalar_type type,
                          const std::array<double, 3>& spacing,
                          const std::array<double, 3>& origin) {
  static const char* axis = "xyz";
  std::int64_t count = 1;
  for (int a = 0; a < 3; ++a) {
    if (dims[a] < 1)
      throw error(std::string("data_gen: dims[") + axis[a] + "] must be >= 1 (got " +
                  std::to_string(dims[a]) + ")");
    if (!std::isfinite(spacing[a]) || spacing[a] == 0.0)
      throw error(std::string("data_gen: spacing along ") + axis[a] +
                  " must be finite and non-zero");
    if (!std::isfinite(origin[a]))
      throw error(std::string("data_gen: origin along ") + axis[a] + " must be finite");
  }
  const auto size = static_cast<std::int64_t>(scalar_type_size(type));
  const std::int64_t limit = std::numeric_limits<std::int64_t>::max() / size;
  for (int a = 0; a < 3; ++a) {
    if (count > limit / dims[a])
      throw error("data_gen: the volume's size in bytes overflows 64 bits");
    count *= dims[a];
  }
  if (static_cast<std::uint64_t>(count * size) > std::numeric_limits<std::size_t>::max())
    throw error("data_gen: the volume's size in bytes does not fit in size_t");
  return static_cast<std::size_t>(count * size);
}

template <class T>
void fill_cube_case(T* out, int case_index) {
  for (int c = 0; c < 8; ++c) out[c] = static_cast<T>((case_index >> c) & 1);
}

}  // namespace

namespace detail {
std::size_t checked_volume_bytes(const std::array<std::int64_t, 3>& dims, scalar_type type,
                                 const std::array<double, 3>& spacing,
                                 const std::array<double, 3>& origin) {
  return checked_bytes(dims, type, spacing, origin);
}
}  // namespace detail

volume::volume(std::array<std::int64_t, 3> dims, scalar_type type, std::array<double, 3> spacing,
               std::array<double, 3> origin, std::array<std::int64_t, 3> extent_begin)
    : dims_(dims), type_(type), spacing_(spacing), origin_(origin), extent_begin_(extent_begin) {
  bytes_.resize(checked_bytes(dims, type, spacing, origin));
}

volume::volume(volume&& o) noexcept
    : bytes_(std::move(o.bytes_)),
      dims_(std::exchange(o.dims_, {0, 0, 0})),
      type_(o.type_),
      spacing_(o.spacing_),
      origin_(o.origin_),
      extent_begin_(o.extent_begin_) {}

volume& volume::operator=(volume&& o) noexcept {
  if (this != &o) {
    bytes_ = std::move(o.bytes_);
    dims_ = std::exchange(o.dims_, {0, 0, 0});
    type_ = o.type_;
    spacing_ = o.spacing_;
    origin_ = o.origin_;
    extent_begin_ = o.extent_begin_;
  }
  return *this;
}

volume_view volume::view() const noexcept {
  volume_view v;
  v.data = bytes_.data();
  v.type = type_;
  v.components = 1;
  v.component = 0;
  v.dims = dims_;
  v.increments = {0, 0, 0};
  v.extent_begin = extent_begin_;
  v.origin = origin_;
  v.spacing = spacing_;
  return v;
}

void volume::check_type(scalar_type t) const {
  if (t != type_)
    throw error(std::string("data_gen::volume holds ") + scalar_type_name(type_) + " values, not " +
                scalar_type_name(t));
}

double volume::value(std::int64_t i, std::int64_t j, std::int64_t k) const noexcept {
  const auto n = static_cast<std::size_t>(index(i, j, k));
  const std::byte* p = bytes_.data();
  switch (type_) {
    case scalar_type::int8: return reinterpret_cast<const std::int8_t*>(p)[n];
    case scalar_type::uint8: return reinterpret_cast<const std::uint8_t*>(p)[n];
    case scalar_type::int16: return reinterpret_cast<const std::int16_t*>(p)[n];
    case scalar_type::uint16: return reinterpret_cast<const std::uint16_t*>(p)[n];
    case scalar_type::int32: return reinterpret_cast<const std::int32_t*>(p)[n];
    case scalar_type::uint32: return reinterpret_cast<const std::uint32_t*>(p)[n];
    case scalar_type::int64:
      return static_cast<double>(reinterpret_cast<const std::int64_t*>(p)[n]);
    case scalar_type::uint64:
      return static_cast<double>(reinterpret_cast<const std::uint64_t*>(p)[n]);
    case scalar_type::float32: return reinterpret_cast<const float*>(p)[n];
    case scalar_type::float64: return reinterpret_cast<const double*>(p)[n];
  }
  return 0.0;
}

volume make_cube_case(int case_index, scalar_type type) {
  if (case_index < 0 || case_index > 255)
    throw error("make_cube_case: case_index must be in [0, 255] (got " +
                std::to_string(case_index) + ")");
  volume v({2, 2, 2}, type);
  void* d = v.data();
  switch (type) {
    case scalar_type::int8: fill_cube_case(static_cast<std::int8_t*>(d), case_index); break;
    case scalar_type::uint8: fill_cube_case(static_cast<std::uint8_t*>(d), case_index); break;
    case scalar_type::int16: fill_cube_case(static_cast<std::int16_t*>(d), case_index); break;
    case scalar_type::uint16: fill_cube_case(static_cast<std::uint16_t*>(d), case_index); break;
    case scalar_type::int32: fill_cube_case(static_cast<std::int32_t*>(d), case_index); break;
    case scalar_type::uint32: fill_cube_case(static_cast<std::uint32_t*>(d), case_index); break;
    case scalar_type::int64: fill_cube_case(static_cast<std::int64_t*>(d), case_index); break;
    case scalar_type::uint64: fill_cube_case(static_cast<std::uint64_t*>(d), case_index); break;
    case scalar_type::float32: fill_cube_case(static_cast<float*>(d), case_index); break;
    case scalar_type::float64: fill_cube_case(static_cast<double*>(d), case_index); break;
  }
  return v;
}

}  // namespace fleet::data_gen
