// Calls a generic lambda with a value of the C++ type behind a scalar_type. Internal.
#pragma once

#include <cstdint>

#include "fleet/volume.h"

namespace fleet::detail {

template <class T>
struct type_tag {
  using type = T;
};

/// f(type_tag<T>{}) for the T that @p t names. @throw fleet::error for an unknown enum value.
template <class F>
decltype(auto) visit_scalar_type(scalar_type t, F&& f) {
  switch (t) {
    case scalar_type::int8: return f(type_tag<std::int8_t>{});
    case scalar_type::uint8: return f(type_tag<std::uint8_t>{});
    case scalar_type::int16: return f(type_tag<std::int16_t>{});
    case scalar_type::uint16: return f(type_tag<std::uint16_t>{});
    case scalar_type::int32: return f(type_tag<std::int32_t>{});
    case scalar_type::uint32: return f(type_tag<std::uint32_t>{});
    case scalar_type::int64: return f(type_tag<std::int64_t>{});
    case scalar_type::uint64: return f(type_tag<std::uint64_t>{});
    case scalar_type::float32: return f(type_tag<float>{});
    case scalar_type::float64: return f(type_tag<double>{});
  }
  throw error("fleet: unknown scalar type");
}

}  // namespace fleet::detail
