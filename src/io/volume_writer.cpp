#include "io/volume_writer.h"

#include <unistd.h>

#include <array>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <utility>
#include <vector>

#include "io/format_table.h"
#include "io/raw_sidecar.h"
#include "io/vdb_module.h"
#include "io/vtk_module.h"

namespace fleet::io {
namespace {

/// Each format: its name and the file name suffixes that ask for it (case matters).
struct format_entry {
  volume_format format;
  const char* name;
  std::array<const char*, 2> suffixes;
};
constexpr format_entry kFormats[] = {
    {volume_format::vti, "vti", {".vti", nullptr}},
    {volume_format::nifti, "nifti", {".nii.gz", ".nii"}},
    {volume_format::metaimage, "metaimage", {".mha", nullptr}},
    {volume_format::raw, "raw", {".raw", nullptr}},
    {volume_format::vdb, "vdb", {".vdb", nullptr}},
};

/// The entry whose suffix @p path ends with, and that suffix; null when none does.
std::pair<const format_entry*, std::string> entry_for_path(const std::string& path) {
  for (const auto& f : kFormats)
    for (const char* suffix : f.suffixes)
      if (suffix && path.ends_with(suffix)) return {&f, suffix};
  return {nullptr, ""};
}

/// Component v.component of every sample, contiguous, x fastest.
std::vector<std::byte> contiguous_copy(const volume_view& v) {
  const std::size_t size = scalar_type_size(v.type);
  const auto inc = v.effective_increments();
  std::vector<std::byte> out(static_cast<std::size_t>(v.sample_count()) * size);
  const auto* base = static_cast<const std::byte*>(v.data) + std::size_t(v.component) * size;
  std::size_t o = 0;
  for (std::int64_t k = 0; k < v.dims[2]; ++k)
    for (std::int64_t j = 0; j < v.dims[1]; ++j)
      for (std::int64_t i = 0; i < v.dims[0]; ++i, o += size)
        std::memcpy(out.data() + o,
                    base + (i * inc[0] + j * inc[1] + k * inc[2]) * std::int64_t(size), size);
  return out;
}

void write_raw(const std::string& path, const std::vector<std::byte>& data) {
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(data.size()));
  if (!f) throw error("fleet: writing '" + path + "' failed");
}

}  // namespace

const char* volume_format_name(volume_format f) noexcept { return detail::name_in(kFormats, f); }

volume_format volume_format_for_path(const std::string& path) {
  if (const auto [e, suffix] = entry_for_path(path); e) return e->format;
  throw error("fleet: cannot tell the volume format of '" + path +
              "'; use .vti, .nii, .nii.gz, .mha, .raw or .vdb (or --format)");
}

volume_format parse_volume_format(std::string_view name) {
  return detail::parse_format<volume_format>(kFormats, name, "volume");
}

void write_volume(const std::string& path, const volume_view& v,
                  std::optional<volume_format> format) {
  v.validate();
  if (!v.axis_aligned())
    throw error("fleet: writing a volume with a rotated direction matrix is not supported");
  const volume_format f = format ? *format : volume_format_for_path(path);
  const std::filesystem::path p(path);
  const auto dir = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw error("fleet: output folder '" + dir.string() + "' does not exist");
  // The suffix stays on the temporary name: VTK's NIfTI writer compresses by it.
  const std::string suffix = entry_for_path(path).second;
  const std::string stem = path.substr(0, path.size() - suffix.size());
  const std::string tmp = stem + ".tmp-" + std::to_string(::getpid()) + suffix;
  const std::vector<std::byte> data = contiguous_copy(v);
  try {
    if (f == volume_format::raw) {
      write_raw(tmp, data);
      std::ofstream j(tmp + ".json");
      j << detail::raw_sidecar_text(v);
      if (!j) throw error("fleet: writing '" + path + ".json' failed");
    } else if (f == volume_format::vdb) {
      detail::vdb().write(tmp, v, data);
    } else {
      const bool ok = detail::vtk().write_image(tmp, v, data, f);
      if (!ok) throw error("fleet: VTK could not write '" + path + "'");
    }
    std::filesystem::rename(tmp, path);
    if (f == volume_format::raw) std::filesystem::rename(tmp + ".json", path + ".json");
  } catch (const std::exception& e) {
    std::filesystem::remove(tmp, ec);
    std::filesystem::remove(tmp + ".json", ec);
    if (dynamic_cast<const error*>(&e)) throw;
    throw error(std::string("fleet: writing '") + path + "' failed: " + e.what());
  }
}

}  // namespace fleet::io
