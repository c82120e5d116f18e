// State shared by the passes of Flying Edges 3D for one contour value. Internal.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include "fleet/flying_edges.h"
#include "fleet/mesh.h"
#include "core/point_arrays.h"
#include "flying_edges/case_tables.h"
#include "flying_edges/cut_cell_cases.h"

namespace fleet::detail {

/// Per x-edge row (j, k): pass 1 fills xl/xr/xpts; pass 2 adds ypts, zpts and, for rows that
/// start a row of cells, the cell trim; pass 3 turns counts into first ids.
struct row_meta {
  std::int32_t xl, xr;            ///< x-edges [xl, xr) hold every crossing of this row
  std::int32_t cell_xl, cell_xr;  ///< cells [cell_xl, cell_xr) of the cell row (j, k) to visit
  std::int32_t xpts, ypts, zpts;  ///< crossings on this row's x-, y- and z-edges
  std::int32_t first_inside;      ///< bit 0: sample 0 is inside; bit 1: sample nx-1 is inside
};

/// Steps (j, k) to the next row of a volume whose rows run j = 0 .. @p rows_y - 1 within each k:
/// the passes walk their rows so instead of dividing each row's index.
inline void next_row(std::int64_t& j, std::int64_t& k, std::int64_t rows_y) noexcept {
  if (++j == rows_y) {
    j = 0;
    ++k;
  }
}

/// fe3d_context::row_state values.
inline constexpr std::uint8_t kRowOutside = 0, kRowInside = 1, kRowMixed = 2;

/// Geometry: world = offset + A * (base + (i, j, k)), gradients to world by G (= D^-T scaled).
/// The structured index base + i is formed first (exact in double), so a sample's world
/// position does not depend on where the view starts: a piece of a volume (a distributed run)
/// places its points bitwise where the whole volume does.
struct grid_geometry {
  double A[9];       // direction * diag(spacing)
  double offset[3];  // origin
  double base[3];    // extent_begin
  double G[9];       // D^-T: rotates gradients computed along the index axes (in world units)
  double inv_h2[3];  // 1 / (2 spacing): central differences
  double inv_h[3];   // 1 / spacing: one-sided differences at the border
  bool diagonal;     // A is diagonal (axis-aligned volume)
  /// Not diagonal, but one nonzero entry per row of A (a volume whose axes are the world's in
  /// another order or sense, as a numpy array's or a medical image's often are): world axis r
  /// then takes index axis perm[r] alone, and G has the same pattern.
  bool permutation;
  int perm[3];
};

/// The geometry of a valid view: what pass 4 places points and turns gradients with, and what
/// the pickers (src/pick) must reproduce bitwise. One baseline copy for every instruction set.
grid_geometry make_grid_geometry(const volume_view& v);

template <class T>
struct fe3d_context {
  // Input.
  const T* s = nullptr;  // component already applied
  std::int64_t nx = 0, ny = 0, nz = 0;
  std::int64_t inc[3]{};
  double value = 0;
  T threshold{};         // inside <=> s >= threshold (exact equivalent of s >= value)
  bool none_inside = false;
  bool reverse_winding = false;  // contour_options::reverse_winding
  grid_geometry geo{};
  /// Gradients take central differences at index n on axis a when grad_lo[a] < n < grad_hi[a]:
  /// {0, dims - 1} for a whole volume; one further on a face with a halo (contour_options).
  std::int64_t grad_lo[3]{0, 0, 0}, grad_hi[3]{0, 0, 0};
  std::vector<attribute_binding> attributes;
  /// Per-row {min, max} then one {min, max} per 64-sample segment (row_minmax), range_stride
  /// values a row, or null: pass 1 classifies a row, or a segment, from them alone when they put
  /// every sample on one side of the threshold.
  const T* ranges = nullptr;
  std::int64_t range_stride = 0;
  /// Where pass 1 also writes the row ranges, in c.ranges' layout (contour_options::
  /// build_ranges), or null. Set only while c.ranges is null.
  T* ranges_out = nullptr;

  // Scratch.
  /// Inside flags, one bit per sample: row r's sample i is bit (i & 63) of
  /// inside[r * row_words + (i >> 6)]. Each row has one more word than it needs, always zero,
  /// so that "the sample to the right" can be read with no bounds check.
  std::uint64_t* inside_bits = nullptr;
  std::int64_t row_words = 0;
  row_meta* rows = nullptr;        // ny*nz
  std::int64_t* point_base = nullptr;  // per row: count, then first id after pass 3
  std::int64_t* tri_base = nullptr;    // per row (as the first row of a cell row)
  /// Per row, from pass 1: kRowOutside or kRowInside when every sample is on that side (no
  /// x-crossing), kRowMixed otherwise. Pass 2 finds the rows of cells that the surface misses
  /// from four of these bytes (two 16-bit loads) instead of four 32-byte records.
  std::uint8_t* row_state = nullptr;
  /// Per row that starts a row of cells with cut cells, from pass 2: the offset in
  /// case_pool->data() of the list of their cases (cut_cell_cases.h), which pass 4 writes the
  /// row's triangles from. Other rows: unset.
  std::uint64_t* row_cases = nullptr;
  case_lists* case_pool = nullptr;  // where pass 2 writes the lists

  // Output.
  mesh_buffers out;
  std::int64_t point_offset = 0;  // ids of this value start here (several contour values)
  std::int64_t tri_offset = 0;

  std::int64_t row_index(std::int64_t j, std::int64_t k) const noexcept { return k * ny + j; }
  const std::uint64_t* row_bits(std::int64_t r) const noexcept {
    return inside_bits + r * row_words;
  }
  const T& at(std::int64_t i, std::int64_t j, std::int64_t k) const noexcept {
    return s[i * inc[0] + j * inc[1] + k * inc[2]];
  }
  bool inside(T v) const noexcept { return !none_inside && v >= threshold; }
};

/// The smallest T threshold with  (v >= threshold) == (double(v) >= value)  for every v of type
/// T, or none_inside when no T can reach value. Integers compare exactly, floats via the
/// smallest float not below value; NaN samples are never inside either way.
/// @p c is any context with members value, none_inside and threshold (of the scalar type T).
template <class T, class Context>
void set_threshold(Context& c, double value) {
  c.value = value;
  c.none_inside = false;
  if constexpr (std::is_floating_point_v<T>) {
    T t = static_cast<T>(value);
    if (static_cast<double>(t) < value) t = std::nextafter(t, std::numeric_limits<T>::infinity());
    c.threshold = t;
  } else {
    const double up = std::ceil(value);
    const double limit = std::ldexp(1.0, std::numeric_limits<T>::digits);  // max + 1, exact
    const double low = static_cast<double>(std::numeric_limits<T>::min());
    if (up >= limit) {
      c.none_inside = true;
      c.threshold = std::numeric_limits<T>::max();
    } else if (up <= low) {
      c.threshold = std::numeric_limits<T>::min();
    } else {
      c.threshold = static_cast<T>(up);
    }
  }
}

}  // namespace fleet::detail
