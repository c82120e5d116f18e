// label_surfaces and label_contours_2d on every backend and thread count against the sequential
// backend, bitwise, without VTK: the file that the thread-sanitizer build (tsan-core, no VTK)
// runs over the label core's parallel passes (pass 1's shared bitmap of labels, pass 2's chunks,
// pass 3's blocks, pass 4's rows, the shared-boundary form).
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "fleet/data_gen.h"
#include "fleet/label_surfaces.h"
#include "fleet/smp.h"

namespace {

bool same_bits(const fleet::triangle_mesh& a, const fleet::triangle_mesh& b) {
  auto eq = [](const auto& x, const auto& y) {
    return x.size() == y.size() &&
           (x.size() == 0 || std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0);
  };
  return eq(a.points, b.points) && eq(a.normals, b.normals) && eq(a.gradients, b.gradients) &&
         eq(a.scalars, b.scalars) && eq(a.cells, b.cells) && eq(a.cells64, b.cells64) &&
         eq(a.cell_labels, b.cell_labels);
}

void expect_same_everywhere(const fleet::volume_view& v, const fleet::label_options& o,
                            bool image) {
  auto run = [&](fleet::triangle_mesh& m) {
    return image ? fleet::label_contours_2d(v, o, m) : fleet::label_surfaces(v, o, m);
  };
  fleet::triangle_mesh ref;
  fleet::label_surfaces_result want;
  {
    fleet::smp::scoped_backend seq(fleet::smp::backend::sequential);
    want = run(ref);
  }
  ASSERT_GT(ref.cell_count(), 0);
  for (auto b : fleet::smp::available_backends())
    for (int threads : {1, 2, 3}) {
      fleet::smp::scoped_backend scope(b, threads);
      fleet::triangle_mesh m;
      const auto got = run(m);
      const std::string what = std::string(fleet::smp::backend_name(b)) + " x" +
                               std::to_string(threads);
      EXPECT_TRUE(same_bits(m, ref)) << what;
      EXPECT_EQ(got.labels, want.labels) << what;
      EXPECT_EQ(got.point_offsets, want.point_offsets) << what;
      EXPECT_EQ(got.cell_offsets, want.cell_offsets) << what;
    }
}

TEST(LabelThreads, PerLabelSurfacesAreTheSequentialBitsOnEveryBackend) {
  // Enough rows for many chunks and blocks; 8- and 32-bit maps (the bitmap and the sorted lists
  // of labels present).
  for (auto type : {fleet::scalar_type::uint8, fleet::scalar_type::int32}) {
    const auto vol = fleet::data_gen::make_voronoi_labels({45, 40, 36}, 60, 4, type);
    fleet::label_options o;
    o.compute_gradients = true;
    expect_same_everywhere(vol.view(), o, false);
    o.select = fleet::label_selection::range;
    o.range_first = 10;
    o.range_last = 30;
    expect_same_everywhere(vol.view(), o, false);
  }
}

TEST(LabelThreads, SharedBoundariesAreTheSequentialBitsOnEveryBackend) {
  const auto vol = fleet::data_gen::make_voronoi_labels({40, 37, 33}, 50, 9);
  fleet::label_options o;
  o.shared_boundaries = true;
  expect_same_everywhere(vol.view(), o, false);
}

TEST(LabelThreads, ImageContoursAreTheSequentialBitsOnEveryBackend) {
  const auto vol = fleet::data_gen::make_voronoi_labels({300, 200, 1}, 80, 2);
  expect_same_everywhere(vol.view(), fleet::label_options{}, true);
}

}  // namespace
