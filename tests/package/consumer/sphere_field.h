// What the package consumers contour: the distance from the centre of an n^3 grid, whose
// isosurface at r is a sphere of radius r about ((n - 1) / 2, ...) in index coordinates.
// Header-only and C++17, so that every consumer can include it.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

inline std::vector<float> sphere_distance(long n) {
  const double c = 0.5 * double(n - 1);
  std::vector<float> s(std::size_t(n * n * n));
  for (long k = 0; k < n; ++k)
    for (long j = 0; j < n; ++j)
      for (long i = 0; i < n; ++i)
        s[std::size_t((k * n + j) * n + i)] =
            float(std::sqrt((i - c) * (i - c) + (j - c) * (j - c) + (k - c) * (k - c)));
  return s;
}
