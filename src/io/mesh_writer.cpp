#include "io/mesh_writer.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "fleet/smp.h"
#include "io/atomic_file.h"
#include "io/format_table.h"
#include "io/path_suffix.h"
#if FLEET_HAVE_VTK_MESH_WRITERS
#include "io/vtk_module.h"
#endif

namespace fleet::io {
namespace {

using detail::atomic_file;
using detail::check_folder;
using detail::temporary_name;

/// Calls @p f(ids) with the mesh's connectivity, of whichever width it stores.
template <class F>
void with_cells(const triangle_mesh& m, F f) {
  if (m.use_64bit_ids)
    f(m.cells64.data());
  else
    f(m.cells.data());
}

/// Triangles (3) or line segments (2, from flying_edges_2d): the writers take both.
void check_cells(const triangle_mesh& m) {
  const int k = m.layout.vertices_per_cell;
  if (k != 3 && k != 2)
    throw error("fleet: the mesh writers take triangles or line segments, not cells of " +
                std::to_string(k) + " vertices");
}

void write_ply_file(const std::string& path, const triangle_mesh& m, const mesh_write_options&) {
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
  if (normals) {
    f.write_records(m.point_count(), 6 * sizeof(float), [&](char* dst, std::int64_t a, std::int64_t b) {
      const float* p = m.points.data() + 3 * a;
      const float* n = m.normals.data() + 3 * a;
      for (std::int64_t i = a; i < b; ++i, dst += 6 * sizeof(float), p += 3, n += 3) {
        std::memcpy(dst, p, 3 * sizeof(float));
        std::memcpy(dst + 3 * sizeof(float), n, 3 * sizeof(float));
      }
    });
  } else {  // the points as they are: x, y, z float32 per vertex
    f.write_kept(m.points.data(), std::size_t(m.point_count()) * 3 * sizeof(float));
  }
  with_cells(m, [&](const auto* ids) {
    if (lines) {
      f.write_records(m.cell_count(), 8, [&](char* dst, std::int64_t a, std::int64_t b) {
        for (std::int64_t t = a; t < b; ++t, dst += 8) {
          const std::int32_t e[2] = {static_cast<std::int32_t>(ids[2 * t]),
                                     static_cast<std::int32_t>(ids[2 * t + 1])};
          std::memcpy(dst, e, sizeof e);
        }
      });
      return;
    }
    // A face: the count 3 (uchar), then three int32 ids, little-endian: made as two 8-byte
    // words (the second's last 3 bytes spill into the next record, or the buffer's slack).
    static_assert(atomic_file::kSlack >= 3 && std::endian::native == std::endian::little);
    f.write_records(m.cell_count(), 13, [&](char* dst, std::int64_t a, std::int64_t b) {
      for (std::int64_t t = a; t < b; ++t, dst += 13) {
        const std::uint64_t i0 = static_cast<std::uint32_t>(ids[3 * t]),
                            i1 = static_cast<std::uint32_t>(ids[3 * t + 1]),
                            i2 = static_cast<std::uint32_t>(ids[3 * t + 2]);
        const std::uint64_t lo = 3u | i0 << 8 | i1 << 40, hi = i1 >> 24 | i2 << 8;
        std::memcpy(dst, &lo, 8);
        std::memcpy(dst + 8, &hi, 8);
      }
    });
  });
  f.commit();
}

void write_stl(const std::string& path, const triangle_mesh& m, const mesh_write_options&) {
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
  f.write_records(m.cell_count(), 50, [&](char* dst, std::int64_t a, std::int64_t b) {
    for (std::int64_t t = a; t < b; ++t, dst += 50) {
      const float* p[3];
      for (int c = 0; c < 3; ++c)
        p[c] = &m.points[3 * static_cast<std::size_t>(m.cell_vertex(t, c))];
      // The facet normal by the right-hand rule, as STL asks (zero for a degenerate triangle).
      const double u[3] = {double(p[1][0]) - p[0][0], double(p[1][1]) - p[0][1],
                           double(p[1][2]) - p[0][2]};
      const double w[3] = {double(p[2][0]) - p[0][0], double(p[2][1]) - p[0][1],
                           double(p[2][2]) - p[0][2]};
      double nrm[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                       u[0] * w[1] - u[1] * w[0]};
      const double len = std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
      float nf[3];
      for (int c = 0; c < 3; ++c) nf[c] = len > 0 ? float(nrm[c] / len) : 0.0f;
      std::memcpy(dst, nf, 12);
      for (int c = 0; c < 3; ++c) std::memcpy(dst + 12 + 12 * c, p[c], 12);
      std::memset(dst + 48, 0, 2);  // the attribute byte count
    }
  });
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

/// Writes @p count items as text, @p line(out, i) appending item i's line to out: blocks of items
/// made on the SMP backend's threads, a few at a time, and written in order (the same bytes as
/// one thread makes).
template <class Line>
void write_text_lines(atomic_file& f, std::int64_t count, Line line) {
  constexpr std::int64_t kPerBlock = 8192;  // under a writer buffer of text: gathered, written behind
  constexpr std::int64_t kBlocks = 8;
  std::vector<std::string> text(kBlocks);
  for (std::int64_t first = 0; first < count; first += kPerBlock * kBlocks) {
    const std::int64_t blocks = std::min(kBlocks, (count - first + kPerBlock - 1) / kPerBlock);
    smp::parallel_for(0, blocks, 1, [&](std::int64_t b0, std::int64_t b1) {
      for (std::int64_t b = b0; b < b1; ++b) {
        std::string& out = text[std::size_t(b)];
        out.clear();
        const std::int64_t i0 = first + b * kPerBlock, i1 = std::min(count, i0 + kPerBlock);
        for (std::int64_t i = i0; i < i1; ++i) line(out, i);
      }
    });
    for (std::int64_t b = 0; b < blocks; ++b) f.write(text[std::size_t(b)]);
  }
}

/// One line "<prefix>x y z" for each of the @p n vectors at @p xyz.
void write_vec3_lines(atomic_file& f, const char* prefix, const float* xyz, std::int64_t n) {
  write_text_lines(f, n, [&](std::string& out, std::int64_t i) {
    out += prefix;
    for (int c = 0; c < 3; ++c) {
      append_float(out, xyz[3 * i + c]);
      out += c < 2 ? ' ' : '\n';
    }
  });
}

void write_obj(const std::string& path, const triangle_mesh& m, const mesh_write_options&) {
  atomic_file f(path);
  f.write("# written by Fleet\n");
  const bool normals = m.layout.normals;
  write_vec3_lines(f, "v ", m.points.data(), m.point_count());
  if (normals) write_vec3_lines(f, "vn ", m.normals.data(), m.point_count());
  if (m.layout.vertices_per_cell == 2) {  // contour lines: OBJ's line element
    write_text_lines(f, m.cell_count(), [&](std::string& out, std::int64_t t) {
      out += "l ";
      append_int(out, m.cell_vertex(t, 0) + 1);
      out += ' ';
      append_int(out, m.cell_vertex(t, 1) + 1);
      out += '\n';
    });
    f.commit();
    return;
  }
  write_text_lines(f, m.cell_count(), [&](std::string& out, std::int64_t t) {
    out += "f ";
    for (int c = 0; c < 3; ++c) {
      const std::int64_t id = m.cell_vertex(t, c) + 1;  // OBJ counts from 1
      append_int(out, id);
      if (normals) {
        out += "//";
        append_int(out, id);
      }
      out += c < 2 ? ' ' : '\n';
    }
  });
  f.commit();
}

// --- glTF 2.0 ---------------------------------------------------------------------------------
// One buffer: positions, then normals (when the mesh has them), then 32-bit indices, all 4-byte
// aligned. .gltf embeds it in the JSON as a base64 data URI; .glb carries it as its binary chunk.

using json = nlohmann::ordered_json;  // keys in the order glTF's examples give them

/// The glTF document that describes the mesh and the size of its one buffer (0 for an empty
/// mesh); gltf_buffer_blocks() gives the buffer's bytes.
struct gltf_parts {
  json doc;
  std::size_t buffer_bytes = 0;
};

/// Calls put(data, bytes, kept) with the glTF buffer's bytes in order: the positions and normals
/// (the mesh's own memory: kept true), then the 32-bit indices (the mesh's own when it stores
/// 32-bit ids; else made a block at a time in scratch memory: kept false, valid during the call).
/// Every block is a multiple of 3 bytes but the last (base64 encodes whole groups of 3).
template <class Put>
void gltf_buffer_blocks(const triangle_mesh& m, Put put) {
  const std::size_t np = std::size_t(m.point_count());
  const std::size_t nidx = std::size_t(m.cell_count()) * std::size_t(m.layout.vertices_per_cell);
  if (np > 0) put(reinterpret_cast<const unsigned char*>(m.points.data()), 12 * np, true);
  if (np > 0 && m.layout.normals)
    put(reinterpret_cast<const unsigned char*>(m.normals.data()), 12 * np, true);
  if (nidx == 0) return;
  if (!m.use_64bit_ids) {  // non-negative int32 ids: the same bytes as uint32
    put(reinterpret_cast<const unsigned char*>(m.cells.data()), 4 * nidx, true);
    return;
  }
  constexpr std::size_t kIds = 3 << 16;  // 768 KiB of indices a block
  std::vector<std::uint32_t> scratch(std::min(kIds, nidx));
  for (std::size_t first = 0; first < nidx; first += kIds) {
    const std::size_t n = std::min(kIds, nidx - first);
    for (std::size_t i = 0; i < n; ++i) scratch[i] = static_cast<std::uint32_t>(m.cells64[first + i]);
    put(reinterpret_cast<const unsigned char*>(scratch.data()), 4 * n, false);
  }
}

/// The number that reads back as exactly @p v when narrowed to float, as short as float allows.
double shortest(float v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  double d = 0;
  std::from_chars(buf, r.ptr, d);
  return d;
}

json buffer_view(std::size_t offset, std::size_t bytes, int target, bool vec3) {
  json v = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}};
  if (vec3) v["byteStride"] = 12;
  v["target"] = target;
  return v;
}

gltf_parts gltf_of(const triangle_mesh& m, const mesh_write_options& opt) {
  const std::int64_t np = m.point_count(), nt = m.cell_count();
  const int k = m.layout.vertices_per_cell;  // 3: TRIANGLES (mode 4); 2: LINES (mode 1)
  if (np > std::int64_t(std::numeric_limits<std::uint32_t>::max()) ||
      k * nt > std::int64_t(std::numeric_limits<std::uint32_t>::max()))
    throw error("fleet: glTF stores 32-bit indices here; this mesh is too large");
  gltf_parts g;
  json& j = g.doc;
  j["asset"] = {{"version", "2.0"}, {"generator", "Fleet"}};
  j["scene"] = 0;
  j["scenes"] = json::array({{{"nodes", json::array({0})}}});
  if (nt == 0) {
    // glTF accessors need count >= 1: an empty surface is a scene with one node and no mesh.
    j["nodes"] = json::array({json::object()});
    return g;
  }
  j["nodes"] = json::array({{{"mesh", 0}}});
  const bool normals = m.layout.normals;
  const std::size_t pos_bytes = std::size_t(np) * 12,
                    idx_bytes = std::size_t(nt) * 4 * std::size_t(k);
  const std::size_t nrm_bytes = normals ? pos_bytes : 0;
  g.buffer_bytes = pos_bytes + nrm_bytes + idx_bytes;
  // glTF requires min and max on POSITION.
  float lo[3], hi[3];
  for (int c = 0; c < 3; ++c) lo[c] = hi[c] = m.points[c];
  for (std::int64_t i = 0; i < np; ++i)
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], m.points[3 * i + c]);
      hi[c] = std::max(hi[c], m.points[3 * i + c]);
    }
  json attributes = {{"POSITION", 0}};
  if (normals) attributes["NORMAL"] = 1;
  const int indices = normals ? 2 : 1;
  // One primitive, or one per group whose indices accessor covers that group's cells.
  std::vector<std::int64_t> groups = opt.cell_groups;
  if (groups.empty()) groups = {0, nt};
  if (groups.front() != 0 || groups.back() != nt || !std::is_sorted(groups.begin(), groups.end()) ||
      (!opt.cell_groups.empty() && opt.group_labels.size() + 1 != groups.size()))
    throw error("fleet: the mesh's cell groups do not cover its cells (a bug)");
  json primitives = json::array();
  for (std::size_t n = 0; n + 1 < groups.size(); ++n) {
    if (groups[n] == groups[n + 1]) continue;  // an accessor needs count >= 1
    json p = {{"attributes", attributes},
              {"indices", indices + int(primitives.size())},
              {"mode", k == 3 ? 4 : 1}};
    if (!opt.cell_groups.empty()) p["extras"] = {{"label", opt.group_labels[n]}};
    primitives.push_back(std::move(p));
  }
  j["meshes"] = json::array({{{"primitives", primitives}}});
  constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
  constexpr int kFloat = 5126, kUnsignedInt = 5125;
  j["bufferViews"] = json::array({buffer_view(0, pos_bytes, kArrayBuffer, true)});
  if (normals) j["bufferViews"].push_back(buffer_view(pos_bytes, nrm_bytes, kArrayBuffer, true));
  j["bufferViews"].push_back(
      buffer_view(pos_bytes + nrm_bytes, idx_bytes, kElementArrayBuffer, false));
  j["accessors"] = json::array({{{"bufferView", 0},
                                 {"componentType", kFloat},
                                 {"count", np},
                                 {"type", "VEC3"},
                                 {"min", {shortest(lo[0]), shortest(lo[1]), shortest(lo[2])}},
                                 {"max", {shortest(hi[0]), shortest(hi[1]), shortest(hi[2])}}}});
  if (normals)
    j["accessors"].push_back(
        {{"bufferView", 1}, {"componentType", kFloat}, {"count", np}, {"type", "VEC3"}});
  for (std::size_t n = 0; n + 1 < groups.size(); ++n) {
    if (groups[n] == groups[n + 1]) continue;
    j["accessors"].push_back({{"bufferView", indices},
                              {"byteOffset", std::size_t(groups[n]) * 4 * std::size_t(k)},
                              {"componentType", kUnsignedInt},
                              {"count", k * (groups[n + 1] - groups[n])},
                              {"type", "SCALAR"}});
  }
  j["buffers"] = json::array({{{"byteLength", g.buffer_bytes}}});
  return g;
}

void write_gltf(const std::string& path, const triangle_mesh& m, const mesh_write_options& opt) {
#if FLEET_HAVE_VTK_MESH_WRITERS
  gltf_parts g = gltf_of(m, opt);
  atomic_file f(path);
  if (g.buffer_bytes == 0) {
    f.write(g.doc.dump() + "\n");
    f.commit();
    return;
  }
  static constexpr std::string_view kUri = "data:application/octet-stream;base64,";
  g.doc["buffers"][0]["uri"] = kUri;
  const std::string text = g.doc.dump();
  // The buffer's base64 goes at the end of the URI, in blocks (a multiple of 3 bytes), so that
  // the text is never held whole.
  const std::size_t at = text.find(kUri) + kUri.size();
  f.write(std::string_view(text).substr(0, at));
  constexpr std::size_t block = 3 << 17;  // base64 of half a buffer: gathered, written behind
  std::vector<unsigned char> b64(block / 3 * 4);
  gltf_buffer_blocks(m, [&](const unsigned char* data, std::size_t bytes, bool) {
    for (std::size_t o = 0; o < bytes; o += block) {
      const std::size_t n = detail::vtk().base64(data + o, std::min(block, bytes - o), b64.data());
      f.write(b64.data(), n);
    }
  });
  f.write(std::string_view(text).substr(at));
  f.write("\n");
  f.commit();
#else
  (void)m;
  (void)opt;
  throw error("fleet: this build has no VTK (its base64): cannot write '" + path +
              "' (write .glb)");
#endif
}

void write_glb(const std::string& path, const triangle_mesh& m, const mesh_write_options& opt) {
  const gltf_parts g = gltf_of(m, opt);
  // Chunks are 4-byte aligned: the JSON is padded with spaces, the binary chunk with zeros.
  std::string text = g.doc.dump();
  text.append((4 - text.size() % 4) % 4, ' ');
  const std::size_t bin = g.buffer_bytes, pad = (4 - bin % 4) % 4;
  const std::uint64_t total = 12 + 8 + text.size() + (bin ? 8 + bin + pad : 0);
  if (total > std::numeric_limits<std::uint32_t>::max())
    throw error("fleet: a .glb file holds at most 4 GiB; this mesh is larger (write .gltf)");
  constexpr std::uint32_t kMagic = 0x46546C67, kJson = 0x4E4F534A,
                          kBin = 0x004E4942;  // "glTF" "JSON" "BIN"
  atomic_file f(path);
  const std::uint32_t header[3] = {kMagic, 2, static_cast<std::uint32_t>(total)};
  f.write(header, sizeof header);
  const std::uint32_t json_chunk[2] = {static_cast<std::uint32_t>(text.size()), kJson};
  f.write(json_chunk, sizeof json_chunk);
  f.write(text);
  if (bin) {
    const std::uint32_t bin_chunk[2] = {static_cast<std::uint32_t>(bin + pad), kBin};
    f.write(bin_chunk, sizeof bin_chunk);
    gltf_buffer_blocks(m, [&](const unsigned char* data, std::size_t bytes, bool kept) {
      if (kept)
        f.write_kept(data, bytes);
      else
        f.write(data, bytes);
    });
    f.write(std::string_view("\0\0\0", pad));
  }
  f.commit();
}

// --- the VTK formats ---------------------------------------------------------------------------

/// .vtp or .vtk through VTK's writers (mesh_writer_vtk.cpp, in the VTK module), under a
/// temporary name.
void write_vtk_format(const std::string& path, const triangle_mesh& mesh, mesh_format format,
                      const mesh_write_options& options) {
  check_folder(path);
  const std::string tmp = temporary_name(path);
  try {
#if FLEET_HAVE_VTK_MESH_WRITERS
    detail::vtk().write_mesh(tmp, path, mesh, format, options);
#else
    (void)format;
    (void)options;
    throw error("fleet: this build has no VTK: cannot write '" + path + "'");
#endif
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    std::remove(tmp.c_str());
    throw error("fleet: cannot rename onto '" + path + "': " + std::strerror(e));
  }
}

void write_vtp(const std::string& path, const triangle_mesh& m, const mesh_write_options& o) {
  write_vtk_format(path, m, mesh_format::vtp, o);
}

void write_vtk_legacy(const std::string& path, const triangle_mesh& m,
                      const mesh_write_options& o) {
  write_vtk_format(path, m, mesh_format::vtk, o);
}

/// Each format: its name (also its file name suffix, after a '.') and its writer.
struct format_writer {
  mesh_format format;
  const char* name;
  void (*write)(const std::string& path, const triangle_mesh& m, const mesh_write_options& o);
};
constexpr format_writer kWriters[] = {
    {mesh_format::vtp, "vtp", write_vtp},        {mesh_format::ply, "ply", write_ply_file},
    {mesh_format::stl, "stl", write_stl},        {mesh_format::obj, "obj", write_obj},
    {mesh_format::vtk, "vtk", write_vtk_legacy}, {mesh_format::gltf, "gltf", write_gltf},
    {mesh_format::glb, "glb", write_glb},
};

}  // namespace

const char* mesh_format_name(mesh_format f) noexcept { return detail::name_in(kWriters, f); }

mesh_format mesh_format_for_path(const std::string& path) {
  for (const auto& w : kWriters)
    if (detail::ends_with_ci(path, std::string(".") + w.name)) return w.format;
  throw error("fleet: cannot tell the mesh format of '" + path +
              "'; use .vtp, .ply, .stl, .obj, .vtk, .gltf or .glb (or --format)");
}

mesh_format parse_mesh_format(std::string_view name) {
  return detail::parse_format<mesh_format>(kWriters, name, "mesh");
}

bool can_write_mesh_format(mesh_format f) noexcept {
#if FLEET_HAVE_VTK_MESH_WRITERS
  (void)f;
  return true;
#else
  return f != mesh_format::vtp && f != mesh_format::vtk && f != mesh_format::gltf;
#endif
}

void write_mesh(const std::string& path, const triangle_mesh& mesh,
                std::optional<mesh_format> format, const mesh_write_options& options) {
  check_cells(mesh);
  const mesh_format f = format ? *format : mesh_format_for_path(path);
  for (const auto& w : kWriters) {
    if (w.format != f) continue;
    if (!can_write_mesh_format(f))
      throw error(std::string("fleet: this build has no VTK: cannot write .") + w.name);
    return w.write(path, mesh, options);
  }
  throw error("fleet: unknown mesh format");
}

void write_ply(const std::string& path, const triangle_mesh& mesh) {
  write_mesh(path, mesh, mesh_format::ply);
}

}  // namespace fleet::io
