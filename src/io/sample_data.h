// The samples of a file whose header Fleet has parsed itself (MetaImage, NRRD): stored raw,
// as text, or as a zlib or gzip stream, read into memory the volume then owns. Every read is
// bounded by the image's byte count, which the caller has checked against the memory available.
// Internal to fleet_io.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "fleet/mesh.h"
#include "io/volume_reader.h"

namespace fleet::io::detail {

/// How the samples are stored.
enum class sample_encoding { raw, text, zlib };

/// What a header says about the samples, and where they are.
struct sample_source {
  /// The file named in errors (the header) and the file that holds the samples.
  std::string path, data_path;
  /// Where the samples (or their stream) start in data_path.
  std::uint64_t offset = 0;
  /// A compressed stream's length in the file; 0: up to the end of the file.
  std::uint64_t stored_bytes = 0;
  /// Bytes of the inflated stream to drop before the samples (NRRD's byte skip on gzip data).
  std::uint64_t inflated_skip = 0;
  sample_encoding encoding = sample_encoding::raw;
  bool big_endian = false;
  scalar_type type = scalar_type::uint8;
  /// Values per sample and samples per axis.
  int components = 1;
  std::array<std::int64_t, 3> dims{1, 1, 1};
  /// read_options::memory_limit: also bounds the text that text samples are read from.
  std::uint64_t memory_limit = 0;
};

/// Bytes of all the values @p s describes; UINT64_MAX when that overflows.
std::uint64_t sample_bytes(const sample_source& s) noexcept;

/// The samples, swapped to this machine's byte order: raw, exactly sample_bytes() of them at
/// s.offset (a file cut short is refused); text, exactly as many numbers as values, each of the
/// type's range (integers) or a number (float, double), separated by white space; zlib, the
/// stream (zlib or gzip header) inflated into exactly sample_bytes() bytes after s.inflated_skip,
/// and it must end there.
/// @pre sample_bytes(s) was checked against the memory available.
/// @throw fleet::error naming s.path for anything else.
std::shared_ptr<fleet::buffer<std::byte>> read_sample_data(const sample_source& s);

/// The volume of @p data laid out as @p s says, placed by @p spacing and @p origin (axis-aligned),
/// its one array named @p name. @throw fleet::error naming s.path when the view is not valid
/// (zero spacing, say).
volume sample_volume(const sample_source& s, std::shared_ptr<fleet::buffer<std::byte>> data,
                     const std::array<double, 3>& spacing, const std::array<double, 3>& origin,
                     input_format format, const std::string& name);

}  // namespace fleet::io::detail
