// Pieces of a volume (fleet/distributed.h) against the whole volume: edge ids against the crossed
// grid edges found by brute force, halo normals, and the union of every decomposition against
// the single extraction of the whole volume.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <vector>

#include "fleet/data_gen.h"
#include "fleet/distributed.h"
#include "fleet/flying_edges.h"

namespace {

namespace dist = fleet::distributed;
using fleet::contour_options;
using fleet::triangle_mesh;
using fleet::volume_view;

/// The whole volume's samples in a read box, copied into a contiguous buffer of its own (as a
/// rank that read only its box would hold them), placed as the whole volume is.
struct box_copy {
  std::vector<std::byte> bytes;
  volume_view view;
};

box_copy copy_box(const volume_view& whole, const dist::box& b) {
  box_copy c;
  const std::size_t ts = fleet::scalar_type_size(whole.type);
  c.bytes.resize(static_cast<std::size_t>(b.count()) * ts);
  const auto inc = whole.effective_increments();
  std::size_t at = 0;
  for (std::int64_t k = b.begin[2]; k < b.end[2]; ++k)
    for (std::int64_t j = b.begin[1]; j < b.end[1]; ++j)
      for (std::int64_t i = b.begin[0]; i < b.end[0]; ++i, at += ts)
        std::memcpy(&c.bytes[at],
                    static_cast<const std::byte*>(whole.data) +
                        (i * inc[0] + j * inc[1] + k * inc[2]) * static_cast<std::int64_t>(ts),
                    ts);
  c.view = whole;
  c.view.data = c.bytes.data();
  c.view.increments = {0, 0, 0};
  for (int a = 0; a < 3; ++a) {
    c.view.dims[a] = b.size(a);
    c.view.extent_begin[a] = whole.extent_begin[a] + b.begin[a];
  }
  return c;
}

/// A triangle as its three global edge ids, rotated so the smallest comes first (orientation
/// kept).
using tri = std::array<std::int64_t, 3>;
tri canonical(tri t) {
  std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
  return t;
}

std::multiset<tri> triangles_by_edge(const triangle_mesh& m) {
  std::multiset<tri> out;
  for (std::int64_t c = 0; c < m.cell_count(); ++c)
    out.insert(canonical({m.edge_ids[std::size_t(m.cell_vertex(c, 0))],
                          m.edge_ids[std::size_t(m.cell_vertex(c, 1))],
                          m.edge_ids[std::size_t(m.cell_vertex(c, 2))]}));
  return out;
}

bool same_bits(const float* a, const float* b, int n) { return std::memcmp(a, b, 4 * n) == 0; }

TEST(Pieces, EdgeIdsAreTheCrossedGridEdges) {
  fleet::data_gen::field_params p;
  p.kind = fleet::data_gen::field_kind::gyroid;
  p.periods = 2;
  p.dims = {23, 19, 17};
  const auto vol = fleet::data_gen::make_field(p);
  const volume_view v = vol.view();
  contour_options o;
  o.values = {0.2};
  o.compute_edge_ids = true;
  triangle_mesh m;
  fleet::flying_edges_3d(v, o, m);
  ASSERT_TRUE(m.layout.edge_ids);
  std::set<std::int64_t> crossed;
  for (std::int64_t k = 0; k < p.dims[2]; ++k)
    for (std::int64_t j = 0; j < p.dims[1]; ++j)
      for (std::int64_t i = 0; i < p.dims[0]; ++i)
        for (int a = 0; a < 3; ++a) {
          std::int64_t q[3] = {i, j, k};
          if (++q[a] >= p.dims[a]) continue;
          if ((vol.value(i, j, k) >= 0.2) != (vol.value(q[0], q[1], q[2]) >= 0.2))
            crossed.insert(3 * (i + p.dims[0] * (j + p.dims[1] * k)) + a);
        }
  const std::set<std::int64_t> got(m.edge_ids.begin(), m.edge_ids.end());
  EXPECT_EQ(got.size(), std::size_t(m.point_count())) << "an edge id is repeated";
  EXPECT_EQ(got, crossed);
  // And each point lies on its edge.
  for (std::int64_t n = 0; n < m.point_count(); ++n) {
    const std::int64_t e = m.edge_ids[std::size_t(n)], a = e % 3, lin = e / 3;
    const double s[3] = {double(lin % p.dims[0]), double((lin / p.dims[0]) % p.dims[1]),
                         double(lin / (p.dims[0] * p.dims[1]))};
    for (int r = 0; r < 3; ++r) {
      const double x = m.points[std::size_t(3 * n + r)];
      if (r == a) {
        EXPECT_GE(x, s[r] - 1e-6);
        EXPECT_LE(x, s[r] + 1 + 1e-6);
      } else {
        EXPECT_EQ(x, s[r]);
      }
    }
  }
}

/// Runs every piece of a decomposition and checks that the union is the whole volume's surface:
/// the owned points are exactly the whole's points, bitwise (coordinates, normals, gradients,
/// scalars), ghosts are owned elsewhere, the triangles are the whole's, and weld() rebuilds it.
void expect_union_is_whole(const volume_view& whole, const contour_options& o, int pieces,
                           dist::decomposition how) {
  SCOPED_TRACE(std::to_string(pieces) + " " + dist::decomposition_name(how) + "s");
  contour_options wo = o;
  wo.compute_edge_ids = true;
  triangle_mesh ref;
  if (o.values.size() == 1) {
    fleet::flying_edges_3d(whole, wo, ref);
  } else {  // global ids of value n are offset by n * (3 * samples), as contour_piece does
    ASSERT_EQ(o.values.size(), 2u);
    triangle_mesh a, b;
    wo.values = {o.values[0]};
    fleet::flying_edges_3d(whole, wo, a);
    wo.values = {o.values[1]};
    fleet::flying_edges_3d(whole, wo, b);
    for (auto& e : b.edge_ids) e += 3 * whole.sample_count();
    std::vector<const dist::piece_mesh*> two;
    dist::piece_mesh pa, pb;
    pa.mesh = std::move(a);
    pb.mesh = std::move(b);
    pa.ghost.resize(std::size_t(pa.mesh.point_count()));
    pb.ghost.resize(std::size_t(pb.mesh.point_count()));
    std::fill(pa.ghost.begin(), pa.ghost.end(), 0);
    std::fill(pb.ghost.begin(), pb.ghost.end(), 0);
    ref = dist::weld({&pa, &pb});
  }
  std::map<std::int64_t, std::int64_t> ref_index;
  for (std::int64_t n = 0; n < ref.point_count(); ++n) ref_index[ref.edge_ids[std::size_t(n)]] = n;

  const auto parts = dist::decompose(whole.dims, pieces, how);
  ASSERT_EQ(parts.size(), std::size_t(pieces));
  std::vector<dist::piece_mesh> out(parts.size());
  std::map<std::int64_t, int> owner;
  std::multiset<tri> tris;
  for (std::size_t n = 0; n < parts.size(); ++n) {
    const box_copy c = copy_box(whole, parts[n].read_box(whole.dims));
    dist::contour_piece(c.view, whole.dims, parts[n], o, out[n]);
    const triangle_mesh& m = out[n].mesh;
    const std::size_t ss = m.layout.scalars ? fleet::scalar_type_size(m.layout.scalars_type) : 0;
    for (std::int64_t q = 0; q < m.point_count(); ++q) {
      const std::size_t s = std::size_t(q);
      const auto it = ref_index.find(m.edge_ids[s]);
      ASSERT_NE(it, ref_index.end()) << "a piece made a point the whole volume does not have";
      const std::size_t r = std::size_t(it->second);
      // Ghost copies too: both pieces compute a seam point bitwise alike, so no crack.
      ASSERT_TRUE(same_bits(&m.points[3 * s], &ref.points[3 * r], 3)) << "point " << q;
      if (m.layout.normals) {
        ASSERT_TRUE(same_bits(&m.normals[3 * s], &ref.normals[3 * r], 3));
      }
      if (m.layout.gradients) {
        ASSERT_TRUE(same_bits(&m.gradients[3 * s], &ref.gradients[3 * r], 3));
      }
      if (ss) {
        ASSERT_EQ(std::memcmp(&m.scalars[ss * s], &ref.scalars[ss * r], ss), 0);
      }
      if (out[n].ghost[s] == 0) {
        ASSERT_TRUE(owner.emplace(m.edge_ids[s], int(n)).second) << "a point owned twice";
      }
    }
    for (const tri& t : triangles_by_edge(m)) tris.insert(t);
  }
  EXPECT_EQ(owner.size(), ref_index.size()) << "a point of the whole volume no piece owns";
  EXPECT_EQ(tris, triangles_by_edge(ref));

  std::vector<const dist::piece_mesh*> ptrs;
  for (const auto& pm : out) ptrs.push_back(&pm);
  const triangle_mesh welded = dist::weld(ptrs);
  EXPECT_EQ(welded.point_count(), ref.point_count());
  EXPECT_EQ(welded.cell_count(), ref.cell_count());
  EXPECT_EQ(triangles_by_edge(welded), triangles_by_edge(ref));
}

TEST(Pieces, DecompositionsCoverEveryCellOnceAndEvenly) {
  const std::array<std::int64_t, 3> dims{31, 20, 17};
  for (auto how : {dist::decomposition::slab, dist::decomposition::block})
    for (int n = 1; n <= 7; ++n) {
      const auto parts = dist::decompose(dims, n, how);
      ASSERT_EQ(parts.size(), std::size_t(n));
      std::int64_t cells = 0;
      std::array<std::int64_t, 3> smallest{1 << 30, 1 << 30, 1 << 30}, largest{0, 0, 0};
      for (const auto& p : parts) {
        cells += p.cells.count();
        for (int a = 0; a < 3; ++a) {
          smallest[a] = std::min(smallest[a], p.cells.size(a));
          largest[a] = std::max(largest[a], p.cells.size(a));
          EXPECT_LT(p.cells.begin[a], p.cells.end[a]);
          EXPECT_GE(p.read_box(dims).begin[a], 0);
          EXPECT_LE(p.read_box(dims).end[a], dims[a]);
        }
        for (const auto& q : parts) {  // boxes are disjoint
          if (&p == &q) continue;
          bool overlap = true;
          for (int a = 0; a < 3; ++a)
            overlap = overlap && p.cells.begin[a] < q.cells.end[a] && q.cells.begin[a] < p.cells.end[a];
          EXPECT_FALSE(overlap);
        }
      }
      EXPECT_EQ(cells, 30 * 19 * 16);
      for (int a = 0; a < 3; ++a)  // as even as integers allow on every axis
        EXPECT_LE(largest[a] - smallest[a], 1) << n << " pieces, axis " << a;
    }
  // Four blocks of a cube are cut across the two slow axes, not as four slabs.
  const auto four = dist::decompose({65, 65, 65}, 4, dist::decomposition::block);
  EXPECT_EQ(four[1].cells.begin[1], 32);
  EXPECT_EQ(four[2].cells.begin[2], 32);
  EXPECT_THROW(dist::decompose(dims, 17, dist::decomposition::slab), fleet::error);
  EXPECT_THROW(dist::decompose(dims, 0, dist::decomposition::block), fleet::error);
  EXPECT_THROW(dist::decompose({1, 5, 5}, 1, dist::decomposition::block), fleet::error);
  EXPECT_THROW(dist::parse_decomposition("cubes"), fleet::error);
}

TEST(Pieces, UnionOfEveryDecompositionIsTheWholeSurface) {
  using fleet::data_gen::field_kind;
  for (field_kind kind : {field_kind::tangle, field_kind::sphere, field_kind::noise}) {
    fleet::data_gen::field_params p;
    p.kind = kind;
    p.dims = {29, 26, 23};  // no piece count divides these evenly
    const auto vol = fleet::data_gen::make_field(p);
    contour_options o;
    o.values = {fleet::data_gen::suggested_iso_value(p)};
    o.compute_gradients = true;
    SCOPED_TRACE(fleet::data_gen::field_kind_name(kind));
    for (int n = 1; n <= 5; ++n)
      for (auto how : {dist::decomposition::slab, dist::decomposition::block})
        expect_union_is_whole(vol.view(), o, n, how);
  }
}

TEST(Pieces, UnionHoldsOnIntegerTiesRotatedPlacedVolumesAndSeveralValues) {
  fleet::data_gen::field_params p;
  p.kind = fleet::data_gen::field_kind::shepp_logan;  // piecewise constant: samples equal iso
  p.type = fleet::scalar_type::uint8;
  p.dims = {27, 30, 25};
  p.spacing = {0.7, 1.3, -0.9};
  p.origin = {3.0, -2.0, 10.5};
  p.extent_begin = std::array<std::int64_t, 3>{-7, 4, 11};
  const auto vol = fleet::data_gen::make_field(p);
  volume_view v = vol.view();
  const double c = std::cos(0.4), s = std::sin(0.4);
  v.direction = {c, -s, 0, s, c, 0, 0, 0, 1};
  contour_options o;
  o.values = {fleet::data_gen::to_stored_value(p, 0.2), fleet::data_gen::to_stored_value(p, 1.0)};
  o.compute_gradients = true;
  for (int n : {2, 3, 4})
    for (auto how : {dist::decomposition::slab, dist::decomposition::block})
      expect_union_is_whole(v, o, n, how);
}

TEST(Pieces, HaloGivesCentralDifferencesOnTheSeam) {
  // On a linear field every central difference is exact, one-sided ones too; on x^2 the one-sided
  // difference at a border is off by h, so without the halo a seam's normals would differ.
  fleet::data_gen::field_params p;
  p.kind = fleet::data_gen::field_kind::sphere;
  p.dims = {20, 20, 20};
  const auto vol = fleet::data_gen::make_field(p);
  const auto parts = dist::decompose(p.dims, 2, dist::decomposition::slab);
  const box_copy c = copy_box(vol.view(), parts[1].read_box(p.dims));
  contour_options o;
  o.values = {fleet::data_gen::suggested_iso_value(p)};
  dist::piece_mesh with;
  dist::contour_piece(c.view, p.dims, parts[1], o, with);
  // The same piece without its halo sample: a view of just its own samples.
  const box_copy bare = copy_box(vol.view(), parts[1].samples());
  contour_options ob = o;
  ob.compute_edge_ids = true;
  triangle_mesh without;
  fleet::flying_edges_3d(bare.view, ob, without);
  ASSERT_EQ(with.mesh.point_count(), without.point_count());
  int seam = 0, differ = 0;
  const std::int64_t plane = parts[1].cells.begin[2];
  for (std::int64_t q = 0; q < without.point_count(); ++q) {
    const std::int64_t lin = without.edge_ids[std::size_t(q)] / 3;
    if (lin / (p.dims[0] * p.dims[1]) != 0 || without.edge_ids[std::size_t(q)] % 3 == 2) continue;
    ++seam;  // on the piece's lower face (local k = 0), an x- or y-edge
    differ += !same_bits(&with.mesh.normals[3 * std::size_t(q)], &without.normals[3 * std::size_t(q)], 3);
  }
  EXPECT_GT(plane, 0);
  EXPECT_GT(seam, 10);
  EXPECT_EQ(differ, seam) << "one-sided and central differences agreed on every seam point";
}

}  // namespace
