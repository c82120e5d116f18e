// The NIfTI-1 header (348 bytes, either byte order) as Fleet parses and checks it, and the
// placement NIfTI's rules give the samples: read_nifti_plain.cpp reads NIfTI-1 files (plain or
// gzip) with it without VTK, read_nifti.cpp checks a header with it before VTK's reader sees
// one, and read_series_nifti.cpp reads 4D files with it. Internal to fleet_io.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fleet/volume.h"

namespace fleet::io::detail {

/// The fields of a NIfTI-1 header Fleet uses, in this machine's byte order, as stored.
struct nifti1_header {
  bool swap = false;        // the file's byte order is not this machine's
  bool compressed = false;  // the file is gzip (its header read through zlib)
  bool magic_n1 = false;    // "n+1": a single-file NIfTI-1
  int ndim = 0;             // dim[0]
  std::array<std::int64_t, 8> dim{};
  std::array<double, 8> pixdim{};  // pixdim[0] is qfac
  int datatype = 0, bitpix = 0;
  double vox_offset = 0, scl_slope = 0, scl_inter = 0, toffset = 0;
  int xyzt_units = 0;
  int qform_code = 0, sform_code = 0;
  std::array<double, 3> quatern{};  // b, c, d
  std::array<double, 3> qoffset{};
  std::array<std::array<double, 4>, 3> srow{};

  /// The scalar type of a plain datatype (the integers and reals NIfTI has, with the bitpix
  /// each needs); std::nullopt for others (complex, RGB) or a bitpix that does not match.
  std::optional<scalar_type> plain_type() const noexcept;
};

/// Reads the first 348 bytes of @p path (plain or gzip) as a NIfTI-1 header; std::nullopt when
/// the file is shorter or sizeof_hdr is not 348 in either byte order (a NIfTI-2 file, or no
/// NIfTI at all).
std::optional<nifti1_header> read_nifti1_header(const std::string& path);

/// What makes @p h unreadable, as "corrupt NIfTI-1 header: ..." (empty when nothing does): no
/// "n+1" magic, dim[0] outside 1..7 or a dimension under 1, a datatype that is not one of
/// NIfTI's with its bitpix, a vox_offset that is not finite or is under 352.
std::string nifti1_problem(const nifti1_header& h);

/// Refuses what nifti1_problem() names; for a whole read (@p memory_limit set:
/// read_options::memory_limit, 0 meaning the memory available) samples that do not fit it (a
/// small .nii.gz can claim any size); and an uncompressed file too short for its samples.
/// @throw fleet::error naming @p path.
void check_nifti1(const std::string& path, const nifti1_header& h,
                  std::optional<std::uint64_t> memory_limit);

/// Samples the header describes (every dimension), saturating.
std::uint64_t nifti1_sample_count(const nifti1_header& h) noexcept;

/// A volume placed from a plain NIfTI-1 header as VTK 9.1's vtkNIFTIImageReader and Fleet's
/// placement of its output place it (read_nifti.cpp): spacing pixdim[1..3] (0 taken as 1), then
/// the sform when its code is set, else the qform when its code is set, else axis-aligned at the
/// origin; with the notes that placement writes.
struct nifti1_placement {
  std::array<double, 3> origin{}, spacing{};
  std::array<double, 9> direction{};
  std::vector<std::string> notes;
};

/// The placement of @p h's samples, or std::nullopt where VTK's reader would store the slices
/// in reverse order (qfac -1 with a qform, or an sform of negative determinant without one),
/// which Fleet leaves to VTK.
std::optional<nifti1_placement> nifti1_place(const nifti1_header& h);

/// Places a volume of data coordinates origin + spacing * index in the world by the 3x4 matrix
/// @p m (a NIfTI form on those coordinates): the new origin is m applied to the old one, each
/// axis's direction and spacing m's 3x3 part times the old spacing.
void apply_nifti_matrix(const double (*m)[4], std::array<double, 3>& origin,
                        std::array<double, 3>& spacing, std::array<double, 9>& direction);

/// Appends the notes a NIfTI placement writes: each of the first min(3, @p ndim) axes whose
/// stored @p pixdim is not a voxel size (zero, negative, not finite), with the @p spacing used
/// instead, and an intensity scaling (@p slope, @p intercept) that is not the identity.
void nifti_notes(const std::array<double, 8>& pixdim, int ndim, const std::array<double, 3>& spacing,
                 double slope, double intercept, std::vector<std::string>& notes);

}  // namespace fleet::io::detail
