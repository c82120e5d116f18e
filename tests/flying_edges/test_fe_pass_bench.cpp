// The passes of Flying Edges run alone (src/flying_edges/fe_pass_bench.h, the entry point of
// bench_flying_edges): prepared, and after each pass repeated with the restores the header asks
// for, they must give exactly the surface of a whole flying_edges_3d() / flying_edges_2d() call,
// in every instruction-set copy (the baseline, AVX2 and the best the CPU has). Otherwise the
// per-pass benchmarks would time other work.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "fleet/flying_edges.h"
#include "fleet/flying_edges_2d.h"
#include "fleet/smp.h"
#include "flying_edges/fe_pass_bench.h"
#include "flying_edges/isa.h"

namespace {

using fleet::triangle_mesh;
using fleet::volume_view;

template <class Buffer>
bool same(const Buffer& x, const Buffer& y) {
  return x.size() == y.size() &&
         (x.size() == 0 || std::memcmp(x.data(), y.data(), x.size() * sizeof(x.data()[0])) == 0);
}

void expect_same_mesh(const triangle_mesh& got, const triangle_mesh& want,
                      const std::string& where) {
  EXPECT_EQ(got.point_count(), want.point_count()) << where;
  EXPECT_EQ(got.cell_count(), want.cell_count()) << where;
  EXPECT_TRUE(same(got.points, want.points)) << where;
  EXPECT_TRUE(same(got.normals, want.normals)) << where;
  EXPECT_TRUE(same(got.cells, want.cells)) << where;
}

/// Runs every pass alone, twice each, with the restores fe_passes documents, and checks the
/// surface after each pass 4.
void exercise(fleet::detail::fe_passes& p, const triangle_mesh& mesh, const triangle_mesh& want,
              const std::string& where) {
  expect_same_mesh(mesh, want, where + " prepared");
  p.generate();
  p.generate();
  expect_same_mesh(mesh, want, where + " pass 4 twice");
  p.classify();
  p.classify();
  p.recount();
  p.generate();
  expect_same_mesh(mesh, want, where + " pass 1 twice");
  p.count();
  p.count();
  p.recount();
  p.generate();
  expect_same_mesh(mesh, want, where + " pass 2 twice");
  for (int n = 0; n < 2; ++n) {
    p.restore_counts();
    p.prefix_sums_and_allocate();
  }
  p.generate();
  expect_same_mesh(mesh, want, where + " pass 3 twice");
  EXPECT_EQ(p.points(), want.point_count()) << where;
  EXPECT_EQ(p.cells(), want.cell_count()) << where;
}

std::vector<float> gyroidish(std::int64_t nx, std::int64_t ny, std::int64_t nz) {
  std::vector<float> s(static_cast<std::size_t>(nx * ny * nz));
  for (std::int64_t k = 0; k < nz; ++k)
    for (std::int64_t j = 0; j < ny; ++j)
      for (std::int64_t i = 0; i < nx; ++i)
        s[static_cast<std::size_t>((k * ny + j) * nx + i)] = static_cast<float>(
            std::sin(0.31 * i) * std::cos(0.23 * j) + std::sin(0.27 * j) * std::cos(0.19 * k) +
            std::sin(0.21 * k) * std::cos(0.33 * i));
  return s;
}

volume_view view_of(const std::vector<float>& s, std::int64_t nx, std::int64_t ny,
                    std::int64_t nz) {
  volume_view v;
  v.data = s.data();
  v.type = fleet::scalar_type::float32;
  v.dims = {nx, ny, nz};
  v.spacing = {0.5, 0.75, 1.25};
  return v;
}

class PassesAlone : public ::testing::TestWithParam<fleet::detail::isa> {
protected:
  void SetUp() override { fleet::detail::set_isa(GetParam()); }
  void TearDown() override { fleet::detail::set_isa(fleet::detail::isa::best); }
};

TEST_P(PassesAlone, Flying3DGivesTheWholeCallsSurface) {
  const auto s = gyroidish(131, 47, 39);  // rows longer than two words, and a partial word
  const volume_view v = view_of(s, 131, 47, 39);
  for (bool normals : {false, true})
    for (int threads : {1, 2}) {
      fleet::smp::scoped_backend scope(fleet::smp::current_backend(), threads);
      fleet::contour_options o;
      o.values = {0.2};
      o.compute_normals = normals;
      o.compute_scalars = false;
      triangle_mesh want, got;
      fleet::flying_edges_3d(v, o, want);
      ASSERT_GT(want.cell_count(), 1000);
      auto p = fleet::detail::make_fe3d_passes(v, o, got);
      exercise(*p, got, want,
               std::string("normals ") + (normals ? "on" : "off") + ", threads " +
                   std::to_string(threads));
    }
}

TEST_P(PassesAlone, Flying2DGivesTheWholeCallsSurface) {
  const auto s = gyroidish(203, 157, 1);
  const volume_view v = view_of(s, 203, 157, 1);
  for (int threads : {1, 2}) {
    fleet::smp::scoped_backend scope(fleet::smp::current_backend(), threads);
    fleet::contour_2d_options o;
    o.values = {0.2};
    triangle_mesh want, got;
    fleet::flying_edges_2d(v, o, want);
    ASSERT_GT(want.cell_count(), 100);
    auto p = fleet::detail::make_fe2d_passes(v, o, got);
    exercise(*p, got, want, "threads " + std::to_string(threads));
  }
}

TEST_P(PassesAlone, EmptySurfaceIsFine) {
  const auto s = gyroidish(40, 30, 20);
  fleet::contour_options o;
  o.values = {100.0};
  triangle_mesh want, got;
  fleet::flying_edges_3d(view_of(s, 40, 30, 20), o, want);
  auto p = fleet::detail::make_fe3d_passes(view_of(s, 40, 30, 20), o, got);
  exercise(*p, got, want, "empty");
  EXPECT_EQ(p->cells(), 0);
}

std::string isa_name(const ::testing::TestParamInfo<fleet::detail::isa>& p) {
  return p.param == fleet::detail::isa::generic ? "generic"
         : p.param == fleet::detail::isa::avx2  ? "avx2"
                                                : "best";
}

INSTANTIATE_TEST_SUITE_P(Isa, PassesAlone,
                         ::testing::Values(fleet::detail::isa::generic, fleet::detail::isa::avx2,
                                           fleet::detail::isa::best),
                         isa_name);

TEST(PassesAloneInput, IsCheckedAsTheWholeCall) {
  const auto s = gyroidish(20, 20, 20);
  triangle_mesh m;
  fleet::contour_options o;
  o.values = {0.1, 0.2};
  EXPECT_THROW(fleet::detail::make_fe3d_passes(view_of(s, 20, 20, 20), o, m), fleet::error);
  o.values = {};
  EXPECT_THROW(fleet::detail::make_fe3d_passes(view_of(s, 20, 20, 20), o, m), fleet::error);
  o.values = {0.1};
  EXPECT_THROW(fleet::detail::make_fe3d_passes(view_of(s, 20, 20, 1), o, m), fleet::error);
  fleet::contour_2d_options o2;
  o2.values = {0.1};
  EXPECT_THROW(fleet::detail::make_fe2d_passes(view_of(s, 20, 20, 20), o2, m), fleet::error);
}

}  // namespace
