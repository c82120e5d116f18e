// fleet-mpi: Fleet's extraction over MPI ranks. Run it under mpirun:
//   mpirun -np 4 fleet-mpi INPUT -o surface.pvtp --value 80
//   mpirun -np 4 fleet-mpi --gen tangle --dims 512,512,512 --value 0 -o tangle.pvtp
// Each rank reads (or generates) only its piece plus a one-sample halo; see mpi_run.h.
#include <mpi.h>

#include <cstdio>
#include <fstream>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/input_options.h"
#include "cli/options.h"
#include "fleet/smp.h"
#include "mpi/mpi_run.h"

namespace {

using fleet::cli::usage_error;

/// What the command line sets beside the run's options.
struct command_line {
  fleet::mpi::run_options run;
  fleet::data_gen::field_params field;
  const CLI::Option* gen = nullptr;  // --gen, to tell whether it was given
  std::string stats;
  bool quiet = false;
};

/// Adds fleet-mpi's options to @p app, bound to @p c.
void add_options(CLI::App& app, command_line& c) {
  fleet::mpi::run_options& o = c.run;
  app.description(
      "Contours a volume on N MPI ranks: each reads only its piece (plus a one-sample\n"
      "halo) and extracts the cells it owns; the union is exactly the surface one\n"
      "process makes (same points, normals and triangles, no duplicates, no cracks).\n"
      "Run it as: mpirun -np N fleet-mpi (INPUT | --gen KIND --dims NX,NY,NZ) --value V");
  app.add_option("INPUT", o.input.path,
                 ".vti, .pvti, raw (+ .json sidecar) and .nii are read in pieces; other formats "
                 "fleet contour reads are read whole on every rank and cropped");
  c.gen = fleet::cli::add_field_kind_option(
      app, "--gen", c.field.kind,
      "generate the field instead (each rank its own samples): " +
          std::string(fleet::cli::kFieldKinds) +
          "; with --dims NX,NY,NZ, --type T, --periods P, --seed S, --spacing SX,SY,SZ, "
          "--origin OX,OY,OZ");
  // --dims, --type, --spacing and --origin describe a raw file, or with --gen the field.
  fleet::cli::add_input_options(app, o.input.read);
  fleet::cli::add_field_detail_options(app, c.field);

  const std::string contouring = "contouring";
  app.add_option("--value", o.contour.values, "contour value (repeatable; at least one)")
      ->check(fleet::cli::finite_number())
      ->allow_extra_args(false)
      ->type_name("V")
      ->group(contouring);
  app.add_flag_callback(
         "--no-normals", [&o] { o.contour.compute_normals = false; }, "no Normals array")
      ->group(contouring);
  app.add_flag("--gradients", o.contour.compute_gradients, "a Gradients array")->group(contouring);
  app.add_flag_callback(
         "--no-scalars", [&o] { o.contour.compute_scalars = false; }, "no scalars array")
      ->group(contouring);
  fleet::cli::add_parsed_option(
      app, "--decompose", o.how,
      [](const std::string& s) { return fleet::distributed::parse_decomposition(s); },
      "slab (along z, the default) | block (a grid of blocks)")
      ->type_name("HOW")
      ->group(contouring);
  fleet::cli::add_smp_options(app, o.backend, o.threads);
  app.get_option("--backend")
      ->description("SMP backend per rank: sequential, openmp, tbb")
      ->group(contouring);
  app.get_option("--threads")->description("SMP threads per rank")->group(contouring);

  const std::string output = "output";
  app.add_option("-o,--output", o.output,
                 "FILE.pvtp: one .vtp piece per rank (FILE_RANK.vtp beside it) with vtkGhostType "
                 "(1 = a point another rank owns) and GlobalPointIds (the grid edge of each "
                 "point); with --gather, any mesh file (.vtp .ply .stl .obj .vtk .gltf .glb)")
      ->type_name("FILE")
      ->group(output);
  app.add_flag("--gather", o.gather, "rank 0 welds the pieces into one file (-o FILE)")
      ->group(output);
  app.add_option("--stats", c.stats, "per-rank piece, bytes read and times, as JSON")
      ->type_name("FILE.json")
      ->group(output);
  app.add_flag("-q", c.quiet, "no per-rank table on stdout")->group(output);
}

/// The checks across options, after parsing. @throw usage_error.
void finish(command_line& c) {
  fleet::mpi::run_options& o = c.run;
  const bool have_input = !o.input.path.empty();
  if (c.gen->count() > 0) {
    if (have_input) throw usage_error("give an input file or --gen, not both");
    if (!o.input.read.raw_dims) throw usage_error("--gen needs --dims NX,NY,NZ");
    c.field.dims = *o.input.read.raw_dims;
    o.input.read.raw_dims.reset();
    c.field.type = o.input.read.raw_type;
    c.field.spacing = o.input.read.raw_spacing;
    c.field.origin = o.input.read.raw_origin;
    o.input.field = c.field;
  } else if (!have_input) {
    throw usage_error("no input (a file, or --gen KIND --dims NX,NY,NZ)");
  }
  if (o.contour.values.empty()) throw usage_error("no contour value (--value V)");
  if (o.gather && o.output.empty()) throw usage_error("--gather needs -o FILE");
}

void write_stats(const std::string& path, const fleet::mpi::run_options& o,
                 const fleet::mpi::run_result& r, int threads) {
  using json = nlohmann::ordered_json;
  auto triple = [](const auto& v) { return json::array({v[0], v[1], v[2]}); };
  json per_rank = json::array();
  for (const auto& s : r.ranks)
    per_rank.push_back({{"rank", s.rank},
                        {"cells_begin", triple(s.cells.begin)},
                        {"cells_end", triple(s.cells.end)},
                        {"cells", s.cells.count()},
                        {"samples_read", s.samples_read},
                        {"bytes_read", s.bytes_read},
                        {"seconds_read", s.seconds_read},
                        {"seconds_contour", s.seconds_contour},
                        {"seconds_write", s.seconds_write},
                        {"points", s.points},
                        {"owned_points", s.owned_points},
                        {"triangles", s.triangles}});
  const json doc = {{"ranks", r.ranks.size()},
                    {"threads_per_rank", threads},
                    {"decomposition", fleet::distributed::decomposition_name(o.how)},
                    {"dims", triple(r.dims)},
                    {"partial_reads", r.partial_reads},
                    {"seconds_total", r.seconds_total},
                    {"points", r.points},
                    {"triangles", r.triangles},
                    {"per_rank", per_rank}};
  std::ofstream f(path + ".tmp");
  f << doc.dump(2) << '\n';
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
  command_line c;
  fleet::cli::app app("", "fleet-mpi");
  add_options(app, c);
  // Every rank parses the same arguments, so every rank stops here together; rank 0 reports.
  std::optional<int> stop = fleet::cli::parse_command_line(app, argc, argv, rank == 0);
  if (!stop) {
    try {
      finish(c);
    } catch (const usage_error& e) {
      stop = fleet::cli::report_usage_error("fleet-mpi", e.what(), rank == 0);
    }
  }
  if (stop) {
    MPI_Finalize();
    return *stop;
  }
  const fleet::mpi::run_options& o = c.run;
  const std::string& stats = c.stats;
  const bool quiet = c.quiet;
  int status = 0;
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
