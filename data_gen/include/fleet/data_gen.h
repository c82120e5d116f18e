// Synthetic scalar volumes for Fleet's tests, benchmarks and command line: analytic fields
// (sphere, gyroid, tangle cube, VTK's wavelet, Marschner-Lobb), seeded fractal noise, a 3D
// Shepp-Logan phantom, the 256 single-cube cases of marching cubes, and a finder for a real MRI
// volume shipped by a Debian package.
//
// Every generator is a pure function of its parameters: the value of a sample depends on its
// index and the field_params only, never on the SMP backend or the thread count, so the output is
// bitwise identical on every backend and thread count. Generation runs in parallel over rows of
// samples with fleet::smp::parallel_for.
//
// Coordinates. A field is evaluated in double precision at each sample, in one of three frames:
//   * world coordinates (sphere): origin + (extent_begin + index) * spacing, as in volume_view;
//   * structured index coordinates (wavelet): extent_begin + index, as in vtkRTAnalyticSource;
//   * normalized coordinates (all other fields): on an axis of d samples, sample i has
//     u = i / (d - 1) in [0, 1] (u = 0.5 when d == 1), whatever the spacing and origin; each field
//     maps u linearly onto its own domain (documented with field_kind).
//
// Scalar types. float32 and float64 volumes hold the field value itself (rounded to float for
// float32). An integer volume holds the field's nominal range, field_range(), mapped linearly
// onto the type's stored_range(), rounded to nearest (halves away from zero) and clamped to the
// stored range; to_stored_value() gives that map, so that an iso value chosen in field units can
// be carried over to the stored values.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "fleet/mesh.h"
#include "fleet/volume.h"

namespace fleet::data_gen {

/// The fields make_field() can generate. The domain in normalized coordinates u in [0, 1]^3 and
/// the nominal range (field_range()) of each:
enum class field_kind {
  /// Euclidean distance, in world units, from the centre of the volume's bounds (the midpoint of
  /// the first and last sample on each axis). The iso-surface at value r is a sphere of radius r.
  /// Range [0, half the length of the bounds' diagonal].
  sphere,
  /// sin(x) cos(y) + sin(y) cos(z) + sin(z) cos(x), with x = 2 pi * periods * u_x (likewise y, z):
  /// field_params::periods periods across the volume on each axis. Range [-1.5, 1.5].
  gyroid,
  /// The tangle cube x^4 - 5x^2 + y^4 - 5y^2 + z^4 - 5z^2 + 11.8 on [-3, 3]^3 (x = -3 + 6 u_x).
  /// Its zero set is the classic tangle. Range [-6.95, 119.8] (the minimum at x^2 = y^2 = z^2 =
  /// 2.5, the maximum at the corners).
  tangle,
  /// vtkRTAnalyticSource's "RTData" with its default parameters (Maximum 255, Center 0,
  /// StandardDeviation 0.5, XFreq 60, YFreq 30, ZFreq 40, XMag 10, YMag 18, ZMag 5, SubsampleRate
  /// 1), evaluated on the structured indices with whole extent [extent_begin, extent_begin + dims
  /// - 1]:  with  x = (0 - i) / (extent width in x)  (likewise y, z; width 1 when dims is 1),
  ///   value = 255 exp(-2 (x^2 + y^2 + z^2)) + 10 sin(60 x) + 18 sin(30 y) + 5 cos(40 z),
  /// with each sinusoid rounded to float as VTK does, so a float32 volume equals VTK's output
  /// bitwise on the same libm. Nominal range [-33, 288].
  wavelet,
  /// The Marschner-Lobb test signal (Marschner and Lobb, "An evaluation of reconstruction filters
  /// for volume rendering", IEEE Visualization 1994) with f_M = 6 and alpha = 0.25 on [-1, 1]^3:
  ///   (1 - sin(pi z / 2) + alpha (1 + cos(2 pi f_M cos(pi r / 2)))) / (2 (1 + alpha)),
  ///   r = sqrt(x^2 + y^2). Range [0, 1]; usually contoured at 0.5.
  marschner_lobb,
  /// Fractal gradient (Perlin-style) noise: field_params::octaves octaves, the first with
  /// field_params::frequency lattice cells across the volume on each axis, each next one at twice
  /// the frequency and half the amplitude, divided by the sum of the amplitudes, scaled by 0.97
  /// and clamped to [-1, 1] (the clamp acts only on rare single-octave peaks). Lattice gradients
  /// come from a hash of (seed, octave, lattice point), so there is no RNG state and any seed
  /// gives a reproducible field. Range [-1, 1] (about [-0.75, 0.75] with 4 octaves).
  noise,
  /// A 3D Shepp-Logan head phantom on [-1, 1]^3: the sum of the densities of the ellipsoids that
  /// contain the point, with the commonly published 3D parameter set (the "modified"
  /// Shepp-Logan of Toft, "The Radon transform", 1996, extended to 3D as in Schabel's phantom3d:
  /// ten ellipsoids with densities 1, -0.8, -0.2, -0.2 and six of 0.1). As there, the point is
  /// rotated by the ellipsoid's z-x-z Euler angles about the origin and then tested against the
  /// axis-aligned ellipsoid. Piecewise constant; the sums are exact multiples of 0.1: 0 (outside,
  /// ventricles), 1 (skull), 0.2 (brain) and 0.3 (small features). Range [0, 1].
  shepp_logan,
};

/// Every field_kind, in declaration order.
inline constexpr std::array<field_kind, 7> all_field_kinds{
    field_kind::sphere,         field_kind::gyroid, field_kind::tangle,     field_kind::wavelet,
    field_kind::marschner_lobb, field_kind::noise,  field_kind::shepp_logan};

/// "sphere", "gyroid", "tangle", "wavelet", "marschner_lobb", "noise" or "shepp_logan".
const char* field_kind_name(field_kind k) noexcept;

/// Parses a field name as printed by field_kind_name(). Case-insensitive; '-' is taken as '_'.
/// @throw fleet::error if @p name is unknown; the message lists the valid names.
field_kind parse_field_kind(std::string_view name);

/// What to generate. Defaults give a 64^3 float32 sphere at unit spacing.
struct field_params {
  field_kind kind = field_kind::sphere;
  /// Samples along x, y, z; each >= 1.
  std::array<std::int64_t, 3> dims{64, 64, 64};
  /// The stored scalar type (see the file comment for integer types).
  scalar_type type = scalar_type::float32;
  /// Sample spacing: finite and non-zero (negative mirrors the axis). Only the sphere's values
  /// depend on it; it is always copied to the volume.
  std::array<double, 3> spacing{1.0, 1.0, 1.0};
  /// World position of structured index (0, 0, 0) (volume_view::origin); finite.
  std::array<double, 3> origin{0.0, 0.0, 0.0};
  /// Structured index of the first sample on each axis (volume_view::extent_begin). When unset:
  /// -(dims / 2) for wavelet, so that dims 21 gives vtkRTAnalyticSource's default whole extent
  /// -10..10 (and dims d in general [-(d/2), d - 1 - d/2]); {0, 0, 0} for every other field.
  std::optional<std::array<std::int64_t, 3>> extent_begin;

  /// sphere: suggested_iso_value() is radius_fraction times half the shortest side of the
  /// bounds (axes with one sample do not count). Finite, >= 0. Does not change the field.
  double radius_fraction = 0.4;
  /// gyroid: periods across the volume on each axis. Finite, > 0.
  double periods = 8.0;
  /// noise: any value; each seed gives a different, reproducible field.
  std::uint64_t seed = 1;
  /// noise: number of octaves, in [1, 16].
  int octaves = 4;
  /// noise: lattice cells across the volume on each axis in the first octave. Finite, > 0.
  double frequency = 4.0;

  /// The extent_begin in force: the explicit one or the default described above.
  std::array<std::int64_t, 3> effective_extent_begin() const noexcept;

  /// Checks everything documented above.
  /// @throw fleet::error naming the first problem (dims < 1, a sample count or byte size that
  ///        overflows, non-finite or zero spacing, non-finite origin, an extent_begin + dims that
  ///        overflows, or a field parameter out of its range).
  void validate() const;
};

/// Parameters for a wavelet equal to vtkRTAnalyticSource with SetWholeExtent(whole_extent):
/// dims and extent_begin from the extent {x0, x1, y0, y1, z0, z1}, origin 0 and spacing 1 (as the
/// VTK source outputs).
/// @throw fleet::error if an extent maximum is below its minimum.
field_params vtk_wavelet_params(const std::array<std::int64_t, 6>& whole_extent,
                                scalar_type type = scalar_type::float32);

/// The nominal range {lo, hi} of a field in field units (see field_kind), which integer types map
/// onto stored_range(). Every value of the field lies in it (the noise within rounding); a
/// bound need not be attained. For the sphere it depends on dims and spacing ({0, 1} for a
/// one-sample volume, so that the map stays finite).
/// @throw fleet::error as field_params::validate().
std::array<double, 2> field_range(const field_params& p);

/// The stored range {lo, hi} that integer types map field_range() onto:
///   int8 [-127, 127]        uint8 [0, 255]
///   int16 [-30000, 30000]   uint16 [0, 60000]
///   int32 [-2e9, 2e9]       uint32 [0, 4e9]
///   int64 [-1e15, 1e15]     uint64 [0, 2e15]   (exactly representable in double)
/// and, for float32 and float64, {-inf, +inf} (values are stored unmapped).
std::array<double, 2> stored_range(scalar_type t) noexcept;

/// The stored value that field value @p v maps to, before rounding and clamping: @p v itself for
/// float types, else lo_t + (v - lo_f) / (hi_f - lo_f) * (hi_t - lo_t), the linear map of
/// field_range(p) = [lo_f, hi_f] onto stored_range(p.type) = [lo_t, hi_t], whose ends map
/// exactly. Use it to turn an iso value in field units into one for the stored volume.
/// @throw fleet::error as field_params::validate().
double to_stored_value(const field_params& p, double v);

/// An iso value, in field units, that gives a typical surface: sphere, radius_fraction of the
/// half shortest side; gyroid, tangle and noise 0; wavelet 157.09 (the midpoint of the default
/// 21^3 wavelet's range, ParaView's default contour); marschner_lobb 0.5; shepp_logan 0.25 (skull
/// and the small features). Convert it with to_stored_value() for integer volumes.
/// @throw fleet::error as field_params::validate().
double suggested_iso_value(const field_params& p);

/// The double-precision field value at sample (i, j, k), indices counted from the first sample
/// (0 <= i < dims[0] and so on), before conversion to the stored type. It computes the whole row
/// (j, k), so it is meant for tests and spot checks, not for sweeping a volume.
/// @throw fleet::error as field_params::validate(), or if (i, j, k) is outside the dims.
double evaluate_field(const field_params& p, std::int64_t i, std::int64_t j, std::int64_t k);

/// A contiguous, x-fastest, single-component volume that owns its samples.
/// Move-only; a moved-from volume is empty. Not thread-safe for concurrent writes to the same
/// samples; concurrent reads are fine.
class volume {
public:
  /// An empty volume (dims {0, 0, 0}, no data).
  volume() = default;
  /// Allocates dims[0] * dims[1] * dims[2] values of @p type, uninitialized (the memory is not
  /// touched, so generators can fault pages in from the threads that fill them).
  /// @throw fleet::error if a dim is < 1, the byte size overflows, or spacing or origin is not
  ///        finite or spacing is zero; std::bad_alloc when memory runs out.
  volume(std::array<std::int64_t, 3> dims, scalar_type type,
         std::array<double, 3> spacing = {1.0, 1.0, 1.0},
         std::array<double, 3> origin = {0.0, 0.0, 0.0},
         std::array<std::int64_t, 3> extent_begin = {0, 0, 0});

  volume(volume&& o) noexcept;
  volume& operator=(volume&& o) noexcept;
  volume(const volume&) = delete;
  volume& operator=(const volume&) = delete;
  ~volume() = default;

  /// A view of the samples: data(), type, dims, extent_begin, origin, spacing, one component,
  /// contiguous increments (all zero), identity direction. Valid while this volume lives and is
  /// not moved from.
  volume_view view() const noexcept;

  bool empty() const noexcept { return bytes_.empty(); }
  const std::array<std::int64_t, 3>& dims() const noexcept { return dims_; }
  scalar_type type() const noexcept { return type_; }
  const std::array<double, 3>& spacing() const noexcept { return spacing_; }
  const std::array<double, 3>& origin() const noexcept { return origin_; }
  const std::array<std::int64_t, 3>& extent_begin() const noexcept { return extent_begin_; }
  std::int64_t sample_count() const noexcept { return dims_[0] * dims_[1] * dims_[2]; }
  std::size_t size_bytes() const noexcept { return bytes_.size(); }

  /// The samples, x fastest (64-byte aligned; null when empty).
  void* data() noexcept { return bytes_.data(); }
  const void* data() const noexcept { return bytes_.data(); }
  /// The samples as T.
  /// @throw fleet::error if T is not the volume's type.
  template <class T>
  T* data_as() {
    check_type(scalar_type_of<T>());
    return reinterpret_cast<T*>(bytes_.data());
  }
  template <class T>
  const T* data_as() const {
    check_type(scalar_type_of<T>());
    return reinterpret_cast<const T*>(bytes_.data());
  }
  /// Linear index of sample (i, j, k), counted from the first sample.
  std::int64_t index(std::int64_t i, std::int64_t j, std::int64_t k) const noexcept {
    return i + dims_[0] * (j + dims_[1] * k);
  }
  /// Sample (i, j, k), counted from the first sample, converted to double.
  /// @pre 0 <= i < dims()[0], likewise j and k; the volume is not empty.
  double value(std::int64_t i, std::int64_t j, std::int64_t k) const noexcept;

private:
  void check_type(scalar_type t) const;

  buffer<std::byte> bytes_;
  std::array<std::int64_t, 3> dims_{0, 0, 0};
  scalar_type type_ = scalar_type::float32;
  std::array<double, 3> spacing_{1.0, 1.0, 1.0};
  std::array<double, 3> origin_{0.0, 0.0, 0.0};
  std::array<std::int64_t, 3> extent_begin_{0, 0, 0};
};

/// Generates the field @p p describes (see field_kind and the file comment), in parallel over rows
/// on the current SMP backend. The result is bitwise identical on every backend and thread count.
/// The volume has p.dims, p.type, p.spacing, p.origin and p.effective_extent_begin().
/// @throw fleet::error as field_params::validate() (checked before any work starts);
///        std::bad_alloc when memory runs out.
volume make_field(const field_params& p);

/// The samples [begin, end) (counted from the first sample) of the field make_field(p) makes,
/// bitwise equal to the same samples of it, without making the rest: a piece of a volume too
/// large for one machine. The volume has the box's dims and extent_begin
/// p.effective_extent_begin() + begin (origin and spacing as p).
/// @throw fleet::error as make_field(), or for a box that is empty or outside p.dims.
volume make_field_box(const field_params& p, const std::array<std::int64_t, 3>& begin,
                      const std::array<std::int64_t, 3>& end);

/// A 2x2x2 volume for marching-cubes case @p case_index: corner c (VTK's voxel order,
/// c = x + 2y + 4z, which is also the volume's memory order) holds 1 when bit c of case_index is
/// set and 0 otherwise, so contouring at 0.5 produces exactly that case. Spacing 1, origin 0.
/// @throw fleet::error if case_index is outside [0, 255].
volume make_cube_case(int case_index, scalar_type type = scalar_type::float32);

/// The path of a real MRI volume on this machine, or an empty string when there is none. In order
/// of preference:
///   1. $FLEET_MRI_VOLUME, when set to an existing file;
///   2. KmeansTest_T1UCharRaw.nii.gz from Debian's insighttoolkit5-examples: a T1 head MRI,
///      NIfTI-1, 128 x 128 x 62 int16 samples (values 0..255), spacing 2 x 2 x 3 mm; read it with
///      vtkNIFTIImageReader;
///   3. BrainProtonDensity3Slices.mha from the same package: 181 x 217 x 3 uint8 (only three
///      slices), MetaImage; read it with vtkMetaImageReader.
/// Fleet itself reads neither format; this only finds the file.
std::string find_mri_volume();

/// A label map: the Voronoi partition of the volume's samples among @p cells seeds placed
/// uniformly at random (from @p seed) in index space; each sample holds 1 + the index of its
/// nearest seed (ties to the lower index), so the labels are 1..cells. Bitwise the same on every
/// backend and thread count. Spacing 1, origin 0.
/// @throw fleet::error if a dim is < 1, cells < 1, or the type cannot hold the label @p cells.
volume make_voronoi_labels(const std::array<std::int64_t, 3>& dims, std::int64_t cells,
                           std::uint64_t seed, scalar_type type = scalar_type::uint16);

}  // namespace fleet::data_gen
