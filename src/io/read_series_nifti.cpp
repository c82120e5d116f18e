// A 4D NIfTI-1 (.nii, .nii.gz) whose dim[4] > 1: one step per time point, read one at a time by
// Fleet itself from the header it checks here (VTK's reader would read every time point as a
// component of one image, the whole series in memory). The first step's placement is the one
// read_volume() gives the file (VTK's reader, with the qform/sform applied).
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <mutex>

#include "core/memory_limit.h"
#include "fleet/mesh.h"
#include "io/nifti_header.h"
#include "io/path_suffix.h"
#include "io/raw_samples.h"
#include "io/reader_common.h"
#include "io/series_internal.h"

namespace fleet::io::detail {
namespace {

namespace fs = std::filesystem;

/// What the header says, checked.
struct nifti_time_header {
  std::array<std::int64_t, 3> dims{};
  std::int64_t steps = 0;
  scalar_type type = scalar_type::uint8;
  std::uint64_t vox_offset = 0;
  bool swap = false;
  double dt = 0, toffset = 0;
  int time_units = 0;  // xyzt_units & 0x38
};

/// The open stream of a .nii.gz and where it stands, so that reading the steps in order inflates
/// the file once (a step behind makes zlib start again).
struct nifti_state {
  nifti_time_header h;
  bool gz = false;
  std::mutex mutex;
  gzFile g = nullptr;
  ~nifti_state() {
    if (g) gzclose(g);
  }
};

/// The header of @p path, or the reason it is not a 4D NIfTI-1 Fleet reads (empty when it is).
std::string parse_header(const std::string& path, nifti_time_header& out) {
  const auto h = read_nifti1_header(path);
  if (!h) return "not a NIfTI-1 file (shorter than its header, or sizeof_hdr is not 348)";
  if (!h->magic_n1) return "not a single-file NIfTI-1 (no \"n+1\" magic)";
  out.swap = h->swap;
  const int nd = h->ndim;
  if (nd < 4 || nd > 7) return "dim[0] is " + std::to_string(nd) + ": no time axis";
  for (int d = 1; d <= nd; ++d)
    if (h->dim[d] < 1) return "dimension " + std::to_string(d) + " is " + std::to_string(h->dim[d]);
  for (int d = 5; d <= nd; ++d)
    if (h->dim[d] != 1)
      return "dimension " + std::to_string(d) + " is " + std::to_string(h->dim[d]) +
             " (Fleet reads a time axis of scalars: dims 5 to 7 must be 1)";
  for (int a = 0; a < 3; ++a) out.dims[a] = h->dim[a + 1];
  out.steps = h->dim[4];
  const auto type = h->plain_type();
  if (!type)
    return "datatype " + std::to_string(h->datatype) + " with " + std::to_string(h->bitpix) +
           " bits per voxel (Fleet reads the integer and real scalar types of a 4D NIfTI)";
  out.type = *type;
  if (h->pixdim[0] < 0)
    return "qfac (pixdim[0]) is -1: the slices are stored flipped, which Fleet does not read "
           "in a 4D NIfTI";
  const double vox = h->vox_offset;
  if (!std::isfinite(vox) || vox < 352.0 || vox > 0x1p62) return "vox_offset " + std::to_string(float(vox));
  out.vox_offset = static_cast<std::uint64_t>(vox);
  const double dt = h->pixdim[4], toff = h->toffset;
  out.dt = std::isfinite(dt) && dt > 0 ? dt : 1.0;
  out.toffset = std::isfinite(toff) ? toff : 0.0;
  out.time_units = h->xyzt_units & 0x38;
  return "";
}

}  // namespace

bool nifti_has_time(const std::string& path) {
  const auto h = read_nifti1_header(path);
  return h && h->ndim >= 4 && h->ndim <= 7 && h->dim[4] > 1;
}

void open_series_nifti4d(series& s) {
  std::error_code ec;
  if (!fs::is_regular_file(s.path, ec)) series_fail(s.path, "no such file");
  auto st = std::make_shared<nifti_state>();
  if (const std::string why = parse_header(s.path, st->h); !why.empty()) series_fail(s.path, why);
  st->gz = ends_with_ci(s.path, ".gz");
  const nifti_time_header& h = st->h;
  const std::uint64_t step_bytes = fleet::detail::saturating_mul(
      fleet::detail::saturating_mul(std::uint64_t(h.dims[0]) * std::uint64_t(h.dims[1]),
                                    std::uint64_t(h.dims[2])),
      scalar_type_size(h.type));
  if (!st->gz) {
    const std::uint64_t size = fs::file_size(s.path, ec);
    const std::uint64_t need = fleet::detail::saturating_mul(step_bytes, std::uint64_t(h.steps));
    if (!ec && (size < h.vox_offset || size - h.vox_offset < need)) {
      const std::uint64_t whole = size < h.vox_offset ? 0 : (size - h.vox_offset) / step_bytes;
      series_fail(s.path, "truncated: " + std::to_string(h.steps) + " steps need " +
                              std::to_string(h.vox_offset + need) + " bytes, the file has " +
                              std::to_string(size) + " (step " + std::to_string(whole) +
                              " is the first cut short)");
    }
  }
  check_claimed_bytes(s.path, "", step_bytes, "one step", s.options.memory_limit);
  first_step_layout(s, s.path);
  if (s.layout.type != h.type || s.layout.components != 1 || s.layout.dims != h.dims)
    series_fail(s.path, "the header and VTK's reading of the first step disagree");
  s.files.assign(static_cast<std::size_t>(h.steps), s.path);
  for (std::int64_t t = 0; t < h.steps; ++t) s.times.push_back(h.toffset + double(t) * h.dt);
  s.times_from_file = true;
  const char* unit = h.time_units == 8 ? "s" : h.time_units == 16 ? "ms" : h.time_units == 24 ? "us" : "";
  s.notes.push_back("time values from the NIfTI toffset and pixdim[4]" +
                    std::string(*unit ? std::string(" (in ") + unit + ")" : " (no time unit)"));
  s.state = st;
}

namespace {

/// Step @p step's samples into @p out (s.step_bytes() of them), in this machine's byte order.
void nifti4d_step_to(const series& s, std::int64_t step, std::byte* out) {
  auto* st = static_cast<nifti_state*>(const_cast<void*>(s.state.get()));
  const std::uint64_t bytes = s.step_bytes();
  const std::uint64_t offset = st->h.vox_offset + std::uint64_t(step) * bytes;
  const std::string who = "step " + std::to_string(step);
  if (!st->gz) {
    const raw_source src{s.layout, offset, st->h.swap};
    try {
      read_samples_into(s.path, src, out, std::size_t(bytes));
    } catch (const error& e) {
      series_fail(s.path, who + ": " + e.what());
    }
    return;
  }
  {
    std::lock_guard lock(st->mutex);
    if (!st->g) st->g = gzopen(s.path.c_str(), "rb");
    if (!st->g) series_fail(s.path, who + ": cannot open the file");
    gzbuffer(st->g, 1 << 20);
    if (gzseek(st->g, z_off_t(offset), SEEK_SET) != z_off_t(offset))
      series_fail(s.path, who + ": truncated (the stream ends before it)");
    const std::int64_t got = gzip_read(st->g, out, bytes);
    if (got < 0 || std::uint64_t(got) < bytes) {
      gzclose(st->g);
      st->g = nullptr;
      series_fail(s.path, who + ": truncated (the stream ends " +
                              std::to_string(bytes - std::uint64_t(std::max<std::int64_t>(got, 0))) +
                              " bytes before the step does)");
    }
  }
  if (st->h.swap) swap_bytes(out, std::size_t(bytes), scalar_type_size(s.layout.type));
}

}  // namespace

volume read_step_nifti4d(const series& s, std::int64_t step) {
  auto data = std::make_shared<fleet::buffer<std::byte>>();
  data->resize(std::size_t(s.step_bytes()));
  nifti4d_step_to(s, step, data->data());
  volume out;
  out.view = s.layout;
  out.view.data = data->data();
  out.format = input_format::nifti;
  out.owner = data;
  out.size_bytes = data->size();
  return out;
}

void read_step_nifti4d_into(const series& s, std::int64_t step, void* out) {
  nifti4d_step_to(s, step, static_cast<std::byte*>(out));
}

}  // namespace fleet::io::detail
