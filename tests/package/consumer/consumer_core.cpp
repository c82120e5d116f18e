// Contours a sphere through the installed fleet::core and checks the output: more than a
// thousand triangles, every point within 0.1 of the radius.
#include <cmath>
#include <cstdio>
#include <vector>

#include "sphere_field.h"
#include <fleet/flying_edges.h>
#include <fleet/smp.h>

int main() {
  const long n = 32;
  std::vector<float> s = sphere_distance(n);
  fleet::volume_view v;
  v.data = s.data();
  v.dims = {n, n, n};
  fleet::contour_options o;
  o.values = {10.0};
  fleet::triangle_mesh m;
  fleet::flying_edges_3d(v, o, m);
  double worst = 0;
  for (long p = 0; p < m.point_count(); ++p) {
    const double x = m.points[3 * p] - 15.5, y = m.points[3 * p + 1] - 15.5, z = m.points[3 * p + 2] - 15.5;
    worst = std::fmax(worst, std::fabs(std::sqrt(x * x + y * y + z * z) - 10.0));
  }
  std::printf("consumer_core: %ld points, %ld triangles, worst radius error %.3f, backend %s\n",
              long(m.point_count()), long(m.cell_count()),
              worst, fleet::smp::backend_name(fleet::smp::current_backend()));
  return m.cell_count() > 1000 && worst < 0.1 ? 0 : 1;
}
