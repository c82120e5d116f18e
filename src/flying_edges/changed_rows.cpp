// find_changed_rows (fleet/changed_rows.h): which x-rows of two volumes of one layout differ, by
// their bytes. (flying_edges_3d_changed_rows, the path that uses them, sits with flying_edges_3d
// in flying_edges_3d.cpp and changed_rows_impl.h.)
#include <cstring>
#include <string>

#include "fleet/changed_rows.h"
#include "fleet/smp.h"

namespace fleet {

void find_changed_rows(const volume_view& a, const volume_view& b, std::uint8_t* changed) {
  a.validate();
  b.validate();
  if (a.type != b.type || a.components != b.components || a.dims != b.dims)
    throw error("fleet: find_changed_rows compares volumes of one type, component count and dims");
  if (!changed) throw error("fleet: find_changed_rows needs room for its marks");
  const std::size_t size = scalar_type_size(a.type);
  const std::size_t tuple = size * static_cast<std::size_t>(a.components);
  const auto ia = a.effective_increments(), ib = b.effective_increments();
  const std::int64_t nx = a.dims[0], ny = a.dims[1], rows = a.dims[1] * a.dims[2];
  const auto* pa = static_cast<const std::byte*>(a.data);
  const auto* pb = static_cast<const std::byte*>(b.data);
  // A row whose tuples follow one another in both volumes is one comparison of its bytes.
  const bool contiguous = ia[0] == a.components && ib[0] == b.components;
  smp::parallel_for(0, rows, std::max<std::int64_t>(1, 16384 / nx), [&](std::int64_t r0, std::int64_t r1) {
    for (std::int64_t r = r0; r < r1; ++r) {
      const std::int64_t j = r % ny, k = r / ny;
      const std::byte* ra = pa + std::size_t(j * ia[1] + k * ia[2]) * size;
      const std::byte* rb = pb + std::size_t(j * ib[1] + k * ib[2]) * size;
      bool differs = false;
      if (contiguous) {
        differs = std::memcmp(ra, rb, std::size_t(nx) * tuple) != 0;
      } else {
        for (std::int64_t i = 0; i < nx && !differs; ++i)
          differs = std::memcmp(ra + std::size_t(i * ia[0]) * size, rb + std::size_t(i * ib[0]) * size, tuple) != 0;
      }
      changed[r] = differs ? 1 : 0;
    }
  });
}

}  // namespace fleet
