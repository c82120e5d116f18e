// Run under mpirun at 1 to 4 ranks (tests/mpi/CMakeLists.txt): the union of the ranks' pieces
// against the single-process extraction of the whole volume, for slab and block decompositions,
// volumes whose size no rank count divides, generated pieces and pieces read from raw, .vti,
// .pvti and .nii files. Exits 0 when every check holds; each failure prints a line on rank 0.
#include <mpi.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPImageDataWriter.h>
#include <vtkXMLPPolyDataReader.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkFloatArray.h>

#include "fleet/data_gen.h"
#include "fleet/distributed.h"
#include "fleet/flying_edges.h"
#include "io/volume_reader.h"
#include "io/volume_writer.h"
#include "mpi/mpi_run.h"

namespace {

namespace dist = fleet::distributed;
namespace fs = std::filesystem;

int rank = 0, ranks = 1, failures = 0;

void check(bool ok, const std::string& what) {
  int all = ok ? 1 : 0, every = 0;
  MPI_Allreduce(&all, &every, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (!every) {
    ++failures;
    if (rank == 0) std::printf("FAIL [%d ranks] %s\n", ranks, what.c_str());
  }
}

using tri = std::array<std::int64_t, 3>;
tri canonical(tri t) {
  std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
  return t;
}

/// The whole volume's surface, with edge ids (the reference every rank count must give).
fleet::triangle_mesh whole_surface(const fleet::volume_view& v, const fleet::contour_options& o) {
  fleet::contour_options w = o;
  w.compute_edge_ids = true;
  fleet::triangle_mesh m;
  fleet::flying_edges_3d(v, w, m);
  return m;
}

/// Welded pieces equal the whole: same points per edge id (bitwise coordinates and normals),
/// same oriented triangles.
bool equal_by_edges(const fleet::triangle_mesh& a, const fleet::triangle_mesh& b, std::string& why) {
  if (a.point_count() != b.point_count() || a.cell_count() != b.cell_count()) {
    why = "counts " + std::to_string(a.point_count()) + "/" + std::to_string(a.cell_count()) +
          " vs " + std::to_string(b.point_count()) + "/" + std::to_string(b.cell_count());
    return false;
  }
  std::map<std::int64_t, std::int64_t> at;
  for (std::int64_t n = 0; n < b.point_count(); ++n) at[b.edge_ids[std::size_t(n)]] = n;
  for (std::int64_t n = 0; n < a.point_count(); ++n) {
    const auto it = at.find(a.edge_ids[std::size_t(n)]);
    if (it == at.end()) { why = "a point on an edge the whole has not"; return false; }
    const std::size_t s = std::size_t(n), r = std::size_t(it->second);
    if (std::memcmp(&a.points[3 * s], &b.points[3 * r], 12) != 0) { why = "coordinates differ"; return false; }
    if (a.layout.normals && std::memcmp(&a.normals[3 * s], &b.normals[3 * r], 12) != 0) {
      why = "normals differ";
      return false;
    }
  }
  std::multiset<tri> ta, tb;
  for (std::int64_t c = 0; c < a.cell_count(); ++c)
    ta.insert(canonical({a.edge_ids[std::size_t(a.cell_vertex(c, 0))], a.edge_ids[std::size_t(a.cell_vertex(c, 1))],
                         a.edge_ids[std::size_t(a.cell_vertex(c, 2))]}));
  for (std::int64_t c = 0; c < b.cell_count(); ++c)
    tb.insert(canonical({b.edge_ids[std::size_t(b.cell_vertex(c, 0))], b.edge_ids[std::size_t(b.cell_vertex(c, 1))],
                         b.edge_ids[std::size_t(b.cell_vertex(c, 2))]}));
  if (ta != tb) { why = "triangles differ"; return false; }
  return true;
}

/// Generated pieces, gathered and welded on rank 0, against the whole volume made on rank 0.
void generated_pieces(const fleet::data_gen::field_params& p, double iso, dist::decomposition how) {
  const std::string name = std::string(fleet::data_gen::field_kind_name(p.kind)) + " " +
                           dist::decomposition_name(how);
  std::vector<dist::piece> parts;
  try {
    parts = dist::decompose(p.dims, ranks, how);
  } catch (const fleet::error&) {
    return;  // fewer cell layers than ranks: nothing to test at this count
  }
  const dist::piece& me = parts[std::size_t(rank)];
  const dist::box rb = me.read_box(p.dims);
  const fleet::data_gen::volume piece_samples = fleet::data_gen::make_field_box(p, rb.begin, rb.end);
  fleet::contour_options o;
  o.values = {iso};
  dist::piece_mesh pm;
  dist::contour_piece(piece_samples.view(), p.dims, me, o, pm);
  const fleet::triangle_mesh welded = fleet::mpi::gather_weld(MPI_COMM_WORLD, pm);
  std::string why;
  bool ok = true;
  if (rank == 0) {
    const fleet::data_gen::volume whole = fleet::data_gen::make_field(p);
    ok = equal_by_edges(welded, whole_surface(whole.view(), o), why);
  }
  check(ok, name + ": welded pieces vs the whole volume: " + why);
}

/// Triangles as coordinate triples (floats, bitwise), for comparing files.
std::multiset<std::array<float, 9>> coordinate_triangles(vtkPolyData* pd) {
  std::multiset<std::array<float, 9>> out;
  vtkNew<vtkIdList> ids;
  vtkCellArray* polys = pd->GetPolys();
  polys->InitTraversal();
  while (polys->GetNextCell(ids)) {
    std::array<std::array<float, 3>, 3> v{};
    for (int c = 0; c < 3; ++c) {
      double x[3];
      pd->GetPoint(ids->GetId(c), x);
      v[std::size_t(c)] = {float(x[0]), float(x[1]), float(x[2])};
    }
    std::rotate(v.begin(), std::min_element(v.begin(), v.end()), v.end());
    std::array<float, 9> t{};
    for (int c = 0; c < 9; ++c) t[std::size_t(c)] = v[std::size_t(c / 3)][std::size_t(c % 3)];
    out.insert(t);
  }
  return out;
}

std::multiset<std::array<float, 9>> coordinate_triangles(const fleet::triangle_mesh& m) {
  std::multiset<std::array<float, 9>> out;
  for (std::int64_t c = 0; c < m.cell_count(); ++c) {
    std::array<std::array<float, 3>, 3> v{};
    for (int k = 0; k < 3; ++k) {
      const std::size_t p = std::size_t(m.cell_vertex(c, k));
      v[std::size_t(k)] = {m.points[3 * p], m.points[3 * p + 1], m.points[3 * p + 2]};
    }
    std::rotate(v.begin(), std::min_element(v.begin(), v.end()), v.end());
    std::array<float, 9> t{};
    for (int k = 0; k < 9; ++k) t[std::size_t(k)] = v[std::size_t(k / 3)][std::size_t(k % 3)];
    out.insert(t);
  }
  return out;
}

/// fleet-mpi's run() on a file: the .pvtp's pieces less their ghost points, and the gathered
/// file, against the whole volume read in one piece; and each rank read only about its piece.
void file_run(const std::string& path, const fleet::volume_view& whole, double iso,
              dist::decomposition how, bool expect_partial) {
  const std::string name = fs::path(path).filename().string() + " " + dist::decomposition_name(how);
  fleet::mpi::run_options o;
  o.input.path = path;
  o.contour.values = {iso};
  o.how = how;
  o.threads = 1;
  const std::string dir = fs::path(path).parent_path().string();
  for (bool gather : {false, true}) {
    o.gather = gather;
    o.output = dir + "/out_" + std::to_string(ranks) + (gather ? ".vtp" : ".pvtp");
    fleet::mpi::run_result r;
    std::string err;
    try {
      r = fleet::mpi::run(MPI_COMM_WORLD, o);
    } catch (const std::exception& e) {
      err = e.what();
    }
    check(err.empty(), name + ": run failed: " + err);
    if (!err.empty()) return;
    bool ok = true;
    std::string why;
    if (rank == 0) {
      const fleet::triangle_mesh ref = whole_surface(whole, o.contour);
      vtkSmartPointer<vtkPolyData> pd;
      if (gather) {
        vtkNew<vtkXMLPolyDataReader> rd;
        rd->SetFileName(o.output.c_str());
        rd->Update();
        pd = rd->GetOutput();
        ok = pd->GetNumberOfPoints() == ref.point_count();
        why = "gathered file has " + std::to_string(pd->GetNumberOfPoints()) + " points, whole " +
              std::to_string(ref.point_count());
      } else {
        vtkNew<vtkXMLPPolyDataReader> rd;
        rd->SetFileName(o.output.c_str());
        rd->Update();
        pd = rd->GetOutput();
        vtkDataArray* ghost = pd->GetPointData()->GetArray("vtkGhostType");
        vtkDataArray* gid = pd->GetPointData()->GetGlobalIds();
        std::int64_t owned = 0;
        std::set<std::int64_t> owned_ids;
        for (vtkIdType n = 0; ghost && n < pd->GetNumberOfPoints(); ++n)
          if (ghost->GetComponent(n, 0) == 0) {
            ++owned;
            if (gid) owned_ids.insert(std::int64_t(gid->GetComponent(n, 0)));
          }
        const std::set<std::int64_t> ref_ids(ref.edge_ids.begin(), ref.edge_ids.end());
        ok = ghost && gid && owned == ref.point_count() && owned_ids == ref_ids;
        why = "owned points of the .pvtp are not the whole's (" + std::to_string(owned) + " vs " +
              std::to_string(ref.point_count()) + ")";
      }
      if (ok && pd->GetNumberOfCells() != ref.cell_count()) {
        ok = false;
        why = "triangle count " + std::to_string(pd->GetNumberOfCells());
      }
      if (ok && coordinate_triangles(pd) != coordinate_triangles(ref)) {
        ok = false;
        why = "the triangles' coordinates differ from the whole's";
      }
      // Partial reads: no rank reads more than its box (plus headers) when several share the file.
      if (ok && expect_partial && ranks > 1) {
        const std::uint64_t file = fs::file_size(path);
        for (const auto& s : r.ranks)
          if (s.bytes_read >= file) {
            ok = false;
            why = "rank " + std::to_string(s.rank) + " read " + std::to_string(s.bytes_read) +
                  " bytes of a " + std::to_string(file) + "-byte file";
          }
      }
      if (ok && r.points != ref.point_count()) {
        ok = false;
        why = "run() counted " + std::to_string(r.points) + " points";
      }
    }
    check(ok, name + (gather ? " --gather: " : " .pvtp: ") + why);
  }
}

/// A rank that cannot read its piece makes every rank fail with its message, and leaves no file.
void errors_reach_every_rank(const std::string& dir) {
  fleet::mpi::run_options o;
  o.input.path = dir + "/missing.raw";
  o.contour.values = {0};
  o.output = dir + "/never.pvtp";
  std::string err;
  try {
    fleet::mpi::run(MPI_COMM_WORLD, o);
  } catch (const fleet::error& e) {
    err = e.what();
  }
  check(err.find("does not exist") != std::string::npos, "a missing file: '" + err + "'");
  check(!fs::exists(o.output) && !fs::exists(fleet::mpi::piece_path(o.output, rank)),
        "a failed run left output behind");
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  using fleet::data_gen::field_kind;
  try {
    for (auto how : {dist::decomposition::slab, dist::decomposition::block}) {
      fleet::data_gen::field_params p;
      p.dims = {37, 29, 31};  // no rank count from 2 to 4 divides the cells evenly on every axis
      for (field_kind k : {field_kind::tangle, field_kind::sphere, field_kind::noise}) {
        p.kind = k;
        generated_pieces(p, fleet::data_gen::suggested_iso_value(p), how);
      }
      p.kind = field_kind::shepp_logan;  // integer samples equal to the iso value (ties)
      p.type = fleet::scalar_type::int16;
      p.spacing = {0.5, 1.25, 2.0};
      p.origin = {-3, 7, 1.5};
      generated_pieces(p, fleet::data_gen::to_stored_value(p, 0.2), how);
    }

    // Files: rank 0 writes them, every rank reads its piece.
    const std::string dir = (fs::temp_directory_path() / ("fleet_mpi_test_" + std::to_string(ranks))).string();
    fleet::data_gen::field_params p;
    p.kind = field_kind::gyroid;
    p.periods = 3;
    p.dims = {41, 35, 33};
    p.spacing = {1.0, 0.75, 1.5};
    const fleet::data_gen::volume whole = fleet::data_gen::make_field(p);
    if (rank == 0) {
      fs::remove_all(dir);
      fs::create_directories(dir);
      fleet::io::write_volume(dir + "/g.raw", whole.view());
      fleet::io::write_volume(dir + "/g.vti", whole.view());
      fleet::io::write_volume(dir + "/g.nii", whole.view());
      vtkNew<vtkImageData> img;  // a .pvti in 3 piece files
      img->SetDimensions(int(p.dims[0]), int(p.dims[1]), int(p.dims[2]));
      img->SetSpacing(p.spacing.data());
      vtkNew<vtkFloatArray> a;
      a->SetName("gyroid");
      a->SetArray(const_cast<float*>(static_cast<const float*>(whole.data())), whole.sample_count(), 1);
      img->GetPointData()->SetScalars(a);
      vtkNew<vtkXMLPImageDataWriter> w;
      w->SetInputData(img);
      w->SetFileName((dir + "/g.pvti").c_str());
      w->SetNumberOfPieces(3);
      w->SetStartPiece(0);
      w->SetEndPiece(2);
      w->Write();
    }
    MPI_Barrier(MPI_COMM_WORLD);
    for (auto how : {dist::decomposition::slab, dist::decomposition::block}) {
      file_run(dir + "/g.raw", whole.view(), 0.3, how, true);
      // VTK reads a small compressed .vti in more than one pass: partial reads are not checked.
      file_run(dir + "/g.vti", whole.view(), 0.3, how, false);
      file_run(dir + "/g.pvti", whole.view(), 0.3, how, false);
      // NIfTI places the volume by its qform; the whole read is the reference there.
      const fleet::io::volume nii = fleet::io::read_volume(dir + "/g.nii");
      file_run(dir + "/g.nii", nii.view, 0.3, how, true);
    }
    errors_reach_every_rank(dir);
    MPI_Barrier(MPI_COMM_WORLD);
    if (rank == 0 && failures == 0) fs::remove_all(dir);
  } catch (const std::exception& e) {
    std::printf("FAIL [rank %d of %d] exception: %s\n", rank, ranks, e.what());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  if (rank == 0) std::printf("%s: %d failure(s) at %d ranks\n", failures ? "FAILED" : "PASSED", failures, ranks);
  MPI_Finalize();
  return failures ? 1 : 0;
}
