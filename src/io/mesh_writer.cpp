#include "io/mesh_writer.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <vector>

namespace fleet::io {
namespace {

/// The temporary name a file is written under before it is renamed onto @p path: in the same
/// folder (a rename across file systems would copy), unique to this process.
std::string temporary_name(const std::string& path) {
  return path + ".tmp-" + std::to_string(::getpid());
}

/// Throws unless the folder @p path goes into exists.
void check_folder(const std::string& path) {
  const std::filesystem::path p(path);
  const auto dir = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw error("fleet: output folder '" + dir.string() + "' does not exist");
}

/// A file written under a temporary name and renamed over the target on commit(); removed if
/// destroyed before. Writes go through a buffer of its own: stdio's is small for meshes.
class atomic_file {
public:
  explicit atomic_file(const std::string& path) : path_(path), tmp_(temporary_name(path)) {
    check_folder(path);
    f_ = std::fopen(tmp_.c_str(), "wb");
    if (!f_) throw error("fleet: cannot write '" + path + "': " + std::strerror(errno));
    buf_.reserve(kBuffer);
  }
  ~atomic_file() {
    if (f_) std::fclose(f_);
    if (!committed_) std::remove(tmp_.c_str());
  }
  atomic_file(const atomic_file&) = delete;
  atomic_file& operator=(const atomic_file&) = delete;

  void write(const void* data, std::size_t bytes) {
    if (buf_.size() + bytes > kBuffer) flush();
    if (bytes >= kBuffer) {
      raw_write(data, bytes);
      return;
    }
    const auto* b = static_cast<const char*>(data);
    buf_.insert(buf_.end(), b, b + bytes);
  }
  void write(std::string_view s) { write(s.data(), s.size()); }
  void commit() {
    flush();
    const int rc = std::fclose(f_);
    f_ = nullptr;
    if (rc != 0) throw error("fleet: writing '" + path_ + "' failed: " + std::strerror(errno));
    if (std::rename(tmp_.c_str(), path_.c_str()) != 0)
      throw error("fleet: cannot rename onto '" + path_ + "': " + std::strerror(errno));
    committed_ = true;
  }

private:
  static constexpr std::size_t kBuffer = std::size_t(1) << 20;
  void flush() {
    raw_write(buf_.data(), buf_.size());
    buf_.clear();
  }
  void raw_write(const void* data, std::size_t bytes) {
    if (bytes && std::fwrite(data, 1, bytes, f_) != bytes)
      throw error("fleet: writing '" + path_ + "' failed: " + std::strerror(errno));
  }
  std::string path_, tmp_;
  std::FILE* f_ = nullptr;
  std::vector<char> buf_;
  bool committed_ = false;
};

bool ends_with_ci(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() &&
         std::equal(suffix.begin(), suffix.end(), s.end() - std::ptrdiff_t(suffix.size()),
                    [](char suffix_char, char c) { return std::tolower(static_cast<unsigned char>(c)) == suffix_char; });
}

constexpr mesh_format kFormats[] = {mesh_format::vtp, mesh_format::ply, mesh_format::stl,
                                    mesh_format::obj, mesh_format::vtk, mesh_format::gltf};

/// Triangles (3) or line segments (2, from flying_edges_2d): the writers take both.
void check_cells(const triangle_mesh& m) {
  const int k = m.layout.vertices_per_cell;
  if (k != 3 && k != 2)
    throw error("fleet: the mesh writers take triangles or line segments, not cells of " +
                std::to_string(k) + " vertices");
}

void write_ply_file(const std::string& path, const triangle_mesh& m) {
  if (m.point_count() > std::numeric_limits<std::int32_t>::max())
    throw error("fleet: PLY stores 32-bit vertex indices; this mesh has too many points");
  atomic_file f(path);
  const bool normals = m.layout.normals;
  std::string header = "ply\nformat binary_little_endian 1.0\ncomment written by Fleet\n";
  header += "element vertex " + std::to_string(m.point_count()) + "\n";
  header += "property float x\nproperty float y\nproperty float z\n";
  if (normals) header += "property float nx\nproperty float ny\nproperty float nz\n";
  const bool lines = m.layout.vertices_per_cell == 2;
  if (lines)  // contour lines: PLY's standard edge element
    header += "element edge " + std::to_string(m.cell_count()) +
              "\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  else
    header += "element face " + std::to_string(m.cell_count()) +
              "\nproperty list uchar int vertex_indices\nend_header\n";
  f.write(header);
  for (std::int64_t i = 0; i < m.point_count(); ++i) {
    f.write(&m.points[3 * i], 3 * sizeof(float));
    if (normals) f.write(&m.normals[3 * i], 3 * sizeof(float));
  }
  if (lines) {
    for (std::int64_t t = 0; t < m.cell_count(); ++t) {
      const std::int32_t e[2] = {static_cast<std::int32_t>(m.cell_vertex(t, 0)),
                                 static_cast<std::int32_t>(m.cell_vertex(t, 1))};
      f.write(e, sizeof e);
    }
    f.commit();
    return;
  }
  unsigned char face[13];
  face[0] = 3;
  for (std::int64_t t = 0; t < m.cell_count(); ++t) {
    for (int c = 0; c < 3; ++c) {
      const std::int32_t id = static_cast<std::int32_t>(m.cell_vertex(t, c));
      std::memcpy(face + 1 + 4 * c, &id, 4);
    }
    f.write(face, sizeof face);
  }
  f.commit();
}

void write_stl(const std::string& path, const triangle_mesh& m) {
  if (m.layout.vertices_per_cell != 3)
    throw error("fleet: STL holds triangles only; write contour lines as .vtp, .vtk, .ply, .obj "
                "or .gltf");
  if (m.cell_count() > std::int64_t(std::numeric_limits<std::uint32_t>::max()))
    throw error("fleet: binary STL counts triangles in 32 bits; this mesh has too many");
  atomic_file f(path);
  // The 80-byte header must not begin with "solid", or readers take the file for ASCII STL.
  char header[80] = {};
  std::snprintf(header, sizeof header, "binary STL written by Fleet");
  f.write(header, sizeof header);
  const std::uint32_t n = static_cast<std::uint32_t>(m.cell_count());
  f.write(&n, 4);
  unsigned char rec[50] = {};
  for (std::int64_t t = 0; t < m.cell_count(); ++t) {
    const float* p[3];
    for (int c = 0; c < 3; ++c) p[c] = &m.points[3 * static_cast<std::size_t>(m.cell_vertex(t, c))];
    // The facet normal by the right-hand rule, as STL asks (zero for a degenerate triangle).
    const double u[3] = {double(p[1][0]) - p[0][0], double(p[1][1]) - p[0][1], double(p[1][2]) - p[0][2]};
    const double w[3] = {double(p[2][0]) - p[0][0], double(p[2][1]) - p[0][1], double(p[2][2]) - p[0][2]};
    double nrm[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    const double len = std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
    float nf[3];
    for (int c = 0; c < 3; ++c) nf[c] = len > 0 ? float(nrm[c] / len) : 0.0f;
    std::memcpy(rec, nf, 12);
    for (int c = 0; c < 3; ++c) std::memcpy(rec + 12 + 12 * c, p[c], 12);
    f.write(rec, sizeof rec);
  }
  f.commit();
}

/// Appends the shortest text that reads back as exactly @p v.
void append_float(std::string& s, float v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

void append_int(std::string& s, std::int64_t v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

void write_obj(const std::string& path, const triangle_mesh& m) {
  atomic_file f(path);
  f.write("# written by Fleet\n");
  const bool normals = m.layout.normals;
  std::string line;
  for (std::int64_t i = 0; i < m.point_count(); ++i) {
    line = "v ";
    for (int c = 0; c < 3; ++c) {
      append_float(line, m.points[3 * i + c]);
      line += c < 2 ? ' ' : '\n';
    }
    f.write(line);
  }
  if (normals)
    for (std::int64_t i = 0; i < m.point_count(); ++i) {
      line = "vn ";
      for (int c = 0; c < 3; ++c) {
        append_float(line, m.normals[3 * i + c]);
        line += c < 2 ? ' ' : '\n';
      }
      f.write(line);
    }
  if (m.layout.vertices_per_cell == 2) {  // contour lines: OBJ's line element
    for (std::int64_t t = 0; t < m.cell_count(); ++t) {
      line = "l ";
      append_int(line, m.cell_vertex(t, 0) + 1);
      line += ' ';
      append_int(line, m.cell_vertex(t, 1) + 1);
      line += '\n';
      f.write(line);
    }
    f.commit();
    return;
  }
  for (std::int64_t t = 0; t < m.cell_count(); ++t) {
    line = "f ";
    for (int c = 0; c < 3; ++c) {
      const std::int64_t id = m.cell_vertex(t, c) + 1;  // OBJ counts from 1
      append_int(line, id);
      if (normals) {
        line += "//";
        append_int(line, id);
      }
      line += c < 2 ? ' ' : '\n';
    }
    f.write(line);
  }
  f.commit();
}

/// Standard base64 (RFC 4648) of @p n bytes, appended to @p out.
void append_base64(std::string& out, const unsigned char* p, std::size_t n) {
  static constexpr char k[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  out.reserve(out.size() + (n + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= n; i += 3) {
    const std::uint32_t v = (std::uint32_t(p[i]) << 16) | (std::uint32_t(p[i + 1]) << 8) | p[i + 2];
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += k[(v >> 6) & 63];
    out += k[v & 63];
  }
  if (n - i == 1) {
    const std::uint32_t v = std::uint32_t(p[i]) << 16;
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += "==";
  } else if (n - i == 2) {
    const std::uint32_t v = (std::uint32_t(p[i]) << 16) | (std::uint32_t(p[i + 1]) << 8);
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += k[(v >> 6) & 63];
    out += '=';
  }
}

std::string json_float(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, static_cast<float>(v));
  return std::string(buf, r.ptr);
}

void write_gltf(const std::string& path, const triangle_mesh& m) {
  const std::int64_t np = m.point_count(), nt = m.cell_count();
  const int k = m.layout.vertices_per_cell;  // 3: TRIANGLES (mode 4); 2: LINES (mode 1)
  if (np > std::int64_t(std::numeric_limits<std::uint32_t>::max()) ||
      k * nt > std::int64_t(std::numeric_limits<std::uint32_t>::max()))
    throw error("fleet: this glTF writer stores 32-bit indices; this mesh is too large");
  atomic_file f(path);
  if (nt == 0) {
    // glTF accessors need count >= 1: an empty surface is a scene with one node and no mesh.
    f.write("{\"asset\":{\"version\":\"2.0\",\"generator\":\"Fleet\"},\"scene\":0,"
            "\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{}]}\n");
    f.commit();
    return;
  }
  const bool normals = m.layout.normals;
  // One buffer: positions, then normals, then indices (all 4-byte aligned).
  const std::size_t pos_bytes = std::size_t(np) * 12, idx_bytes = std::size_t(nt) * 4 * std::size_t(k);
  const std::size_t nrm_bytes = normals ? pos_bytes : 0;
  std::vector<unsigned char> buf(pos_bytes + nrm_bytes + idx_bytes);
  std::memcpy(buf.data(), m.points.data(), pos_bytes);
  if (normals) std::memcpy(buf.data() + pos_bytes, m.normals.data(), nrm_bytes);
  unsigned char* idx = buf.data() + pos_bytes + nrm_bytes;
  for (std::int64_t t = 0; t < nt; ++t)
    for (int c = 0; c < k; ++c) {
      const std::uint32_t id = static_cast<std::uint32_t>(m.cell_vertex(t, c));
      std::memcpy(idx + 4 * (k * t + c), &id, 4);
    }
  // glTF requires min and max on POSITION.
  float lo[3], hi[3];
  for (int c = 0; c < 3; ++c) lo[c] = hi[c] = m.points[c];
  for (std::int64_t i = 0; i < np; ++i)
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], m.points[3 * i + c]);
      hi[c] = std::max(hi[c], m.points[3 * i + c]);
    }
  std::string j = "{\"asset\":{\"version\":\"2.0\",\"generator\":\"Fleet\"},\"scene\":0,"
                  "\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0}],";
  j += "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0";
  if (normals) j += ",\"NORMAL\":1";
  j += "},\"indices\":" + std::to_string(normals ? 2 : 1) + ",\"mode\":" + std::string(k == 3 ? "4" : "1") + "}]}],";
  j += "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":" + std::to_string(pos_bytes) +
       ",\"byteStride\":12,\"target\":34962}";
  if (normals)
    j += ",{\"buffer\":0,\"byteOffset\":" + std::to_string(pos_bytes) +
         ",\"byteLength\":" + std::to_string(nrm_bytes) + ",\"byteStride\":12,\"target\":34962}";
  j += ",{\"buffer\":0,\"byteOffset\":" + std::to_string(pos_bytes + nrm_bytes) +
       ",\"byteLength\":" + std::to_string(idx_bytes) + ",\"target\":34963}],";
  j += "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":" + std::to_string(np) +
       ",\"type\":\"VEC3\",\"min\":[" + json_float(lo[0]) + "," + json_float(lo[1]) + "," +
       json_float(lo[2]) + "],\"max\":[" + json_float(hi[0]) + "," + json_float(hi[1]) + "," +
       json_float(hi[2]) + "]}";
  if (normals)
    j += ",{\"bufferView\":1,\"componentType\":5126,\"count\":" + std::to_string(np) +
         ",\"type\":\"VEC3\"}";
  j += ",{\"bufferView\":" + std::to_string(normals ? 2 : 1) +
       ",\"componentType\":5125,\"count\":" + std::to_string(k * nt) + ",\"type\":\"SCALAR\"}],";
  j += "\"buffers\":[{\"byteLength\":" + std::to_string(buf.size()) +
       ",\"uri\":\"data:application/octet-stream;base64,";
  f.write(j);
  // Base64 in blocks (a multiple of 3 bytes), so the text never has to be held whole.
  constexpr std::size_t block = 3 << 18;
  std::string b64;
  for (std::size_t o = 0; o < buf.size(); o += block) {
    b64.clear();
    append_base64(b64, buf.data() + o, std::min(block, buf.size() - o));
    f.write(b64);
  }
  f.write("\"}]}\n");
  f.commit();
}

}  // namespace

const char* mesh_format_name(mesh_format f) noexcept {
  switch (f) {
    case mesh_format::vtp: return "vtp";
    case mesh_format::ply: return "ply";
    case mesh_format::stl: return "stl";
    case mesh_format::obj: return "obj";
    case mesh_format::vtk: return "vtk";
    case mesh_format::gltf: return "gltf";
  }
  return "unknown";
}

mesh_format mesh_format_for_path(const std::string& path) {
  for (mesh_format f : kFormats)
    if (ends_with_ci(path, std::string(".") + mesh_format_name(f))) return f;
  throw error("fleet: cannot tell the mesh format of '" + path +
              "'; use .vtp, .ply, .stl, .obj, .vtk or .gltf (or --format)");
}

mesh_format parse_mesh_format(std::string_view name) {
  for (mesh_format f : kFormats)
    if (name == mesh_format_name(f)) return f;
  throw error("fleet: unknown mesh format '" + std::string(name) +
              "'; known: vtp, ply, stl, obj, vtk, gltf");
}

bool can_write_mesh_format(mesh_format f) noexcept {
#if FLEET_HAVE_VTK_MESH_WRITERS
  (void)f;
  return true;
#else
  return f != mesh_format::vtp && f != mesh_format::vtk;
#endif
}

void write_mesh(const std::string& path, const triangle_mesh& mesh,
                std::optional<mesh_format> format, const mesh_write_options& options) {
  check_cells(mesh);
  const mesh_format f = format ? *format : mesh_format_for_path(path);
  switch (f) {
    case mesh_format::ply: return write_ply_file(path, mesh);
    case mesh_format::stl: return write_stl(path, mesh);
    case mesh_format::obj: return write_obj(path, mesh);
    case mesh_format::gltf: return write_gltf(path, mesh);
    case mesh_format::vtp:
    case mesh_format::vtk: {
      if (!can_write_mesh_format(f))
        throw error(std::string("fleet: this build has no VTK: cannot write .") + mesh_format_name(f));
      check_folder(path);
      const std::string tmp = temporary_name(path);
      try {
        detail::write_vtk_mesh(tmp, path, mesh, f, options);
      } catch (...) {
        std::remove(tmp.c_str());
        throw;
      }
      if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        const int e = errno;
        std::remove(tmp.c_str());
        throw error("fleet: cannot rename onto '" + path + "': " + std::strerror(e));
      }
      return;
    }
  }
  throw error("fleet: unknown mesh format");
}

void write_ply(const std::string& path, const triangle_mesh& mesh) {
  write_mesh(path, mesh, mesh_format::ply);
}

#if !FLEET_HAVE_VTK_MESH_WRITERS
void detail::write_vtk_mesh(const std::string&, const std::string& path, const triangle_mesh&,
                            mesh_format, const mesh_write_options&) {
  throw error("fleet: this build has no VTK: cannot write '" + path + "'");
}
#endif

}  // namespace fleet::io
