#include "label_maps.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <map>
#include <type_traits>
#include <unordered_map>

#include "fleet/smp.h"

namespace fleet::cli {
namespace {

double parse_label(const std::string& text, const std::string& spec) {
  double v = 0;
  const char* b = text.data();
  const char* e = b + text.size();
  const auto r = std::from_chars(b, e, v);
  if (text.empty() || r.ec != std::errc() || r.ptr != e || !std::isfinite(v))
    throw error("--labels '" + spec + "': '" + text + "' is not a finite number (give all, " +
                "a list such as 3,5,9, or a range such as 1:20)");
  return v;
}

template <class F>
decltype(auto) with_type(scalar_type t, F&& f) {
  switch (t) {
    case scalar_type::int8: return f(std::int8_t{});
    case scalar_type::uint8: return f(std::uint8_t{});
    case scalar_type::int16: return f(std::int16_t{});
    case scalar_type::uint16: return f(std::uint16_t{});
    case scalar_type::int32: return f(std::int32_t{});
    case scalar_type::uint32: return f(std::uint32_t{});
    case scalar_type::int64: return f(std::int64_t{});
    case scalar_type::uint64: return f(std::uint64_t{});
    case scalar_type::float32: return f(float{});
    case scalar_type::float64: break;
  }
  return f(double{});
}

}  // namespace

void parse_label_selection(const std::string& spec, label_options& opt) {
  if (spec == "all") {
    opt.select = label_selection::all;
    return;
  }
  if (const auto colon = spec.find(':'); colon != std::string::npos) {
    opt.select = label_selection::range;
    opt.range_first = parse_label(spec.substr(0, colon), spec);
    opt.range_last = parse_label(spec.substr(colon + 1), spec);
    if (opt.range_first > opt.range_last)
      throw error("--labels '" + spec + "': the range's first label is larger than its last");
    return;
  }
  opt.select = label_selection::list;
  opt.labels.clear();
  std::size_t b = 0;
  while (true) {
    const std::size_t e = spec.find(',', b);
    opt.labels.push_back(parse_label(spec.substr(b, e == std::string::npos ? e : e - b), spec));
    if (e == std::string::npos) break;
    b = e + 1;
  }
}

std::vector<std::pair<double, std::int64_t>> label_counts(const volume_view& v,
                                                          std::int64_t* nan_count) {
  const auto inc = v.effective_increments();
  const std::int64_t rows = v.dims[1] * v.dims[2];
  using counts = std::map<double, std::int64_t>;
  struct partial {
    counts c;
    std::int64_t nans = 0;
  };
  const std::int64_t grain = std::max<std::int64_t>(1, (std::int64_t(1) << 16) / v.dims[0]);
  partial total = with_type(v.type, [&](auto tag) {
    using T = decltype(tag);
    const T* base = static_cast<const T*>(v.data) + v.component;
    return smp::parallel_reduce(
        0, rows, grain, partial{},
        [&](std::int64_t b, std::int64_t e, partial acc) {
          // Label maps hold long runs of one label: a run is counted once, and a hash map per
          // chunk keeps a map with thousands of labels cheap.
          std::unordered_map<T, std::int64_t> h;
          for (std::int64_t r = b; r < e; ++r) {
            const T* row = base + (r % v.dims[1]) * inc[1] + (r / v.dims[1]) * inc[2];
            std::int64_t i = 0;
            while (i < v.dims[0]) {
              const T x = row[i * inc[0]];
              std::int64_t j = i + 1;
              while (j < v.dims[0] && row[j * inc[0]] == x) ++j;
              if constexpr (std::is_floating_point_v<T>) {
                if (std::isnan(x)) {
                  // NaN never equals itself: each NaN sample is a run of one.
                  ++acc.nans;
                  i = j;
                  continue;
                }
              }
              h[x] += j - i;
              i = j;
            }
          }
          for (const auto& [value, n] : h) acc.c[double(value) == 0.0 ? 0.0 : double(value)] += n;
          return acc;
        },
        [](partial a, partial b) {
          for (const auto& [value, n] : b.c) a.c[value] += n;
          a.nans += b.nans;
          return a;
        });
  });
  if (nan_count) *nan_count = total.nans;
  return {total.c.begin(), total.c.end()};
}

std::string label_text(double label) {
  if (label == std::trunc(label) && std::fabs(label) < 9.2e18)
    return std::to_string(static_cast<long long>(label));
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, label);
  return std::string(buf, r.ptr);
}

std::string label_file_name(const std::string& pattern, double label) {
  static constexpr std::string_view key = "{label}";
  std::string out;
  std::size_t b = 0;
  for (std::size_t at = pattern.find(key); at != std::string::npos; at = pattern.find(key, b)) {
    out += pattern.substr(b, at - b);
    out += label_text(label);
    b = at + key.size();
  }
  return out + pattern.substr(b);
}

void copy_label_surface(const triangle_mesh& all, const label_surfaces_result& result,
                        std::size_t n, triangle_mesh& out) {
  const std::int64_t p0 = result.point_offsets[n], p1 = result.point_offsets[n + 1];
  const std::int64_t c0 = result.cell_offsets[n], c1 = result.cell_offsets[n + 1];
  mesh_layout l = all.layout;
  l.points = p1 - p0;
  l.cells = c1 - c0;
  l.attributes.clear();  // label_surfaces interpolates no point arrays
  const mesh_buffers b = out.allocate(l);
  const auto points = std::size_t(l.points);
  std::memcpy(b.points, all.points.data() + 3 * p0, 3 * points * sizeof(float));
  if (l.normals) std::memcpy(b.normals, all.normals.data() + 3 * p0, 3 * points * sizeof(float));
  if (l.gradients)
    std::memcpy(b.gradients, all.gradients.data() + 3 * p0, 3 * points * sizeof(float));
  if (l.scalars) {
    const std::size_t size = scalar_type_size(l.scalars_type);
    std::memcpy(b.scalars, all.scalars.data() + size * std::size_t(p0), size * points);
  }
  const int per = l.vertices_per_cell;  // 3, or 2 for a label image's contour lines
  for (std::int64_t c = 0; c < l.cells; ++c)
    for (int k = 0; k < per; ++k) {
      const std::int64_t id = all.cell_vertex(c0 + c, k) - p0;
      if (b.cells64) b.cells64[per * c + k] = id;
      else b.cells32[per * c + k] = static_cast<std::int32_t>(id);
    }
}

}  // namespace fleet::cli
