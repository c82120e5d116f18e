// Decomposition, per-piece contouring and welding (fleet/distributed.h).
#include "fleet/distributed.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <unordered_map>

namespace fleet::distributed {
namespace {

/// Splits n cells into p runs as even as integers allow: run i is [i n / p, (i + 1) n / p).
std::int64_t split_point(std::int64_t n, std::int64_t p, std::int64_t i) { return n * i / p; }

/// Appends @p src (one value's output) to @p dst, point ids shifted by dst's points so far.
void append(triangle_mesh& dst, const triangle_mesh& src) {
  const std::int64_t p0 = dst.layout.points, c0 = dst.layout.cells;
  mesh_layout l = src.layout;
  l.points += p0;
  l.cells += c0;
  triangle_mesh grown;
  grown.use_64bit_ids = dst.use_64bit_ids || src.use_64bit_ids;
  grown.allocate(l);
  auto copy = [](auto& to, const auto& a, const auto& b) {
    std::copy(a.begin(), a.end(), to.begin());
    std::copy(b.begin(), b.end(), to.begin() + static_cast<std::ptrdiff_t>(a.size()));
  };
  copy(grown.points, dst.points, src.points);
  if (l.normals) copy(grown.normals, dst.normals, src.normals);
  if (l.gradients) copy(grown.gradients, dst.gradients, src.gradients);
  if (l.scalars) copy(grown.scalars, dst.scalars, src.scalars);
  if (l.edge_ids) copy(grown.edge_ids, dst.edge_ids, src.edge_ids);
  for (std::int64_t c = 0; c < l.cells; ++c)
    for (int v = 0; v < 3; ++v) {
      const std::int64_t id = c < c0 ? dst.cell_vertex(c, v) : src.cell_vertex(c - c0, v) + p0;
      const std::size_t at = static_cast<std::size_t>(3 * c + v);
      if (grown.use_64bit_ids) grown.cells64[at] = id;
      else grown.cells[at] = static_cast<std::int32_t>(id);
    }
  dst = std::move(grown);
}

}  // namespace

const char* decomposition_name(decomposition d) noexcept {
  return d == decomposition::slab ? "slab" : "block";
}

decomposition parse_decomposition(const std::string& name) {
  if (name == "slab") return decomposition::slab;
  if (name == "block") return decomposition::block;
  throw error("fleet: unknown decomposition '" + name + "'; known: slab, block");
}

box piece::samples() const noexcept {
  box b = cells;
  for (int a = 0; a < 3; ++a) ++b.end[a];
  return b;
}

box piece::read_box(const std::array<std::int64_t, 3>& dims) const noexcept {
  box b = samples();
  for (int a = 0; a < 3; ++a) {
    if (b.begin[a] > 0) --b.begin[a];
    if (b.end[a] < dims[a]) ++b.end[a];
  }
  return b;
}

std::vector<piece> decompose(const std::array<std::int64_t, 3>& dims, int pieces,
                             decomposition how) {
  if (pieces < 1) throw error("fleet: a decomposition needs at least one piece");
  for (int a = 0; a < 3; ++a)
    if (dims[a] < 2)
      throw error("fleet: a distributed volume needs at least 2 samples on every axis");
  const std::array<std::int64_t, 3> cells{dims[0] - 1, dims[1] - 1, dims[2] - 1};
  std::array<std::int64_t, 3> grid{1, 1, pieces};
  if (how == decomposition::slab) {
    if (cells[2] < pieces)
      throw error("fleet: " + std::to_string(pieces) + " slabs need at least as many cell layers"
                  " along z; the volume has " + std::to_string(cells[2]) +
                  " (use the block decomposition)");
  } else {
    // Seam area in samples: each cut across axis a reads a plane of the other two axes twice.
    double best = std::numeric_limits<double>::infinity();
    bool found = false;
    for (std::int64_t px = 1; px <= pieces; ++px) {
      if (pieces % px) continue;
      for (std::int64_t py = 1; py <= pieces / px; ++py) {
        if ((pieces / px) % py) continue;
        const std::int64_t pz = pieces / px / py;
        if (px > cells[0] || py > cells[1] || pz > cells[2]) continue;
        // A cut across x splits every row, which a file then gives in short pieces (one read
        // per row instead of one per slab): it counts twice its area. On a tie z is split
        // first, then y.
        const double area = double(px - 1) * double(dims[1]) * double(dims[2]) * 2.0 +
                            double(py - 1) * double(dims[0]) * double(dims[2]) * 1.0005 +
                            double(pz - 1) * double(dims[0]) * double(dims[1]);
        if (area < best) {
          best = area;
          grid = {px, py, pz};
          found = true;
        }
      }
    }
    if (!found)
      throw error("fleet: cannot split " + std::to_string(cells[0]) + "x" +
                  std::to_string(cells[1]) + "x" + std::to_string(cells[2]) + " cells into " +
                  std::to_string(pieces) + " blocks");
  }
  std::vector<piece> out;
  out.reserve(static_cast<std::size_t>(pieces));
  for (std::int64_t z = 0; z < grid[2]; ++z)
    for (std::int64_t y = 0; y < grid[1]; ++y)
      for (std::int64_t x = 0; x < grid[0]; ++x) {
        piece p;
        p.index = static_cast<int>(out.size());
        const std::int64_t at[3] = {x, y, z};
        for (int a = 0; a < 3; ++a) {
          p.cells.begin[a] = split_point(cells[a], grid[a], at[a]);
          p.cells.end[a] = split_point(cells[a], grid[a], at[a] + 1);
        }
        out.push_back(p);
      }
  return out;
}

void contour_piece(const volume_view& read, const std::array<std::int64_t, 3>& dims,
                   const piece& p, const contour_options& options, piece_mesh& out) {
  const box rb = p.read_box(dims), sb = p.samples();
  for (int a = 0; a < 3; ++a)
    if (read.dims[a] != rb.size(a))
      throw error("fleet: piece " + std::to_string(p.index) + " was given " +
                  std::to_string(read.dims[0]) + "x" + std::to_string(read.dims[1]) + "x" +
                  std::to_string(read.dims[2]) + " samples; its read box has " +
                  std::to_string(rb.size(0)) + "x" + std::to_string(rb.size(1)) + "x" +
                  std::to_string(rb.size(2)));
  if (!options.interpolate.empty())
    throw error("fleet: interpolated point arrays are not supported in a distributed run");
  read.validate();
  const auto inc = read.effective_increments();
  volume_view v = read;
  v.increments = inc;
  std::int64_t shift = 0;
  contour_options o = options;
  o.compute_edge_ids = true;
  for (int a = 0; a < 3; ++a) {
    const std::int64_t lo = sb.begin[a] - rb.begin[a];
    shift += lo * inc[a];
    v.dims[a] = sb.size(a);
    v.extent_begin[a] = read.extent_begin[a] + lo;
    o.halo_below[a] = lo > 0;
    o.halo_above[a] = sb.end[a] < rb.end[a];
  }
  v.data = static_cast<const std::byte*>(read.data) +
           shift * static_cast<std::int64_t>(scalar_type_size(read.type));

  // One call per value: a point's global id then also says which value's surface it is on.
  const std::int64_t edges = 3 * dims[0] * dims[1] * dims[2];
  out.mesh = triangle_mesh{};
  out.stats = contour_stats{};
  for (std::size_t n = 0; n < options.values.size(); ++n) {
    o.values = {options.values[n]};
    triangle_mesh one;
    const contour_stats st = flying_edges_3d(v, o, n == 0 ? out.mesh : one);
    out.stats.points += st.points;
    out.stats.cells += st.cells;
    out.stats.seconds_classify += st.seconds_classify;
    out.stats.seconds_count += st.seconds_count;
    out.stats.seconds_allocate += st.seconds_allocate;
    out.stats.seconds_generate += st.seconds_generate;
    out.stats.seconds_total += st.seconds_total;
    triangle_mesh& m = n == 0 ? out.mesh : one;
    // Local edge ids to whole-volume ones.
    const std::int64_t nx = v.dims[0], ny = v.dims[1];
    for (std::int64_t& e : m.edge_ids) {
      const std::int64_t axis = e % 3, lin = e / 3;
      const std::int64_t i = lin % nx + sb.begin[0], j = (lin / nx) % ny + sb.begin[1],
                         k = lin / (nx * ny) + sb.begin[2];
      e = static_cast<std::int64_t>(n) * edges + 3 * (i + dims[0] * (j + dims[1] * k)) + axis;
    }
    if (n != 0) append(out.mesh, one);
  }
  const std::int64_t np = out.mesh.point_count();
  out.ghost.resize(static_cast<std::size_t>(np));
  for (std::int64_t q = 0; q < np; ++q) {
    std::int64_t lin = (out.mesh.edge_ids[static_cast<std::size_t>(q)] % edges) / 3;
    bool owned = true;
    for (int a = 0; a < 3; ++a) {
      const std::int64_t s = lin % dims[a];
      lin /= dims[a];
      owned = owned && (s < p.cells.end[a] || p.cells.end[a] == dims[a] - 1);
    }
    out.ghost[static_cast<std::size_t>(q)] = owned ? 0 : 1;
  }
}

triangle_mesh weld(const std::vector<const piece_mesh*>& pieces) {
  triangle_mesh out;
  if (pieces.empty()) return out;
  mesh_layout l = pieces.front()->mesh.layout;
  l.points = l.cells = 0;
  std::unordered_map<std::int64_t, std::int64_t> index;
  for (const piece_mesh* p : pieces) {
    for (std::size_t q = 0; q < p->ghost.size(); ++q) l.points += p->ghost[q] == 0;
    l.cells += p->mesh.cell_count();
  }
  index.reserve(static_cast<std::size_t>(l.points));
  out.allocate(l);
  std::int64_t next = 0;
  for (const piece_mesh* p : pieces) {
    const triangle_mesh& m = p->mesh;
    const std::size_t ssize = l.scalars ? scalar_type_size(l.scalars_type) : 0;
    for (std::int64_t q = 0; q < m.point_count(); ++q) {
      const std::size_t s = static_cast<std::size_t>(q), d = static_cast<std::size_t>(next);
      if (p->ghost[s]) continue;
      if (!index.emplace(m.edge_ids[s], next).second)
        throw error("fleet: two pieces own the point on edge " + std::to_string(m.edge_ids[s]));
      std::memcpy(&out.points[3 * d], &m.points[3 * s], 3 * sizeof(float));
      if (l.normals) std::memcpy(&out.normals[3 * d], &m.normals[3 * s], 3 * sizeof(float));
      if (l.gradients) std::memcpy(&out.gradients[3 * d], &m.gradients[3 * s], 3 * sizeof(float));
      if (l.scalars) std::memcpy(&out.scalars[ssize * d], &m.scalars[ssize * s], ssize);
      out.edge_ids[d] = m.edge_ids[s];
      ++next;
    }
  }
  std::int64_t cell = 0;
  for (const piece_mesh* p : pieces) {
    const triangle_mesh& m = p->mesh;
    for (std::int64_t c = 0; c < m.cell_count(); ++c, ++cell)
      for (int v = 0; v < 3; ++v) {
        const std::int64_t e = m.edge_ids[static_cast<std::size_t>(m.cell_vertex(c, v))];
        const auto it = index.find(e);
        if (it == index.end())
          throw error("fleet: no piece owns the point on edge " + std::to_string(e) +
                      " (a piece is missing)");
        const std::size_t at = static_cast<std::size_t>(3 * cell + v);
        if (out.use_64bit_ids) out.cells64[at] = it->second;
        else out.cells[at] = static_cast<std::int32_t>(it->second);
      }
  }
  return out;
}

}  // namespace fleet::distributed
