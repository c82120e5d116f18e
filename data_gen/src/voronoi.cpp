// make_voronoi_labels: a seeded Voronoi partition as a label map. Seeds are bucketed on a grid
// of about one seed per bucket, and each sample searches rings of buckets outwards until no
// unsearched bucket can hold a nearer seed, so the cost does not grow with the number of cells.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "fleet/data_gen.h"
#include "fleet/smp.h"

namespace fleet::data_gen {

namespace {

std::uint64_t splitmix(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double max_label(scalar_type t) {
  switch (t) {
    case scalar_type::int8: return 127;
    case scalar_type::uint8: return 255;
    case scalar_type::int16: return 32767;
    case scalar_type::uint16: return 65535;
    case scalar_type::float32: return 16777216.0;
    default: return 9.0e15;
  }
}

template <class T>
void store(void* data, std::int64_t at, std::int64_t label) {
  static_cast<T*>(data)[at] = static_cast<T>(label);
}

}  // namespace

volume make_voronoi_labels(const std::array<std::int64_t, 3>& dims, std::int64_t cells,
                           std::uint64_t seed, scalar_type type) {
  if (cells < 1) throw error("fleet: a Voronoi label map needs at least one cell");
  if (double(cells) > max_label(type))
    throw error("fleet: " + std::to_string(cells) + " labels do not fit in " +
                scalar_type_name(type));
  volume vol(dims, type);  // checks the dims
  std::vector<std::array<double, 3>> seeds(static_cast<std::size_t>(cells));
  std::uint64_t state = seed;
  for (auto& s : seeds)
    for (int a = 0; a < 3; ++a)
      s[a] = double(splitmix(state) >> 11) * 0x1.0p-53 * double(dims[a] - 1);

  // Buckets of edge b (index units), about one seed each.
  const double cellvol = double(dims[0]) * double(dims[1]) * double(dims[2]) / double(cells);
  const double b = std::max(1.0, std::cbrt(cellvol));
  std::array<std::int64_t, 3> nb{};
  for (int a = 0; a < 3; ++a) nb[a] = std::max<std::int64_t>(1, std::int64_t(double(dims[a]) / b) + 1);
  std::vector<std::vector<std::int32_t>> bucket(static_cast<std::size_t>(nb[0] * nb[1] * nb[2]));
  auto bucket_of = [&](double x, int a) {
    return std::min<std::int64_t>(nb[a] - 1, std::int64_t(x / b));
  };
  for (std::size_t n = 0; n < seeds.size(); ++n)
    bucket[std::size_t(bucket_of(seeds[n][0], 0) +
                       nb[0] * (bucket_of(seeds[n][1], 1) + nb[1] * bucket_of(seeds[n][2], 2)))]
        .push_back(std::int32_t(n));

  void* data = vol.data();
  const std::int64_t rows = dims[1] * dims[2];
  smp::parallel_for(0, rows, std::max<std::int64_t>(1, 4096 / dims[0]), [&](std::int64_t r0, std::int64_t r1) {
    for (std::int64_t r = r0; r < r1; ++r) {
      const std::int64_t j = r % dims[1], k = r / dims[1];
      for (std::int64_t i = 0; i < dims[0]; ++i) {
        const double p[3] = {double(i), double(j), double(k)};
        const std::int64_t c[3] = {bucket_of(p[0], 0), bucket_of(p[1], 1), bucket_of(p[2], 2)};
        double best = std::numeric_limits<double>::infinity();
        std::int32_t who = 0;
        for (std::int64_t ring = 0;; ++ring) {
          for (std::int64_t z = c[2] - ring; z <= c[2] + ring; ++z) {
            if (z < 0 || z >= nb[2]) continue;
            for (std::int64_t y = c[1] - ring; y <= c[1] + ring; ++y) {
              if (y < 0 || y >= nb[1]) continue;
              const bool shell_yz = std::abs(z - c[2]) == ring || std::abs(y - c[1]) == ring;
              for (std::int64_t x = c[0] - ring; x <= c[0] + ring; ++x) {
                if (x < 0 || x >= nb[0]) continue;
                if (!shell_yz && std::abs(x - c[0]) != ring) continue;
                for (std::int32_t n : bucket[std::size_t(x + nb[0] * (y + nb[1] * z))]) {
                  const auto& s = seeds[std::size_t(n)];
                  const double d = (s[0] - p[0]) * (s[0] - p[0]) + (s[1] - p[1]) * (s[1] - p[1]) +
                                   (s[2] - p[2]) * (s[2] - p[2]);
                  if (d < best || (d == best && n < who)) {
                    best = d;
                    who = n;
                  }
                }
              }
            }
          }
          // Any seed not searched yet lies at least ring * b away.
          const double reach = double(ring) * b;
          const bool all = ring >= std::max({nb[0], nb[1], nb[2]});
          if (all || (best < std::numeric_limits<double>::infinity() && best < reach * reach))
            break;
        }
        const std::int64_t at = i + dims[0] * r;
        const std::int64_t label = std::int64_t(who) + 1;
        switch (type) {
          case scalar_type::int8: store<std::int8_t>(data, at, label); break;
          case scalar_type::uint8: store<std::uint8_t>(data, at, label); break;
          case scalar_type::int16: store<std::int16_t>(data, at, label); break;
          case scalar_type::uint16: store<std::uint16_t>(data, at, label); break;
          case scalar_type::int32: store<std::int32_t>(data, at, label); break;
          case scalar_type::uint32: store<std::uint32_t>(data, at, label); break;
          case scalar_type::int64: store<std::int64_t>(data, at, label); break;
          case scalar_type::uint64: store<std::uint64_t>(data, at, label); break;
          case scalar_type::float32: store<float>(data, at, label); break;
          case scalar_type::float64: store<double>(data, at, label); break;
        }
      }
    }
  });
  return vol;
}

}  // namespace fleet::data_gen
