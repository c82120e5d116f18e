// fleet gen --steps N: a time-varying field written as a series: a gyroid whose phase moves, a
// beating sphere, or a front that moves through a still volume (KIND front: only the rows near
// the front change from one step to the next). Written as a .pvd of .vti files, numbered files
// (a name with %d / %0Nd, any volume format), a 4D NIfTI (.nii, .nii.gz), or one raw file with a
// sidecar that names the steps. Every file goes to a temporary name first; a failure removes
// every file the run wrote.
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "fleet/data_gen.h"
#include "fleet/smp.h"
#include "io/nifti4d_header.h"
#include "io/volume_writer.h"
#include "options.h"
#include "series_commands.h"

namespace fleet::cli {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// The nominal range of a series field, mapped onto an integer type's stored range.
std::array<double, 2> series_range(const gen_series_args& a) {
  if (a.kind == "sphere") {
    double d2 = 0;
    for (int ax = 0; ax < 3; ++ax) {
      const double half = 0.5 * double(a.p.dims[ax] - 1) * std::abs(a.p.spacing[ax]);
      d2 += half * half;
    }
    return {0.0, std::sqrt(d2) / 0.75};
  }
  return {-1.5, 1.5};
}

template <class T>
void store(void* out, std::size_t n, const double* v, const std::array<double, 2>& range,
           scalar_type type) {
  T* o = static_cast<T*>(out) + 0;
  if constexpr (std::is_floating_point_v<T>) {
    for (std::size_t i = 0; i < n; ++i) o[i] = static_cast<T>(v[i]);
  } else {
    const auto sr = data_gen::stored_range(type);
    const double scale = (sr[1] - sr[0]) / (range[1] - range[0]);
    for (std::size_t i = 0; i < n; ++i) {
      const double x = std::clamp(std::round(sr[0] + (v[i] - range[0]) * scale), sr[0], sr[1]);
      o[i] = static_cast<T>(x);
    }
  }
}

}  // namespace

/// Step @p t of the series field, contiguous x fastest, of a.p.type.
data_gen::volume make_series_step(const gen_series_args& a, std::int64_t t) {
  const auto& p = a.p;
  data_gen::volume vol(p.dims, p.type, p.spacing, p.origin);
  const double phase = 2.0 * kPi * double(t) / double(std::max<std::int64_t>(a.steps, 1));
  const auto range = series_range(a);
  auto u = [&](int ax, std::int64_t i) { return p.dims[ax] > 1 ? double(i) / double(p.dims[ax] - 1) : 0.5; };
  const double w = std::max(a.change, 1e-6) / 2.0;
  const double front = (double(t) + 0.5) / double(std::max<std::int64_t>(a.steps, 1));
  const std::size_t tsize = scalar_type_size(p.type);
  smp::parallel_for(0, p.dims[2], 1, [&](std::int64_t kb, std::int64_t ke) {
    std::vector<double> row(static_cast<std::size_t>(p.dims[0]));
    for (std::int64_t k = kb; k < ke; ++k)
      for (std::int64_t j = 0; j < p.dims[1]; ++j) {
        for (std::int64_t i = 0; i < p.dims[0]; ++i) {
          double v;
          if (a.kind == "sphere") {
            double d2 = 0;
            const std::int64_t idx[3] = {i, j, k};
            for (int ax = 0; ax < 3; ++ax) {
              const double c = (double(idx[ax]) - 0.5 * double(p.dims[ax] - 1)) * p.spacing[ax];
              d2 += c * c;
            }
            v = std::sqrt(d2) / (1.0 + 0.25 * std::sin(phase));
          } else {
            const double x = 2 * kPi * p.periods * u(0, i), y = 2 * kPi * p.periods * u(1, j),
                         z = 2 * kPi * p.periods * u(2, k);
            if (a.kind == "gyroid") {
              v = std::sin(x + phase) * std::cos(y) + std::sin(y) * std::cos(z) +
                  std::sin(z) * std::cos(x + phase);
            } else {  // front: a still gyroid, half as strong, plus a ramp that moves along z
              const double g = std::sin(x) * std::cos(y) + std::sin(y) * std::cos(z) +
                               std::sin(z) * std::cos(x);
              v = g / 3.0 + std::clamp((u(2, k) - front) / w, -1.0, 1.0);
            }
          }
          row[static_cast<std::size_t>(i)] = v;
        }
        void* out = static_cast<std::byte*>(vol.data()) +
                    std::size_t(vol.index(0, j, k)) * tsize;
        switch (p.type) {
          case scalar_type::int8: store<std::int8_t>(out, row.size(), row.data(), range, p.type); break;
          case scalar_type::uint8: store<std::uint8_t>(out, row.size(), row.data(), range, p.type); break;
          case scalar_type::int16: store<std::int16_t>(out, row.size(), row.data(), range, p.type); break;
          case scalar_type::uint16: store<std::uint16_t>(out, row.size(), row.data(), range, p.type); break;
          case scalar_type::int32: store<std::int32_t>(out, row.size(), row.data(), range, p.type); break;
          case scalar_type::uint32: store<std::uint32_t>(out, row.size(), row.data(), range, p.type); break;
          case scalar_type::int64: store<std::int64_t>(out, row.size(), row.data(), range, p.type); break;
          case scalar_type::uint64: store<std::uint64_t>(out, row.size(), row.data(), range, p.type); break;
          case scalar_type::float32: store<float>(out, row.size(), row.data(), range, p.type); break;
          case scalar_type::float64: store<double>(out, row.size(), row.data(), range, p.type); break;
        }
      }
  });
  return vol;
}

namespace {

/// The one %d / %0Nd conversion of @p name filled with @p n ("%%" is a '%'); nothing without one.
std::optional<std::string> numbered_name(const std::string& name, std::int64_t n) {
  std::string out;
  bool found = false;
  for (std::size_t p = 0; p < name.size(); ++p) {
    if (name[p] != '%') {
      out += name[p];
      continue;
    }
    if (p + 1 < name.size() && name[p + 1] == '%') {
      out += '%';
      ++p;
      continue;
    }
    std::size_t q = p + 1;
    const bool zero = q < name.size() && name[q] == '0';
    std::size_t width = 0;
    while (q < name.size() && std::isdigit(static_cast<unsigned char>(name[q])) && width < 100)
      width = width * 10 + std::size_t(name[q++] - '0');
    if (q >= name.size() || name[q] != 'd' || found || width > 32)
      throw usage_error("-o: a numbered name holds one %d, %Nd or %0Nd conversion ('" + name + "')");
    std::string d = std::to_string(n);
    if (d.size() < width) d.insert(0, width - d.size(), zero ? '0' : ' ');
    out += d;
    found = true;
    p = q;
  }
  if (!found) return std::nullopt;
  return out;
}

/// The NIfTI-1 header of the 4D series @p a describes (io::nifti4d_header).
std::string nifti4d_header(const gen_series_args& a) {
  for (int n = 0; n < 3; ++n)
    if (a.p.dims[n] > 32767) throw usage_error("a 4D NIfTI holds at most 32767 samples or steps per axis");
  if (a.steps > 32767) throw usage_error("a 4D NIfTI holds at most 32767 samples or steps per axis");
  volume_view layout;
  layout.dims = a.p.dims;
  layout.type = a.p.type;
  layout.spacing = a.p.spacing;
  layout.origin = a.p.origin;
  return io::nifti4d_header(layout, a.steps, a.dt);
}

std::string temp_name(const std::string& path) { return path + ".tmp" + std::to_string(::getpid()); }

}  // namespace

int run_gen_series(const gen_series_args& a) {
  const std::string& out = a.output;
  for (int ax = 0; ax < 3; ++ax)
    if (a.p.dims[ax] < 2) throw usage_error("a series needs at least 2 samples per axis");
  {
    const fs::path p(out);
    const auto dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw error("output folder '" + dir.string() + "' does not exist");
  }
  std::vector<std::string> written;  // removed if anything fails
  std::vector<double> times;
  for (std::int64_t t = 0; t < a.steps; ++t) times.push_back(double(t) * a.dt);
  std::string what;
  try {
    if (ends_with(out, ".pvd")) {
      const std::string stem = out.substr(0, out.size() - 4);
      std::string pvd = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
                        "byte_order=\"LittleEndian\">\n  <Collection>\n";
      for (std::int64_t t = 0; t < a.steps; ++t) {
        char name[32];
        std::snprintf(name, sizeof name, "_%04lld.vti", static_cast<long long>(t));
        const std::string file = stem + name;
        const data_gen::volume v = make_series_step(a, t);
        io::write_volume(file, v.view(), io::volume_format::vti);
        written.push_back(file);
        char ts[64];
        std::snprintf(ts, sizeof ts, "%.17g", times[std::size_t(t)]);
        pvd += "    <DataSet timestep=\"" + std::string(ts) + "\" part=\"0\" file=\"" +
               fs::path(file).filename().string() + "\"/>\n";
      }
      pvd += "  </Collection>\n</VTKFile>\n";
      const std::string tmp = temp_name(out);
      std::ofstream(tmp, std::ios::binary) << pvd;
      fs::rename(tmp, out);
      written.push_back(out);
      what = ".pvd of " + std::to_string(a.steps) + " .vti files";
    } else if (numbered_name(out, 0)) {
      for (std::int64_t t = 0; t < a.steps; ++t) {
        const std::string file = *numbered_name(out, t);
        const data_gen::volume v = make_series_step(a, t);
        io::write_volume(file, v.view(), a.format);
        written.push_back(file);
      }
      what = std::to_string(a.steps) + " numbered files";
    } else if (ends_with(out, ".nii") || ends_with(out, ".nii.gz")) {
      for (int ax = 0; ax < 3; ++ax)
        if (!(a.p.spacing[ax] > 0)) throw usage_error("a 4D NIfTI needs positive spacing");
      const std::string tmp = temp_name(out);
      const bool gz = ends_with(out, ".gz");
      gzFile g = gz ? gzopen(tmp.c_str(), "wb6") : nullptr;
      std::ofstream f;
      if (!gz) f.open(tmp, std::ios::binary);
      if ((gz && !g) || (!gz && !f)) throw error("cannot write '" + out + "'");
      written.push_back(tmp);
      bool ok = true;
      auto put = [&](const void* data, std::size_t n) {
        if (gz) {
          for (std::size_t at = 0; ok && at < n;) {
            const unsigned c = unsigned(std::min<std::size_t>(n - at, 1u << 30));
            ok = gzwrite(g, static_cast<const char*>(data) + at, c) == int(c);
            at += c;
          }
        } else {
          f.write(static_cast<const char*>(data), std::streamsize(n));
          ok = ok && bool(f);
        }
      };
      const std::string h = nifti4d_header(a);
      put(h.data(), h.size());
      for (std::int64_t t = 0; ok && t < a.steps; ++t) {
        const data_gen::volume v = make_series_step(a, t);
        put(v.data(), v.size_bytes());
      }
      if (gz) ok = gzclose(g) == Z_OK && ok;
      else f.close(), ok = ok && bool(f);
      if (!ok) throw error("cannot write '" + out + "'");
      fs::rename(tmp, out);
      written.back() = out;
      what = "4D NIfTI";
    } else if (ends_with(out, ".raw")) {
      const std::string tmp = temp_name(out);
      std::ofstream f(tmp, std::ios::binary);
      written.push_back(tmp);
      for (std::int64_t t = 0; f && t < a.steps; ++t) {
        const data_gen::volume v = make_series_step(a, t);
        f.write(static_cast<const char*>(v.data()), std::streamsize(v.size_bytes()));
      }
      f.close();
      if (!f) throw error("cannot write '" + out + "'");
      auto three = [](const auto& v) {
        char b[200];
        std::snprintf(b, sizeof b, "[%.17g, %.17g, %.17g]", double(v[0]), double(v[1]), double(v[2]));
        return std::string(b);
      };
      std::string json = "{\n  \"dims\": " + three(a.p.dims) + ",\n  \"type\": \"" +
                         scalar_type_name(a.p.type) + "\",\n  \"byte_order\": \"little\",\n" +
                         "  \"spacing\": " + three(a.p.spacing) + ",\n  \"origin\": " +
                         three(a.p.origin) + ",\n  \"steps\": " + std::to_string(a.steps) +
                         ",\n  \"times\": [";
      for (std::size_t n = 0; n < times.size(); ++n) {
        char b[40];
        std::snprintf(b, sizeof b, "%s%.17g", n ? ", " : "", times[n]);
        json += b;
      }
      json += "]\n}\n";
      const std::string jtmp = temp_name(out + ".json");
      std::ofstream(jtmp) << json;
      written.push_back(jtmp);
      fs::rename(tmp, out);
      written[written.size() - 2] = out;
      fs::rename(jtmp, out + ".json");
      written.back() = out + ".json";
      what = "raw series (+ .json)";
    } else {
      throw usage_error("a series of " + std::to_string(a.steps) +
                        " steps is written as OUT.pvd, a numbered name (ct_%03d.nii.gz), a 4D "
                        ".nii/.nii.gz or a .raw");
    }
  } catch (...) {
    for (const auto& w : written) {
      std::error_code ec;
      fs::remove(w, ec);
    }
    throw;
  }
  std::printf("fleet gen: %s series, %lld steps of %lldx%lldx%lld %s, wrote %s (%s)\n",
              a.kind.c_str(), static_cast<long long>(a.steps), static_cast<long long>(a.p.dims[0]),
              static_cast<long long>(a.p.dims[1]), static_cast<long long>(a.p.dims[2]),
              scalar_type_name(a.p.type), out.c_str(), what.c_str());
  return 0;
}

}  // namespace fleet::cli
