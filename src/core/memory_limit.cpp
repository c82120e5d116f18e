#include "core/memory_limit.h"

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <limits>

#include "fleet/volume.h"

namespace fleet::detail {

std::uint64_t saturating_mul(std::uint64_t a, std::uint64_t b) noexcept {
  if (a != 0 && b > std::numeric_limits<std::uint64_t>::max() / a)
    return std::numeric_limits<std::uint64_t>::max();
  return a * b;
}

namespace {
std::uint64_t saturating_add(std::uint64_t a, std::uint64_t b) noexcept {
  return a > std::numeric_limits<std::uint64_t>::max() - b ? std::numeric_limits<std::uint64_t>::max()
                                                            : a + b;
}

/// @p bytes in the largest binary unit that leaves at least 1 of it (bytes up to GiB), so that a
/// limit of a few MiB does not read "0.00 GiB".
std::string human_size(std::uint64_t bytes) {
  static const char* const kUnits[] = {"KiB", "MiB", "GiB"};
  if (bytes < 1024) return std::to_string(bytes) + " bytes";
  double v = double(bytes) / 1024.0;
  int u = 0;
  while (u < 2 && v >= 1024.0) {
    v /= 1024.0;
    ++u;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f %s", v, kUnits[u]);
  return buf;
}
}  // namespace

std::uint64_t available_memory_bytes() noexcept {
  std::uint64_t bytes = 0;
  if (std::FILE* f = std::fopen("/proc/meminfo", "r")) {
    char line[256];
    while (std::fgets(line, sizeof line, f)) {
      unsigned long long kib = 0;
      if (std::sscanf(line, "MemAvailable: %llu kB", &kib) == 1) {
        bytes = saturating_mul(kib, 1024);
        break;
      }
    }
    std::fclose(f);
  }
  if (bytes == 0) {
    const long pages = ::sysconf(_SC_AVPHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
    if (pages > 0 && page > 0) bytes = saturating_mul(std::uint64_t(pages), std::uint64_t(page));
  }
  return saturating_add(bytes, block_cache_bytes());
}

std::uint64_t output_bytes(const mesh_layout& l) noexcept {
  const std::uint64_t points = l.points > 0 ? std::uint64_t(l.points) : 0;
  const std::uint64_t cells = l.cells > 0 ? std::uint64_t(l.cells) : 0;
  std::uint64_t per_point = 3 * sizeof(float);
  if (l.normals) per_point += 3 * sizeof(float);
  if (l.gradients) per_point += 3 * sizeof(float);
  if (l.scalars) per_point += scalar_type_size(l.scalars_type);
  if (l.edge_ids) per_point += sizeof(std::int64_t);
  for (const auto& a : l.attributes)
    per_point += std::uint64_t(a.components) * scalar_type_size(a.type);
  const std::uint64_t id_bytes =
      points > std::uint64_t(std::numeric_limits<std::int32_t>::max()) ? 8 : 4;
  const std::uint64_t per_cell = std::uint64_t(l.vertices_per_cell) * id_bytes +
                                 (l.cell_labels ? 2 * scalar_type_size(l.cell_labels_type) : 0);
  return saturating_add(saturating_mul(points, per_point), saturating_mul(cells, per_cell));
}

std::uint64_t effective_memory_limit(std::uint64_t limit) noexcept {
  return limit != 0 ? limit : available_memory_bytes();
}

void check_memory(std::uint64_t bytes, std::uint64_t limit, const std::string& what,
                  const char* setting) {
  const std::uint64_t allowed = effective_memory_limit(limit);
  if (bytes <= allowed) return;
  throw memory_limit_error(
      "fleet: " + what + " would need " + human_size(bytes) + ", more than the " +
      (limit != 0 ? "memory limit of " + human_size(allowed)
                  : human_size(allowed) + " this machine has available") +
      (setting ? std::string(" (") + setting + " sets the limit)" : std::string()));
}

}  // namespace fleet::detail
