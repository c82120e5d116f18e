// Series of volumes: simulation steps, 4D CT and MR. One header for the four ways a series is
// stored, each read by its own file:
//   - a ParaView collection (.pvd) of volume files, one DataSet per step (read_series_pvd.cpp);
//   - a numbered file pattern: printf-style "ct_%03d.nii.gz" or a glob "step_*.vti", the files
//     sorted naturally (step_2 before step_10) (read_series_pattern.cpp);
//   - a 4D NIfTI (.nii, .nii.gz) whose dim[4] > 1, one step per time point (read_series_nifti.cpp);
//   - raw samples, step after step in one file, with a JSON sidecar whose "steps" names the step
//     count (read_series_raw.cpp).
// Opening a series reads headers only (and the first step's placement); a step is read when it is
// asked for, so that a player or the command line holds only a few steps at a time. Every step
// must have the first step's dims, type, components and placement: read_step() refuses one that
// does not, naming it and what differs. Used by `fleet info` and `fleet contour` on a series.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "fleet/volume.h"
#include "io/volume_reader.h"

namespace fleet::io {

enum class series_format { pvd, pattern, nifti4d, raw };

/// "pvd", "pattern", "nifti4d", "raw".
const char* series_format_name(series_format f) noexcept;

/// An opened series: what every step holds and where the steps are; the samples are read by
/// read_step().
struct series {
  series_format format = series_format::pvd;
  /// The path it was opened from (the .pvd, the pattern, the NIfTI or raw file).
  std::string path;
  /// Per step: the file it is read from (for a 4D NIfTI or raw series the one file, each time).
  std::vector<std::string> files;
  /// Per step: its time value: the .pvd's timestep, the 4D NIfTI's toffset + t * pixdim[4], the
  /// raw sidecar's "times"; the step index where the file has none.
  std::vector<double> times;
  /// Whether times come from the file (false: they are the step indices).
  bool times_from_file = false;
  /// The first step's layout and placement, with no data: every step must match it.
  volume_view layout;
  /// The first step's array name ("" when the format has no names).
  std::string array_name;
  /// The options each step is read with.
  read_options options;
  /// What was left out or worth knowing, a line each (a NIfTI scaling not applied, ...).
  std::vector<std::string> notes;
  /// Format-specific state (the raw or NIfTI layout of the samples in the file).
  std::shared_ptr<const void> state;

  std::int64_t steps() const noexcept { return static_cast<std::int64_t>(files.size()); }
  /// Bytes of one step's samples (all components).
  std::uint64_t step_bytes() const noexcept;
};

/// Whether @p path names a series rather than one volume: a .pvd; a name holding a printf
/// conversion (%d, %0Nd) or a glob character (* or ?) that is not an existing file; a NIfTI file
/// whose header has dim[0] >= 4 and dim[4] > 1; a raw file whose sidecar has "steps". Reads at
/// most the NIfTI header or the sidecar; never throws for a file that is not a series (the volume
/// readers report its problems).
bool is_series_path(const std::string& path, const read_options& options = {});

/// Opens the series at @p path: lists its steps and reads the first step's layout.
/// @throw fleet::error naming the file for: a .pvd that is not a strict VTK collection (the XML
///        grammar and the checks are in docs/series.md), a step file that does not exist
///        (naming the step), a pattern that matches no file or two files of the same number, a
///        4D NIfTI header outside what Fleet reads (NIfTI-1 only, dims 5 to 7 of 1, a known
///        datatype, a file long enough for every step), a raw sidecar whose steps is not an
///        integer >= 1 or whose file does not hold exactly that many steps, and what
///        read_volume_box() throws for the first step.
series open_series(const std::string& path, const read_options& options = {});

/// Reads step @p step of @p s (the whole volume, placed as the first step is).
/// @throw fleet::error for a step out of range; a step whose dims, type, components, extent,
///        origin, spacing or direction differ from the first's ("step 3 ('x_3.vti'): dims
///        32x32x30, the first step has 32x32x32"); and what read_volume() throws, prefixed with
///        the step.
volume read_step(const series& s, std::int64_t step);

/// Reads step @p step of @p s into @p out: s.step_bytes() bytes, x fastest, components
/// interleaved, this machine's byte order (what a playback session's loader fills). A 4D NIfTI
/// or a raw series is read straight into @p out (no buffer of its own, no copy); a file a step is
/// read by read_step() and copied.
/// @throw fleet::error for a step out of range, @p bytes other than s.step_bytes(), and what
///        read_step() throws.
void read_step_into(const series& s, std::int64_t step, void* out, std::size_t bytes);

/// Process policy for a program that reads the steps of a series one after another (the
/// command line, fleet-host): keeps the memory of a freed step for the next one. Each step's
/// samples (tens of MiB) are allocated by its reader, often on a reader thread, and freed after
/// use; glibc serves such a block by mmap and unmaps it when freed, so every step would fault in
/// fresh pages (150 ms for 64 MiB on the project's VMs, more than reading the step). One arena,
/// large blocks from the heap and no trimming keep the freed pages for the next step; the
/// process then holds its peak (a few steps) until it exits. Call once, before the first read;
/// nothing on a C library other than glibc.
void keep_step_memory_warm() noexcept;

/// Refuses @p v, read as step @p step of @p s, when its layout differs from the first step's.
/// @throw fleet::error naming the step and what differs.
void check_step_layout(const series& s, std::int64_t step, const volume_view& v);

namespace detail {
/// A collection file's DataSet entry.
struct pvd_entry {
  double timestep = 0;
  bool has_timestep = false;
  std::string file;
  int part = 0;
};
/// Parses the text of a .pvd (VTKFile type="Collection"), strictly: an XML declaration and
/// comments, then <VTKFile type="Collection" ...> holding one <Collection> of empty <DataSet .../>
/// elements with a file attribute (timestep, part, group and name optional), attribute values
/// quoted and holding only the five predefined entities or decimal/hex character references
/// below 128; nothing else. @throw fleet::error naming @p path and the byte where it stops.
std::vector<pvd_entry> parse_pvd(const std::string& text, const std::string& path);
/// "a_2" before "a_10": digit runs compared as numbers, the rest byte by byte.
bool natural_less(const std::string& a, const std::string& b);
}  // namespace detail

}  // namespace fleet::io
