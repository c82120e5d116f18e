// Uses the installed fleet::interactive alone: a progressive session on a sphere distance field
// gives its coarse surface at once and the full one from its thread; every point of both must lie
// within a sample spacing of the analytic sphere (the coarse one within its coarse spacing).
#include <cmath>
#include <cstdio>
#include <vector>

#include "sphere_field.h"
#include <fleet/interactive.h>

namespace {

double worst_radius_error(const fleet::triangle_mesh& m, double centre, double radius) {
  double worst = 0;
  for (long p = 0; p < m.point_count(); ++p) {
    const double x = m.points[3 * p] - centre, y = m.points[3 * p + 1] - centre,
                 z = m.points[3 * p + 2] - centre;
    worst = std::fmax(worst, std::fabs(std::sqrt(x * x + y * y + z * z) - radius));
  }
  return worst;
}

}  // namespace

int main() {
  const long n = 65;
  const double c = 32.0, r = 20.0;
  std::vector<float> s = sphere_distance(n);
  fleet::volume_view v;
  v.data = s.data();
  v.dims = {n, n, n};
  fleet::interactive_options io;
  io.preview_rate = {4, 4, 4};
  fleet::progressive_contour session(v, io);
  const fleet::interactive_result coarse = session.request(r);
  const auto full = session.wait(10.0);
  if (!full || !coarse.mesh || !full->mesh) {
    std::printf("consumer_interactive: no %s surface\n", full ? "coarse" : "full");
    return 1;
  }
  const double coarse_error = worst_radius_error(*coarse.mesh, c, r);
  const double full_error = worst_radius_error(*full->mesh, c, r);
  std::printf("consumer_interactive: coarse k=%d %ld triangles (worst %.3f), full %ld triangles "
              "(worst %.3f)\n",
              coarse.rate[0], long(coarse.mesh->cell_count()), coarse_error,
              long(full->mesh->cell_count()), full_error);
  const bool ok = coarse.rate[0] == 4 && full->full_resolution() &&
                  coarse.mesh->cell_count() > 100 && full->mesh->cell_count() > 1000 &&
                  coarse_error < 4.0 && full_error < 1.0;
  return ok ? 0 : 1;
}
