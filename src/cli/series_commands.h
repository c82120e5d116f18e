// fleet info and fleet contour on a series of volumes (io/series.h): what run_info and
// run_contour call when their input is a series (a .pvd, a file pattern, a 4D NIfTI, a raw file
// whose sidecar names its steps).
#pragma once

#include <string>
#include <vector>

#include <optional>

#include "fleet/data_gen.h"
#include "io/volume_reader.h"
#include "io/volume_writer.h"

namespace fleet::cli {

/// What fleet contour's command line gives the series path.
struct series_contour_args {
  io::read_options read;
  std::string input, output, backend;
  std::vector<double> values;
  bool normals = false, gradients = false, scalars = false, quiet = false, verbose = false;
  int component = 0, threads = 0, sample_rate = 1;
};

/// fleet contour SERIES -v V -o OUT.pvd: one .vtp per step (OUT_0000.vtp, ...) and OUT.pvd, a
/// ParaView collection with the steps' time values. A reader thread reads step t + 1 while step t
/// is contoured and written (at most two steps read ahead). On any failure every file written is
/// removed. Returns the exit status. @throw usage_error for an output that is not a .pvd, and what
/// the series readers and the core throw.
int run_contour_series(const series_contour_args& args);

/// fleet info SERIES: the steps, their file names, dims, placement, type, the time values, and
/// each step's value range (every step is read).
int run_info_series(const std::string& input, const io::read_options& opt);

/// What fleet gen --steps gives the series path.
struct gen_series_args {
  /// "gyroid" (its phase moves along x), "sphere" (its radius beats: distance from the centre
  /// over 1 + sin(phase) / 4) or "front" (a still gyroid / 3 plus a ramp of width change along z
  /// that moves from bottom to top: only the rows near the front change between steps).
  std::string kind;
  data_gen::field_params p;
  std::int64_t steps = 1;
  double change = 0.1;  ///< front: the ramp's width, as a fraction of the volume along z
  double dt = 1.0;      ///< time between steps (the .pvd's timestep, the NIfTI's pixdim[4])
  std::string output;
  std::optional<io::volume_format> format;  ///< numbered files: the format of each
};

/// Step @p t (of a.steps) of the series field: contiguous, x fastest, of a.p.type (integer types
/// hold the field's nominal range mapped onto data_gen::stored_range, as fleet gen's fields).
data_gen::volume make_series_step(const gen_series_args& a, std::int64_t t);

/// fleet gen KIND --steps N -o OUT: OUT.pvd (+ OUT_NNNN.vti), a numbered name (ct_%03d.nii.gz),
/// a 4D .nii/.nii.gz, or a .raw with its sidecar (steps and times). @throw usage_error for another
/// output name; fleet::error when a file cannot be written (every file written is removed).
int run_gen_series(const gen_series_args& args);

}  // namespace fleet::cli
