// NIfTI-1 and NIfTI-2, .nii and .nii.gz, through vtkNIFTIImageReader: the files Fleet does not
// read alone (read_nifti_plain.cpp sends them here), placed by the sform or qform as NIfTI says;
// the samples of an uncompressed file (whole or a box) are read by Fleet itself. Fuzzed by
// fuzz/fuzz_read_nifti.
#include <vtkDataObject.h>
#include <vtkInformation.h>
#include <vtkMatrix4x4.h>
#include <vtkNIFTIImageHeader.h>
#include <vtkNIFTIImageReader.h>
#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include <zlib.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <optional>
#include <sstream>

#include "core/memory_limit.h"
#include "io/nifti_header.h"
#include "io/path_suffix.h"
#include "io/raw_samples.h"
#include "io/reader_table.h"
#include "io/vtk_image_volume.h"

namespace fleet::io::detail {
namespace {

namespace fs = std::filesystem;

/// Applies the 4x4 matrix @p m (row-major, on VTK's data coordinates origin + spacing * ijk) to
/// the view (apply_nifti_matrix).
void apply_affine(volume_view& v, const vtkMatrix4x4* m) {
  const double* e = m->GetData();
  const double rows[3][4] = {{e[0], e[1], e[2], e[3]}, {e[4], e[5], e[6], e[7]}, {e[8], e[9], e[10], e[11]}};
  apply_nifti_matrix(rows, v.origin, v.spacing, v.direction);
}

/// vtkNIFTIImageReader 9.1 crashes (SIGBUS) on some corrupt headers (found by
/// fuzz/fuzz_read_nifti: a 348-byte header without the magic, datatype 0, vox_offset 0), so a
/// single-file NIfTI-1 header is checked first: sizeof_hdr 348 (either byte order), the magic
/// "n+1", 1 to 7 dimensions each >= 1, a known datatype whose bitpix matches, a finite
/// vox_offset >= 352, and (uncompressed) a file long enough for the samples. For a whole read
/// (@p memory_limit set: read_options::memory_limit, 0 meaning the memory available), the
/// samples must also fit it: a small .nii.gz can claim any size. NIfTI-2 headers (sizeof_hdr
/// 540) get the magic and dimension checks.
void check_nifti_header(const std::string& path, std::optional<std::uint64_t> memory_limit) {
  if (const auto h1 = read_nifti1_header(path)) {
    check_nifti1(path, *h1, memory_limit);
    return;
  }
  unsigned char h[540] = {};
  int got = 0;
  if (gzFile g = gzopen(path.c_str(), "rb")) {  // reads plain files too
    got = gzread(g, h, sizeof h);
    gzclose(g);
  }
  if (got < 348) fail(path, "not a NIfTI file: shorter than a NIfTI-1 header");
  auto i32 = [&](int at, bool swap) {
    std::uint32_t v;
    std::memcpy(&v, h + at, 4);
    if (swap) v = __builtin_bswap32(v);
    return static_cast<std::int32_t>(v);
  };
  auto i64 = [&](int at, bool swap) {
    std::uint64_t v;
    std::memcpy(&v, h + at, 8);
    if (swap) v = __builtin_bswap64(v);
    return static_cast<std::int64_t>(v);
  };
  const bool swap2 = i32(0, false) != 540 && i32(0, true) == 540;
  if (got >= 540 && i32(0, swap2) == 540) {
    if (std::memcmp(h + 4, "n+2\0", 4) != 0) fail(path, "corrupt NIfTI-2 header: no \"n+2\" magic");
    const std::int64_t nd = i64(16, swap2);
    if (nd < 1 || nd > 7)
      fail(path, "corrupt NIfTI-2 header: " + std::to_string(nd) + " dimensions");
    for (int d = 1; d <= nd; ++d)
      if (i64(16 + 8 * d, swap2) < 1)
        fail(path, "corrupt NIfTI-2 header: dimension " + std::to_string(d));
  } else {
    fail(path, "not a NIfTI-1 or NIfTI-2 file (sizeof_hdr is neither 348 nor 540)");
  }
}

/// Applies the NIfTI placement rules to a volume @p r has read.
void place_nifti(volume& out, vtkNIFTIImageReader* r) {
  vtkNIFTIImageHeader* h = r->GetNIFTIHeader();
  // NIfTI's rule: the sform (a general affine) when its code says it is set, else the qform (a
  // rotation, offset and the voxel sizes). vtkNIFTIImageReader gives both as matrices on its
  // data coordinates (having flipped the slices itself when qfac is -1) but leaves them out of the
  // image, so Fleet applies the one in force.
  if (h && h->GetSFormCode() > 0 && r->GetSFormMatrix()) {
    apply_affine(out.view, r->GetSFormMatrix());
    out.notes.push_back("placed by the NIfTI sform (code " + std::to_string(h->GetSFormCode()) +
                        ")");
  } else if (h && h->GetQFormCode() > 0 && r->GetQFormMatrix()) {
    apply_affine(out.view, r->GetQFormMatrix());
    out.notes.push_back("placed by the NIfTI qform (code " + std::to_string(h->GetQFormCode()) +
                        ")");
  } else {
    out.notes.push_back("no NIfTI qform or sform: origin 0, axis-aligned");
  }
  if (h) {
    std::array<double, 8> pixdim{};
    for (int d = 0; d < 8; ++d) pixdim[d] = h->GetPixDim(d);
    nifti_notes(pixdim, int(h->GetDim(0)), out.view.spacing, r->GetRescaleSlope(),
                r->GetRescaleIntercept(), out.notes);
  }
}

/// A reader set on @p path, its header checked first, for the information pass and update extent.
vtkSmartPointer<vtkNIFTIImageReader> extent_reader(const std::string& path) {
  check_nifti_header(path, std::nullopt);  // a box of a file larger than memory can be read
  auto r = vtkSmartPointer<vtkNIFTIImageReader>::New();
  r->SetFileName(path.c_str());
  return r;
}

/// The raw layout of the samples of the file @p r has read the header of, when Fleet can read
/// them itself: an uncompressed file (@p info.partial_reads) with positive qfac (VTK flips the
/// slices otherwise), a plain scalar type and no dimension past the third.
std::optional<raw_source> plain_samples(vtkNIFTIImageReader* r, const volume_info& info) {
  if (!info.partial_reads) return std::nullopt;
  vtkNIFTIImageHeader* h = r->GetNIFTIHeader();
  static const std::pair<int, scalar_type> kTypes[] = {
      {2, scalar_type::uint8},    {4, scalar_type::int16},    {8, scalar_type::int32},
      {16, scalar_type::float32}, {64, scalar_type::float64}, {256, scalar_type::int8},
      {512, scalar_type::uint16}, {768, scalar_type::uint32}, {1024, scalar_type::int64},
      {1280, scalar_type::uint64}};
  std::optional<scalar_type> type;
  for (const auto& [code, t] : kTypes)
    if (h && h->GetDataType() == code) type = t;
  bool plain = h && type && r->GetQFac() > 0;
  for (int d = 4; plain && d <= 7 && d <= h->GetDim(0); ++d) plain = h->GetDim(d) <= 1;
  if (!plain) return std::nullopt;
  raw_source src;
  src.offset = std::uint64_t(h->GetVoxOffset());
  src.big_endian = r->GetSwapBytes() != 0;  // "swap" relative to this little-endian machine
  src.view.type = *type;
  src.view.dims = info.dims;
  src.view.extent_begin = info.extent_begin;
  vtkInformation* oi = r->GetOutputInformation(0);
  double sp[3] = {1, 1, 1}, org[3] = {0, 0, 0};
  if (oi->Has(vtkDataObject::SPACING())) oi->Get(vtkDataObject::SPACING(), sp);
  if (oi->Has(vtkDataObject::ORIGIN())) oi->Get(vtkDataObject::ORIGIN(), org);
  src.view.spacing = {sp[0], sp[1], sp[2]};
  src.view.origin = {org[0], org[1], org[2]};
  // A spacing the core refuses is named by VTK's reading (read_image), as for a compressed file.
  for (double x : sp)
    if (!std::isfinite(x) || x == 0.0) return std::nullopt;
  return src;
}

/// place_nifti, then the placement checked: a qform or sform with a non-finite or singular part
/// (a NaN quaternion, a zero pixdim) is refused, naming what is wrong.
void place_nifti_checked(const std::string& path, volume& out, vtkNIFTIImageReader* r) {
  place_nifti(out, r);
  check_placement(path, out);
}

/// The name vtkNIFTIImageReader gives the one array it reads.
constexpr const char* kVtkArrayName = "NIFTI";

volume read_nifti(const std::string& path, const read_options& opt) {
  check_nifti_header(path, opt.memory_limit);
  if (!ends_with_ci(path, ".gz")) {
    // A plain file's samples are read by Fleet into memory that is not zero-filled first
    // (vtkNIFTIImageReader's image is: a fresh page each 4 KiB), placed as VTK places them.
    auto r = vtkSmartPointer<vtkNIFTIImageReader>::New();  // the header is checked above
    r->SetFileName(path.c_str());
    const volume_info info = probe_extent(path, r, input_format::nifti, true);
    if (const auto src = plain_samples(r, info)) {
      check_single_array(path, opt, kVtkArrayName);
      volume out = read_samples_box(path, *src, {0, 0, 0}, src->view.dims);
      out.format = input_format::nifti;
      out.array_name = kVtkArrayName;
      out.available_arrays = {kVtkArrayName};
      place_nifti_checked(path, out, r);
      return out;
    }
  }
  vtkNew<vtkNIFTIImageReader> r;
  check_can_read(r.Get(), path, "NIfTI-1 or NIfTI-2");
  volume out = read_image(r.Get(), path, opt, input_format::nifti);
  place_nifti_checked(path, out, r);
  return out;
}

volume_info probe_nifti(const std::string& path, const read_options&) {
  return probe_extent(path, extent_reader(path), input_format::nifti, !ends_with_ci(path, ".gz"));
}

volume read_nifti_box(const std::string& path, const read_options& opt, const volume_info& info,
                      const box_corner& begin, const box_corner& end) {
  const auto r = extent_reader(path);
  whole_extent(path, r);
  // vtkNIFTIImageReader reads a file from its start up to the last slice asked for: Fleet reads
  // the samples of a plain file itself, a run at a time, then places them as VTK places them.
  volume out;
  if (const auto src = plain_samples(r, info)) {
    out = read_samples_box(path, *src, begin, end);
    out.format = input_format::nifti;
  } else {
    out = read_extent(path, r, opt, info, begin, end);
  }
  place_nifti_checked(path, out, r);
  return out;
}

}  // namespace

// Named in reader_table.cpp.
extern const format_reader nifti_reader{input_format::nifti, nullptr, {nullptr, nullptr},
                                        read_nifti,          probe_nifti, read_nifti_box};

}  // namespace fleet::io::detail
