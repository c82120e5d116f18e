// noise: fractal gradient noise in the manner of Perlin's "Improving noise" (SIGGRAPH 2002):
// gradients from the twelve cube-edge directions at the integer lattice points, quintic fade,
// trilinear blend of the eight corner ramps. The gradient at a lattice point is picked by a hash
// of (seed, octave, point) instead of a permutation table, so the field has no state, any 64-bit
// seed works, and the value at a sample depends on nothing but its coordinates.
#include <cmath>
#include <vector>

#include "field_internal.h"

namespace fleet::data_gen::detail {

namespace {

/// The splitmix64 finalizer: a cheap bijective 64-bit mixer with good avalanche.
constexpr std::uint64_t mix(std::uint64_t h) noexcept {
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ull;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebull;
  h ^= h >> 31;
  return h;
}

constexpr std::uint64_t kx = 0x9e3779b97f4a7c15ull;
constexpr std::uint64_t ky = 0xc2b2ae3d27d4eb4full;
constexpr std::uint64_t kz = 0x165667b19e3779f9ull;

/// The twelve edge directions of the cube.
constexpr double gradients[12][3] = {{1, 1, 0}, {-1, 1, 0}, {1, -1, 0}, {-1, -1, 0},
                                     {1, 0, 1}, {-1, 0, 1}, {1, 0, -1}, {-1, 0, -1},
                                     {0, 1, 1}, {0, -1, 1}, {0, 1, -1}, {0, -1, -1}};

/// Maps a hash to one of the twelve gradients (multiply-shift: no modulo bias worth the name).
inline const double* gradient(std::uint64_t h) noexcept {
  return gradients[((h >> 32) * 12u) >> 32];
}

constexpr double fade(double t) noexcept { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }

/// Where a sample lies in one octave's lattice along one axis.
struct lattice_axis {
  std::vector<std::int64_t> cell;
  std::vector<double> t;  ///< position inside the cell, [0, 1)
  std::vector<double> w;  ///< fade(t)
};

class noise final : public row_evaluator {
public:
  explicit noise(const field_params& p) : octaves_(p.octaves) {
    double freq = p.frequency;
    double amp = 1.0;
    double amp_sum = 0.0;
    for (int o = 0; o < octaves_; ++o) {
      seed_.push_back(mix(p.seed + kx * static_cast<std::uint64_t>(o + 1)));
      amp_.push_back(amp);
      amp_sum += amp;
      for (int a = 0; a < 3; ++a) {
        const auto u = axis_coordinates(p.dims[a], 0.0, 1.0);
        lattice_axis la;
        for (double v : u) {
          const double x = v * freq;
          const double c = std::floor(x);
          la.cell.push_back(static_cast<std::int64_t>(c));
          la.t.push_back(x - c);
          la.w.push_back(fade(x - c));
        }
        axes_.push_back(std::move(la));
      }
      freq *= 2.0;
      amp *= 0.5;
    }
    // One octave of gradient noise over edge gradients peaks a little above 1 (about 1.02 seen
    // over 10^8 samples); the 0.97 brings it inside [-1, 1] and the clamp in row() makes the
    // documented range hold even for the rare higher peak.
    norm_ = 0.97 / amp_sum;
  }

  void row(std::int64_t j, std::int64_t k, double* out) const override {
    const std::size_t nx = axes_[0].cell.size();
    for (std::size_t i = 0; i < nx; ++i) out[i] = 0.0;
    for (int o = 0; o < octaves_; ++o) {
      const lattice_axis& ax = axes_[static_cast<std::size_t>(3 * o)];
      const lattice_axis& ay = axes_[static_cast<std::size_t>(3 * o + 1)];
      const lattice_axis& az = axes_[static_cast<std::size_t>(3 * o + 2)];
      const auto sj = static_cast<std::size_t>(j);
      const auto sk = static_cast<std::size_t>(k);
      const std::int64_t cy = ay.cell[sj], cz = az.cell[sk];
      const double ty = ay.t[sj], tz = az.t[sk], wy = ay.w[sj], wz = az.w[sk];
      // Hash of the (y, z) part of the four lattice rows around this row, finished per x cell.
      std::uint64_t hyz[2][2];
      for (int dz = 0; dz < 2; ++dz)
        for (int dy = 0; dy < 2; ++dy)
          hyz[dz][dy] = mix(
              mix(seed_[static_cast<std::size_t>(o)] ^ static_cast<std::uint64_t>(cz + dz) * kz) ^
              static_cast<std::uint64_t>(cy + dy) * ky);
      const double amp = amp_[static_cast<std::size_t>(o)];
      std::size_t i = 0;
      while (i < nx) {
        const std::int64_t cx = ax.cell[i];
        std::size_t end = i + 1;
        while (end < nx && ax.cell[end] == cx) ++end;
        // Per corner (dx, dy, dz): the gradient's x component and the constant y, z part of its
        // ramp, for all the samples of this row inside the cell.
        double gx[2][2][2], cyz[2][2][2];
        for (int dz = 0; dz < 2; ++dz)
          for (int dy = 0; dy < 2; ++dy)
            for (int dx = 0; dx < 2; ++dx) {
              const double* g =
                  gradient(mix(hyz[dz][dy] ^ static_cast<std::uint64_t>(cx + dx) * kx));
              gx[dz][dy][dx] = g[0];
              cyz[dz][dy][dx] = g[1] * (ty - dy) + g[2] * (tz - dz);
            }
        for (std::size_t s = i; s < end; ++s) {
          const double tx = ax.t[s], wx = ax.w[s];
          double e[2][2];
          for (int dz = 0; dz < 2; ++dz)
            for (int dy = 0; dy < 2; ++dy) {
              const double r0 = gx[dz][dy][0] * tx + cyz[dz][dy][0];
              const double r1 = gx[dz][dy][1] * (tx - 1.0) + cyz[dz][dy][1];
              e[dz][dy] = r0 + wx * (r1 - r0);
            }
          const double f0 = e[0][0] + wy * (e[0][1] - e[0][0]);
          const double f1 = e[1][0] + wy * (e[1][1] - e[1][0]);
          out[s] += amp * (f0 + wz * (f1 - f0));
        }
        i = end;
      }
    }
    for (std::size_t i = 0; i < nx; ++i) {
      const double v = out[i] * norm_;
      out[i] = v < -1.0 ? -1.0 : (v > 1.0 ? 1.0 : v);
    }
  }

private:
  int octaves_;
  std::vector<std::uint64_t> seed_;
  std::vector<double> amp_;
  std::vector<lattice_axis> axes_;  ///< x, y, z for octave 0, then octave 1, ...
  double norm_ = 1.0;
};

}  // namespace

std::unique_ptr<row_evaluator> make_noise(const field_params& p) {
  return std::make_unique<noise>(p);
}

}  // namespace fleet::data_gen::detail
