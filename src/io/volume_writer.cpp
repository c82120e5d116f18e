#include "io/volume_writer.h"

#include <unistd.h>

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkMetaImageWriter.h>
#include <vtkNIFTIImageWriter.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLImageDataWriter.h>

#include <openvdb/openvdb.h>
#include <openvdb/tools/Dense.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "core/scalar_dispatch.h"
#include "vtk/vtk_types.h"

namespace fleet::io {
namespace {

struct known_suffix {
  const char* suffix;
  volume_format format;
};
constexpr known_suffix kSuffixes[] = {
    {".nii.gz", volume_format::nifti}, {".vti", volume_format::vti},
    {".nii", volume_format::nifti},    {".mha", volume_format::metaimage},
    {".raw", volume_format::raw},      {".vdb", volume_format::vdb},
};

bool ends_with(const std::string& s, const char* suffix) {
  const std::size_t n = std::strlen(suffix);
  return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

/// The suffix to keep on the temporary name (VTK's NIfTI writer compresses by extension).
std::string suffix_of(const std::string& path) {
  for (const auto& k : kSuffixes)
    if (ends_with(path, k.suffix)) return k.suffix;
  return "";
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
        std::memcpy(out.data() + o, base + (i * inc[0] + j * inc[1] + k * inc[2]) * std::int64_t(size),
                    size);
  return out;
}

void write_raw(const std::string& path, const std::vector<std::byte>& data) {
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(data.size()));
  if (!f) throw error("fleet: writing '" + path + "' failed");
}

std::string sidecar_json(const volume_view& v) {
  auto arr = [](const auto& a) {
    std::string s = "[";
    for (std::size_t n = 0; n < a.size(); ++n) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.17g", double(a[n]));
      s += (n ? ", " : "") + std::string(buf);
    }
    return s + "]";
  };
  return std::string("{\n  \"dims\": ") + arr(v.dims) + ",\n  \"type\": \"" +
         scalar_type_name(v.type) + "\",\n  \"byte_order\": \"little\",\n  \"spacing\": " +
         arr(v.spacing) + ",\n  \"origin\": " + arr(v.origin) + ",\n  \"extent_begin\": " +
         arr(v.extent_begin) + "\n}\n";
}

void write_vdb(const std::string& path, const volume_view& v, const std::vector<std::byte>& data) {
  openvdb::initialize();
  auto grid = openvdb::FloatGrid::create(0.0f);
  grid->setName("density");
  grid->setGridClass(openvdb::GRID_FOG_VOLUME);
  openvdb::math::Mat4d m = openvdb::math::Mat4d::identity();
  for (int a = 0; a < 3; ++a) {
    m(a, a) = v.spacing[a];
    m(3, a) = v.origin[a] + v.spacing[a] * double(v.extent_begin[a]);
  }
  grid->setTransform(openvdb::math::Transform::createLinearTransform(m));
  // Samples as float, x fastest, then OpenVDB's own parallel dense-to-sparse copy.
  std::vector<float> f(static_cast<std::size_t>(v.sample_count()));
  detail::visit_scalar_type(v.type, [&](auto tag) {
    using T = typename decltype(tag)::type;
    const T* s = reinterpret_cast<const T*>(data.data());
    for (std::size_t n = 0; n < f.size(); ++n) f[n] = static_cast<float>(s[n]);
  });
  const openvdb::CoordBBox box(
      openvdb::Coord(0, 0, 0),
      openvdb::Coord(int(v.dims[0] - 1), int(v.dims[1] - 1), int(v.dims[2] - 1)));
  openvdb::tools::Dense<float, openvdb::tools::LayoutXYZ> dense(box, f.data());
  openvdb::tools::copyFromDense(dense, *grid, 0.0f);  // exact zeros stay inactive background
  openvdb::io::File file(path);
  file.write({grid});
  file.close();
}

}  // namespace

const char* volume_format_name(volume_format f) noexcept {
  switch (f) {
    case volume_format::vti: return "vti";
    case volume_format::nifti: return "nifti";
    case volume_format::metaimage: return "metaimage";
    case volume_format::raw: return "raw";
    case volume_format::vdb: return "vdb";
  }
  return "unknown";
}

volume_format volume_format_for_path(const std::string& path) {
  for (const auto& k : kSuffixes)
    if (ends_with(path, k.suffix)) return k.format;
  throw error("fleet: cannot tell the volume format of '" + path +
              "'; use .vti, .nii, .nii.gz, .mha, .raw or .vdb (or --format)");
}

volume_format parse_volume_format(std::string_view name) {
  for (volume_format f : {volume_format::vti, volume_format::nifti, volume_format::metaimage,
                          volume_format::raw, volume_format::vdb})
    if (name == volume_format_name(f)) return f;
  throw error("fleet: unknown volume format '" + std::string(name) +
              "'; known: vti, nifti, metaimage, raw, vdb");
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
  const std::string suffix = suffix_of(path);
  const std::string stem = path.substr(0, path.size() - suffix.size());
  const std::string tmp = stem + ".tmp-" + std::to_string(::getpid()) + suffix;
  const std::vector<std::byte> data = contiguous_copy(v);
  try {
    if (f == volume_format::raw) {
      write_raw(tmp, data);
      std::ofstream j(tmp + ".json");
      j << sidecar_json(v);
      if (!j) throw error("fleet: writing '" + path + ".json' failed");
    } else if (f == volume_format::vdb) {
      write_vdb(tmp, v, data);
    } else {
      vtkNew<vtkImageData> img;
      img->SetExtent(int(v.extent_begin[0]), int(v.extent_begin[0] + v.dims[0] - 1),
                     int(v.extent_begin[1]), int(v.extent_begin[1] + v.dims[1] - 1),
                     int(v.extent_begin[2]), int(v.extent_begin[2] + v.dims[2] - 1));
      img->SetSpacing(v.spacing.data());
      img->SetOrigin(v.origin.data());
      vtkSmartPointer<vtkDataArray> a;
      a.TakeReference(vtkDataArray::CreateDataArray(vtk_adapter::to_vtk_type(v.type)));
      a->SetName("scalars");
      a->SetVoidArray(const_cast<std::byte*>(data.data()), v.sample_count(), 1);  // no copy
      img->GetPointData()->SetScalars(a);
      int ok = 0;
      if (f == volume_format::vti) {
        vtkNew<vtkXMLImageDataWriter> w;
        w->SetFileName(tmp.c_str());
        w->SetInputData(img);
        w->SetDataModeToAppended();
        ok = w->Write();
      } else if (f == volume_format::metaimage) {
        vtkNew<vtkMetaImageWriter> w;
        w->SetFileName(tmp.c_str());
        w->SetInputData(img);
        w->Write();
        ok = std::filesystem::exists(tmp) ? 1 : 0;
      } else {
        vtkNew<vtkNIFTIImageWriter> w;
        w->SetFileName(tmp.c_str());
        w->SetInputData(img);
        w->Write();
        ok = std::filesystem::exists(tmp) ? 1 : 0;
      }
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
