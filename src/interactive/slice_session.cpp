// slice_session: plane cuts on the session's thread, the newest plane first, a coarse cut the
// frame budget picks (its costs from cost_model.h, the choice from budget_choice.h) and then the
// full one; the meshes come from mesh_pool.h.
#include "fleet/slice_session.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "fleet/smp.h"
#include "interactive/budget_choice.h"
#include "interactive/cost_model.h"
#include "interactive/mesh_pool.h"

namespace fleet {
namespace {

using clock = std::chrono::steady_clock;

/// One resolution of the volume: its view, the scratch of its cuts (the session's thread is the
/// only one that cuts after the constructor) and what the cost model knows of it.
struct slice_level {
  volume_view view{};
  plane_cut_workspace workspace;
  detail::level_record record;
  sample_rate rate() const noexcept { return record.rate; }
  bool full() const noexcept { return rate() == sample_rate{1, 1, 1}; }
};

/// A request: its plane, where it ran from, and its cancellation flags (the full cut's, set by
/// a newer request; the destructor's, which also stops the coarse cut).
struct slice_job {
  std::uint64_t generation = 0;
  std::array<double, 3> origin{}, normal{};
  smp::backend backend = smp::backend::sequential;
  int threads = 0;
  clock::time_point requested{};
  std::atomic<bool> cancel_full{false};
  std::atomic<bool> stop{false};
};

/// The cost model reads a cut's timings as an extraction's: its triangles, the passes that
/// scale with them (allocation and generation) and the whole.
contour_stats as_contour_stats(const plane_cut_stats& s) {
  contour_stats c;
  c.points = s.points;
  c.cells = s.cells;
  c.seconds_classify = s.seconds_classify;
  c.seconds_count = s.seconds_count;
  c.seconds_allocate = s.seconds_allocate;
  c.seconds_generate = s.seconds_generate;
  c.seconds_total = s.seconds_total;
  return c;
}

void check_plane(const std::array<double, 3>& origin, const std::array<double, 3>& normal) {
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(origin[a]) || !std::isfinite(normal[a]))
      throw error("fleet: slice_session: the plane's origin and normal must be finite");
  if (normal[0] == 0 && normal[1] == 0 && normal[2] == 0)
    throw error("fleet: slice_session: the plane's normal must not be zero");
}

}  // namespace

struct slice_session::impl {
  impl(const volume_view& volume, const slice_options& options);
  ~impl();

  slice_level& level_for(sample_rate rate);
  plane_cut_options cut_options(const slice_job& j, const std::atomic<bool>* cancel) const;
  void warm_up();
  void set_row_estimates() const;
  std::size_t pick(double budget, bool hysteresis, const triangle_mesh& into,
                   double* predicted) const;
  void publish(slice_result r, bool final_cut);
  std::optional<slice_result> take_ready();
  void worker_main();

  volume_view full;
  slice_options opt;
  std::vector<std::unique_ptr<slice_level>> levels;
  std::vector<slice_level*> order;  // the budget's levels, coarsest first
  slice_level* full_level = nullptr;
  slice_level* preview_level = nullptr;
  std::shared_ptr<detail::mesh_pool> coarse_pool, full_pool;

  // The cost model, under model_mutex (the session's thread learns, choose_rate() reads).
  mutable std::mutex model_mutex;
  mutable detail::cost_model model;
  double row_density = 0;  // visited rows of the last cut times its factor squared
  std::optional<std::size_t> last_level;

  // Shared with the thread, under mutex.
  mutable std::mutex mutex;
  std::condition_variable wake, done;
  std::uint64_t generation = 0;        // the newest request
  std::uint64_t delivered = 0;         // the newest generation handed over by latest()/wait()
  std::uint64_t final_generation = 0;  // the newest generation whose last cut is finished
  std::shared_ptr<slice_job> pending, running;
  std::optional<slice_result> ready;
  bool ready_final = false;
  std::exception_ptr failure;
  bool stop = false;
  std::atomic<std::uint64_t> cancelled{0};
  std::thread worker;
};

slice_session::impl::impl(const volume_view& volume, const slice_options& options)
    : full(volume), opt(options) {
  volume.validate();
  for (int a = 0; a < 3; ++a)
    if (volume.dims[a] < 2)
      throw error("fleet: slice_session needs at least 2 samples along every axis");
  if (!(opt.frame_budget >= 0.0) || !std::isfinite(opt.frame_budget))
    throw error("fleet: frame_budget must be a finite number of seconds >= 0");
  coarse_pool = std::make_shared<detail::mesh_pool>();
  full_pool = std::make_shared<detail::mesh_pool>();
  full_level = &level_for({1, 1, 1});
  preview_level = &level_for(opt.preview_rate);  // checks it
  if (opt.frame_budget > 0) {
    for (int k = 8; k >= 2; k /= 2) {
      const auto d = strided_dims(full.dims, {k, k, k});
      if (std::min({d[0], d[1], d[2]}) >= 2) order.push_back(&level_for({k, k, k}));
    }
    order.push_back(full_level);
    warm_up();
  }
  worker = std::thread([this] { worker_main(); });
}

slice_session::impl::~impl() {
  {
    std::lock_guard lock(mutex);
    stop = true;
    pending.reset();
    if (running) {
      running->stop.store(true);
      running->cancel_full.store(true);
    }
  }
  wake.notify_all();
  if (worker.joinable()) worker.join();
}

slice_level& slice_session::impl::level_for(sample_rate rate) {
  for (auto& l : levels)
    if (l->rate() == rate) return *l;
  auto l = std::make_unique<slice_level>();
  l->record.rate = rate;
  l->view = rate == sample_rate{1, 1, 1} ? full : strided_view(full, rate);
  for (int a = 0; a < 3; ++a)
    if (l->view.dims[a] < 2)
      throw error("fleet: sample rate " + std::to_string(rate[a]) + " leaves axis " +
                  std::to_string(a) + " with fewer than 2 samples");
  l->record.samples = l->view.dims[1] * l->view.dims[2];  // until a cut tells its rows
  levels.push_back(std::move(l));
  return *levels.back();
}

plane_cut_options slice_session::impl::cut_options(const slice_job& j,
                                                   const std::atomic<bool>* cancel) const {
  plane_cut_options o;
  o.origin = j.origin;
  o.normal = j.normal;
  o.compute_scalars = opt.compute_scalars;
  o.compute_normals = opt.compute_normals;
  o.memory_limit = opt.memory_limit;
  o.cancel = cancel;
  return o;
}

void slice_session::impl::warm_up() {
  // Every level is cut twice through the volume's centre by an oblique plane (the second, warm,
  // time is its first for the cost model) into one of its pool's meshes, and a second mesh is
  // given as much room: a cut inside the frame should neither fault in scratch nor grow a mesh.
  // The model is fitted on the two coarsest levels, as the iso-value sessions' is.
  slice_job j;
  std::array<double, 3> lo{}, hi{};
  for (int a = 0; a < 3; ++a) hi[a] = double(full.dims[a] - 1);
  for (int a = 0; a < 3; ++a) {
    double c = 0;  // world centre: the index-space centre through origin, spacing, direction
    for (int b = 0; b < 3; ++b)
      c += full.direction[a * 3 + b] * full.spacing[b] *
           (double(full.extent_begin[b]) + 0.5 * (lo[b] + hi[b]));
    j.origin[a] = full.origin[a] + c;
  }
  j.normal = {0.36, 0.48, 0.8};
  const plane_cut_options o = cut_options(j, nullptr);
  std::vector<plane_cut_stats> warm;
  for (slice_level* l : order) {
    auto& pool = l->full() ? full_pool : coarse_pool;
    auto a = pool->take(), b = pool->take();
    cut_plane(l->view, o, *a, &l->workspace);
    const plane_cut_stats st = cut_plane(l->view, o, *a, &l->workspace);
    warm.push_back(st);
    l->record.samples = std::max<std::int64_t>(1, st.rows_visited);
    l->record.prepared = {st.seconds_total, double(st.cells)};
    model.remember_layout(a->layout);
    b->reserve(a->layout);
    pool->give_back(std::move(a));
    pool->give_back(std::move(b));
  }
  const contour_stats s0 = as_contour_stats(warm[0]);
  if (order.size() < 2) {
    model.fit(order[0]->record, s0, nullptr, nullptr);
  } else {
    const contour_stats s1 = as_contour_stats(warm[1]);
    model.fit(order[0]->record, s0, &order[1]->record, &s1);
  }
  // The density of the last (finest) warm cut, for the first request's estimates.
  const double k = detail::mean_factor(order.back()->rate());
  row_density = double(warm.back().rows_visited) * k * k;
}

void slice_session::impl::set_row_estimates() const {
  // The cost model's per-level work count: the rows the newest plane visits at that level,
  // which, like its triangles, shrink with the factor squared.
  if (row_density <= 0) return;
  for (slice_level* l : order) {
    const double k = detail::mean_factor(l->rate());
    l->record.samples = std::max<std::int64_t>(1, std::int64_t(std::llround(row_density / (k * k))));
  }
}

std::size_t slice_session::impl::pick(double budget, bool hysteresis, const triangle_mesh& into,
                                      double* predicted) const {
  set_row_estimates();
  std::vector<detail::level_cost> costs;
  for (slice_level* l : order)
    costs.push_back({model.margin_for(l->record) * model.predict(l->record),
                     l->full() ? 0.0 : model.growth_seconds(l->record, into, false)});
  const detail::budget_choice c =
      detail::choose_level(costs, budget, hysteresis ? last_level : std::nullopt);
  if (predicted) *predicted = model.predict(order[c.level]->record) + costs[c.level].growth;
  return c.level;
}

void slice_session::impl::publish(slice_result r, bool final_cut) {
  std::lock_guard lock(mutex);
  // Never behind what the caller has already seen, or what waits to be taken.
  if (r.generation < delivered || (ready && r.generation < ready->generation)) {
    cancelled.fetch_add(1);
    return;
  }
  if (final_cut) final_generation = std::max(final_generation, r.generation);
  ready = std::move(r);
  ready_final = final_cut;
  done.notify_all();
}

void slice_session::impl::worker_main() {
  for (;;) {
    std::shared_ptr<slice_job> j;
    {
      std::unique_lock lock(mutex);
      wake.wait(lock, [this] { return stop || pending; });
      if (stop) return;
      j = std::move(pending);
      running = j;
    }
    std::exception_ptr caught;
    try {
      smp::scoped_backend scope(j->backend, j->threads);
      // The coarse cut: the budget's level, or the preview's. It is never cancelled by a newer
      // request (it fits the budget), so that a plane moving every frame still shows cuts.
      slice_level* l = preview_level;
      double predicted = 0;
      std::unique_ptr<triangle_mesh> mesh;
      if (opt.frame_budget > 0) {
        std::lock_guard lock(model_mutex);
        mesh = coarse_pool->take();
        const std::size_t i = pick(opt.frame_budget, true, *mesh, &predicted);
        last_level = i;
        l = order[i];
        if (l->full()) {
          coarse_pool->give_back(std::move(mesh));
          mesh.reset();
        }
      }
      auto& pool = l->full() ? full_pool : coarse_pool;
      if (!mesh) mesh = pool->take();
      const std::size_t room_before = mesh->capacity_bytes();
      slice_result r;
      r.generation = j->generation;
      r.origin = j->origin;
      r.normal = j->normal;
      r.rate = l->rate();
      r.predicted_seconds = predicted;
      try {
        r.stats = cut_plane(l->view, cut_options(*j, &j->stop), *mesh, &l->workspace);
      } catch (...) {
        pool->give_back(std::move(mesh));
        throw;
      }
      r.latency_seconds = std::chrono::duration<double>(clock::now() - j->requested).count();
      const bool grew = mesh->capacity_bytes() > room_before;
      const mesh_layout out = mesh->layout;
      r.mesh = pool->share(std::move(mesh));
      const bool final_cut = l->full() || !opt.refine;
      if (opt.frame_budget > 0) {
        std::lock_guard lock(model_mutex);
        const double k = detail::mean_factor(l->rate());
        row_density = double(r.stats.rows_visited) * k * k;
        l->record.samples = std::max<std::int64_t>(1, r.stats.rows_visited);
        model.learn(l->record, predicted, as_contour_stats(r.stats), out, grew);
      }
      publish(std::move(r), final_cut);
      if (final_cut) {
        std::lock_guard lock(mutex);
        running.reset();
        done.notify_all();
        continue;
      }

      // The full cut, unless a newer request is waiting; a newer one cancels it.
      {
        std::lock_guard lock(mutex);
        if (pending || j->cancel_full.load()) {
          running.reset();
          cancelled.fetch_add(1);
          done.notify_all();
          continue;
        }
      }
      auto fmesh = full_pool->take();
      slice_result f;
      f.generation = j->generation;
      f.origin = j->origin;
      f.normal = j->normal;
      try {
        f.stats = cut_plane(full_level->view, cut_options(*j, &j->cancel_full), *fmesh,
                            &full_level->workspace);
      } catch (...) {
        full_pool->give_back(std::move(fmesh));
        throw;
      }
      f.latency_seconds = std::chrono::duration<double>(clock::now() - j->requested).count();
      f.mesh = full_pool->share(std::move(fmesh));
      bool newer = false;
      {
        std::lock_guard lock(mutex);
        newer = generation != j->generation;
      }
      if (newer) {
        cancelled.fetch_add(1);  // finished, but a newer plane was asked for: not shown
      } else {
        publish(std::move(f), true);
      }
      std::lock_guard lock(mutex);
      running.reset();
      done.notify_all();
    } catch (const fleet::cancelled&) {
      std::lock_guard lock(mutex);
      running.reset();
      cancelled.fetch_add(1);
      done.notify_all();
    } catch (...) {
      caught = std::current_exception();
    }
    // Published only after the handler has ended, so the worker holds no reference to the
    // exception once the caller may rethrow it (and destroy it on the caller's thread).
    if (caught) {
      std::lock_guard lock(mutex);
      running.reset();
      if (j->generation == generation) failure = std::move(caught);
      done.notify_all();
    }
  }
}

std::optional<slice_result> slice_session::impl::take_ready() {
  if (failure) std::rethrow_exception(std::exchange(failure, nullptr));
  std::optional<slice_result> out = std::move(ready);
  ready.reset();
  if (out) delivered = std::max(delivered, out->generation);
  return out;
}

// --- the public class forwards to its implementation -------------------------------------------

slice_session::slice_session(const volume_view& volume, slice_options options)
    : impl_(std::make_unique<impl>(volume, options)) {}

slice_session::~slice_session() = default;

std::uint64_t slice_session::request(const std::array<double, 3>& origin,
                                     const std::array<double, 3>& normal) {
  check_plane(origin, normal);
  impl& d = *impl_;
  auto j = std::make_shared<slice_job>();
  j->origin = origin;
  j->normal = normal;
  j->backend = smp::current_backend();
  j->threads = smp::configured_threads();
  j->requested = clock::now();
  std::uint64_t gen;
  {
    std::lock_guard lock(d.mutex);
    gen = j->generation = ++d.generation;
    if (d.pending) {
      d.pending.reset();  // never started: dropped
      d.cancelled.fetch_add(1);
    }
    if (d.running) d.running->cancel_full.store(true);
    d.pending = std::move(j);
  }
  d.wake.notify_one();
  return gen;
}

std::optional<slice_result> slice_session::latest() {
  std::lock_guard lock(impl_->mutex);
  return impl_->take_ready();
}

std::optional<slice_result> slice_session::wait(double timeout_seconds) {
  impl& d = *impl_;
  std::unique_lock lock(d.mutex);
  d.done.wait_for(lock, std::chrono::duration<double>(std::max(0.0, timeout_seconds)), [&] {
    if (d.failure) return true;
    if (d.generation == 0) return true;  // nothing asked
    if (d.ready && d.ready_final && d.ready->generation == d.generation) return true;
    // The newest request's last cut was handed over already, or it ended with nothing to hand
    // over (cancelled, failed): nothing more will come for it.
    const bool scheduled = d.pending || (d.running && d.running->generation == d.generation);
    return !scheduled && !(d.ready && d.ready->generation == d.generation);
  });
  return d.take_ready();
}

std::uint64_t slice_session::requested() const noexcept {
  std::lock_guard lock(impl_->mutex);
  return impl_->generation;
}

std::uint64_t slice_session::cancelled_count() const noexcept { return impl_->cancelled.load(); }

std::pair<sample_rate, double> slice_session::choose_rate(double budget_seconds) const {
  impl& d = *impl_;
  if (d.opt.frame_budget <= 0 && d.order.empty()) return {d.preview_level->rate(), 0.0};
  if (!(budget_seconds >= 0) || !std::isfinite(budget_seconds))
    throw error("fleet: choose_rate: the budget must be a finite number of seconds >= 0");
  std::lock_guard lock(d.model_mutex);
  auto mesh = d.coarse_pool->take();  // the one a request would write into
  double predicted = 0;
  const std::size_t i = d.pick(budget_seconds, false, *mesh, &predicted);
  d.coarse_pool->give_back(std::move(mesh));
  return {d.order[i]->rate(), predicted};
}

}  // namespace fleet
