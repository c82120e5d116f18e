// fleet-mpi: Fleet's extraction over MPI ranks. Run it under mpirun:
//   mpirun -np 4 fleet-mpi INPUT -o surface.pvtp --value 80
//   mpirun -np 4 fleet-mpi --gen tangle --dims 512,512,512 --value 0 -o tangle.pvtp
// Each rank reads (or generates) only its piece plus a one-sample halo; see mpi_run.h.
#include <mpi.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <string_view>

#include "cli/commands.h"
#include "cli/input_options.h"
#include "fleet/smp.h"
#include "mpi/mpi_run.h"

namespace {

using fleet::cli::usage_error;

void usage(std::FILE* out) {
  std::fprintf(out,
               "usage: mpirun -np N fleet-mpi (INPUT | --gen KIND --dims NX,NY,NZ) --value V [options]\n"
               "\n"
               "Contours a volume on N MPI ranks: each reads only its piece (plus a one-sample\n"
               "halo) and extracts the cells it owns; the union is exactly the surface one\n"
               "process makes (same points, normals and triangles, no duplicates, no cracks).\n"
               "\n"
               "input:\n"
               "  INPUT                 .vti, .pvti, raw (+ .json sidecar) and .nii are read in\n"
               "                        pieces; other formats fleet contour reads are read whole\n"
               "                        on every rank and cropped\n"
               "  --gen KIND            generate the field instead (each rank its own samples):\n"
               "                        sphere, gyroid, tangle, wavelet, marschner_lobb, noise,\n"
               "                        shepp_logan; with --dims NX,NY,NZ, --type T, --periods P,\n"
               "                        --seed S, --spacing SX,SY,SZ, --origin OX,OY,OZ\n");
  fleet::cli::print_input_options_help(out);
  std::fprintf(out,
               "\n"
               "contouring:\n"
               "  --value V             contour value (repeatable; at least one)\n"
               "  --no-normals          no Normals array\n"
               "  --gradients           a Gradients array\n"
               "  --no-scalars          no scalars array\n"
               "  --decompose slab|block  slabs along z (default) or a grid of blocks\n"
               "  --backend B           SMP backend per rank: sequential, openmp, tbb\n"
               "  --threads T           SMP threads per rank\n"
               "\n"
               "output:\n"
               "  -o FILE.pvtp          one .vtp piece per rank (FILE_RANK.vtp beside it) with\n"
               "                        vtkGhostType (1 = a point another rank owns) and\n"
               "                        GlobalPointIds (the grid edge of each point)\n"
               "  --gather -o FILE      rank 0 welds the pieces into one file (.vtp .ply .stl .obj\n"
               "                        .vtk .gltf)\n"
               "  --stats FILE.json     per-rank piece, bytes read and times, as JSON\n"
               "  -q                    no per-rank table on stdout\n");
}

void parse(int argc, char** argv, fleet::mpi::run_options& o, std::string& stats, bool& quiet) {
  bool have_input = false;
  fleet::data_gen::field_params field;
  bool gen = false;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    auto next = [&]() -> const char* {
      if (i + 1 >= argc) throw usage_error(std::string(a) + " needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      usage(stdout);
      std::exit(0);
    } else if (fleet::cli::parse_input_option(argc, argv, i, o.input.read)) {
      // --dims, --type, --spacing and --origin describe a raw file, or with --gen the field.
    } else if (a == "--gen") {
      try {
        field.kind = fleet::data_gen::parse_field_kind(next());
      } catch (const fleet::error& e) {
        throw usage_error(e.what());
      }
      gen = true;
    } else if (a == "--periods") {
      field.periods = fleet::cli::parse_number(std::string(a), next());
    } else if (a == "--seed") {
      field.seed = std::uint64_t(fleet::cli::parse_integer(std::string(a), next(), 0, LONG_MAX));
    } else if (a == "--value") {
      o.contour.values.push_back(fleet::cli::parse_number(std::string(a), next()));
    } else if (a == "--no-normals") {
      o.contour.compute_normals = false;
    } else if (a == "--gradients") {
      o.contour.compute_gradients = true;
    } else if (a == "--no-scalars") {
      o.contour.compute_scalars = false;
    } else if (a == "--decompose") {
      try {
        o.how = fleet::distributed::parse_decomposition(next());
      } catch (const fleet::error& e) {
        throw usage_error(e.what());
      }
    } else if (a == "--backend") {
      o.backend = next();
    } else if (a == "--threads") {
      o.threads = int(fleet::cli::parse_integer(std::string(a), next(), 1, 1024));
    } else if (a == "-o" || a == "--output") {
      o.output = next();
    } else if (a == "--gather") {
      o.gather = true;
    } else if (a == "--stats") {
      stats = next();
    } else if (a == "-q") {
      quiet = true;
    } else if (!a.empty() && a[0] == '-') {
      throw usage_error("unknown option '" + std::string(a) + "' (see fleet-mpi --help)");
    } else if (!have_input) {
      o.input.path = std::string(a);
      have_input = true;
    } else {
      throw usage_error("unexpected argument '" + std::string(a) + "'");
    }
  }
  if (gen) {
    if (have_input) throw usage_error("give an input file or --gen, not both");
    if (!o.input.read.raw_dims) throw usage_error("--gen needs --dims NX,NY,NZ");
    field.dims = *o.input.read.raw_dims;
    o.input.read.raw_dims.reset();
    field.type = o.input.read.raw_type;
    field.spacing = o.input.read.raw_spacing;
    field.origin = o.input.read.raw_origin;
    o.input.field = field;
  } else if (!have_input) {
    throw usage_error("no input (a file, or --gen KIND --dims NX,NY,NZ)");
  }
  if (o.contour.values.empty()) throw usage_error("no contour value (--value V)");
  if (o.gather && o.output.empty()) throw usage_error("--gather needs -o FILE");
}

void write_stats(const std::string& path, const fleet::mpi::run_options& o,
                 const fleet::mpi::run_result& r, int threads) {
  std::ofstream f(path + ".tmp");
  f << "{\n  \"ranks\": " << r.ranks.size() << ",\n  \"threads_per_rank\": " << threads
    << ",\n  \"decomposition\": \"" << fleet::distributed::decomposition_name(o.how)
    << "\",\n  \"dims\": [" << r.dims[0] << ", " << r.dims[1] << ", " << r.dims[2]
    << "],\n  \"partial_reads\": " << (r.partial_reads ? "true" : "false")
    << ",\n  \"seconds_total\": " << r.seconds_total << ",\n  \"points\": " << r.points
    << ",\n  \"triangles\": " << r.triangles << ",\n  \"per_rank\": [\n";
  for (std::size_t n = 0; n < r.ranks.size(); ++n) {
    const auto& s = r.ranks[n];
    f << "    {\"rank\": " << s.rank << ", \"cells_begin\": [" << s.cells.begin[0] << ", "
      << s.cells.begin[1] << ", " << s.cells.begin[2] << "], \"cells_end\": [" << s.cells.end[0]
      << ", " << s.cells.end[1] << ", " << s.cells.end[2] << "], \"cells\": " << s.cells.count()
      << ", \"samples_read\": " << s.samples_read << ", \"bytes_read\": " << s.bytes_read
      << ", \"seconds_read\": " << s.seconds_read << ", \"seconds_contour\": " << s.seconds_contour
      << ", \"seconds_write\": " << s.seconds_write << ", \"points\": " << s.points
      << ", \"owned_points\": " << s.owned_points << ", \"triangles\": " << s.triangles << "}"
      << (n + 1 < r.ranks.size() ? ",\n" : "\n");
  }
  f << "  ]\n}\n";
  f.close();
  if (!f || std::rename((path + ".tmp").c_str(), path.c_str()) != 0) {
    std::remove((path + ".tmp").c_str());
    throw fleet::error("fleet-mpi: cannot write '" + path + "'");
  }
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  fleet::mpi::run_options o;
  std::string stats;
  bool quiet = false;
  int status = 0;
  try {
    parse(argc, argv, o, stats, quiet);
  } catch (const usage_error& e) {
    // Every rank parses the same arguments, so every rank stops here together.
    if (rank == 0) std::fprintf(stderr, "fleet-mpi: %s (see fleet-mpi --help)\n", e.what());
    MPI_Finalize();
    return 2;
  }
  try {
    const fleet::mpi::run_result r = fleet::mpi::run(MPI_COMM_WORLD, o);
    if (rank == 0) {
      const int threads = o.threads > 0 ? o.threads : fleet::smp::max_threads();
      if (!quiet) {
        std::printf("fleet-mpi: %d ranks x %d threads, %s, volume %lldx%lldx%lld, %s reads\n",
                    ranks, threads, fleet::distributed::decomposition_name(o.how),
                    (long long)r.dims[0], (long long)r.dims[1], (long long)r.dims[2],
                    r.partial_reads ? "partial" : "whole-file");
        std::printf("rank  cells            read MiB  read ms  contour ms  write ms  points  "
                    "owned  triangles\n");
        for (const auto& s : r.ranks)
          std::printf("%4d  %4lldx%4lldx%4lld  %8.1f  %7.1f  %10.1f  %8.1f  %6lld  %5lld  %9lld\n",
                      s.rank, (long long)s.cells.size(0), (long long)s.cells.size(1),
                      (long long)s.cells.size(2), double(s.bytes_read) / 1048576.0,
                      1e3 * s.seconds_read, 1e3 * s.seconds_contour, 1e3 * s.seconds_write,
                      (long long)s.points, (long long)s.owned_points, (long long)s.triangles);
        std::printf("total: %lld points, %lld triangles in %.1f ms%s%s\n", (long long)r.points,
                    (long long)r.triangles, 1e3 * r.seconds_total,
                    o.output.empty() ? "" : "; wrote ", o.output.c_str());
      }
      if (!stats.empty()) write_stats(stats, o, r, threads);
    }
  } catch (const std::exception& e) {
    if (rank == 0) std::fprintf(stderr, "fleet-mpi: %s\n", e.what());
    status = 1;
  }
  MPI_Finalize();
  return status;
}
