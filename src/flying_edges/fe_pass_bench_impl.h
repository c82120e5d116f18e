// The passes of Flying Edges 2D and 3D alone (fe_pass_bench.h), for one instruction set:
// compiled in fe_isa_*.cpp with both drivers, inside the same namespace and target pragma, so
// that each pass here is the drivers' own code. Internal.
#pragma once

#include <algorithm>
#include <memory>
#include <vector>

#include "flying_edges/fe2d_driver_impl.h"
#include "flying_edges/fe3d_driver_impl.h"
#include "flying_edges/fe_pass_bench.h"

FLEET_FE_TARGET_BEGIN

namespace fleet::detail::FLEET_FE_ISA {
namespace {

/// fe_passes over a driver (fe3d_driver or fe2d_driver, which name their passes alike).
template <class Driver, class Options>
class driver_passes final : public fe_passes {
public:
  /// @p plane: the volume, or the image relabelled by image_as_plane(). Runs passes 1 to 4 once.
  driver_passes(const volume_view& plane, const Options& options, mesh_sink& sink)
      : options_(options), sink_(sink) {
    layout_ = driver_.bind_input(plane, options_);  // keeps a pointer to options_, not options
    driver_.bind_scratch(ws_);
    using T = std::remove_cv_t<std::remove_pointer_t<decltype(driver_.c.s)>>;
    set_threshold<T>(driver_.c, options_.values[0]);
    samples_ = driver_.c.nx * driver_.c.ny * driver_.c.nz;
    counts_.resize(static_cast<std::size_t>(driver_.c.ny * driver_.c.nz));
    recount();
    generate();
  }

  void classify() override { driver_.classify(); }
  void count() override { driver_.count_rows(); }
  void prefix_sums_and_allocate() override {
    const auto [points, cells] = driver_.prefix_sums();
    layout_.points = points;
    layout_.cells = cells;
    allocate_output(driver_, sink_, layout_);
    points_ = points;
    cells_ = cells;
  }
  void restore_counts() override { std::copy(counts_.begin(), counts_.end(), driver_.c.tri_base); }
  void generate() override {
    if (points_ > 0) driver_.generate_rows();  // as a whole call: no buffers to write otherwise
  }
  void recount() override {
    driver_.classify();
    driver_.count_rows();
    std::copy(driver_.c.tri_base, driver_.c.tri_base + counts_.size(), counts_.begin());
    prefix_sums_and_allocate();
  }

private:
  Options options_;
  mesh_sink& sink_;
  Driver driver_;
  contour_workspace::impl ws_;
  mesh_layout layout_;
  std::vector<std::int64_t> counts_;  // pass 2's per-row triangle (segment) counts
};

}  // namespace

std::unique_ptr<fe_passes> make_fe3d_passes(const volume_view& volume,
                                            const contour_options& options, mesh_sink& sink) {
  return visit_scalar_type(volume.type, [&](auto tag) -> std::unique_ptr<fe_passes> {
    using T = typename decltype(tag)::type;
    return std::make_unique<driver_passes<fe3d_driver<T>, contour_options>>(volume, options, sink);
  });
}

std::unique_ptr<fe_passes> make_fe2d_passes(const volume_view& image, int normal_axis,
                                            const contour_2d_options& options, mesh_sink& sink) {
  return visit_scalar_type(image.type, [&](auto tag) -> std::unique_ptr<fe_passes> {
    using T = typename decltype(tag)::type;
    return std::make_unique<driver_passes<fe2d_driver<T>, contour_2d_options>>(
        image_as_plane(image, normal_axis), options, sink);
  });
}

}  // namespace fleet::detail::FLEET_FE_ISA

FLEET_FE_TARGET_END
