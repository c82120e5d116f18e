// fleet-mpi's distributed run (mpi_run.h).
#include "mpi/mpi_run.h"

#include <climits>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>

#include "fleet/smp.h"
#include "io/mesh_writer.h"

namespace fleet::mpi {
namespace {

namespace fs = std::filesystem;
namespace dist = fleet::distributed;

int rank_of(MPI_Comm comm) {
  int r = 0;
  MPI_Comm_rank(comm, &r);
  return r;
}

int size_of(MPI_Comm comm) {
  int n = 1;
  MPI_Comm_size(comm, &n);
  return n;
}

/// Bytes this process has read through read(2) and friends so far (/proc/self/io rchar): counts
/// what the readers really read, whatever they do inside.
std::uint64_t bytes_read_so_far() {
  std::ifstream f("/proc/self/io");
  std::string key;
  std::uint64_t v = 0;
  while (f >> key >> v)
    if (key == "rchar:") return v;
  return 0;
}

/// Sends @p n values of T from every rank to @p root, which gets them concatenated in rank order.
template <class T>
std::vector<T> gather_array(MPI_Comm comm, const T* data, std::int64_t n, int root) {
  const std::uint64_t bytes = std::uint64_t(n) * sizeof(T);
  if (bytes > std::uint64_t(INT_MAX))
    throw error("fleet-mpi: a piece's array of " + std::to_string(bytes) +
                " bytes is too large to gather (2 GiB at most); write a .pvtp instead");
  const int mine = static_cast<int>(bytes);
  const int ranks = size_of(comm), me = rank_of(comm);
  std::vector<int> counts(me == root ? std::size_t(ranks) : 0), displs(counts.size());
  MPI_Gather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, root, comm);
  std::vector<T> all;
  if (me == root) {
    std::int64_t total = 0;
    for (int r = 0; r < ranks; ++r) {
      if (total > INT_MAX) throw error("fleet-mpi: the gathered mesh exceeds 2 GiB per array");
      displs[std::size_t(r)] = static_cast<int>(total);
      total += counts[std::size_t(r)];
    }
    if (total > INT_MAX) throw error("fleet-mpi: the gathered mesh exceeds 2 GiB per array");
    all.resize(std::size_t(total) / sizeof(T));
  }
  MPI_Gatherv(data, mine, MPI_BYTE, all.data(), counts.data(), displs.data(), MPI_BYTE, root, comm);
  return all;
}

}  // namespace

namespace detail {

void agree(MPI_Comm comm, const std::string& message, bool failed) {
  const int ranks = size_of(comm);
  int mine = failed ? rank_of(comm) : ranks, first = ranks;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm);
  if (first == ranks) return;
  int len = static_cast<int>(message.size());
  MPI_Bcast(&len, 1, MPI_INT, first, comm);
  std::string text = message;
  text.resize(std::size_t(len));
  MPI_Bcast(text.data(), len, MPI_CHAR, first, comm);
  throw error(ranks > 1 ? "rank " + std::to_string(first) + ": " + text : text);
}

}  // namespace detail

std::string piece_path(const std::string& path, int rank) {
  const fs::path p(path);
  return (p.parent_path() / (p.stem().string() + "_" + std::to_string(rank) + ".vtp")).string();
}

void write_pvtp(const std::string& path, int ranks, const mesh_layout& layout,
                const std::string& scalars_name) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\"?>\n"
       "<VTKFile type=\"PPolyData\" version=\"0.1\" byte_order=\"LittleEndian\" "
       "header_type=\"UInt32\">\n"
       "  <PPolyData GhostLevel=\"0\">\n"
       "    <PPointData"
    << (layout.normals ? " Normals=\"Normals\"" : "")
    << (layout.gradients ? " Vectors=\"Gradients\"" : "")
    << (layout.scalars ? " Scalars=\"" + scalars_name + "\"" : "")
    << " GlobalIds=\"GlobalPointIds\">\n";
  if (layout.normals)
    x << "      <PDataArray type=\"Float32\" Name=\"Normals\" NumberOfComponents=\"3\"/>\n";
  if (layout.gradients)
    x << "      <PDataArray type=\"Float32\" Name=\"Gradients\" NumberOfComponents=\"3\"/>\n";
  if (layout.scalars) {
    static const char* names[] = {"Int8",   "UInt8",  "Int16", "UInt16",  "Int32",
                                  "UInt32", "Int64",  "UInt64", "Float32", "Float64"};
    x << "      <PDataArray type=\"" << names[static_cast<int>(layout.scalars_type)]
      << "\" Name=\"" << scalars_name << "\"/>\n";
  }
  x << "      <PDataArray type=\"UInt8\" Name=\"vtkGhostType\"/>\n"
       "      <PDataArray type=\"Int64\" Name=\"GlobalPointIds\"/>\n"
       "    </PPointData>\n"
       "    <PPoints>\n"
       "      <PDataArray type=\"Float32\" NumberOfComponents=\"3\"/>\n"
       "    </PPoints>\n";
  for (int r = 0; r < ranks; ++r)
    x << "    <Piece Source=\"" << fs::path(piece_path(path, r)).filename().string() << "\"/>\n";
  x << "  </PPolyData>\n</VTKFile>\n";
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << x.str();
    f.flush();
    if (!f) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw error("fleet-mpi: cannot write '" + path + "'");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw error("fleet-mpi: cannot write '" + path + "': " + ec.message());
  }
}

triangle_mesh gather_weld(MPI_Comm comm, const dist::piece_mesh& piece, int root) {
  const int me = rank_of(comm), ranks = size_of(comm);
  const triangle_mesh& m = piece.mesh;
  const std::int64_t np = m.point_count(), nc = m.cell_count();
  // Every piece has the same layout (the same options); the root needs each one's counts.
  std::vector<std::int64_t> counts(me == root ? std::size_t(2 * ranks) : 0);
  const std::int64_t mine[2] = {np, nc};
  MPI_Gather(mine, 2, MPI_INT64_T, counts.data(), 2, MPI_INT64_T, root, comm);
  std::vector<std::int64_t> cells(std::size_t(3 * nc));
  for (std::int64_t c = 0; c < nc; ++c)
    for (int v = 0; v < 3; ++v) cells[std::size_t(3 * c + v)] = m.cell_vertex(c, v);
  const std::size_t ss = m.layout.scalars ? scalar_type_size(m.layout.scalars_type) : 0;
  auto points = gather_array(comm, m.points.data(), 3 * np, root);
  auto normals = gather_array(comm, m.normals.data(), m.layout.normals ? 3 * np : 0, root);
  auto gradients = gather_array(comm, m.gradients.data(), m.layout.gradients ? 3 * np : 0, root);
  auto scalars = gather_array(comm, m.scalars.data(), std::int64_t(ss) * np, root);
  auto ids = gather_array(comm, m.edge_ids.data(), np, root);
  auto ghost = gather_array(comm, piece.ghost.data(), np, root);
  auto all_cells = gather_array(comm, cells.data(), 3 * nc, root);
  if (me != root) return {};
  std::vector<dist::piece_mesh> parts(static_cast<std::size_t>(ranks));
  std::int64_t p0 = 0, c0 = 0;
  for (int r = 0; r < ranks; ++r) {
    dist::piece_mesh& pm = parts[std::size_t(r)];
    mesh_layout l = m.layout;
    l.points = counts[std::size_t(2 * r)];
    l.cells = counts[std::size_t(2 * r + 1)];
    pm.mesh.use_64bit_ids = true;
    pm.mesh.allocate(l);
    const auto n = std::size_t(l.points);
    std::memcpy(pm.mesh.points.data(), &points[std::size_t(3 * p0)], 12 * n);
    if (l.normals) std::memcpy(pm.mesh.normals.data(), &normals[std::size_t(3 * p0)], 12 * n);
    if (l.gradients) std::memcpy(pm.mesh.gradients.data(), &gradients[std::size_t(3 * p0)], 12 * n);
    if (ss) std::memcpy(pm.mesh.scalars.data(), &scalars[ss * std::size_t(p0)], ss * n);
    std::memcpy(pm.mesh.edge_ids.data(), &ids[std::size_t(p0)], 8 * n);
    pm.ghost.resize(n);
    std::memcpy(pm.ghost.data(), &ghost[std::size_t(p0)], n);
    std::memcpy(pm.mesh.cells64.data(), &all_cells[std::size_t(3 * c0)], 24 * std::size_t(l.cells));
    p0 += l.points;
    c0 += l.cells;
  }
  std::vector<const dist::piece_mesh*> ptrs;
  for (const auto& pm : parts) ptrs.push_back(&pm);
  return dist::weld(ptrs);
}

run_result run(MPI_Comm comm, const run_options& o) {
  const int me = rank_of(comm), ranks = size_of(comm);
  run_result result;
  MPI_Barrier(comm);
  const double t_start = MPI_Wtime();

  // The whole volume's size: from the generator, or from the file's header on rank 0.
  io::volume_info info;
  collectively(comm, [&] {
    if (o.input.field) {
      o.input.field->validate();
      info.dims = o.input.field->dims;
      info.partial_reads = true;
    } else if (me == 0) {
      info = io::probe_volume(o.input.path, o.input.read);
    }
  });
  std::int64_t head[4] = {info.dims[0], info.dims[1], info.dims[2], info.partial_reads};
  MPI_Bcast(head, 4, MPI_INT64_T, 0, comm);
  const std::array<std::int64_t, 3> dims{head[0], head[1], head[2]};
  result.dims = dims;
  result.partial_reads = head[3] != 0;

  std::vector<dist::piece> parts;
  collectively(comm, [&] { parts = dist::decompose(dims, ranks, o.how); });
  const dist::piece& p = parts[std::size_t(me)];
  const dist::box rb = p.read_box(dims);

  rank_stats st;
  st.rank = me;
  st.cells = p.cells;
  st.samples_read = rb.count();
  std::optional<io::volume> file_piece;
  std::optional<data_gen::volume> generated;
  volume_view view;
  collectively(comm, [&] {
    smp::scoped_backend backend(o.backend.empty() ? smp::backend_name(smp::current_backend())
                                                  : o.backend,
                                o.threads);
    const std::uint64_t r0 = bytes_read_so_far();
    const double t0 = MPI_Wtime();
    if (o.input.field) {
      generated = data_gen::make_field_box(*o.input.field, rb.begin, rb.end);
      view = generated->view();
    } else {
      file_piece = io::read_volume_box(o.input.path, o.input.read, rb.begin, rb.end);
      view = file_piece->view;
    }
    st.seconds_read = MPI_Wtime() - t0;
    st.bytes_read = bytes_read_so_far() - r0;
  });

  dist::piece_mesh piece;
  collectively(comm, [&] {
    smp::scoped_backend backend(o.backend.empty() ? smp::backend_name(smp::current_backend())
                                                  : o.backend,
                                o.threads);
    const double t0 = MPI_Wtime();
    dist::contour_piece(view, dims, p, o.contour, piece);
    st.seconds_contour = MPI_Wtime() - t0;
  });
  st.points = piece.mesh.point_count();
  st.triangles = piece.mesh.cell_count();
  for (std::uint8_t g : piece.ghost) st.owned_points += g == 0;

  const double t_write = MPI_Wtime();
  io::mesh_write_options wo;
  wo.scalars_name = o.input.field ? "scalars"
                    : file_piece && !file_piece->array_name.empty() ? file_piece->array_name
                                                                    : "scalars";
  if (!o.output.empty() && o.gather) {
    triangle_mesh welded;
    collectively(comm, [&] { welded = gather_weld(comm, piece, 0); });
    collectively(comm, [&] {
      if (me == 0) io::write_mesh(o.output, welded, std::nullopt, wo);
    });
  } else if (!o.output.empty()) {
    const std::string mine = piece_path(o.output, me);
    try {
      collectively(comm, [&] {
        if (fs::path(o.output).extension() != ".pvtp")
          throw error("fleet-mpi: the pieces are written as a .pvtp (got '" + o.output +
                      "'); use --gather for one welded file");
        wo.ghost = piece.ghost.data();
        wo.global_ids = piece.mesh.edge_ids.data();
        io::write_mesh(mine, piece.mesh, io::mesh_format::vtp, wo);
      });
      collectively(comm, [&] {
        if (me == 0) write_pvtp(o.output, ranks, piece.mesh.layout, wo.scalars_name);
      });
    } catch (const error&) {
      std::error_code ec;  // no half-written output: a failed run leaves no piece behind
      fs::remove(mine, ec);
      throw;
    }
  }
  st.seconds_write = MPI_Wtime() - t_write;

  // Stats to rank 0 (plain bytes: the struct is trivially copyable).
  static_assert(std::is_trivially_copyable_v<rank_stats>);
  std::vector<rank_stats> all(me == 0 ? std::size_t(ranks) : 0);
  MPI_Gather(&st, sizeof st, MPI_BYTE, all.data(), sizeof st, MPI_BYTE, 0, comm);
  std::int64_t sums[2] = {st.owned_points, st.triangles}, totals[2] = {0, 0};
  MPI_Reduce(sums, totals, 2, MPI_INT64_T, MPI_SUM, 0, comm);
  MPI_Barrier(comm);
  result.seconds_total = MPI_Wtime() - t_start;
  result.ranks = me == 0 ? std::move(all) : std::vector<rank_stats>{st};
  result.points = totals[0];
  result.triangles = totals[1];
  return result;
}

}  // namespace fleet::mpi
