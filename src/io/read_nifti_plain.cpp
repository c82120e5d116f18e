// NIfTI's entry in the reader table. The files Fleet reads without VTK: single-file NIfTI-1,
// plain or gzip, of a plain scalar type, three dimensions or fewer, whose slices VTK would keep
// in order; their header parsed and placed by nifti_header.h, their samples read as raw samples
// (inflated as they are read for .nii.gz). Every other NIfTI file, and a box of a .nii.gz, goes
// to the VTK module (read_nifti.cpp, vtkNIFTIImageReader), which then loads. Fuzzed by
// fuzz/fuzz_read_nifti.
#include <cmath>
#include <optional>

#include "io/nifti_header.h"
#include "io/path_suffix.h"
#include "io/raw_samples.h"
#include "io/reader_common.h"
#include "io/reader_table.h"
#include "io/vtk_module.h"

namespace fleet::io::detail {
namespace {

/// The name vtkNIFTIImageReader gives the one array it reads, which Fleet's reading keeps.
constexpr const char* kArrayName = "NIFTI";

struct plain_file {
  raw_source src;  // unplaced: spacing 1, origin 0
  nifti1_placement place;
  bool compressed = false;  // a gzip stream: read whole, inflated as it is read
};

/// The layout of a file Fleet reads itself, its header checked (with @p memory_limit for a
/// whole read); std::nullopt for a file the VTK module reads.
/// @throw fleet::error for a NIfTI-1 header that check_nifti1() refuses.
std::optional<plain_file> plain_layout(const std::string& path,
                                       std::optional<std::uint64_t> memory_limit) {
  const auto h = read_nifti1_header(path);
  if (!h) return std::nullopt;
  check_nifti1(path, *h, memory_limit);
  const auto type = h->plain_type();
  if (!type) return std::nullopt;
  for (int d = 4; d <= h->ndim; ++d)
    if (h->dim[d] > 1) return std::nullopt;
  // A pixdim that is not finite gives VTK's image a spacing the core refuses: VTK's reading
  // names that, as for a compressed file.
  for (int a = 1; a <= 3; ++a)
    if (!std::isfinite(h->pixdim[a])) return std::nullopt;
  auto place = nifti1_place(*h);
  if (!place) return std::nullopt;
  plain_file f;
  f.compressed = h->compressed || ends_with_ci(path, ".gz");
  f.src.offset = static_cast<std::uint64_t>(h->vox_offset);
  f.src.big_endian = h->swap;  // this machine is little-endian (raw_samples.h)
  f.src.view.type = *type;
  for (int a = 0; a < 3; ++a) f.src.view.dims[a] = a < h->ndim ? h->dim[a + 1] : 1;
  f.place = std::move(*place);
  return f;
}

/// The samples read, placed (after the read: a placement the core refuses is named as the file's).
volume finish(const std::string& path, volume out, plain_file& f) {
  out.format = input_format::nifti;
  out.array_name = kArrayName;
  out.available_arrays = {kArrayName};
  out.view.origin = f.place.origin;
  out.view.spacing = f.place.spacing;
  out.view.direction = f.place.direction;
  out.notes = std::move(f.place.notes);
  check_placement(path, out);
  return out;
}

const format_reader& vtk_nifti() { return vtk().reader(input_format::nifti); }

volume read(const std::string& path, const read_options& opt) {
  auto f = plain_layout(path, opt.memory_limit);
  if (!f) return vtk_nifti().read(path, opt);
  check_single_array(path, opt, kArrayName);
  return finish(path,
                f->compressed ? read_gzip_samples(path, f->src)
                              : read_samples_box(path, f->src, {0, 0, 0}, f->src.view.dims),
                *f);
}

volume_info probe(const std::string& path, const read_options& opt) {
  const auto f = plain_layout(path, std::nullopt);  // a box of a file larger than memory can be read
  if (!f) return vtk_nifti().probe(path, opt);
  volume_info info;
  info.format = input_format::nifti;
  info.dims = f->src.view.dims;
  info.partial_reads = !f->compressed;
  return info;
}

volume read_box(const std::string& path, const read_options& opt, const volume_info& info,
                const box_corner& begin, const box_corner& end) {
  auto f = plain_layout(path, std::nullopt);
  // A gzip stream cannot be read from the middle: VTK's reader inflates up to the box's end.
  if (!f || f->compressed) return vtk_nifti().read_box(path, opt, info, begin, end);
  return finish(path, read_samples_box(path, f->src, begin, end), *f);
}

}  // namespace

// Named in reader_table.cpp.
extern const format_reader nifti_format{input_format::nifti, "nifti", {".nii", ".nii.gz"}, read,
                                        probe, read_box};

}  // namespace fleet::io::detail
