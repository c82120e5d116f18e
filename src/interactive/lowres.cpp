// Low-resolution views of a volume: the strided view (in place) and the box-averaged pyramid.
#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <string>
#include <type_traits>
#include <vector>

#include "core/memory_limit.h"
#include "core/scalar_dispatch.h"
#include "fleet/interactive.h"
#include "fleet/smp.h"

namespace fleet {
namespace {

void check_rate(sample_rate rate) {
  for (int a = 0; a < 3; ++a)
    if (rate[a] < 1)
      throw error("fleet: sample rate must be >= 1 on every axis (axis " + std::to_string(a) +
                  " has " + std::to_string(rate[a]) + ")");
}

void check_dims(const std::array<std::int64_t, 3>& dims) {
  for (int a = 0; a < 3; ++a)
    if (dims[a] < 1) throw error("fleet: every dimension must be >= 1");
}

/// World position of structured index @p idx (relative to extent_begin) of @p v.
std::array<double, 3> world_of(const volume_view& v, const std::array<double, 3>& idx) {
  std::array<double, 3> w = v.origin;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      w[r] += v.direction[3 * r + c] * v.spacing[c] *
              (static_cast<double>(v.extent_begin[c]) + idx[c]);
  return w;
}

}  // namespace

std::array<std::int64_t, 3> strided_dims(const std::array<std::int64_t, 3>& dims,
                                         sample_rate rate) {
  check_rate(rate);
  check_dims(dims);
  std::array<std::int64_t, 3> out{};
  for (int a = 0; a < 3; ++a) out[a] = (dims[a] - 1) / rate[a] + 1;
  return out;
}

std::array<std::int64_t, 3> averaged_dims(const std::array<std::int64_t, 3>& dims,
                                          sample_rate rate) {
  check_rate(rate);
  check_dims(dims);
  std::array<std::int64_t, 3> out{};
  for (int a = 0; a < 3; ++a) out[a] = dims[a] / rate[a];
  return out;
}

volume_view strided_view(const volume_view& volume, sample_rate rate) {
  volume.validate();
  volume_view v = volume;
  v.dims = strided_dims(volume.dims, rate);
  const auto inc = volume.effective_increments();
  for (int a = 0; a < 3; ++a) {
    v.increments[a] = inc[a] * rate[a];
    v.spacing[a] = volume.spacing[a] * rate[a];
  }
  // The origin becomes the first sample's position, so that the coarse index is simply the fine
  // one divided by k (an extent starting at e0 would otherwise need e0 to be a multiple of k).
  v.origin = world_of(volume, {0.0, 0.0, 0.0});
  v.extent_begin = {0, 0, 0};
  return v;
}

volume_view compact_copy(const volume_view& view, buffer<std::byte>& out,
                         std::uint64_t memory_limit) {
  view.validate();
  const std::size_t size = scalar_type_size(view.type);
  const std::uint64_t bytes =
      detail::saturating_mul(std::uint64_t(view.sample_count()), std::uint64_t(size));
  detail::check_memory(bytes, memory_limit, "a compact copy of a strided level",
                       "the memory limit (interactive_options::memory_limit)");
  out.resize(static_cast<std::size_t>(bytes));
  const auto inc = view.effective_increments();
  const std::array<std::int64_t, 3> d = view.dims;
  detail::visit_scalar_type(view.type, [&](auto tag) {
    using T = typename decltype(tag)::type;
    const T* s = static_cast<const T*>(view.data) + view.component;
    T* o = reinterpret_cast<T*>(out.data());
    // One row (j, k) per item: each reads its fine row's cache lines once.
    smp::parallel_for(0, d[1] * d[2], std::max<std::int64_t>(1, 16384 / d[0]),
                      [&](std::int64_t b, std::int64_t e) {
                        for (std::int64_t r = b; r < e; ++r) {
                          const T* p = s + (r % d[1]) * inc[1] + (r / d[1]) * inc[2];
                          T* q = o + r * d[0];
                          for (std::int64_t i = 0; i < d[0]; ++i) q[i] = p[i * inc[0]];
                        }
                      });
  });
  volume_view v = view;
  v.data = out.data();
  v.components = 1;
  v.component = 0;
  v.increments = {0, 0, 0};
  return v;
}

struct volume_pyramid::impl {
  struct stored_level {
    sample_rate rate{};
    volume_view view{};
    buffer<std::byte> samples;
  };
  std::uint64_t memory_limit = 0;
  mutable std::mutex mutex;
  std::vector<std::unique_ptr<stored_level>> levels;
};

namespace {

/// Mean of each block, summed in double in x-fastest order within the block (dz, then dy, then
/// dx), one coarse row (J, K) per task item.
template <class T, class O>
void average_blocks(const volume_view& v, sample_rate rate, const std::array<std::int64_t, 3>& d,
                    O* out) {
  const T* s = static_cast<const T*>(v.data) + v.component;
  const auto inc = v.effective_increments();
  const std::int64_t rows = d[1] * d[2];
  const double inv = 1.0 / (double(rate[0]) * double(rate[1]) * double(rate[2]));
  smp::parallel_for(0, rows, std::max<std::int64_t>(1, 4096 / d[0]), [&](std::int64_t b,
                                                                         std::int64_t e) {
    std::vector<double> acc(static_cast<std::size_t>(d[0]));
    for (std::int64_t r = b; r < e; ++r) {
      const std::int64_t J = r % d[1], K = r / d[1];
      std::fill(acc.begin(), acc.end(), 0.0);
      for (int dz = 0; dz < rate[2]; ++dz)
        for (int dy = 0; dy < rate[1]; ++dy) {
          const T* p = s + (J * rate[1] + dy) * inc[1] + (K * rate[2] + dz) * inc[2];
          for (std::int64_t I = 0; I < d[0]; ++I) {
            const T* q = p + I * rate[0] * inc[0];
            double sum = acc[static_cast<std::size_t>(I)];
            for (int dx = 0; dx < rate[0]; ++dx) sum += static_cast<double>(q[dx * inc[0]]);
            acc[static_cast<std::size_t>(I)] = sum;
          }
        }
      O* o = out + r * d[0];
      for (std::int64_t I = 0; I < d[0]; ++I)
        o[I] = static_cast<O>(acc[static_cast<std::size_t>(I)] * inv);
    }
  });
}

}  // namespace

volume_pyramid::volume_pyramid(const volume_view& volume, std::uint64_t memory_limit)
    : full_(volume), impl_(std::make_unique<impl>()) {
  volume.validate();
  impl_->memory_limit = memory_limit;
}
volume_pyramid::~volume_pyramid() = default;

volume_view volume_pyramid::level(sample_rate rate) {
  check_rate(rate);
  if (rate == sample_rate{1, 1, 1}) return full_;
  const auto d = averaged_dims(full_.dims, rate);
  for (int a = 0; a < 3; ++a)
    if (d[a] < 2)
      throw error("fleet: averaging by " + std::to_string(rate[a]) + " leaves axis " +
                  std::to_string(a) + " with fewer than 2 samples");
  std::lock_guard lock(impl_->mutex);
  for (const auto& l : impl_->levels)
    if (l->rate == rate) return l->view;
  auto l = std::make_unique<impl::stored_level>();
  l->rate = rate;
  const bool dbl = full_.type == scalar_type::float64;
  const std::uint64_t n = detail::saturating_mul(detail::saturating_mul(std::uint64_t(d[0]), std::uint64_t(d[1])),
                                                 std::uint64_t(d[2]));
  const std::uint64_t bytes = detail::saturating_mul(n, dbl ? sizeof(double) : sizeof(float));
  detail::check_memory(bytes, impl_->memory_limit, "averaged pyramid level " + std::to_string(rate[0]) + "x" +
                                                 std::to_string(rate[1]) + "x" + std::to_string(rate[2]),
                       "the pyramid's memory limit (interactive_options::memory_limit)");
  l->samples.resize(static_cast<std::size_t>(bytes));
  detail::visit_scalar_type(full_.type, [&](auto tag) {
    using T = typename decltype(tag)::type;
    if (dbl)
      average_blocks<T, double>(full_, rate, d, reinterpret_cast<double*>(l->samples.data()));
    else
      average_blocks<T, float>(full_, rate, d, reinterpret_cast<float*>(l->samples.data()));
  });
  volume_view& v = l->view;
  v.data = l->samples.data();
  v.type = dbl ? scalar_type::float64 : scalar_type::float32;
  v.components = 1;
  v.component = 0;
  v.dims = d;
  v.increments = {0, 0, 0};
  v.extent_begin = {0, 0, 0};
  v.direction = full_.direction;
  for (int a = 0; a < 3; ++a) v.spacing[a] = full_.spacing[a] * rate[a];
  // A block's mean stands for the block's centre: (k - 1) / 2 fine samples in from its corner.
  v.origin = world_of(full_, {0.5 * (rate[0] - 1), 0.5 * (rate[1] - 1), 0.5 * (rate[2] - 1)});
  impl_->levels.push_back(std::move(l));
  return impl_->levels.back()->view;
}

std::size_t volume_pyramid::bytes() const {
  std::lock_guard lock(impl_->mutex);
  std::size_t b = 0;
  for (const auto& l : impl_->levels) b += l->samples.size();
  return b;
}

}  // namespace fleet
