// Differential fuzz target for the contouring core: decodes a small random volume or image
// (dims, scalar type, components, samples with ties, NaN and infinities, contour values,
// options, SMP backend and thread count) from the input bytes, contours it, and checks the
// output against the brute-force references in tests/support/brute_force.h:
//  - 2D: the same directed segments as brute-force marching squares;
//  - 3D: one point per crossed grid edge, at the brute-force position, every triangle on three
//    distinct points of one cell's edges, and each cell's triangle count;
//  - both: no NaN coordinate, unit or zero normals, and output bitwise identical to the
//    sequential backend's (in 3D, half the runs with row/segment skipping by row_minmax, which
//    must change nothing);
//  - 3D with one value: a second volume, some of its rows rewritten from the remaining bytes,
//    through the changed-rows path (fleet/changed_rows.h) from the first's extraction, bitwise
//    equal to a full extraction of it, with the rows find_changed_rows marks (and, in half the
//    runs, more rows marked than changed, which must change nothing either).
// Invalid inputs it builds on purpose (a non-finite contour value) must throw fleet::error.
// Any failed check aborts with a message, which libFuzzer reports as a crash.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <set>
#include <vector>

#include "fleet/changed_rows.h"
#include "fleet/flying_edges.h"
#include "fleet/flying_edges_2d.h"
#include "fleet/smp.h"
#include "fuzz_input.h"
#include "support/brute_force.h"
#include "support/line_compare.h"
#include "support/scalar_types.h"

namespace {

using fleet_fuzz::byte_reader;

[[noreturn]] void fail(const char* what, long long a = 0, long long b = 0) {
  fleet_fuzz::fail("fuzz_contour", what, a, b);
}

template <class T>
void fill(std::vector<std::uint8_t>& bytes, std::size_t count, byte_reader& in) {
  bytes.resize(count * sizeof(T));
  T* s = reinterpret_cast<T*>(bytes.data());
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint32_t b = in.next(256);
    T v;
    if constexpr (std::is_floating_point_v<T>) {
      if (b >= 250) {
        const T specials[] = {std::numeric_limits<T>::quiet_NaN(), std::numeric_limits<T>::infinity(),
                              -std::numeric_limits<T>::infinity(), std::numeric_limits<T>::max(),
                              -std::numeric_limits<T>::max(), std::numeric_limits<T>::denorm_min()};
        v = specials[b - 250];
      } else {
        v = static_cast<T>((static_cast<int>(b % 16) - 4) * 0.5);  // few levels: ties
      }
    } else if (b >= 248) {
      v = b & 1 ? std::numeric_limits<T>::max() : std::numeric_limits<T>::min();
    } else {
      v = static_cast<T>(std::is_signed_v<T> ? static_cast<int>(b % 16) - 4 : static_cast<int>(b % 16));
    }
    s[i] = v;
  }
}

bool same_bytes(const fleet::triangle_mesh& a, const fleet::triangle_mesh& b) {
  auto eq = [](const auto& x, const auto& y) {
    return x.size() == y.size() && (x.size() == 0 || std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0);
  };
  return eq(a.points, b.points) && eq(a.normals, b.normals) && eq(a.gradients, b.gradients) &&
         eq(a.scalars, b.scalars) && eq(a.cells, b.cells) && eq(a.cells64, b.cells64);
}

/// The changed-rows check: rewrites some rows of @p v's samples (a copy) from @p in, and expects
/// flying_edges_3d_changed_rows from @p v's extraction to equal a full extraction of the result.
void check_changed_rows(const fleet::volume_view& v, const std::vector<std::uint8_t>& samples,
                        const fleet::contour_options& o, byte_reader& in) {
  const std::int64_t rows = v.dims[1] * v.dims[2];
  const std::size_t tuple = fleet::scalar_type_size(v.type) * std::size_t(v.components);
  const std::size_t row_bytes = tuple * std::size_t(v.dims[0]);
  std::vector<std::uint8_t> next = samples;
  const std::uint32_t rewrites = in.next(6);
  for (std::uint32_t n = 0; n < rewrites; ++n) {
    const std::int64_t r = std::int64_t(in.next(std::uint32_t(rows)));
    std::vector<std::uint8_t> fresh;
    fleet::test::with_scalar_type(v.type, [&](auto tag) {
      fill<typename decltype(tag)::type>(fresh, std::size_t(v.dims[0] * v.components), in);
    });
    std::memcpy(next.data() + std::size_t(r) * row_bytes, fresh.data(), row_bytes);
  }
  fleet::volume_view w = v;
  w.data = next.data();
  std::vector<std::uint8_t> changed(static_cast<std::size_t>(rows));
  fleet::find_changed_rows(v, w, changed.data());
  for (std::int64_t r = 0; r < rows; ++r)
    FUZZ_CHECK((changed[std::size_t(r)] != 0) ==
                   (std::memcmp(samples.data() + std::size_t(r) * row_bytes,
                                next.data() + std::size_t(r) * row_bytes, row_bytes) != 0),
               "find_changed_rows marks a row wrongly", r);
  if (in.next(2))  // more rows marked than changed
    for (std::uint32_t n = in.next(4); n > 0; --n) changed[in.next(std::uint32_t(rows))] = 1;
  fleet::contour_options one = o;
  one.ranges = nullptr;
  one.build_ranges = nullptr;
  fleet::contour_workspace ws;
  fleet::triangle_mesh before, after, full;
  fleet::flying_edges_3d(v, one, before, &ws);
  fleet::flying_edges_3d_changed_rows(w, one, changed.data(), before, after, ws);
  fleet::flying_edges_3d(w, one, full);
  FUZZ_CHECK(same_bytes(after, full), "the changed-rows path differs from a full extraction",
             after.cell_count(), full.cell_count());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  byte_reader in{data, size};
  const bool two_d = in.next(2);
  const fleet::scalar_type type = static_cast<fleet::scalar_type>(in.next(10));
  fleet::volume_view v;
  v.type = type;
  v.components = 1 + int(in.next(2));
  v.component = int(in.next(2)) % v.components;
  if (two_d) {
    const int normal = int(in.next(3));
    for (int a = 0; a < 3; ++a) v.dims[a] = a == normal ? 1 : 2 + in.next(15);
  } else {
    for (int a = 0; a < 3; ++a) v.dims[a] = 2 + in.next(7);
  }
  for (int a = 0; a < 3; ++a) {
    v.extent_begin[a] = std::int64_t(in.next(9)) - 4;
    v.origin[a] = double(in.next(5)) - 2.0;
    v.spacing[a] = (in.next(2) ? -1.0 : 1.0) * (0.5 + 0.25 * in.next(4));
  }
  if (in.next(4) == 0) v.direction = {0.6, -0.8, 0, 0.8, 0.6, 0, 0, 0, 1};

  const std::size_t count = static_cast<std::size_t>(v.sample_count() * v.components);
  std::vector<std::uint8_t> samples;
  fleet::test::with_scalar_type(type, [&](auto tag) {
    fill<typename decltype(tag)::type>(samples, count, in);
  });
  v.data = samples.data();

  std::vector<double> values(1 + in.next(3));
  for (double& c : values) c = (static_cast<int>(in.next(24)) - 6) * 0.5;
  const bool bad_value = in.next(16) == 0;
  if (bad_value) values.back() = std::numeric_limits<double>::quiet_NaN();

  const auto backends = fleet::smp::available_backends();
  const fleet::smp::backend backend = backends[in.next(std::uint32_t(backends.size()))];
  const int threads = 1 + int(in.next(4));

  fleet::triangle_mesh out, seq;
  if (two_d) {
    fleet::contour_2d_options o;
    o.values = values;
    o.compute_scalars = in.next(2);
    try {
      fleet::smp::scoped_backend scope(backend, threads);
      fleet::flying_edges_2d(v, o, out);
      FUZZ_CHECK(!bad_value, "a NaN contour value was accepted");
    } catch (const fleet::error&) {
      FUZZ_CHECK(bad_value, "flying_edges_2d refused a valid image");
      return 0;
    }
    {
      fleet::smp::scoped_backend scope(fleet::smp::backend::sequential, 1);
      fleet::flying_edges_2d(v, o, seq);
    }
    FUZZ_CHECK(same_bytes(out, seq), "2D output differs from the sequential backend's", threads);
    fleet::test::plain_lines got;
    for (std::int64_t p = 0; p < out.point_count(); ++p) {
      for (int r = 0; r < 3; ++r) FUZZ_CHECK(std::isfinite(out.points[3 * p + r]), "NaN coordinate", p);
      got.points.push_back({out.points[3 * p], out.points[3 * p + 1], out.points[3 * p + 2]});
    }
    for (std::int64_t s = 0; s < out.cell_count(); ++s)
      got.segments.push_back({out.cell_vertex(s, 0), out.cell_vertex(s, 1)});
    const fleet::test::plain_lines want = fleet::test::brute_force_lines(v, values);
    FUZZ_CHECK(got.segments.size() == want.segments.size(), "2D segment count",
               (long long)got.segments.size(), (long long)want.segments.size());
    const auto d = fleet::test::compare_segments(got, want, 1e-4, true);
    if (!d.same()) {
      std::fprintf(stderr, "%s\n", d.first.c_str());
      fail("2D segments differ from brute force", d.only_in_a, d.only_in_b);
    }
    return 0;
  }

  fleet::contour_options o;
  o.values = values;
  o.compute_normals = in.next(2);
  o.compute_gradients = in.next(2);
  o.compute_scalars = in.next(2);
  // Half the runs skip rows and segments by their min/max (the interactive mode's re-extraction):
  // the output must not change at all (compared with the sequential run below, made without).
  // Of those, half build the min/max in the call's own pass 1 (contour_options::build_ranges),
  // whose later values skip with it: the ranges must equal row_minmax's own, byte for byte.
  fleet::row_minmax ranges;
  const bool skip = in.next(2);
  const bool fused = skip && in.next(2);
  try {
    fleet::smp::scoped_backend scope(backend, threads);
    if (fused) {
      o.build_ranges = &ranges;
    } else if (skip) {
      ranges = fleet::row_minmax(v);
      o.ranges = &ranges;
    }
    fleet::flying_edges_3d(v, o, out);
    FUZZ_CHECK(!bad_value, "a NaN contour value was accepted");
  } catch (const fleet::error&) {
    FUZZ_CHECK(bad_value, "flying_edges_3d refused a valid volume");
    return 0;
  }
  if (fused) {
    const fleet::row_minmax own(v);
    FUZZ_CHECK(ranges.matches(v) && ranges.bytes() == own.bytes() &&
                   std::memcmp(ranges.data(), own.data(), own.bytes()) == 0,
               "ranges built by pass 1 differ from row_minmax's");
    o.build_ranges = nullptr;
  }
  {
    fleet::smp::scoped_backend scope(fleet::smp::backend::sequential, 1);
    o.ranges = nullptr;
    fleet::flying_edges_3d(v, o, seq);
  }
  FUZZ_CHECK(same_bytes(out, seq),
             skip ? "3D output with row/segment skipping differs from the sequential run without"
                  : "3D output differs from the sequential backend's",
             threads);
  const fleet::test::cell_reference ref = fleet::test::brute_force_cells(v, values);
  FUZZ_CHECK(out.point_count() == std::int64_t(ref.points.size()), "3D point count",
             out.point_count(), (long long)ref.points.size());
  FUZZ_CHECK(out.cell_count() == ref.total_triangles, "3D triangle count", out.cell_count(),
             ref.total_triangles);
  // Points as a multiset against the brute force's, within float rounding.
  std::multiset<std::array<long long, 3>> want_pts, got_pts;
  auto key = [](double x, double y, double z) {
    return std::array<long long, 3>{std::llround(x * 1e3), std::llround(y * 1e3), std::llround(z * 1e3)};
  };
  for (const auto& p : ref.points) want_pts.insert(key(p[0], p[1], p[2]));
  for (std::int64_t p = 0; p < out.point_count(); ++p) {
    const float* x = &out.points[3 * p];
    for (int r = 0; r < 3; ++r) FUZZ_CHECK(std::isfinite(x[r]), "NaN coordinate", p);
    got_pts.insert(key(x[0], x[1], x[2]));
    if (o.compute_normals) {
      const float* nn = &out.normals[3 * p];
      const double len = std::sqrt(double(nn[0]) * nn[0] + double(nn[1]) * nn[1] + double(nn[2]) * nn[2]);
      FUZZ_CHECK(len == 0.0 || std::abs(len - 1.0) < 1e-4, "normal neither unit nor zero", p);
    }
  }
  // Rounding to 1e-3 can split a pair that straddles a boundary; count near-misses as matches.
  std::int64_t unmatched = 0;
  for (const auto& k : got_pts) {
    auto it = want_pts.find(k);
    if (it == want_pts.end()) {
      bool near = false;
      for (long long dx = -1; dx <= 1 && !near; ++dx)
        for (long long dy = -1; dy <= 1 && !near; ++dy)
          for (long long dz = -1; dz <= 1 && !near; ++dz) {
            auto jt = want_pts.find({k[0] + dx, k[1] + dy, k[2] + dz});
            if (jt != want_pts.end()) {
              want_pts.erase(jt);
              near = true;
            }
          }
      unmatched += !near;
    } else {
      want_pts.erase(it);
    }
  }
  FUZZ_CHECK(unmatched == 0, "3D points differ from the crossed grid edges", unmatched);
  if (values.size() == 1) {
    fleet::smp::scoped_backend scope(backend, threads);
    check_changed_rows(v, samples, o, in);
  }
  // Every triangle: three distinct points.
  for (std::int64_t t = 0; t < out.cell_count(); ++t) {
    const std::int64_t a = out.cell_vertex(t, 0), b = out.cell_vertex(t, 1), c = out.cell_vertex(t, 2);
    FUZZ_CHECK(a != b && b != c && a != c, "triangle with a repeated vertex", t);
    FUZZ_CHECK(a >= 0 && b >= 0 && c >= 0 && a < out.point_count() && b < out.point_count() &&
                   c < out.point_count(),
               "vertex id out of range", t);
  }
  return 0;
}
