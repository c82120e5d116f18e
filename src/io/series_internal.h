// The series formats by kind: each one's opener and step reader, defined in its own file
// (read_series_<format>.cpp); series.cpp answers the public API (io/series.h) from them.
// Internal to fleet_io.
#pragma once

#include <cstdint>
#include <string>

#include "io/series.h"

namespace fleet::io::detail {

/// @throw fleet::error "fleet: cannot read the series '<path>': <what>".
[[noreturn]] void series_fail(const std::string& path, const std::string& what);

/// The layout (no data) and array name of @p file's volume, from as little of it as its format
/// allows (a one-sample box); for the first step of a series of files.
void first_step_layout(series& s, const std::string& file);

/// One opener per format: fills files, times, layout (and state) of @p s, whose path and options
/// are set.
void open_series_pvd(series& s);
void open_series_pattern(series& s);
void open_series_nifti4d(series& s);
void open_series_raw(series& s);

/// The samples of one step of a 4D NIfTI or a raw series (one file holding every step).
volume read_step_nifti4d(const series& s, std::int64_t step);
volume read_step_raw(const series& s, std::int64_t step);
/// The same samples read straight into @p out (s.step_bytes() of them).
void read_step_nifti4d_into(const series& s, std::int64_t step, void* out);
void read_step_raw_into(const series& s, std::int64_t step, void* out);

/// Whether the header of @p path is a NIfTI-1 whose dim[0] >= 4 and dim[4] > 1 (no throw).
bool nifti_has_time(const std::string& path);
/// The "steps" of raw file @p path's sidecar PATH.json, if it has one (no throw: 0 otherwise).
std::uint64_t raw_sidecar_steps(const std::string& path);

}  // namespace fleet::io::detail
