// The interpolation of extra point arrays, shared by every generating pass (point_arrays.h).
#include "core/point_arrays.h"

#include <type_traits>

#include "core/scalar_dispatch.h"

namespace fleet::detail {
namespace {

template <class A>
using interpolated_t = std::conditional_t<std::is_same_v<A, double>, double, float>;

template <class A>
void interpolate_attribute(const void* in, int components, std::int64_t id0, std::int64_t id1,
                           double t, void* out, std::int64_t out_id) {
  using O = interpolated_t<A>;
  const A* a = static_cast<const A*>(in);
  O* o = static_cast<O*>(out) + out_id * components;
  for (int n = 0; n < components; ++n) {
    const double v0 = static_cast<double>(a[id0 + n]), v1 = static_cast<double>(a[id1 + n]);
    o[n] = static_cast<O>(v0 + t * (v1 - v0));
  }
}

}  // namespace

void check_point_arrays(const std::vector<point_array_view>& arrays) {
  for (const point_array_view& a : arrays) {
    if (!a.data) throw error("fleet: attribute array '" + a.name + "' has no data");
    if (a.components < 1) throw error("fleet: attribute array '" + a.name + "' has no components");
  }
}

void bind_point_arrays(const std::vector<point_array_view>& arrays, std::int64_t nx,
                       std::int64_t ny, std::vector<mesh_layout::attribute>& layout,
                       std::vector<attribute_binding>& bindings) {
  for (const point_array_view& a : arrays) {
    const scalar_type out_type =
        a.type == scalar_type::float64 ? scalar_type::float64 : scalar_type::float32;
    layout.push_back({a.name, out_type, a.components});
    attribute_binding b{};
    b.data = a.data;
    b.components = a.components;
    if (a.increments[0] == 0 && a.increments[1] == 0 && a.increments[2] == 0)
      b.inc = {a.components, a.components * nx, a.components * nx * ny};
    else
      b.inc = a.increments;
    b.interpolate = visit_scalar_type(a.type, [](auto tag) -> attribute_fn {
      return &interpolate_attribute<typename decltype(tag)::type>;
    });
    b.out_tuple_bytes = std::size_t(a.components) * scalar_type_size(out_type);
    bindings.push_back(b);
  }
}

}  // namespace fleet::detail
