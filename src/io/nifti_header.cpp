#include "io/nifti_header.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <utility>

#include "core/memory_limit.h"
#include "io/path_suffix.h"
#include "io/reader_common.h"

namespace fleet::io::detail {

std::optional<scalar_type> nifti1_header::plain_type() const noexcept {
  static const std::pair<int, std::pair<int, scalar_type>> kTypes[] = {
      {2, {8, scalar_type::uint8}},      {4, {16, scalar_type::int16}},
      {8, {32, scalar_type::int32}},     {16, {32, scalar_type::float32}},
      {64, {64, scalar_type::float64}},  {256, {8, scalar_type::int8}},
      {512, {16, scalar_type::uint16}},  {768, {32, scalar_type::uint32}},
      {1024, {64, scalar_type::int64}},  {1280, {64, scalar_type::uint64}}};
  for (const auto& [code, t] : kTypes)
    if (code == datatype && t.first == bitpix) return t.second;
  return std::nullopt;
}

std::optional<nifti1_header> read_nifti1_header(const std::string& path) {
  unsigned char b[348] = {};
  int got = 0;
  bool direct = true;
  if (gzFile g = gzopen(path.c_str(), "rb")) {  // reads plain files too
    got = gzread(g, b, sizeof b);
    direct = gzdirect(g) != 0;
    gzclose(g);
  }
  if (got < 348) return std::nullopt;
  std::uint32_t size;
  std::memcpy(&size, b, 4);
  nifti1_header h;
  h.swap = size != 348 && __builtin_bswap32(size) == 348;
  if (!h.swap && size != 348) return std::nullopt;
  h.compressed = !direct;
  auto i16 = [&](int at) {
    std::uint16_t v;
    std::memcpy(&v, b + at, 2);
    if (h.swap) v = __builtin_bswap16(v);
    return static_cast<std::int16_t>(v);
  };
  auto f32 = [&](int at) {
    std::uint32_t v;
    std::memcpy(&v, b + at, 4);
    if (h.swap) v = __builtin_bswap32(v);
    float f;
    std::memcpy(&f, &v, 4);
    return static_cast<double>(f);
  };
  h.magic_n1 = std::memcmp(b + 344, "n+1\0", 4) == 0;
  h.ndim = i16(40);
  for (int d = 0; d < 8; ++d) {
    h.dim[d] = i16(40 + 2 * d);
    h.pixdim[d] = f32(76 + 4 * d);
  }
  h.datatype = i16(70);
  h.bitpix = i16(72);
  h.vox_offset = f32(108);
  h.scl_slope = f32(112);
  h.scl_inter = f32(116);
  h.xyzt_units = b[123];
  h.toffset = f32(136);
  h.qform_code = i16(252);
  h.sform_code = i16(254);
  for (int a = 0; a < 3; ++a) {
    h.quatern[a] = f32(256 + 4 * a);
    h.qoffset[a] = f32(268 + 4 * a);
    for (int c = 0; c < 4; ++c) h.srow[a][c] = f32(280 + 16 * a + 4 * c);
  }
  return h;
}

std::string nifti1_problem(const nifti1_header& h) {
  if (!h.magic_n1)
    return "corrupt NIfTI-1 header: no \"n+1\" magic (a single-file .nii must have it)";
  if (h.ndim < 1 || h.ndim > 7)
    return "corrupt NIfTI-1 header: " + std::to_string(h.ndim) + " dimensions";
  for (int d = 1; d <= h.ndim; ++d)
    if (h.dim[d] < 1)
      return "corrupt NIfTI-1 header: dimension " + std::to_string(d) + " is " +
             std::to_string(h.dim[d]);
  static const std::pair<int, int> kTypes[] = {{2, 8},     {4, 16},    {8, 32},   {16, 32},
                                               {64, 64},   {256, 8},   {512, 16}, {768, 32},
                                               {1024, 64}, {1280, 64}, {128, 24}, {2304, 32}};
  bool known = false;
  for (const auto& [t, b] : kTypes) known |= t == h.datatype && b == h.bitpix;
  if (!known)
    return "corrupt or unsupported NIfTI-1 header: datatype " + std::to_string(h.datatype) +
           " with " + std::to_string(h.bitpix) + " bits per voxel";
  // Also bounded above: converting a float beyond 2^64 to an integer is undefined.
  if (!std::isfinite(h.vox_offset) || h.vox_offset < 352.0 || h.vox_offset > 0x1p62)
    return "corrupt NIfTI-1 header: vox_offset " + std::to_string(float(h.vox_offset));
  return "";
}

void check_nifti1(const std::string& path, const nifti1_header& h,
                  std::optional<std::uint64_t> memory_limit) {
  if (const std::string why = nifti1_problem(h); !why.empty()) fail(path, why);
  const std::uint64_t bytes =
      fleet::detail::saturating_mul(nifti1_sample_count(h), static_cast<std::uint64_t>(h.bitpix)) / 8;
  if (memory_limit) check_claimed_bytes(path, "", bytes, "the image its header describes", *memory_limit);
  if (!ends_with_ci(path, ".gz")) {
    std::error_code ec;
    const std::uint64_t size = std::filesystem::file_size(path, ec);
    const std::uint64_t need = static_cast<std::uint64_t>(h.vox_offset) + bytes;
    if (!ec && size < need)
      fail(path, "truncated: the header asks for " + std::to_string(need) + " bytes, the file has " +
                     std::to_string(size));
  }
}

std::uint64_t nifti1_sample_count(const nifti1_header& h) noexcept {
  std::uint64_t count = 1;  // seven dimensions of 32767 overflow 64 bits
  for (int d = 1; d <= h.ndim && d < 8; ++d)
    count = fleet::detail::saturating_mul(count, static_cast<std::uint64_t>(std::max<std::int64_t>(h.dim[d], 0)));
  return count;
}

std::optional<nifti1_placement> nifti1_place(const nifti1_header& h) {
  // vtkNIFTIImageReader takes a zero pixdim as 1; its image has that spacing and origin 0, and
  // a 4x4 matrix M per form maps its data coordinates (origin + spacing * index) to NIfTI's.
  std::array<double, 8> pix = h.pixdim;
  for (double& p : pix)
    if (p == 0.0) p = 1.0;
  const std::array<double, 3> spacing{pix[1], pix[2], pix[3]};
  double q[3][4] = {}, s[3][4] = {};
  if (h.qform_code > 0) {
    // The rotation of the unit quaternion (a, b, c, d), a = sqrt(1 - b^2 - c^2 - d^2) (0 where
    // that is negative), divided by its squared norm in case it is not quite unit; entries
    // under 2^-22 are rounding and set to 0, then each row made unit, as VTK does.
    const double b = h.quatern[0], c = h.quatern[1], d = h.quatern[2];
    const double a2 = 1.0 - b * b - c * c - d * d;
    const double a = a2 > 0.0 ? std::sqrt(a2) : 0.0;
    const double n = 1.0 / (a * a + b * b + c * c + d * d);
    double r[3][3] = {{(a * a + b * b - c * c - d * d) * n, 2 * (b * c - a * d) * n, 2 * (b * d + a * c) * n},
                      {2 * (b * c + a * d) * n, (a * a + c * c - b * b - d * d) * n, 2 * (c * d - a * b) * n},
                      {2 * (b * d - a * c) * n, 2 * (c * d + a * b) * n, (a * a + d * d - b * b - c * c) * n}};
    for (auto& row : r) {
      for (double& x : row)
        if (std::abs(x) < 0x1p-22) x = 0.0;
      const double len = std::sqrt(row[0] * row[0] + row[1] * row[1] + row[2] * row[2]);
      if (len != 0.0)
        for (double& x : row) x /= len;
    }
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) q[i][j] = r[i][j];
      q[i][3] = h.qoffset[i];
    }
    if (h.pixdim[0] < 0) return std::nullopt;  // qfac -1: VTK reverses the slices
  }
  if (h.sform_code > 0) {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) s[i][j] = h.srow[i][j] / spacing[j];
      s[i][3] = h.srow[i][3];
    }
    const double det = s[0][0] * (s[1][1] * s[2][2] - s[1][2] * s[2][1]) -
                       s[0][1] * (s[1][0] * s[2][2] - s[1][2] * s[2][0]) +
                       s[0][2] * (s[1][0] * s[2][1] - s[1][1] * s[2][0]);
    if (det < 0 && h.qform_code == 0) return std::nullopt;  // VTK reverses the slices
  }
  nifti1_placement p;
  p.spacing = spacing;
  p.direction = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const double(*m)[4] = h.sform_code > 0 ? s : h.qform_code > 0 ? q : nullptr;
  if (m) {
    apply_nifti_matrix(m, p.origin, p.spacing, p.direction);
    p.notes.push_back(std::string("placed by the NIfTI ") + (h.sform_code > 0 ? "sform" : "qform") +
                      " (code " + std::to_string(h.sform_code > 0 ? h.sform_code : h.qform_code) + ")");
  } else {
    p.notes.push_back("no NIfTI qform or sform: origin 0, axis-aligned");
  }
  nifti_notes(h.pixdim, h.ndim, p.spacing, h.scl_slope, h.scl_inter, p.notes);
  return p;
}

void apply_nifti_matrix(const double (*m)[4], std::array<double, 3>& origin,
                        std::array<double, 3>& spacing, std::array<double, 9>& direction) {
  std::array<double, 3> o{};
  for (int r = 0; r < 3; ++r)
    o[r] = m[r][0] * origin[0] + m[r][1] * origin[1] + m[r][2] * origin[2] + m[r][3];
  // Sample with structured index idx is at data coordinate origin + spacing * idx, and so at
  // (M origin + t) + M spacing idx in the world: extent_begin stays as it is.
  std::array<double, 9> dir{};
  std::array<double, 3> sp{};
  for (int a = 0; a < 3; ++a) {
    const double c[3] = {m[0][a] * spacing[a], m[1][a] * spacing[a], m[2][a] * spacing[a]};
    const double len = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    sp[a] = len;
    for (int r = 0; r < 3; ++r) dir[3 * r + a] = len > 0 ? c[r] / len : 0.0;
  }
  origin = o;
  spacing = sp;
  direction = dir;
}

void nifti_notes(const std::array<double, 8>& pixdim, int ndim, const std::array<double, 3>& spacing,
                 double slope, double intercept, std::vector<std::string>& notes) {
  // A zero pixdim is taken as 1, a negative or non-finite one passed on (VTK does so without a
  // word): say so, with the spacing the placement gave that axis in the end. Only the axes the
  // file has (a 2D image's pixdim[3] means nothing).
  for (int a = 0; a < 3 && a < ndim; ++a) {
    const double p = pixdim[a + 1];
    if (std::isfinite(p) && p > 0.0) continue;
    std::ostringstream s;
    s << "the NIfTI pixdim[" << a + 1 << "] is " << p << ", not a voxel size: spacing "
      << spacing[a] << " used along axis " << a;
    notes.push_back(s.str());
  }
  if (slope != 1.0 || intercept != 0.0) {
    std::ostringstream s;
    s << "the NIfTI intensity scaling (slope " << slope << ", intercept " << intercept
      << ") is not applied: iso values are in stored units";
    notes.push_back(s.str());
  }
}

}  // namespace fleet::io::detail
