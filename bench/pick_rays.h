// The rays the picking benchmarks shoot (bench/pick_vs_vtk.cpp, bench/pick_labels_vs_vtk.cpp).
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include "bench_util.h"
#include "fleet/smp.h"
#include "vtk_smp_shim.h"
#include "fleet/volume.h"

namespace fleet_bench {

/// --rays, --rounds (default @p rounds as given) and --threads, as both picking benchmarks take
/// them.
inline void add_pick_options(CLI::App& app, int& rays, int& rounds, int& threads,
                             const std::string& threads_help) {
  app.add_option("--rays", rays, "rays per round (default " + std::to_string(rays) + ")")
      ->check(CLI::Range(1, 1 << 24));
  app.add_option("--rounds", rounds,
                 "rounds; medians over them (default " + std::to_string(rounds) + ")")
      ->check(CLI::Range(1, 1000));
  app.add_option("--threads", threads, threads_help + " (default " + std::to_string(threads) + ")")
      ->check(CLI::Range(1, 1024));
}

/// Fleet's and VTK's thread counts for a picking benchmark: VTK sequential at 1 thread, else
/// its STDThread backend.
inline void use_pick_threads(int threads) {
  fleet::smp::set_num_threads(threads);
  if (threads == 1)
    vtk_smp_use("Sequential", 1);
  else
    vtk_smp_use("STDThread", threads);
}

struct ray3 {
  double o[3], d[3];
};

/// Rays from a sphere around the volume through random points of its middle half: most of them
/// meet the surface, after crossing a part of the volume as a user's pointer would.
inline std::vector<ray3> make_rays(const fleet::volume_view& v, int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  double c[3], ext = 0;
  for (int a = 0; a < 3; ++a) {
    const double len = (double(v.dims[a]) - 1) * v.spacing[a];
    c[a] = v.origin[a] + len / 2;
    ext += len * len;
  }
  ext = std::sqrt(ext);
  std::vector<ray3> rays(static_cast<std::size_t>(n));
  for (ray3& r : rays) {
    double s[3] = {g(rng), g(rng), g(rng)};
    const double l = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    for (int a = 0; a < 3; ++a) {
      r.o[a] = c[a] + s[a] / l * ext;
      const double target = c[a] + (u(rng) - 0.5) * 0.5 * ext / std::sqrt(3.0);
      r.d[a] = target - r.o[a];
    }
  }
  return rays;
}

}  // namespace fleet_bench
