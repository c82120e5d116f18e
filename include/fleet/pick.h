// Ray picking on the isosurface that flying_edges_3d extracts, without extracting it: the ray is
// walked through the cells it crosses (a 3D DDA in index space), each cell's triangles are built
// from the same case tables and the same point arithmetic as pass 4 of Flying Edges 3D, and the
// first triangle the ray meets is returned. Nothing is precomputed and nothing depends on the
// contour value, so a pick after an iso-value change costs what any other pick costs (a
// row_minmax, computed once per volume, lets the walk skip the cells the surface cannot cut).
//
// Guarantees:
//  - the hit triangle is one that flying_edges_3d(volume, {value}) writes: its three points are
//    bitwise the points it writes, in the same order, and the point normals are its normals;
//  - the walk is watertight: a ray that meets the extracted mesh always hits (a ray along a cell
//    face or edge, or through a mesh vertex, included), and the hit is the mesh's first one
//    along the ray (up to rounding, among triangles that the ray meets within a few ulps); a
//    triangle whose plane holds the ray (within 1e-9 radians) is never the one hit;
//  - no output is ever NaN; a miss is std::nullopt;
//  - the result does not depend on the SMP backend or thread count (picking is sequential).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "fleet/flying_edges.h"
#include "fleet/label_surfaces.h"
#include "fleet/volume.h"

namespace fleet {

/// A ray in world coordinates: the points origin + t * direction / |direction| for t in
/// [0, max_distance] (t in world units).
struct pick_ray {
  std::array<double, 3> origin{0.0, 0.0, 0.0};
  /// Finite and non-zero; need not be unit length.
  std::array<double, 3> direction{0.0, 0.0, 1.0};
  /// The farthest hit wanted, in world units; >= 0 (infinity: no limit).
  double max_distance = std::numeric_limits<double>::infinity();
};

/// What pick_surface() computes besides the hit itself.
struct pick_options {
  /// Optional per-row value ranges of exactly this volume (row_minmax): cells whose four x-rows'
  /// 64-sample segments lie all on one side of the value are skipped without reading samples.
  /// The result is identical with and without it.
  const row_minmax* ranges = nullptr;
  /// Extra point arrays to interpolate at the hit (contour_options::interpolate's meaning: each
  /// is interpolated onto the triangle's points as flying_edges_3d does, in float, or in double
  /// for a float64 array, and then barycentrically to the hit).
  std::vector<point_array_view> interpolate;
};

/// The first point where a ray meets the surface.
struct surface_hit {
  /// World position of the hit, on the triangle (vertices[0] + b1 (vertices[1] - vertices[0]) +
  /// b2 (vertices[2] - vertices[0]), in double).
  std::array<double, 3> position{};
  /// Distance from the ray's origin, in world units (>= 0).
  double distance = 0.0;
  /// The cell holding the triangle: the structured index (extent_begin plus the index counted
  /// from the view's first sample) of its lower corner sample.
  std::array<std::int64_t, 3> cell{};
  /// The cell's marching-cubes case (bit c set when corner c = x + 2y + 4z is inside, value >=
  /// the contour value) and the triangle's index among the case's triangles (0 to 4), in the
  /// order flying_edges_3d writes them.
  std::uint8_t cell_case = 0;
  int triangle = 0;
  /// The triangle's points, bitwise as flying_edges_3d writes them, in its vertex order.
  std::array<std::array<float, 3>, 3> vertices{};
  /// Barycentric weights of the hit on vertices 0, 1, 2 (each in [0, 1], summing to 1).
  std::array<double, 3> barycentric{};
  /// The normals flying_edges_3d writes at the three points (compute_normals: unit, against the
  /// gradient; (0, 0, 0) where the gradient is zero or not finite).
  std::array<std::array<float, 3>, 3> vertex_normals{};
  /// The vertex normals interpolated barycentrically and normalized: the shading normal at the
  /// hit; (0, 0, 0) when they cancel.
  std::array<double, 3> normal{};
  /// The triangle's own unit normal, (v1 - v0) x (v2 - v0) normalized: on a volume whose index-to-
  /// world map keeps orientation, it points towards decreasing values, as the mesh's triangles
  /// do; a mirrored map (an odd number of negative spacings, or a direction with determinant -1)
  /// mirrors it as it mirrors the drawn triangles. (0, 0, 0) for a degenerate triangle.
  std::array<double, 3> face_normal{};
  /// True when the ray meets the triangle's front (its face_normal points back at the ray).
  bool front_face = false;
  /// The interpolated extra arrays (pick_options::interpolate), one after the other: array n's
  /// components start after the components of arrays 0 .. n-1.
  std::vector<double> attributes;
};

/// The first point, along @p ray, of the surface that flying_edges_3d extracts from @p volume at
/// contour value @p value (the same triangles: see the file comment), or std::nullopt when the
/// ray meets no triangle within [0, ray.max_distance]. Reads only the samples of the cells the
/// ray crosses (and of their neighbours where the ray runs within rounding of a cell face), and
/// for the point normals the samples around those cells; at most about dims[0] + dims[1] +
/// dims[2] cells.
/// @pre volume.dims are all >= 2.
/// @throw fleet::error for an invalid view (volume_view::validate()), a dimension < 2, a
///        non-finite value, a ray with a non-finite or zero direction, a non-finite origin, a
///        negative or NaN max_distance, options.ranges computed for another view, or an
///        attribute array with no data or no components.
/// Threading: sequential, on the calling thread; concurrent calls on the same volume are safe.
std::optional<surface_hit> pick_surface(const volume_view& volume, double value,
                                        const pick_ray& ray, const pick_options& options = {});

/// The first point where a ray meets the surfaces of a label map.
struct label_hit {
  /// World position of the hit, on the triangle (as surface_hit::position).
  std::array<double, 3> position{};
  /// Distance from the ray's origin, in world units (>= 0).
  double distance = 0.0;
  /// The label whose surface holds the hit triangle (a value of the map).
  double label = 0.0;
  /// True when the ray enters the label's region there (it comes from another value); false
  /// when it leaves it (the ray started inside the region).
  bool entering = false;
  /// The cell holding the triangle (as surface_hit::cell).
  std::array<std::int64_t, 3> cell{};
  /// The cell's case for the label (bit c set when corner c = x + 2y + 4z holds the label) and
  /// the triangle's index among the case's triangles, in the order label_surfaces writes them.
  std::uint8_t cell_case = 0;
  int triangle = 0;
  /// The triangle's points, bitwise as label_surfaces writes them, in its vertex order.
  std::array<std::array<float, 3>, 3> vertices{};
  /// Barycentric weights of the hit on vertices 0, 1, 2 (each in [0, 1], summing to 1).
  std::array<double, 3> barycentric{};
  /// The triangle's own unit normal, (v1 - v0) x (v2 - v0) normalized ((0, 0, 0) when
  /// degenerate): out of the label's region, mirrored with a mirroring index-to-world map.
  std::array<double, 3> face_normal{};
  /// True when the ray meets the triangle's front (its face_normal points back at the ray).
  bool front_face = false;
};

/// The first point, along @p ray, of the per-label surfaces that label_surfaces(@p labels,
/// @p options) extracts (the same triangles: each hit triangle's points are bitwise the points
/// it writes), with the label hit; std::nullopt when the ray meets none within [0,
/// ray.max_distance]. options.select, labels, range_first, range_last and background choose
/// the labels as there (label_selection::all: every value but the background); the array
/// options, progress, cancel and memory_limit are ignored. Where two labels meet, both of
/// their surfaces pass through the boundary: of triangles met within rounding of each other
/// (1e-9 of a cell), the hit is on the label the ray enters. Reads only the samples of the
/// cells the ray crosses (and their neighbours within rounding); nothing depends on the labels
/// chosen, so a pick after a change of selection costs what any pick costs.
/// @pre labels.dims are all >= 2.
/// @throw fleet::error for an invalid view, a dimension < 2, options.shared_boundaries (not
///        offered), a selection label_surfaces refuses, or a bad ray (as pick_surface()).
/// Threading: sequential, on the calling thread; concurrent calls on the same map are safe.
std::optional<label_hit> pick_labels(const volume_view& labels, const pick_ray& ray,
                                     const label_options& options = {});

/// Where a ray meets a plane through the volume, and the data there.
struct plane_hit {
  std::array<double, 3> position{};
  /// Distance from the ray's origin, in world units (>= 0).
  double distance = 0.0;
  /// The hit in continuous structured-index coordinates (sample (i, j, k) of the volume at
  /// extent_begin + (i, j, k)).
  std::array<double, 3> index{};
  /// The contoured component, trilinearly interpolated from the 8 samples around the hit (in
  /// double). NaN only where one of those samples is NaN.
  double value = 0.0;
};

/// The point where @p ray meets the plane through @p point with normal @p normal (world
/// coordinates), and the trilinearly interpolated value of @p volume there; std::nullopt when
/// the ray is parallel to the plane (within about 1e-12 radians), meets it behind its origin
/// or past max_distance, or meets it outside the volume's bounds (the box of its samples).
/// Volumes one sample thick along an axis (a 2D image) are accepted.
/// @throw fleet::error for an invalid view, a bad ray (as pick_surface()), or a non-finite
///        point or a non-finite or zero normal.
/// Threading: sequential; reads 8 samples.
std::optional<plane_hit> pick_plane(const volume_view& volume, const std::array<double, 3>& point,
                                    const std::array<double, 3>& normal, const pick_ray& ray);

}  // namespace fleet
