// progressive_contour: the session. The immediate surface on the calling thread, the full one on
// the session's worker thread, cancellation of stale work, and the frame budget's choice of level
// (its costs from cost_model.h, the choice itself from budget_choice.h); the spare meshes come
// from mesh_pool.h and are grown ahead of need on the grower thread.
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/value_range.h"
#include "fleet/interactive.h"
#include "interactive/budget_choice.h"
#include "interactive/cost_model.h"
#include "interactive/mesh_pool.h"

namespace fleet {
namespace {

using clock = std::chrono::steady_clock;

double seconds_between(clock::time_point a, clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

bool uniform(sample_rate r) { return r[0] == r[1] && r[1] == r[2]; }

/// What every extraction of a session asks for: one value, the session's arrays and its memory
/// limit (the row ranges and the cancellation flag are set per call).
contour_options extraction_options(const interactive_options& opt, double value) {
  contour_options o;
  o.values = {value};
  o.compute_normals = opt.compute_normals;
  o.compute_gradients = opt.compute_gradients;
  o.compute_scalars = opt.compute_scalars;
  o.memory_limit = opt.memory_limit;
  return o;
}

/// One resolution of the volume, with its metadata, the scratch of the immediate extraction and
/// what the cost model knows of it.
struct level {
  volume_view view{};
  buffer<std::byte> copy;  // the samples view reads, when a compact copy (strided_copy)
  row_minmax ranges;
  contour_workspace workspace;  // used by request() only (the worker has its own)
  detail::level_record record;
  sample_rate rate() const noexcept { return record.rate; }
};

/// A background extraction: its request and its cancellation flag.
struct job {
  std::uint64_t generation = 0;
  double value = 0;
  smp::backend backend = smp::backend::sequential;
  int threads = 0;
  std::atomic<bool> cancel{false};
  clock::time_point cancel_time{};  // guarded by the session's mutex
};

/// The budget's choice for one request.
struct pick {
  level* l = nullptr;
  double predicted = 0;  // seconds: the extraction's, and the growth of the mesh it writes into
  // A finer level whose extraction fits the budget but whose surface the mesh has no room for
  // (null when none): the grower should grow a spare for it.
  level* grow_for = nullptr;
};

/// A calibration extraction kept for the request that made it (request()).
struct kept_extraction {
  const level* l = nullptr;
  double value = 0;
  contour_stats stats;
  std::unique_ptr<triangle_mesh> mesh;
};

}  // namespace

struct progressive_contour::impl {
  impl(const volume_view& volume, const interactive_options& options);
  ~impl();

  interactive_result request(double value);
  std::optional<interactive_result> take_ready();
  std::optional<interactive_result> wait(double timeout_seconds);
  pick pick_rate(double budget, double value, bool hysteresis, const triangle_mesh& into);

  level& level_for(sample_rate rate);
  void prepare_budget();
  void calibrate(double value);
  void release_kept();
  void post_growth(mesh_layout target);
  void grow_spare(const mesh_layout& target);
  void worker_main();
  void grower_main();

  volume_view full;
  interactive_options opt;
  std::unique_ptr<volume_pyramid> pyramid;
  std::vector<std::unique_ptr<level>> levels;  // all made by the constructor
  std::vector<level*> uniform_order;           // its uniform levels, coarsest first
  const level* full_level = nullptr;
  std::shared_ptr<detail::mesh_pool> preview_pool, full_pool;

  // Used by request() and choose_rate() only, under request_mutex.
  mutable std::mutex request_mutex;
  detail::cost_model model;
  bool calibrated = false;
  bool prepared = false;  // prepare_budget() has faulted in the levels the budget may pick
  std::array<kept_extraction, 2> kept;  // the calibration's last extraction of each level
  const level* last_level = nullptr;    // the budget's last choice

  // Shared with the threads, under mutex.
  mutable std::mutex mutex;
  std::condition_variable wake, done, grow_wake;
  std::uint64_t generation = 0;
  std::shared_ptr<job> pending, running;
  std::optional<mesh_layout> grow;    // a spare mesh for the grower to grow to this layout
  std::atomic<bool> growing{false};   // one is posted or being grown (written under mutex)
  bool requesting = false;            // a request() is running: the grower waits
  std::optional<interactive_result> ready;
  std::exception_ptr failure;
  bool stop = false;
  double max_cancel_latency = 0;
  std::atomic<std::uint64_t> cancelled{0};
  std::thread worker;
  std::thread grower;  // with a frame budget only
};

progressive_contour::impl::impl(const volume_view& volume, const interactive_options& options)
    : full(volume), opt(options) {
  volume.validate();
  for (int a = 0; a < 3; ++a)
    if (volume.dims[a] < 2)
      throw error("fleet: progressive_contour needs at least 2 samples along every axis");
  if (!(opt.frame_budget >= 0.0) || !std::isfinite(opt.frame_budget))
    throw error("fleet: frame_budget must be a finite number of seconds >= 0");
  if (opt.mode == downsample_mode::averaged)
    pyramid = std::make_unique<volume_pyramid>(volume, opt.memory_limit);
  preview_pool = std::make_shared<detail::mesh_pool>();
  full_pool = std::make_shared<detail::mesh_pool>();
  full_level = &level_for({1, 1, 1});
  level_for(opt.preview_rate);  // checks it
  if (opt.frame_budget > 0)
    for (int k = 2; k <= 8; k *= 2) {
      const auto d = opt.mode == downsample_mode::strided ? strided_dims(full.dims, {k, k, k})
                                                          : averaged_dims(full.dims, {k, k, k});
      if (std::min({d[0], d[1], d[2]}) >= 2) level_for({k, k, k});
    }
  for (const auto& l : levels)
    if (uniform(l->rate())) uniform_order.push_back(l.get());
  std::sort(uniform_order.begin(), uniform_order.end(), [](const level* x, const level* y) {
    return x->record.samples < y->record.samples;
  });
  if (opt.frame_budget > 0) {
    model.set_fresh_seconds_per_byte(detail::fresh_memory_seconds_per_byte());
    prepare_budget();
  }
  worker = std::thread([this] { worker_main(); });
  if (opt.frame_budget > 0) grower = std::thread([this] { grower_main(); });
}

progressive_contour::impl::~impl() {
  {
    std::lock_guard lock(mutex);
    stop = true;
    pending.reset();
    if (running) running->cancel.store(true);
  }
  wake.notify_all();
  grow_wake.notify_all();
  if (worker.joinable()) worker.join();
  if (grower.joinable()) grower.join();
}

level& progressive_contour::impl::level_for(sample_rate rate) {
  for (auto& l : levels)
    if (l->rate() == rate) return *l;
  auto l = std::make_unique<level>();
  l->record.rate = rate;
  if (rate == sample_rate{1, 1, 1})
    l->view = full;
  else if (opt.mode == downsample_mode::strided && opt.strided_copy)
    l->view = compact_copy(strided_view(full, rate), l->copy, opt.memory_limit);
  else if (opt.mode == downsample_mode::strided)
    l->view = strided_view(full, rate);
  else
    l->view = pyramid->level(rate);
  for (int a = 0; a < 3; ++a)
    if (l->view.dims[a] < 2)
      throw error("fleet: sample rate " + std::to_string(rate[a]) + " leaves axis " +
                  std::to_string(a) + " with fewer than 2 samples");
  if (opt.skip_rows) l->ranges = row_minmax(l->view, opt.memory_limit);
  l->record.samples = l->view.sample_count();
  levels.push_back(std::move(l));
  return *levels.back();
}

void progressive_contour::impl::release_kept() {
  for (kept_extraction& k : kept)
    if (k.mesh) preview_pool->give_back(std::move(k.mesh));
}

void progressive_contour::impl::prepare_budget() {
  // A level's first extraction faults in its scratch and grows a mesh to its surface, which a
  // request inside a frame cannot afford. So every level the budget may pick is extracted here,
  // coarsest first, twice into one of the preview pool's meshes (the second, warm, time is the
  // level's first for the cost model), and a second mesh is given as much room. The full level
  // only when the finest other level took at most half the budget, so that large volumes do not
  // pay for a level the budget will not pick. The model itself is fitted at the first request's
  // value (calibrate()): pass 1's cost depends on the rows the value lets it skip.
  const auto range = detail::value_range(uniform_order.front()->view);
  contour_options o =
      extraction_options(opt, std::isnan(range[0]) ? 0.0 : 0.5 * (range[0] + range[1]));
  double finest_seconds = 0;
  for (level* l : uniform_order) {
    const bool is_full = l->rate() == sample_rate{1, 1, 1};
    if (is_full && uniform_order.size() > 1 && finest_seconds > 0.5 * opt.frame_budget) break;
    o.ranges = opt.skip_rows ? &l->ranges : nullptr;
    auto a = preview_pool->take(), b = preview_pool->take();
    flying_edges_3d(l->view, o, *a, &l->workspace);
    const contour_stats st = flying_edges_3d(l->view, o, *a, &l->workspace);
    finest_seconds = st.seconds_total;
    l->record.prepared = {st.seconds_total, double(st.cells)};
    b->reserve(a->layout);
    preview_pool->give_back(std::move(a));
    preview_pool->give_back(std::move(b));
  }
  prepared = true;
}

void progressive_contour::impl::calibrate(double value) {
  // Times the two coarsest levels (1/512 and 1/64 of the volume at k = 8 and 4), keeping each
  // level's faster run and its last extraction: when the request that calibrates picks one of
  // these levels, its surface is already made.
  contour_options o = extraction_options(opt, value);
  release_kept();
  auto time_level = [&](level& l, contour_stats& best, kept_extraction& keep) {
    o.ranges = opt.skip_rows ? &l.ranges : nullptr;
    auto mesh = preview_pool->take();
    contour_stats st;
    for (int rep = 0; rep < (prepared ? 1 : 2); ++rep) {
      st = flying_edges_3d(l.view, o, *mesh, &l.workspace);
      if (rep == 0 || st.seconds_total < best.seconds_total) best = st;
    }
    keep.l = &l;
    keep.value = value;
    keep.stats = st;
    keep.mesh = std::move(mesh);
  };
  contour_stats s0, s1;
  level& l0 = *uniform_order[0];
  time_level(l0, s0, kept[0]);
  if (uniform_order.size() < 2) {
    model.fit(l0.record, s0, nullptr, nullptr);
  } else {
    level& l1 = *uniform_order[1];
    time_level(l1, s1, kept[1]);
    model.fit(l0.record, s0, &l1.record, &s1);
  }
  for (const kept_extraction& k : kept)
    if (k.mesh) model.remember_layout(k.mesh->layout);
  calibrated = true;
}

pick progressive_contour::impl::pick_rate(double budget, double value, bool hysteresis,
                                          const triangle_mesh& into) {
  if (!calibrated) calibrate(value);
  // The margin multiplies the extraction's prediction, not the page faults (measured apart).
  const bool busy = growing.load();
  std::vector<detail::level_cost> costs;
  std::optional<std::size_t> last;
  for (level* l : uniform_order) {
    if (hysteresis && l == last_level) last = costs.size();
    costs.push_back({model.margin_for(l->record) * model.predict(l->record),
                     model.growth_seconds(l->record, into, busy)});
  }
  const detail::budget_choice c = detail::choose_level(costs, budget, last);
  pick p;
  p.l = uniform_order[c.level];
  // A level picked though it must grow while the grower is busy (the coarsest) counts its growth
  // as nothing, so that the margin does not learn from an infinite prediction.
  const double g = costs[c.level].growth;
  p.predicted = model.predict(p.l->record) + (std::isfinite(g) ? g : 0.0);
  if (c.grow_for) p.grow_for = uniform_order[*c.grow_for];
  return p;
}

void progressive_contour::impl::post_growth(mesh_layout target) {
  // Posted once the request's extraction is done: the grower would fault pages in beside it.
  bool posted = false;
  {
    std::lock_guard lock(mutex);
    if (!growing) {
      grow = std::move(target);
      growing = true;  // from now on no request grows a mesh beside the grower
      posted = true;
    }
  }
  if (posted) grow_wake.notify_one();
}

void progressive_contour::impl::grow_spare(const mesh_layout& target) {
  if (opt.memory_limit > 0 && triangle_mesh{}.missing_bytes(target) > opt.memory_limit) return;
  std::unique_ptr<triangle_mesh> m = preview_pool->take_to_grow(target);
  if (!m) return;
  // While a request runs the grower waits between pages (faulting pages in beside an extraction
  // slows it even at the idle policy), but at most 20 ms at a time, so that requests back to
  // back do not keep the growth off for good.
  auto pause = [this] {
    std::unique_lock lock(mutex);
    grow_wake.wait_for(lock, std::chrono::milliseconds(20), [this] { return stop || !requesting; });
  };
  try {
    m->reserve(target, pause);
  } catch (const std::bad_alloc&) {
    // Not grown: a request that picks the level grows its mesh itself (or fails with the error
    // that extraction reports).
  }
  preview_pool->give_back(std::move(m));
}

interactive_result progressive_contour::impl::request(double value) {
  if (!std::isfinite(value)) throw error("fleet: contour values must be finite");
  std::lock_guard serial(request_mutex);
  std::uint64_t gen;
  // Until this request returns, the grower thread waits (grow_spare).
  struct requesting_scope {
    impl& s;
    ~requesting_scope() {
      {
        std::lock_guard lock(s.mutex);
        s.requesting = false;
      }
      s.grow_wake.notify_all();
    }
  } requesting_guard{*this};
  {
    std::lock_guard lock(mutex);
    requesting = true;
    gen = ++generation;
    ready.reset();
    failure = nullptr;
    if (pending) {
      pending.reset();  // never started: dropped
      cancelled.fetch_add(1);
    }
    if (running && !running->cancel.load()) {
      running->cancel_time = clock::now();
      running->cancel.store(true);
    }
  }

  interactive_result res;
  res.generation = gen;
  res.value = value;
  level* l = nullptr;
  std::unique_ptr<triangle_mesh> taken;    // the mesh the budget chose for (the most room)
  std::optional<mesh_layout> grow_target;  // a spare to grow, after this extraction
  if (opt.frame_budget > 0) {
    taken = preview_pool->take();
    const pick p = pick_rate(opt.frame_budget, value, true, *taken);
    l = p.l;
    last_level = l;
    res.predicted_seconds = p.predicted;
    if (p.grow_for) grow_target = model.roomy_layout(p.grow_for->record);
  } else {
    l = &level_for(opt.preview_rate);
  }
  res.rate = l->rate();
  contour_options o = extraction_options(opt, value);
  o.ranges = opt.skip_rows ? &l->ranges : nullptr;
  std::unique_ptr<triangle_mesh> mesh;
  for (kept_extraction& k : kept)
    if (!mesh && k.mesh && k.l == l && k.value == value) {
      mesh = std::move(k.mesh);  // this request calibrated, on the level it picked
      res.stats = k.stats;
    }
  release_kept();
  bool grew = false;
  if (mesh) {
    if (taken) preview_pool->give_back(std::move(taken));
  } else {
    mesh = taken ? std::move(taken) : preview_pool->take();
    const std::size_t bytes_before = mesh->capacity_bytes();
    try {
      res.stats = flying_edges_3d(l->view, o, *mesh, &l->workspace);
    } catch (...) {
      preview_pool->give_back(std::move(mesh));
      throw;
    }
    grew = mesh->capacity_bytes() > bytes_before;
    // What the growth cost beyond the extraction's prediction raises the cost of fresh memory
    // where it is more than the constructor's probe found.
    if (grew && res.predicted_seconds > 0)
      model.learn_growth(double(mesh->capacity_bytes() - bytes_before),
                         res.stats.seconds_total - model.predict(l->record));
  }
  const mesh_layout out = mesh->layout;
  res.mesh = preview_pool->share(std::move(mesh));
  model.learn(l->record, res.predicted_seconds, res.stats, out, grew);
  if (opt.frame_budget > 0 && !grow_target) {
    // The next request at this level needs a spare with room for its surface too while the
    // caller holds this result, or it would take a coarser level or grow inside the frame.
    const mesh_layout next = model.roomy_layout(l->record);
    if (!preview_pool->has_room_for(next)) grow_target = next;
  }
  if (grow_target) post_growth(*grow_target);

  if (opt.refine && !res.full_resolution()) {
    auto j = std::make_shared<job>();
    j->generation = gen;
    j->value = value;
    j->backend = smp::current_backend();
    j->threads = smp::configured_threads();
    {
      std::lock_guard lock(mutex);
      pending = std::move(j);
    }
    wake.notify_one();
  }
  return res;
}

void progressive_contour::impl::grower_main() {
  // At the idle policy the grower takes only what the frame loop leaves, rather than a CPU from
  // the next request; where the system refuses, the lowest priority of the normal policy.
  const sched_param none{};
  if (pthread_setschedparam(pthread_self(), SCHED_IDLE, &none) != 0)
    setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 19);
  std::unique_lock lock(mutex);
  for (;;) {
    grow_wake.wait(lock, [this] { return stop || grow; });
    if (stop) return;
    const mesh_layout target = std::move(*grow);
    grow.reset();
    lock.unlock();
    grow_spare(target);
    lock.lock();
    growing = false;
  }
}

void progressive_contour::impl::worker_main() {
  contour_workspace ws;  // the background extraction's own scratch
  const level& full_res = *full_level;
  for (;;) {
    std::shared_ptr<job> j;
    {
      std::unique_lock lock(mutex);
      wake.wait(lock, [this] { return stop || pending; });
      if (stop) return;
      j = std::move(pending);
      running = j;
    }
    contour_options o = extraction_options(opt, j->value);
    o.ranges = opt.skip_rows ? &full_res.ranges : nullptr;
    o.cancel = &j->cancel;
    auto mesh = full_pool->take();
    std::exception_ptr caught;
    try {
      smp::scoped_backend scope(j->backend, j->threads);
      interactive_result res;
      res.generation = j->generation;
      res.value = j->value;
      res.rate = {1, 1, 1};
      res.stats = flying_edges_3d(full_res.view, o, *mesh, &ws);
      res.mesh = full_pool->share(std::move(mesh));
      std::lock_guard lock(mutex);
      running.reset();
      if (j->generation == generation && !j->cancel.load()) {
        ready = std::move(res);
      } else {
        cancelled.fetch_add(1);  // finished, but a newer request came first: never delivered
      }
      done.notify_all();
    } catch (const fleet::cancelled&) {
      if (mesh) full_pool->give_back(std::move(mesh));
      std::lock_guard lock(mutex);
      running.reset();
      cancelled.fetch_add(1);
      max_cancel_latency =
          std::max(max_cancel_latency, seconds_between(j->cancel_time, clock::now()));
      done.notify_all();
    } catch (...) {
      caught = std::current_exception();
    }
    // Published only after the handler has ended, so the worker holds no reference to the
    // exception once the caller may rethrow it (and destroy it on the caller's thread).
    if (caught) {
      if (mesh) full_pool->give_back(std::move(mesh));
      std::lock_guard lock(mutex);
      running.reset();
      if (j->generation == generation) failure = std::move(caught);
      done.notify_all();
    }
  }
}

std::optional<interactive_result> progressive_contour::impl::take_ready() {
  if (failure) std::rethrow_exception(std::exchange(failure, nullptr));
  std::optional<interactive_result> out = std::move(ready);
  ready.reset();
  return out;
}

std::optional<interactive_result> progressive_contour::impl::wait(double timeout_seconds) {
  std::unique_lock lock(mutex);
  auto scheduled = [this] { return pending || (running && running->generation == generation); };
  done.wait_for(lock, std::chrono::duration<double>(std::max(0.0, timeout_seconds)),
                [&] { return ready || failure || !scheduled(); });
  return take_ready();
}

// --- the public class forwards to its implementation -------------------------------------------

progressive_contour::progressive_contour(const volume_view& volume, interactive_options options)
    : impl_(std::make_unique<impl>(volume, options)) {}

progressive_contour::~progressive_contour() = default;

interactive_result progressive_contour::request(double value) { return impl_->request(value); }

std::optional<interactive_result> progressive_contour::poll() {
  std::lock_guard lock(impl_->mutex);
  return impl_->take_ready();
}

std::optional<interactive_result> progressive_contour::wait(double timeout_seconds) {
  return impl_->wait(timeout_seconds);
}

std::uint64_t progressive_contour::cancelled_count() const noexcept {
  return impl_->cancelled.load();
}

double progressive_contour::max_cancel_latency() const noexcept {
  std::lock_guard lock(impl_->mutex);
  return impl_->max_cancel_latency;
}

std::pair<sample_rate, double> progressive_contour::choose_rate(double budget, double value) {
  if (!std::isfinite(value)) throw error("fleet: contour values must be finite");
  std::lock_guard serial(impl_->request_mutex);
  auto mesh = impl_->preview_pool->take();  // the one a request would write into
  const pick p = impl_->pick_rate(budget, value, false, *mesh);
  impl_->preview_pool->give_back(std::move(mesh));
  return {p.l->rate(), p.predicted};
}

double progressive_contour::budget_margin() const {
  std::lock_guard serial(impl_->request_mutex);
  return impl_->model.margin();
}

}  // namespace fleet
