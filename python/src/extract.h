// The numpy side of fleet._fleet: a volume_view over an array's own memory (any strides, any of
// the core's types), and one contouring call with the GIL released, cancellable by Ctrl-C, into a
// triangle_mesh that the returned arrays then own.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <array>
#include <atomic>
#include <functional>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "fleet/flying_edges.h"
#include "fleet/mesh.h"
#include "fleet/volume.h"

namespace fleet::python {

namespace py = pybind11;

/// An array read in place. Fleet's axis f reads array axis perm[f]; x (f = 0) is the array's axis
/// of smallest stride, so that C-order data is read along its last axis and Fortran-order data
/// along its first.
struct array_volume {
  py::array array;  ///< keeps the samples alive
  fleet::volume_view view;
  std::array<int, 3> perm{2, 1, 0};
  /// Every increment is zero (a broadcast scalar): one value, no surface at any level.
  bool constant = false;
};

/// Reads @p obj (a numpy array or any buffer) without copying it. A 2D array is a (n0, n1, 1)
/// volume.
/// @throw py::type_error for a dtype the core does not read (bool is read as uint8);
///        py::value_error for a bad ndim, a stride that is not a multiple of the item size.
array_volume read_array(const py::handle& obj);

/// @throw py::value_error when @p v is a broadcast value (every stride 0), which only
/// extract() can answer without reading samples the view cannot address; @p what names the call.
void refuse_broadcast(const array_volume& v, const char* what);

/// Smallest and largest finite sample of @p v, in parallel with the GIL released; NaNs when none.
std::array<double, 2> finite_range(const array_volume& v);

/// What one call asks for, in the array's axis order.
struct request {
  std::vector<double> values;
  /// World = matrix * (array index, axis 0 first) + offset; matrix row-major.
  std::array<double, 9> matrix{1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::array<double, 3> offset{0, 0, 0};
  std::array<int, 3> sample_rate{1, 1, 1};
  /// +1: triangles' right-hand normals towards decreasing values in the world (VTK's, Fleet's
  /// winding); -1: towards increasing values (scikit-image's gradient_direction='descent').
  int winding = 1;
  bool normals = true, gradients = false, scalars = false;
  int threads = 0;          ///< 0: the SMP layer's setting
  std::string backend;      ///< empty: the SMP layer's setting
  py::object progress;      ///< None or progress(fraction) -> False to cancel
  std::uint64_t memory_limit = 0;
};

/// The view of @p v placed at world = @p matrix (3x3, row-major, array axes) * index + @p offset.
/// @throw py::value_error for a zero or non-finite column of @p matrix.
fleet::volume_view placed_view(const array_volume& v, const std::array<double, 9>& matrix,
                               const std::array<double, 3>& offset);
/// Whether the array's axis order and @p matrix together mirror the core's index space in the
/// world (the core's triangles then face the other way there).
bool mirrored(const array_volume& v, const std::array<double, 9>& matrix);
/// Reverses every triangle of @p m (the last two vertices swapped), in parallel.
void reverse_winding(fleet::triangle_mesh& m);

/// How one call runs: threads (0: the SMP layer's setting), backend (empty: the same), and None
/// or progress(fraction) -> False to cancel.
struct call_settings {
  int threads = 0;
  std::string backend;
  py::object progress;
};
/// The core's call, given the progress function and the cancel flag to put in its options.
using core_body =
    std::function<void(const std::function<bool(double)>& progress, const std::atomic<bool>* cancel)>;
/// Runs @p body with the GIL released, under @p s's backend and threads, with Ctrl-C and
/// progress wired to the cancel flag. @throw KeyboardInterrupt (Ctrl-C), what progress raises,
/// fleet.Cancelled when it returned False, what @p body throws.
void run_core_call(const call_settings& s, const core_body& body);

/// The core's timings and counts as a dict.
py::dict stats_dict(const fleet::contour_stats& stats);
/// The arrays of @p mesh as extract() returns them, owning its buffers (no copy); scalars of
/// @p scalars_dtype.
py::dict mesh_dict(std::unique_ptr<fleet::triangle_mesh> mesh, const py::dtype& scalars_dtype,
                   const fleet::contour_stats& stats);

/// Contours @p v (placed and sampled as @p r says) and returns a dict of arrays that own the
/// mesh's buffers: points (n, 3) float32, cells (m, 2 or 3) int32 (int64 past 2^31 - 1 points),
/// normals / gradients (n, 3) float32 or None, scalars (n,) of the input's dtype or None,
/// vertices_per_cell, stats (the core's contour_stats as a dict).
/// @throw KeyboardInterrupt (Ctrl-C), MemoryError (past the memory limit), ValueError (bad input),
///        what progress raises, fleet.Cancelled when progress returned False.
py::dict extract(const array_volume& v, const request& r);

/// Frees the scratch memory kept between calls and Fleet's cache of freed output blocks.
void release_memory();

}  // namespace fleet::python
