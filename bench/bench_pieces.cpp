// Pieces of a volume too large for one machine, measured one at a time: a distributed run's time
// per rank is its piece's time, so measuring real pieces of the big volume (generated box by box,
// data_gen::make_field_box, never the whole) predicts the run on a cluster without guessing.
//
//   bench_pieces --field gyroid --periods 64 --dims 4096,4096,4096 --pieces 512
//                --decompose block --sample 8 --threads 2 --reps 3   (one line)
//
// For each sampled piece (evenly spread over the piece indices, first and last included) it
// prints the cells, the samples and bytes a rank reads (halo included), the generation time, the
// median contour time (contour_piece, normals on) and the output; then the slowest piece, which
// bounds the run's extraction time with one rank per piece.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "bench_util.h"

#include "fleet/data_gen.h"
#include "fleet/distributed.h"
#include "fleet/smp.h"

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

int main(int argc, char** argv) {
  fleet::data_gen::field_params p;
  p.kind = fleet::data_gen::field_kind::gyroid;
  p.periods = 64;
  p.dims = {4096, 4096, 4096};
  int pieces = 512, sample = 8, threads = 0, reps = 3;
  auto how = fleet::distributed::decomposition::block;
  double value = 0;
  fleet::cli::app app(
      "Pieces of a volume too large for one machine, generated and contoured one at a "
      "time: what one rank of a distributed run does.",
      "bench_pieces");
  fleet::cli::add_field_kind_option(app, "--field", p.kind,
                                    std::string(fleet::cli::kFieldKinds) + " (default gyroid)");
  app.add_option("--periods", p.periods, "gyroid periods across the volume (default 64)")
      ->check(fleet::cli::finite_number())
      ->type_name("P");
  fleet::cli::add_three_option(app, "--dims", p.dims, "the whole volume (default 4096,4096,4096)",
                               true)
      ->type_name("NX,NY,NZ");
  app.add_option("--pieces", pieces, "pieces of the volume (default 512)")
      ->check(fleet::cli::integer_in(1, 1 << 24));
  fleet::cli::add_parsed_option(
      app, "--decompose", how,
      [](const std::string& s) { return fleet::distributed::parse_decomposition(s); },
      "slab | block (default block)")
      ->type_name("HOW");
  app.add_option("--sample", sample, "pieces measured, spread evenly (default 8)")
      ->check(fleet::cli::integer_in(1, 1 << 24));
  app.add_option("--threads", threads, "threads (default: all)")
      ->check(fleet::cli::integer_in(0, 1024));
  app.add_option("--reps", reps, "repetitions per piece (default 3)")
      ->check(fleet::cli::integer_in(1, 1000));
  const CLI::Option* value_opt =
      app.add_option("--value", value, "iso value (default: the field's suggested one)")
          ->check(fleet::cli::finite_number())
          ->type_name("V");
  if (const auto status = fleet_bench::parse(app, argc, argv)) return *status;
  const bool have_value = value_opt->count() > 0;
  try {
    if (threads > 0) fleet::smp::set_num_threads(threads);
    if (!have_value) value = fleet::data_gen::suggested_iso_value(p);
    const auto parts = fleet::distributed::decompose(p.dims, pieces, how);
    std::printf("# %s %lldx%lldx%lld (periods %g), %d %s pieces, value %g, %d threads, "
                "median of %d\n",
                fleet::data_gen::field_kind_name(p.kind), (long long)p.dims[0],
                (long long)p.dims[1], (long long)p.dims[2], p.periods, pieces,
                fleet::distributed::decomposition_name(how), value, fleet::smp::max_threads(),
                reps);
    std::printf("piece  cells           read_samples  read_MiB  gen_s  contour_ms  points     "
                "triangles  Mtri/s\n");
    fleet::contour_options o;
    o.values = {value};
    double slowest = 0, sum = 0;
    std::int64_t tris_total = 0;
    const int k = std::max(1, std::min(sample, pieces));
    for (int s = 0; s < k; ++s) {
      const int idx = k == 1 ? 0 : int((long long)s * (pieces - 1) / (k - 1));
      const auto& piece = parts[std::size_t(idx)];
      const auto rb = piece.read_box(p.dims);
      double t0 = now();
      const auto vol = fleet::data_gen::make_field_box(p, rb.begin, rb.end);
      const double gen = now() - t0;
      std::vector<double> times;
      fleet::distributed::piece_mesh out;
      for (int r = 0; r < reps; ++r) {
        t0 = now();
        fleet::distributed::contour_piece(vol.view(), p.dims, piece, o, out);
        times.push_back(now() - t0);
      }
      std::sort(times.begin(), times.end());
      const double med = times[times.size() / 2];
      slowest = std::max(slowest, med);
      sum += med;
      tris_total += out.mesh.cell_count();
      std::printf("%5d  %4lldx%4lldx%4lld  %12lld  %8.1f  %5.2f  %10.1f  %9lld  %9lld  %6.1f\n",
                  idx, (long long)piece.cells.size(0), (long long)piece.cells.size(1),
                  (long long)piece.cells.size(2), (long long)rb.count(),
                  double(rb.count()) * double(fleet::scalar_type_size(p.type)) / 1048576.0, gen,
                  1e3 * med, (long long)out.mesh.point_count(), (long long)out.mesh.cell_count(),
                  double(out.mesh.cell_count()) / med / 1e6);
    }
    std::printf("# sampled pieces: mean %.1f ms, slowest %.1f ms; %.0f triangles per piece on "
                "average (all %d pieces: about %.2f G triangles)\n",
                1e3 * sum / k, 1e3 * slowest, double(tris_total) / k, pieces,
                double(tris_total) / k * pieces / 1e9);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_pieces: %s\n", e.what());
    return 1;
  }
  return 0;
}
