// The tests' own dispatch on fleet::scalar_type: calls f with a value of the C++ type that a
// scalar_type names (int8 ... uint64, float32, float64). Written apart from the core's dispatch,
// so that the tests do not take the type mapping from the code under test.
#pragma once

#include <cstdint>
#include <utility>

#include "fleet/volume.h"

namespace fleet::test {

template <class T>
struct type_tag {
  using type = T;
};

/// Calls @p f(type_tag<T>{}) for the C++ type T of @p t and returns what it returns.
template <class F>
decltype(auto) with_scalar_type(fleet::scalar_type t, F&& f) {
  using st = fleet::scalar_type;
  switch (t) {
    case st::int8: return std::forward<F>(f)(type_tag<std::int8_t>{});
    case st::uint8: return std::forward<F>(f)(type_tag<std::uint8_t>{});
    case st::int16: return std::forward<F>(f)(type_tag<std::int16_t>{});
    case st::uint16: return std::forward<F>(f)(type_tag<std::uint16_t>{});
    case st::int32: return std::forward<F>(f)(type_tag<std::int32_t>{});
    case st::uint32: return std::forward<F>(f)(type_tag<std::uint32_t>{});
    case st::int64: return std::forward<F>(f)(type_tag<std::int64_t>{});
    case st::uint64: return std::forward<F>(f)(type_tag<std::uint64_t>{});
    case st::float32: return std::forward<F>(f)(type_tag<float>{});
    case st::float64: break;
  }
  return std::forward<F>(f)(type_tag<double>{});
}

}  // namespace fleet::test
