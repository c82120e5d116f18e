// Flying Edges 2D: the public entry point. Checks the input, then runs the driver
// (fe2d_driver_impl.h) compiled for the instruction set flying_edges_3d() would use.
#include "fleet/flying_edges_2d.h"

#include <cmath>
#include <limits>
#include <string>

#include "flying_edges/fe_pass_bench.h"
#include "flying_edges/isa.h"
#include "flying_edges/workspace_impl.h"

namespace fleet {

int image_normal_axis(const volume_view& image) noexcept {
  int normal = -1;
  for (int a = 0; a < 3; ++a) {
    if (image.dims[a] == 1) {
      if (normal >= 0) return -1;
      normal = a;
    } else if (image.dims[a] < 2) {
      return -1;
    }
  }
  return normal;
}

namespace {

int check_image(const volume_view& v, const contour_2d_options& opt) {
  v.validate();
  const int normal = image_normal_axis(v);
  if (normal < 0)
    throw error("fleet: flying_edges_2d needs an image one sample thick along exactly one axis "
                "and at least 2 samples along the other two (dims " + std::to_string(v.dims[0]) +
                " x " + std::to_string(v.dims[1]) + " x " + std::to_string(v.dims[2]) + ")");
  const std::int64_t row = v.dims[normal == 0 ? 1 : 0];
  if (row > std::numeric_limits<std::int32_t>::max() / 2)
    throw error("fleet: image rows too long for 32-bit per-row counts");
  if (opt.values.empty()) throw error("fleet: no contour values given");
  for (double x : opt.values)
    if (!std::isfinite(x)) throw error("fleet: contour values must be finite");
  return normal;
}

}  // namespace

contour_stats flying_edges_2d(const volume_view& image, const contour_2d_options& options,
                              mesh_sink& sink, contour_workspace* workspace) {
  const int normal = check_image(image, options);
  contour_workspace temporary;
  contour_workspace::impl& ws = workspace ? workspace->get() : temporary.get();
  ws.previous.valid = false;  // its scratch now holds a 2D run's
#if FLEET_HAVE_AVX2_PATH
  switch (detail::selected_isa()) {
    case detail::isa::avx512: return detail::avx512::run_2d(image, normal, options, sink, ws);
    case detail::isa::avx2: return detail::avx2::run_2d(image, normal, options, sink, ws);
    default: break;
  }
#endif
  return detail::generic::run_2d(image, normal, options, sink, ws);
}

// Beside flying_edges_2d() so that the passes alone get the same checks and the same copy.
std::unique_ptr<detail::fe_passes> detail::make_fe2d_passes(const volume_view& image,
                                                            const contour_2d_options& options,
                                                            mesh_sink& sink) {
  const int normal = check_image(image, options);
  if (options.values.size() != 1)
    throw error("fleet: the passes run alone take exactly one contour value");
#if FLEET_HAVE_AVX2_PATH
  switch (selected_isa()) {
    case isa::avx512: return avx512::make_fe2d_passes(image, normal, options, sink);
    case isa::avx2: return avx2::make_fe2d_passes(image, normal, options, sink);
    default: break;
  }
#endif
  return generic::make_fe2d_passes(image, normal, options, sink);
}

}  // namespace fleet
