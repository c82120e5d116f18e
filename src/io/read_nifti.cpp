// NIfTI-1 and NIfTI-2, .nii and .nii.gz (vtkNIFTIImageReader), placed by the sform or qform
// as NIfTI says; the samples of uncompressed files (whole or a box) are read by Fleet itself. Fuzzed by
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
#include "io/path_suffix.h"
#include "io/raw_samples.h"
#include "io/reader_table.h"
#include "io/vtk_image_volume.h"

namespace fleet::io::detail {
namespace {

namespace fs = std::filesystem;
using fleet::detail::saturating_mul;

/// Applies the 4x4 index-to-world matrix @p m (acting on VTK's data coordinates
/// origin + spacing * ijk) to the view: the new origin is m applied to the old one, and each axis's
/// direction and spacing come from m's 3x3 part times the old spacing.
void apply_affine(volume_view& v, const vtkMatrix4x4* m) {
  const double* e = m->GetData();  // row-major
  std::array<double, 3> o{};
  for (int r = 0; r < 3; ++r)
    o[r] = e[4 * r + 0] * v.origin[0] + e[4 * r + 1] * v.origin[1] + e[4 * r + 2] * v.origin[2] +
           e[4 * r + 3];
  // Sample with structured index idx is at VTK coordinate origin + spacing * idx, and so at
  // (A origin + t) + A spacing idx in the world: extent_begin stays as it is.
  std::array<double, 9> dir{};
  std::array<double, 3> spacing{};
  for (int a = 0; a < 3; ++a) {
    const double c[3] = {e[4 * 0 + a] * v.spacing[a], e[4 * 1 + a] * v.spacing[a],
                         e[4 * 2 + a] * v.spacing[a]};
    const double len = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    spacing[a] = len;
    for (int r = 0; r < 3; ++r) dir[3 * r + a] = len > 0 ? c[r] / len : 0.0;
  }
  v.origin = o;
  v.spacing = spacing;
  v.direction = dir;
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
  auto i16 = [&](int at, bool swap) {
    std::uint16_t v;
    std::memcpy(&v, h + at, 2);
    if (swap) v = __builtin_bswap16(v);
    return static_cast<std::int16_t>(v);
  };
  auto i64 = [&](int at, bool swap) {
    std::uint64_t v;
    std::memcpy(&v, h + at, 8);
    if (swap) v = __builtin_bswap64(v);
    return static_cast<std::int64_t>(v);
  };
  const bool swap1 = i32(0, false) != 348 && i32(0, true) == 348;
  const bool swap2 = i32(0, false) != 540 && i32(0, true) == 540;
  if (i32(0, swap1) == 348) {
    if (std::memcmp(h + 344, "n+1\0", 4) != 0)
      fail(path, "corrupt NIfTI-1 header: no \"n+1\" magic (a single-file .nii must have it)");
    const int nd = i16(40, swap1);
    if (nd < 1 || nd > 7)
      fail(path, "corrupt NIfTI-1 header: " + std::to_string(nd) + " dimensions");
    std::uint64_t count = 1;  // saturating: seven dimensions of 32767 overflow 64 bits
    for (int d = 1; d <= nd; ++d) {
      const int n = i16(40 + 2 * d, swap1);
      if (n < 1)
        fail(path,
             "corrupt NIfTI-1 header: dimension " + std::to_string(d) + " is " + std::to_string(n));
      count = saturating_mul(count, static_cast<std::uint64_t>(n));
    }
    const int datatype = i16(70, swap1), bitpix = i16(72, swap1);
    static const std::pair<int, int> kTypes[] = {{2, 8},     {4, 16},    {8, 32},   {16, 32},
                                                 {64, 64},   {256, 8},   {512, 16}, {768, 32},
                                                 {1024, 64}, {1280, 64}, {128, 24}, {2304, 32}};
    bool known = false;
    for (const auto& [t, b] : kTypes) known |= t == datatype && b == bitpix;
    if (!known)
      fail(path, "corrupt or unsupported NIfTI-1 header: datatype " + std::to_string(datatype) +
                     " with " + std::to_string(bitpix) + " bits per voxel");
    std::uint32_t bits;
    std::memcpy(&bits, h + 108, 4);
    if (swap1) bits = __builtin_bswap32(bits);
    float vox;
    std::memcpy(&vox, &bits, 4);
    // Also bounded above: converting a float beyond 2^64 to an integer is undefined.
    if (!std::isfinite(vox) || vox < 352.0f || vox > 0x1p62f)
      fail(path, "corrupt NIfTI-1 header: vox_offset " + std::to_string(vox));
    if (memory_limit)
      check_claimed_bytes(path, "",
                          saturating_mul(count, static_cast<std::uint64_t>(bitpix)) / 8,
                          "the image its header describes", *memory_limit);
    if (!ends_with_ci(path, ".gz")) {
      std::error_code ec;
      const std::uint64_t size = fs::file_size(path, ec);
      const std::uint64_t need = static_cast<std::uint64_t>(vox) +
                                 saturating_mul(count, static_cast<std::uint64_t>(bitpix)) / 8;
      if (!ec && size < need)
        fail(path, "truncated: the header asks for " + std::to_string(need) +
                       " bytes, the file has " + std::to_string(size));
    }
  } else if (got >= 540 && i32(0, swap2) == 540) {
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
  // vtkNIFTIImageReader takes a zero pixdim as 1, and passes a negative or non-finite one on,
  // without a word: say so, with the spacing the placement gave that axis in the end.
  // Only the axes the file has (a 2D image's pixdim[3] means nothing).
  for (int a = 0; h && a < 3 && a < h->GetDim(0); ++a) {
    const double p = h->GetPixDim(a + 1);
    if (std::isfinite(p) && p > 0.0) continue;
    std::ostringstream s;
    s << "the NIfTI pixdim[" << a + 1 << "] is " << p << ", not a voxel size: spacing "
      << out.view.spacing[a] << " used along axis " << a;
    out.notes.push_back(s.str());
  }
  if (r->GetRescaleSlope() != 1.0 || r->GetRescaleIntercept() != 0.0) {
    std::ostringstream s;
    s << "the NIfTI intensity scaling (slope " << r->GetRescaleSlope() << ", intercept "
      << r->GetRescaleIntercept() << ") is not applied: iso values are in stored units";
    out.notes.push_back(s.str());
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
