#include "io/mesh_writer.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <vector>

namespace fleet::io {
namespace {

/// A file written under a temporary name and renamed over the target on commit(); removed if
/// destroyed before.
class atomic_file {
public:
  explicit atomic_file(const std::string& path) : path_(path) {
    const std::filesystem::path p(path);
    const auto dir = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec))
      throw error("fleet: output folder '" + dir.string() + "' does not exist");
    tmp_ = path + ".tmp-" + std::to_string(::getpid());
    f_ = std::fopen(tmp_.c_str(), "wb");
    if (!f_) throw error("fleet: cannot write '" + path + "': " + std::strerror(errno));
  }
  ~atomic_file() {
    if (f_) std::fclose(f_);
    if (!committed_) std::remove(tmp_.c_str());
  }
  void write(const void* data, std::size_t bytes) {
    if (bytes && std::fwrite(data, 1, bytes, f_) != bytes)
      throw error("fleet: writing '" + path_ + "' failed: " + std::strerror(errno));
  }
  void commit() {
    const int rc = std::fclose(f_);
    f_ = nullptr;
    if (rc != 0) throw error("fleet: writing '" + path_ + "' failed: " + std::strerror(errno));
    if (std::rename(tmp_.c_str(), path_.c_str()) != 0)
      throw error("fleet: cannot rename onto '" + path_ + "': " + std::strerror(errno));
    committed_ = true;
  }

private:
  std::string path_, tmp_;
  std::FILE* f_ = nullptr;
  bool committed_ = false;
};

}  // namespace

void write_ply(const std::string& path, const triangle_mesh& m) {
  if (m.layout.vertices_per_cell != 3) throw error("fleet: write_ply needs triangles");
  if (m.point_count() > std::numeric_limits<std::int32_t>::max())
    throw error("fleet: PLY stores 32-bit vertex indices; this mesh has too many points");
  atomic_file f(path);
  const bool normals = m.layout.normals;
  std::string header = "ply\nformat binary_little_endian 1.0\ncomment written by Fleet\n";
  header += "element vertex " + std::to_string(m.point_count()) + "\n";
  header += "property float x\nproperty float y\nproperty float z\n";
  if (normals) header += "property float nx\nproperty float ny\nproperty float nz\n";
  header += "element face " + std::to_string(m.cell_count()) + "\n";
  header += "property list uchar int vertex_indices\nend_header\n";
  f.write(header.data(), header.size());
  // Vertices and faces in blocks: interleaving needs a copy, and a block bounds its size.
  constexpr std::int64_t block = 1 << 16;
  std::vector<float> v;
  for (std::int64_t b = 0; b < m.point_count(); b += block) {
    const std::int64_t e = std::min(m.point_count(), b + block);
    v.clear();
    for (std::int64_t i = b; i < e; ++i) {
      v.insert(v.end(), &m.points[3 * i], &m.points[3 * i] + 3);
      if (normals) v.insert(v.end(), &m.normals[3 * i], &m.normals[3 * i] + 3);
    }
    f.write(v.data(), v.size() * sizeof(float));
  }
  std::vector<unsigned char> faces;
  for (std::int64_t b = 0; b < m.cell_count(); b += block) {
    const std::int64_t e = std::min(m.cell_count(), b + block);
    faces.resize(static_cast<std::size_t>(e - b) * 13);
    unsigned char* out = faces.data();
    for (std::int64_t t = b; t < e; ++t) {
      *out++ = 3;
      for (int c = 0; c < 3; ++c) {
        const std::int32_t id = static_cast<std::int32_t>(m.cell_vertex(t, c));
        std::memcpy(out, &id, 4);
        out += 4;
      }
    }
    f.write(faces.data(), faces.size());
  }
  f.commit();
}

}  // namespace fleet::io
