// Views of scalar volumes and point arrays: what the contouring core reads. A view never owns its
// samples; it describes where they are (pointer and strides) and where they lie in the world
// (origin, spacing, direction), the way vtkImageData does.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace fleet {

/// Every exception Fleet throws for bad input or a resource limit derives from this.
class error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// The fleet::error for an output or scratch memory larger than the memory limit (or than what
/// the machine has available): bindings tell it from bad input (Python raises MemoryError).
class memory_limit_error : public error {
public:
  using error::error;
};

/// The scalar types the core reads, from int8 to uint64, float and double.
enum class scalar_type : std::uint8_t {
  int8, uint8, int16, uint16, int32, uint32, int64, uint64, float32, float64
};

/// "int8", ..., "float32", "float64".
const char* scalar_type_name(scalar_type t) noexcept;
/// Size in bytes of one value of type @p t.
std::size_t scalar_type_size(scalar_type t) noexcept;

/// The scalar_type of a C++ type (only for the ten types above).
template <class T> constexpr scalar_type scalar_type_of();
template <> constexpr scalar_type scalar_type_of<std::int8_t>() { return scalar_type::int8; }
template <> constexpr scalar_type scalar_type_of<std::uint8_t>() { return scalar_type::uint8; }
template <> constexpr scalar_type scalar_type_of<std::int16_t>() { return scalar_type::int16; }
template <> constexpr scalar_type scalar_type_of<std::uint16_t>() { return scalar_type::uint16; }
template <> constexpr scalar_type scalar_type_of<std::int32_t>() { return scalar_type::int32; }
template <> constexpr scalar_type scalar_type_of<std::uint32_t>() { return scalar_type::uint32; }
template <> constexpr scalar_type scalar_type_of<std::int64_t>() { return scalar_type::int64; }
template <> constexpr scalar_type scalar_type_of<std::uint64_t>() { return scalar_type::uint64; }
template <> constexpr scalar_type scalar_type_of<float>() { return scalar_type::float32; }
template <> constexpr scalar_type scalar_type_of<double>() { return scalar_type::float64; }

/// A strided 3D array of samples on a regular grid, placed in the world like vtkImageData:
/// the sample with structured index (i, j, k), each in [extent_begin[a], extent_begin[a] + dims[a]),
/// lies at  origin + direction * (i * spacing[0], j * spacing[1], k * spacing[2]).
struct volume_view {
  /// First value of the sample at the extent's lower corner (component 0 of it).
  const void* data = nullptr;
  scalar_type type = scalar_type::float32;
  /// Values per sample (interleaved), >= 1.
  int components = 1;
  /// The component that is contoured, in [0, components).
  int component = 0;
  /// Samples along x, y, z (>= 1 each).
  std::array<std::int64_t, 3> dims{0, 0, 0};
  /// Distance, in values (not bytes), between neighbouring samples along x, y and z. All zero
  /// means contiguous x-fastest: {components, components*dims[0], components*dims[0]*dims[1]}.
  std::array<std::int64_t, 3> increments{0, 0, 0};
  /// Structured index of the first sample on each axis (VTK's extent minimum; may be negative).
  std::array<std::int64_t, 3> extent_begin{0, 0, 0};
  std::array<double, 3> origin{0.0, 0.0, 0.0};
  /// Sample spacing; each finite and non-zero (negative spacing mirrors the axis, as in VTK).
  std::array<double, 3> spacing{1.0, 1.0, 1.0};
  /// Row-major 3x3 index-to-world rotation (VTK's direction matrix); must be invertible.
  std::array<double, 9> direction{1, 0, 0, 0, 1, 0, 0, 0, 1};

  /// The increments in force: the explicit ones, or the contiguous default.
  std::array<std::int64_t, 3> effective_increments() const noexcept;
  /// dims[0] * dims[1] * dims[2] (no overflow check; see validate()).
  std::int64_t sample_count() const noexcept { return dims[0] * dims[1] * dims[2]; }
  /// True when direction is the identity matrix.
  bool axis_aligned() const noexcept;

  /// Checks everything documented above.
  /// @throw fleet::error naming the first problem found (null data, dims < 1, sample count that
  ///        overflows 64 bits, components < 1, component out of range, non-finite or zero
  ///        spacing, non-finite origin, singular or non-finite direction).
  void validate() const;
};

/// A point-data array to interpolate onto the contour (vtkFlyingEdges3D's InterpolateAttributes).
/// It has one tuple per sample of the volume it goes with.
struct point_array_view {
  /// A name for the output array (copied into the result's layout).
  std::string name;
  const void* data = nullptr;
  scalar_type type = scalar_type::float32;
  /// Values per tuple, >= 1.
  int components = 1;
  /// As volume_view::increments, in values; all zero means contiguous x-fastest.
  std::array<std::int64_t, 3> increments{0, 0, 0};
};

}  // namespace fleet
