// Interactive slices (fleet/slice_session.h): a hand sweeping a plane through a volume, one
// request a frame (11.1 ms apart), with the frame budget picking the coarse factor; then the
// same sweep with every step waited for (the step's full cut). Reports, per size: the factor each
// request got, the request-to-coarse-cut latency (median, max), the coarse cut's own time, the
// full cut's latency, and direct fleet::cut_plane calls on the same planes for reference (same
// process, same volume, same thread count).
//
//   bench_slice_session [--sizes 256,512] [--threads 2] [--steps 100] [--budget-ms 11.1]
//                       [--field wavelet]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "bench_util.h"
#include "fleet/data_gen.h"
#include "fleet/plane_cut.h"
#include "fleet/slice_session.h"
#include "fleet/smp.h"

namespace {

using fleet_bench::median;
using vec3 = std::array<double, 3>;

double max_of(const std::vector<double>& v) {
  return v.empty() ? 0 : *std::max_element(v.begin(), v.end());
}

/// The plane of sweep step @p i of @p n: an oblique plane through the volume's centre, moved along
/// its normal across the middle 60% of the volume and tilting a little, as a hand does.
void sweep_plane(const fleet::data_gen::volume& v, int i, int n, vec3& origin, vec3& normal) {
  const double t = n > 1 ? double(i) / (n - 1) : 0.5;
  normal = {0.3 + 0.1 * std::sin(6.28 * t), 0.5, 0.81};
  const double len = std::sqrt(normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]);
  for (double& c : normal) c /= len;
  double half = 0;
  for (int a = 0; a < 3; ++a) {
    const double c = v.origin()[a] +
                     (double(v.extent_begin()[a]) + 0.5 * double(v.dims()[a] - 1)) * v.spacing()[a];
    origin[a] = c;
    half = std::max(half, 0.5 * double(v.dims()[a] - 1) * std::abs(v.spacing()[a]));
  }
  const double s = (t - 0.5) * 1.2 * half;
  for (int a = 0; a < 3; ++a) origin[a] += s * normal[a];
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes{256, 512};
  int threads = 2, steps = 100;
  double budget_ms = 11.1;
  auto kind = fleet::data_gen::field_kind::wavelet;
  fleet::cli::app app("Interactive slices: a plane swept one request a frame, the frame budget "
                      "picking the coarse factor, the full cut following.",
                      "bench_slice_session");
  app.add_option("--sizes", sizes, "samples per axis (default 256,512)")->delimiter(',');
  app.add_option("--threads", threads, "threads (default 2)")->check(fleet::cli::integer_in(0, 1024));
  app.add_option("--steps", steps, "plane positions in the sweep (default 100)")
      ->check(fleet::cli::integer_in(2, 100000));
  app.add_option("--budget-ms", budget_ms, "frame budget (default 11.1)")
      ->check(fleet::cli::number_above(0, 10000));
  fleet::cli::add_field_kind_option(app, "--field", kind,
                                    std::string(fleet::cli::kFieldKinds) + " (default wavelet)");
  if (const auto status = fleet_bench::parse(app, argc, argv)) return *status;
  if (threads > 0) fleet::smp::set_num_threads(threads);
  const double frame = budget_ms / 1e3;
  std::printf("# %s, %d steps, budget %.1f ms, %s x%d\n", fleet::data_gen::field_kind_name(kind),
              steps, budget_ms, fleet::smp::backend_name(fleet::smp::current_backend()),
              fleet::smp::max_threads());
  for (int n : sizes) {
    fleet::data_gen::field_params p;
    p.kind = kind;
    p.dims = {n, n, n};
    const fleet::data_gen::volume v = fleet::data_gen::make_field(p);
    std::vector<vec3> origins(steps), normals(steps);
    for (int i = 0; i < steps; ++i) sweep_plane(v, i, steps, origins[i], normals[i]);

    // Direct full-resolution cuts of the same planes (a reused mesh and workspace).
    std::vector<double> direct;
    double cells = 0;
    {
      fleet::triangle_mesh m;
      fleet::plane_cut_workspace ws;
      for (int i = 0; i < steps; ++i) {
        fleet::plane_cut_options o;
        o.origin = origins[i];
        o.normal = normals[i];
        const auto st = fleet::cut_plane(v.view(), o, m, &ws);
        direct.push_back(st.seconds_total * 1e3);
        cells = std::max(cells, double(st.cells));
      }
    }

    fleet::slice_options so;
    so.frame_budget = frame;
    const auto t_make = fleet_bench::clock_type::now();
    fleet::slice_session s(v.view(), so);
    const double make_ms =
        std::chrono::duration<double, std::milli>(fleet_bench::clock_type::now() - t_make).count();

    // Paced: one request a frame; at the start of the next frame, whatever latest() has.
    std::map<int, int> factors;
    std::vector<double> coarse_latency, coarse_cut, full_latency;
    int shown_late = 0;
    for (int i = 0; i < steps; ++i) {
      const auto t0 = fleet_bench::clock_type::now();
      s.request(origins[i], normals[i]);
      std::this_thread::sleep_until(t0 + std::chrono::duration<double>(frame));
      if (auto r = s.latest()) {
        ++factors[r->rate[0]];
        coarse_latency.push_back(r->latency_seconds * 1e3);
        coarse_cut.push_back(r->stats.seconds_total * 1e3);
        if (r->generation != std::uint64_t(i + 1)) ++shown_late;
      } else {
        ++shown_late;
      }
    }
    s.wait(10.0);
    // Each step waited for: the full cut's latency from its request.
    for (int i = 0; i < steps; i += std::max(1, steps / 20)) {
      const std::uint64_t g = s.request(origins[i], normals[i]);
      std::optional<fleet::slice_result> r;
      do r = s.wait(10.0);
      while (r && !(r->generation == g && r->full_resolution()));
      if (r) full_latency.push_back(r->latency_seconds * 1e3);
    }
    std::printf("%d^3 (%.0f cut triangles at most; session made in %.0f ms):\n", n, cells, make_ms);
    std::printf("  direct cut_plane, full resolution: median %.2f ms, max %.2f ms\n",
                median(direct), max_of(direct));
    std::printf("  paced, one request a frame: factors");
    for (auto [k, c] : factors) std::printf(" k=%d x%d", k, c);
    std::printf("; request to first cut: median %.2f ms, max %.2f ms (the cut itself median %.2f, "
                "max %.2f ms); %d of %d frames showed an older plane or none\n",
                median(coarse_latency), max_of(coarse_latency), median(coarse_cut),
                max_of(coarse_cut), shown_late, steps);
    std::printf("  request to full-resolution cut (step waited for): median %.2f ms, max %.2f ms "
                "over %zu\n",
                median(full_latency), max_of(full_latency), full_latency.size());
  }
  return 0;
}
