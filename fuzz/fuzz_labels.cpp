// Differential fuzz target for the label core (fleet/label_surfaces.h): decodes a small random
// label map (scalar type, dims, components, placement, a few label values among them the type's
// limits, -0 and +0, NaN and infinities in float maps), a selection (all, a list, a range), a
// background, normals, the SMP backend and thread count, and checks:
//  - each selected label's surface is the surface flying_edges_3d gives on that label's
//    indicator (1 where a sample holds the label, 0 elsewhere) at 0.5: the same triangles (as
//    sets of oriented vertex triples, to float rounding) and as many points, the label as every
//    point's scalar; so vtkDiscreteFlyingEdges3D's rule, through another core;
//  - the output is bitwise the sequential backend's, and, for a component of interleaved
//    samples, bitwise that of the same labels stored contiguously (the vector paths of passes 1
//    and 2 against the sample-by-sample ones);
//  - normals are unit or zero, no coordinate is NaN;
//  - with a point array interpolated (two components interleaved with a third value), the same
//    surface bit for bit, and each point's tuple the mean of the samples at the two ends of the
//    edge its position names (brute force).
// Any failed check aborts with a message, which libFuzzer reports as a crash.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <vector>

#include "fleet/flying_edges.h"
#include "fleet/label_surfaces.h"
#include "fleet/smp.h"
#include "fuzz_input.h"
#include "support/scalar_types.h"

namespace {

using fleet_fuzz::byte_reader;

[[noreturn]] void fail(const char* what, long long a = 0, long long b = 0) {
  fleet_fuzz::fail("fuzz_labels", what, a, b);
}

/// The label values a map draws from: small values, the type's limits, and in float maps -0,
/// +0, infinities and NaN.
template <class T>
T palette_value(std::uint32_t b) {
  if constexpr (std::is_floating_point_v<T>) {
    const T special[] = {std::numeric_limits<T>::quiet_NaN(),
                         -T(0),
                         T(0),
                         std::numeric_limits<T>::infinity(),
                         -std::numeric_limits<T>::max(),
                         std::numeric_limits<T>::max()};
    return b < 6 ? special[b] : static_cast<T>(int(b % 16) - 5);
  } else {
    if (b < 2) return b ? std::numeric_limits<T>::max() : std::numeric_limits<T>::min();
    return static_cast<T>(std::is_signed_v<T> ? int(b % 16) - 5 : int(b % 16));
  }
}

bool same_bytes(const fleet::triangle_mesh& a, const fleet::triangle_mesh& b) {
  auto eq = [](const auto& x, const auto& y) {
    return x.size() == y.size() &&
           (x.size() == 0 || std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0);
  };
  return eq(a.points, b.points) && eq(a.normals, b.normals) && eq(a.scalars, b.scalars) &&
         eq(a.cells, b.cells) && eq(a.cells64, b.cells64);
}

using triangle = std::array<float, 9>;

/// Triangles [c0, c1) of @p m as vertex positions, each rotated to start at its smallest vertex
/// (keeping its orientation), sorted.
std::vector<triangle> triangles_of(const fleet::triangle_mesh& m, std::int64_t c0,
                                   std::int64_t c1) {
  std::vector<triangle> out;
  for (std::int64_t c = c0; c < c1; ++c) {
    std::array<std::array<float, 3>, 3> v;
    for (int q = 0; q < 3; ++q) {
      const std::int64_t id = m.cell_vertex(c, q);
      FUZZ_CHECK(id >= 0 && id < m.point_count(), "a triangle's vertex id is out of range", c, id);
      for (int r = 0; r < 3; ++r) v[std::size_t(q)][std::size_t(r)] = m.points[3 * id + r];
    }
    const int first = int(std::min_element(v.begin(), v.end()) - v.begin());
    triangle t;
    for (int q = 0; q < 3; ++q)
      for (int r = 0; r < 3; ++r)
        t[std::size_t(3 * q + r)] = v[std::size_t((first + q) % 3)][std::size_t(r)];
    out.push_back(t);
  }
  std::sort(out.begin(), out.end());
  return out;
}

template <class T>
void run(byte_reader& in) {
  fleet::volume_view v;
  v.type = fleet::scalar_type_of<T>();
  v.components = 1 + int(in.next(2));
  v.component = int(in.next(2)) % v.components;
  // Rows long enough for several vectors of pass 1 and their tails.
  v.dims[0] = 2 + in.next(40);
  v.dims[1] = 2 + in.next(8);
  v.dims[2] = 2 + in.next(8);
  for (int a = 0; a < 3; ++a) {
    v.extent_begin[a] = std::int64_t(in.next(7)) - 3;
    v.origin[a] = double(in.next(5)) - 2.0;
    v.spacing[a] = (in.next(4) == 0 ? -1.0 : 1.0) * (0.5 + 0.25 * in.next(4));
  }
  if (in.next(4) == 0) v.direction = {0, 1, 0, 0, 0, -1, -1, 0, 0};  // a permutation

  std::vector<T> palette(1 + in.next(6));
  for (T& p : palette) p = palette_value<T>(in.next(256));
  const std::int64_t n = v.sample_count();
  std::vector<T> labels(static_cast<std::size_t>(n));
  for (T& s : labels) s = palette[in.next(std::uint32_t(palette.size()))];
  std::vector<T> samples(static_cast<std::size_t>(n * v.components));
  for (std::int64_t s = 0; s < n; ++s)
    for (int c = 0; c < v.components; ++c)
      samples[std::size_t(s * v.components + c)] =
          c == v.component ? labels[std::size_t(s)] : palette_value<T>(in.next(256));
  v.data = samples.data();

  fleet::label_options o;
  o.compute_normals = in.next(2);
  o.compute_scalars = true;
  switch (in.next(3)) {
    case 0: o.select = fleet::label_selection::all; break;
    case 1:  // the map's values, in any order and repeated, and one it may not hold
      o.select = fleet::label_selection::list;
      for (std::uint32_t k = 1 + in.next(4); k > 0; --k) {
        const T l = palette[in.next(std::uint32_t(palette.size()))];
        if (l == l) o.labels.push_back(double(l));
      }
      o.labels.push_back(double(int(in.next(16)) - 5));
      break;
    default: {  // between two of the map's values
      const double a = double(palette[in.next(std::uint32_t(palette.size()))]);
      const double b = double(palette[in.next(std::uint32_t(palette.size()))]);
      o.select = fleet::label_selection::range;
      o.range_first = a == a ? a : -1;
      o.range_last = b == b ? b : 1;
      if (o.range_last < o.range_first) std::swap(o.range_first, o.range_last);
    }
  }
  o.background = double(int(in.next(4)) - 1);

  const auto backends = fleet::smp::available_backends();
  const fleet::smp::backend backend = backends[in.next(std::uint32_t(backends.size()))];
  const int threads = 1 + int(in.next(3));

  fleet::triangle_mesh out, seq, flat;
  fleet::label_surfaces_result res;
  {
    fleet::smp::scoped_backend scope(backend, threads);
    res = fleet::label_surfaces(v, o, out);
  }
  {
    fleet::smp::scoped_backend scope(fleet::smp::backend::sequential, 1);
    fleet::label_surfaces(v, o, seq);
    fleet::volume_view w = v;
    w.data = labels.data();
    w.components = 1;
    w.component = 0;
    fleet::label_surfaces(w, o, flat);
  }
  FUZZ_CHECK(same_bytes(out, seq), "output differs from the sequential backend's", threads);
  FUZZ_CHECK(same_bytes(out, flat), "a component of interleaved samples differs from contiguous",
             v.components);
  FUZZ_CHECK(res.point_offsets.size() == res.labels.size() + 1 &&
                 res.cell_offsets.size() == res.labels.size() + 1,
             "offsets do not match the labels");
  for (std::int64_t p = 0; p < 3 * out.point_count(); ++p) {
    FUZZ_CHECK(std::isfinite(out.points[p]), "non-finite coordinate", p);
    if (o.compute_normals && p % 3 == 0) {
      const double len = std::hypot(out.normals[p], out.normals[p + 1], out.normals[p + 2]);
      FUZZ_CHECK(len == 0 || std::abs(len - 1) < 1e-5, "a normal is neither unit nor zero", p);
    }
  }

  // A point array: the same surface, each point's tuple its edge's mean.
  std::vector<float> attr(static_cast<std::size_t>(3 * n));
  for (float& a : attr) a = float(int(in.next(2001)) - 1000) * 0.125f;
  fleet::label_options oa = o;
  oa.interpolate = {{"attr", attr.data(), fleet::scalar_type::float32, 2,
                     {3, 3 * v.dims[0], 3 * v.dims[0] * v.dims[1]}}};
  fleet::triangle_mesh with;
  {
    fleet::smp::scoped_backend scope(backend, threads);
    fleet::label_surfaces(v, oa, with);
  }
  FUZZ_CHECK(same_bytes(with, out), "interpolating a point array changed the surface");
  FUZZ_CHECK(with.attributes.size() == 1, "no interpolated array");
  const float* got = reinterpret_cast<const float*>(with.attributes[0].data());
  for (std::int64_t p = 0; p < with.point_count(); ++p) {
    std::int64_t lo[3], hi[3];
    int half = 0;
    for (int c = 0; c < 3; ++c) {
      // The index from the position: D is orthogonal, so its inverse is its transpose.
      double u = 0;
      for (int r = 0; r < 3; ++r)
        u += v.direction[std::size_t(3 * r + c)] *
             (double(with.points[3 * p + r]) - v.origin[std::size_t(r)]);
      u = u / v.spacing[std::size_t(c)] - double(v.extent_begin[std::size_t(c)]);
      lo[c] = std::int64_t(std::floor(u + 1e-3));
      hi[c] = std::int64_t(std::ceil(u - 1e-3));
      half += lo[c] != hi[c];
      FUZZ_CHECK(lo[c] >= 0 && hi[c] < v.dims[c], "a point outside the volume", p, c);
    }
    FUZZ_CHECK(half == 1, "a point that is not an edge's midpoint", p, half);
    const std::int64_t s0 = lo[0] + v.dims[0] * (lo[1] + v.dims[1] * lo[2]);
    const std::int64_t s1 = hi[0] + v.dims[0] * (hi[1] + v.dims[1] * hi[2]);
    for (int c = 0; c < 2; ++c) {
      const double a0 = attr[std::size_t(3 * s0 + c)], a1 = attr[std::size_t(3 * s1 + c)];
      FUZZ_CHECK(got[2 * p + c] == float(a0 + 0.5 * (a1 - a0)),
                 "an interpolated value is not its edge's mean", p, c);
    }
  }

  // Each label against flying_edges_3d on its indicator.
  std::vector<float> indicator(static_cast<std::size_t>(n));
  fleet::volume_view iv = v;
  iv.type = fleet::scalar_type::float32;
  iv.components = 1;
  iv.component = 0;
  iv.increments = {0, 0, 0};
  iv.data = indicator.data();
  fleet::contour_options fe;
  fe.values = {0.5};
  // A sample holds label l when it equals l; a listed label that T cannot hold exactly (a 64-bit
  // type's maximum named by its double, 2^64 or 2^63) holds none (label_surfaces.h). The labels
  // that all and range find are the map's own values (their doubles, possibly rounded, name
  // them).
  auto holds = [&](T sample, double l) {
    if (o.select != fleet::label_selection::list) return double(sample) == l;
    if constexpr (std::is_floating_point_v<T>) {
      return double(T(l)) == l && sample == T(l);
    } else {
      if (l != std::floor(l) || l < double(std::numeric_limits<T>::min()) ||
          l >= std::ldexp(1.0, std::numeric_limits<T>::digits))
        return false;
      return sample == T(l);
    }
  };
  for (std::size_t k = 0; k < res.labels.size(); ++k) {
    const double l = res.labels[k];
    for (std::int64_t s = 0; s < n; ++s)
      indicator[std::size_t(s)] = holds(labels[std::size_t(s)], l) ? 1.0f : 0.0f;
    fleet::triangle_mesh ref;
    fleet::flying_edges_3d(iv, fe, ref);
    const std::int64_t p0 = res.point_offsets[k], p1 = res.point_offsets[k + 1];
    const std::int64_t c0 = res.cell_offsets[k], c1 = res.cell_offsets[k + 1];
    FUZZ_CHECK(p1 - p0 == ref.point_count(), "a label's point count", p1 - p0, ref.point_count());
    FUZZ_CHECK(c1 - c0 == ref.cell_count(), "a label's triangle count", c1 - c0, ref.cell_count());
    for (std::int64_t c = c0; c < c1; ++c)
      for (int q = 0; q < 3; ++q) {
        const std::int64_t id = out.cell_vertex(c, q);
        FUZZ_CHECK(id >= p0 && id < p1, "a triangle uses another label's point", c, id);
      }
    const T* scalars = static_cast<const T*>(static_cast<const void*>(out.scalars.data()));
    for (std::int64_t p = p0; p < p1; ++p)
      FUZZ_CHECK(double(scalars[p]) == l, "a point's scalar is not its label", p);
    const auto a = triangles_of(out, c0, c1), b = triangles_of(ref, 0, ref.cell_count());
    for (std::size_t t = 0; t < a.size(); ++t)
      for (std::size_t r = 0; r < 9; ++r)
        FUZZ_CHECK(std::abs(a[t][r] - b[t][r]) <= 1e-5f * (1.0f + std::abs(b[t][r])),
                   "a label's triangles differ from flying_edges_3d on its indicator", (long long)k,
                   (long long)t);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  byte_reader in{data, size};
  const fleet::scalar_type type = static_cast<fleet::scalar_type>(in.next(10));
  fleet::test::with_scalar_type(type, [&](auto tag) { run<typename decltype(tag)::type>(in); });
  return 0;
}
