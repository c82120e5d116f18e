// value_index: the samples of a volume grouped by value, so that a call at a value near the last
// one finds the samples that changed side without reading the volume.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>

#include "core/memory_limit.h"
#include "core/scalar_dispatch.h"
#include "fleet/flying_edges.h"
#include "interactive/value_index_access.h"

namespace fleet {
namespace {

std::atomic<std::uint64_t> next_index_id{1};

bool is_nan(double v) noexcept { return v != v; }

}  // namespace

value_index::value_index(const volume_view& volume, std::uint64_t memory_limit) {
  volume.validate();
  const std::int64_t nx = volume.dims[0], ny = volume.dims[1], nz = volume.dims[2];
  const std::int64_t words = detail::value_index_access::row_words(nx);
  const std::uint64_t bits = detail::saturating_mul(
      detail::saturating_mul(std::uint64_t(ny), std::uint64_t(nz)), std::uint64_t(64 * words));
  if (bits > std::numeric_limits<std::uint32_t>::max())
    throw error("fleet: value_index takes volumes of fewer than 2^32 padded samples (" +
                std::to_string(nx) + " x " + std::to_string(ny) + " x " + std::to_string(nz) +
                " has " + std::to_string(bits) + ")");
  const std::int64_t samples = nx * ny * nz;
  const std::int64_t buckets = std::clamp<std::int64_t>(samples / 64, 1, std::int64_t{1} << 16);
  detail::check_memory(std::uint64_t(samples) * 4 + std::uint64_t(buckets + 1) * 8, memory_limit,
                       "the value index", "the value_index memory limit");
  const auto inc = volume.effective_increments();
  detail::visit_scalar_type(volume.type, [&](auto tag) {
    using T = typename decltype(tag)::type;
    const T* s = static_cast<const T*>(volume.data) + volume.component;
    auto each = [&](auto&& f) {  // f(value, bit address), in sample order
      for (std::int64_t k = 0; k < nz; ++k)
        for (std::int64_t j = 0; j < ny; ++j) {
          const T* row = s + j * inc[1] + k * inc[2];
          const std::uint64_t base = std::uint64_t(k * ny + j) * std::uint64_t(64 * words);
          for (std::int64_t i = 0; i < nx; ++i) f(static_cast<double>(row[i * inc[0]]), base + i);
        }
    };
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    each([&](double v, std::uint64_t) {
      lo = v < lo ? v : lo;  // NaN compares false
      hi = v > hi ? v : hi;
    });
    lo_ = lo;
    buckets_ = buckets;
    scale_ = hi > lo ? static_cast<double>(buckets) / (hi - lo) : 0.0;
    starts_.resize(static_cast<std::size_t>(buckets + 1));
    std::fill(starts_.begin(), starts_.end(), 0);
    std::int64_t listed = 0;
    each([&](double v, std::uint64_t) {
      if (is_nan(v)) return;
      ++starts_[static_cast<std::size_t>(detail::value_index_access::bucket(*this, v)) + 1];
      ++listed;
    });
    for (std::int64_t b = 0; b < buckets; ++b) starts_[b + 1] += starts_[b];
    order_.resize(static_cast<std::size_t>(listed));
    buffer<std::uint64_t> next;
    next.resize(static_cast<std::size_t>(buckets));
    std::copy(starts_.begin(), starts_.begin() + buckets, next.begin());
    each([&](double v, std::uint64_t at) {
      if (is_nan(v)) return;
      order_[next[static_cast<std::size_t>(detail::value_index_access::bucket(*this, v))]++] =
          static_cast<std::uint32_t>(at);
    });
  });
  view_ = volume;
  id_ = next_index_id.fetch_add(1, std::memory_order_relaxed);
}

bool value_index::matches(const volume_view& v) const noexcept {
  return id_ != 0 && v.data == view_.data && v.type == view_.type &&
         v.component == view_.component && v.components == view_.components &&
         v.dims == view_.dims && v.effective_increments() == view_.effective_increments();
}

}  // namespace fleet
