#include "io/nifti4d_header.h"

#include <cstring>
#include <utility>

#include "fleet/volume.h"

namespace fleet::io {

std::string nifti4d_header(const volume_view& layout, std::int64_t steps, double dt) {
  if (layout.components != 1) throw error("fleet: a 4D NIfTI holds one component a sample");
  for (int ax = 0; ax < 3; ++ax)
    if (!(layout.spacing[ax] > 0)) throw error("fleet: a 4D NIfTI needs positive spacing");
  unsigned char h[352] = {};
  auto put16 = [&](int at, std::int16_t v) { std::memcpy(h + at, &v, 2); };
  auto put32 = [&](int at, std::int32_t v) { std::memcpy(h + at, &v, 4); };
  auto putf = [&](int at, float v) { std::memcpy(h + at, &v, 4); };
  put32(0, 348);
  const std::int64_t d[8] = {4, layout.dims[0], layout.dims[1], layout.dims[2], steps, 1, 1, 1};
  for (int n = 0; n < 8; ++n) {
    if (d[n] > 32767 || d[n] < 1)
      throw error("fleet: a 4D NIfTI holds 1 to 32767 samples or steps per axis");
    put16(40 + 2 * n, static_cast<std::int16_t>(d[n]));
  }
  static const std::pair<scalar_type, int> kCodes[] = {
      {scalar_type::uint8, 2},     {scalar_type::int16, 4},    {scalar_type::int32, 8},
      {scalar_type::float32, 16},  {scalar_type::float64, 64}, {scalar_type::int8, 256},
      {scalar_type::uint16, 512},  {scalar_type::uint32, 768}, {scalar_type::int64, 1024},
      {scalar_type::uint64, 1280}};
  for (const auto& [t, code] : kCodes)
    if (t == layout.type) put16(70, static_cast<std::int16_t>(code));
  put16(72, static_cast<std::int16_t>(8 * scalar_type_size(layout.type)));
  putf(76, 1.0f);  // qfac
  for (int ax = 0; ax < 3; ++ax) putf(80 + 4 * ax, static_cast<float>(layout.spacing[ax]));
  putf(92, static_cast<float>(dt));
  putf(108, 352.0f);  // vox_offset
  h[123] = 2 | 8;     // mm and seconds
  put16(252, 1);      // qform_code: scanner; no rotation, the origin in qoffset
  for (int ax = 0; ax < 3; ++ax) putf(268 + 4 * ax, static_cast<float>(layout.origin[ax]));
  std::memcpy(h + 344, "n+1\0", 4);
  return std::string(reinterpret_cast<const char*>(h), sizeof h);
}

}  // namespace fleet::io
