// Samples stored raw in a file, x fastest, from a byte offset (of the file, or of its gzip stream):
// the raw format's own files and the NIfTI files Fleet reads itself. Internal to fleet_io.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "io/volume_reader.h"

namespace fleet::io::detail {

/// Where and how a file holds its samples: the view of the whole volume without data.
struct raw_source {
  volume_view view;
  std::uint64_t offset = 0;
  bool big_endian = false;
};

/// Reads the samples of box [b, e) (counted from the first sample): one read per run of samples
/// that is contiguous in the file (the whole box when it spans x and y), swapped to this
/// machine's byte order. The view's extent_begin is the whole one's plus @p b.
/// @pre the box is inside src.view.dims, and the file holds every sample.
/// @throw fleet::error when the file cannot be opened or read.
volume read_samples_box(const std::string& path, const raw_source& src,
                        const std::array<std::int64_t, 3>& b, const std::array<std::int64_t, 3>& e);

/// Reads every sample of @p src into @p out (x fastest, this machine's byte order), with no
/// buffer of its own: for a caller that owns the memory (a playback session's step).
/// @pre the file holds every sample.
/// @throw fleet::error when @p bytes is not the samples' size, or the file cannot be read.
void read_samples_into(const std::string& path, const raw_source& src, void* out,
                       std::size_t bytes);

/// Reads every sample of @p src from the gzip file @p path (src.offset counted in the inflated
/// stream), swapped to this machine's byte order, into memory that is not zero-filled first.
/// @throw fleet::error when the file cannot be opened, the stream is corrupt or ends before the
///        samples do.
volume read_gzip_samples(const std::string& path, const raw_source& src);

/// Reads up to @p bytes from the open gzip stream @p g (a gzFile) into @p out: the bytes read
/// (fewer where the stream ends), or -1 for a corrupt stream.
std::int64_t gzip_read(void* g, std::byte* out, std::uint64_t bytes) noexcept;

/// Reverses the bytes of each of the @p bytes / @p size values at @p p (a byte order swap).
void swap_bytes(std::byte* p, std::size_t bytes, std::size_t size) noexcept;

}  // namespace fleet::io::detail
