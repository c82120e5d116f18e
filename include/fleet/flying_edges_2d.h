// Flying Edges 2D: contour lines of images on raw arrays.
//
// The 2D form of the algorithm in Schroeder, Maynard, Geveci, "Flying Edges: A High-Performance
// Scalable Isosurface Algorithm", IEEE LDAV 2015, with the same four passes over rows of the
// image as the 3D core (fleet/flying_edges.h): classify the samples of every row (one inside bit
// per sample) and count its crossing edges along the row; count the crossings on the edges
// between each pair of rows and the segments of that row of pixels; an exclusive prefix sum gives
// every row its first point and segment id and the sink allocates once; generate points and
// segments in place. The output is bitwise identical on every SMP backend and thread count.
//
// The image is a volume_view one sample thick along one axis: an XY, XZ or YZ plane of the
// world (after the direction matrix). Its two other axes, a (the first) and b (the second),
// span the image; rows run along a.
//
// Conventions (those of vtkFlyingEdges2D where it is right):
//  - a sample is "inside" when its value is >= the contour value;
//  - every crossed edge gets one point, shared by the segments on both sides of it;
//  - segments run with the inside on their left in the (a, b) plane, so closed contours turn
//    counter-clockwise around the regions above the contour value; a pixel with its inside
//    corners on a diagonal gets two segments, each cutting off one inside corner;
//  - points lie at origin + direction * (spacing * index) in world coordinates, the collapsed
//    axis included (vtkFlyingEdges2D 9.1 writes XZ and YZ images' points into the XY plane);
//  - with several contour values the output holds each value's lines in turn, in the order given.
// NaN policy as in 3D: a NaN sample is never inside; a crossing next to a NaN or infinite
// sample is placed by the clamped interpolation parameter, at the edge midpoint when undefined.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "fleet/flying_edges.h"
#include "fleet/mesh.h"
#include "fleet/volume.h"

namespace fleet {

/// What to extract from an image. Defaults are vtkFlyingEdges2D's.
struct contour_2d_options {
  /// Contour values; at least one, each finite.
  std::vector<double> values;
  /// Per-point scalar equal to the contour value, of the input's scalar type.
  bool compute_scalars = true;
  /// As contour_options::progress: called on the calling thread between passes with the
  /// fraction done; returning false makes the call throw fleet::cancelled.
  std::function<bool(double fraction)> progress;
  /// As contour_options::memory_limit: 0 means what the machine has available.
  std::uint64_t memory_limit = 0;
};

/// The axis along which @p image is one sample thick (0, 1 or 2), or -1 when no axis or more
/// than one is (the view is not a 2D image flying_edges_2d accepts). Reads only dims.
int image_normal_axis(const volume_view& image) noexcept;

/// Extracts the contour lines of @p image at @p options.values into @p sink as line segments
/// (mesh_layout::vertices_per_cell == 2; no normals or gradients). Runs on the SMP backend in
/// force on the calling thread (fleet/smp.h).
/// @pre exactly one of image.dims is 1 and the other two are >= 2 (image_normal_axis() >= 0).
/// @throw fleet::error for an invalid view (volume_view::validate()), a view that is not one
///        sample thick along exactly one axis, no contour values or a non-finite one, an output
///        or scratch memory larger than options.memory_limit; whatever
///        the sink's allocate() throws; fleet::cancelled when options.progress asks to stop.
///        Nothing is written to the sink on error, except that allocate() has been called when
///        the error comes after it.
/// @param workspace scratch memory to reuse (the same type the 3D core uses), or null.
contour_stats flying_edges_2d(const volume_view& image, const contour_2d_options& options,
                              mesh_sink& sink, contour_workspace* workspace = nullptr);

}  // namespace fleet
