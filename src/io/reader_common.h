// What the volume readers (read_<format>.cpp) share: the error that names the file, the first
// bytes of a file, the checks of a file long enough for its samples and of a size its header
// claims, and the crop of a volume to a box. Internal to fleet_io.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "io/volume_reader.h"

namespace fleet::io::detail {

/// @throw fleet::error "fleet: cannot read '<path>': <what>".
[[noreturn]] void fail(const std::string& path, const std::string& what);

/// The first @p n bytes of a file (fewer when it is shorter; none when it cannot be read).
std::string file_head(const std::string& path, std::size_t n);

/// Refuses a volume whose placement the core would not take (a non-finite or zero spacing, a
/// non-finite origin, a singular direction), naming what is wrong: for the readers that place
/// the samples themselves after a library read them (NIfTI's qform and sform, OpenVDB's
/// transform). @throw fleet::error "fleet: cannot read '<path>': <what>".
void check_placement(const std::string& path, const volume& v);

/// Refuses a file cut short: its samples, @p bytes of them, start at byte @p data_start.
/// (Several of VTK's readers read a short file without a word.)
void check_samples_fit(const std::string& path, std::uint64_t data_start, std::uint64_t bytes);

/// Refuses @p opt.array when it is set and is not @p name, the one array a file holds; called
/// before the samples are read.
void check_single_array(const std::string& path, const read_options& opt, const std::string& name);

/// Bytes of the samples of the array that was read (all components).
std::uint64_t array_bytes(const volume& v) noexcept;

/// Refuses, before anything is allocated, a size that a file's header claims and that is more
/// than @p limit (read_options::memory_limit; 0: what the machine can give;
/// fleet::detail::check_memory): fails naming @p path, with @p prefix (such as "corrupt .vti: ")
/// before the memory check's own message about @p what.
void check_claimed_bytes(const std::string& path, const std::string& prefix, std::uint64_t bytes,
                         const std::string& what, std::uint64_t limit);

/// Refuses a volume just read whose samples take more than @p opt.memory_limit (when set): for
/// the formats whose sizes only the library knows before it reads, bounded by the file's size.
void check_read_bytes(const std::string& path, const read_options& opt, const volume& v);

/// The samples [b, e) (counted from the first sample of the whole volume, @p whole_begin being
/// its structured index) of a volume that holds at least them: a view into the same memory.
/// @throw fleet::error when @p v does not cover the box.
volume crop(const std::string& path, volume v, const std::array<std::int64_t, 3>& whole_begin,
            const std::array<std::int64_t, 3>& b, const std::array<std::int64_t, 3>& e);

}  // namespace fleet::io::detail
