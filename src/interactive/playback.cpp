// playback_session: the held steps and their slots, the prefetch thread that fills them in the
// direction of play, and each request's extraction, at the level the frame budget picks with the
// interactive mode's own cost model and choice (cost_model.h, budget_choice.h) and into meshes of
// its mesh pool (mesh_pool.h).
#include "fleet/playback.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "interactive/budget_choice.h"
#include "interactive/cost_model.h"
#include "interactive/mesh_pool.h"

namespace fleet {
namespace {

/// One held step: its samples and, per level, the row ranges its first extraction there built.
struct slot {
  std::int64_t step = -1;  // -1: free
  enum class state { free, loading, ready } st = state::free;
  buffer<std::byte> data;
  std::map<int, row_minmax> ranges;  // by factor; valid for this step's samples only
  int pinned = 0;                    // requests extracting from it
  std::uint64_t used = 0;            // the generation that last asked for it
};

/// One uniform factor of the series (the same for every step), with the cost model's record of
/// it and the scratch of its extractions.
struct level {
  int k = 1;
  detail::level_record record;
  contour_workspace workspace;
};

}  // namespace

struct playback_session::impl {
  impl(const volume_view& layout, std::int64_t steps, step_loader load, playback_options opt);
  ~impl();

  playback_result request(std::int64_t step, double value);
  slot* acquire(std::int64_t step, std::unique_lock<std::mutex>& lock, bool& was_held);
  slot* free_slot(const std::vector<std::int64_t>& keep);
  void load_into(slot& s, std::int64_t step, std::unique_lock<std::mutex>& lock);
  std::vector<std::int64_t> ahead(std::int64_t step) const;
  volume_view view_of(const slot& s, int k) const;
  level& pick_level(double value, slot& s, const triangle_mesh& into, double& predicted);
  void calibrate(double value, slot& s);
  void prefetch_main();

  volume_view layout;
  std::int64_t steps;
  std::size_t step_bytes;
  step_loader load;
  playback_options opt;
  std::vector<std::unique_ptr<level>> levels;  // coarsest first; the last one is k = 1
  std::shared_ptr<detail::mesh_pool> pool = std::make_shared<detail::mesh_pool>();

  // Used by request() only, under request_mutex.
  std::mutex request_mutex;
  detail::cost_model model;
  bool calibrated = false;
  std::optional<std::size_t> last_level;
  // Written by request() under request_mutex and mutex both; read by the prefetch thread (the
  // step it must not evict) under mutex.
  std::int64_t last_step = -1;

  // Shared with the prefetch thread, under mutex.
  mutable std::mutex mutex;
  std::condition_variable changed;  // a slot became ready or free, wishes changed, or stop
  std::vector<std::unique_ptr<slot>> slots;
  std::vector<std::int64_t> wishes;  // steps to load ahead, nearest first
  std::atomic<int> dir{1};
  std::uint64_t generation = 0;
  bool prefetch_busy = false;
  bool stop = false;
  std::atomic<std::uint64_t> load_count{0};
  std::thread prefetcher;
};

playback_session::impl::impl(const volume_view& lay, std::int64_t n, step_loader loader,
                             playback_options options)
    : layout(lay), steps(n), load(std::move(loader)), opt(options) {
  layout.increments = {0, 0, 0};
  static const char kAny = 0;
  volume_view check = layout;
  check.data = &kAny;  // validate() wants data; the steps bring their own
  check.validate();
  for (int a = 0; a < 3; ++a)
    if (layout.dims[a] < 2)
      throw error("fleet: playback_session needs at least 2 samples along every axis");
  if (steps < 1) throw error("fleet: playback_session needs at least one step");
  if (!load) throw error("fleet: playback_session needs a step loader");
  if (!(opt.frame_budget >= 0.0) || !std::isfinite(opt.frame_budget))
    throw error("fleet: frame_budget must be a finite number of seconds >= 0");
  if (opt.prefetch < 0) throw error("fleet: prefetch must be >= 0");
  step_bytes = std::size_t(layout.sample_count()) * std::size_t(layout.components) *
               scalar_type_size(layout.type);
  const std::uint64_t budget = opt.memory_budget ? opt.memory_budget : 4 * std::uint64_t(step_bytes);
  const std::size_t count =
      std::size_t(std::clamp<std::uint64_t>(budget / std::max<std::size_t>(step_bytes, 1), 2,
                                             std::uint64_t(std::max<std::int64_t>(steps, 2))));
  for (std::size_t s = 0; s < count; ++s) slots.push_back(std::make_unique<slot>());
  // The levels the budget may pick: 8, 4, 2 (those leaving 2 samples per axis), then 1.
  for (int k = opt.frame_budget > 0 ? 8 : 1; k >= 1; k /= 2) {
    const auto d = strided_dims(layout.dims, {k, k, k});
    if (std::min({d[0], d[1], d[2]}) < 2) continue;
    auto l = std::make_unique<level>();
    l->k = k;
    l->record.rate = {k, k, k};
    l->record.samples = d[0] * d[1] * d[2];
    levels.push_back(std::move(l));
  }
  if (opt.frame_budget > 0) model.set_fresh_seconds_per_byte(detail::fresh_memory_seconds_per_byte());
  prefetcher = std::thread([this] { prefetch_main(); });
}

playback_session::impl::~impl() {
  {
    std::lock_guard lock(mutex);
    stop = true;
  }
  changed.notify_all();
  prefetcher.join();
}

std::vector<std::int64_t> playback_session::impl::ahead(std::int64_t step) const {
  // The steps after @p step in the direction of play, as far as the slots allow (one stays
  // for the shown step).
  std::vector<std::int64_t> out;
  const std::int64_t room = std::min<std::int64_t>(opt.prefetch, std::int64_t(slots.size()) - 1);
  const int d = dir.load();
  for (std::int64_t n = 1; n <= room && n < steps; ++n) {
    std::int64_t s = step + d * n;
    if (opt.loop)
      s = ((s % steps) + steps) % steps;
    else if (s < 0 || s >= steps)
      break;
    out.push_back(s);
  }
  return out;
}

slot* playback_session::impl::free_slot(const std::vector<std::int64_t>& keep) {
  // A free slot, else the least recently asked-for ready one that is neither pinned nor wanted.
  slot* best = nullptr;
  for (auto& s : slots) {
    if (s->st == slot::state::free) return s.get();
    if (s->st != slot::state::ready || s->pinned) continue;
    if (std::find(keep.begin(), keep.end(), s->step) != keep.end()) continue;
    if (!best || s->used < best->used) best = s.get();
  }
  return best;
}

void playback_session::impl::load_into(slot& s, std::int64_t step, std::unique_lock<std::mutex>& lock) {
  s.step = step;
  s.st = slot::state::loading;
  s.ranges.clear();  // the same memory will hold other samples
  lock.unlock();
  try {
    s.data.resize(step_bytes);
    load_count.fetch_add(1);
    load(step, s.data.data(), step_bytes);
  } catch (...) {
    lock.lock();
    s.step = -1;
    s.st = slot::state::free;
    changed.notify_all();
    throw;
  }
  lock.lock();
  s.st = slot::state::ready;
  changed.notify_all();
}

slot* playback_session::impl::acquire(std::int64_t step, std::unique_lock<std::mutex>& lock,
                                      bool& was_held) {
  was_held = false;
  for (;;) {
    slot* found = nullptr;
    for (auto& s : slots)
      if (s->step == step && s->st != slot::state::free) found = s.get();
    if (found && found->st == slot::state::ready) {
      was_held = true;
      return found;
    }
    if (found) {  // the prefetch thread is loading it: wait rather than load it twice
      changed.wait(lock);
      continue;
    }
    slot* s = free_slot({});
    if (!s) {  // every slot is loading or pinned: one frees up soon
      changed.wait(lock);
      continue;
    }
    load_into(*s, step, lock);
    return s;
  }
}

volume_view playback_session::impl::view_of(const slot& s, int k) const {
  volume_view v = layout;
  v.data = s.data.data();
  return k == 1 ? v : strided_view(v, {k, k, k});
}

void playback_session::impl::calibrate(double value, slot& s) {
  // As the interactive mode calibrates: the two coarsest levels timed on this step (the faster
  // of two runs each, the first one faulting in their scratch).
  contour_options o;
  o.values = {value};
  o.compute_normals = opt.compute_normals;
  o.compute_gradients = opt.compute_gradients;
  o.compute_scalars = opt.compute_scalars;
  o.memory_limit = opt.memory_limit;
  contour_stats st[2];
  const std::size_t n = std::min<std::size_t>(2, levels.size());
  for (std::size_t l = 0; l < n; ++l) {
    auto mesh = pool->take();
    for (int rep = 0; rep < 2; ++rep) {
      const contour_stats r = flying_edges_3d(view_of(s, levels[l]->k), o, *mesh, &levels[l]->workspace);
      if (rep == 0 || r.seconds_total < st[l].seconds_total) st[l] = r;
    }
    model.remember_layout(mesh->layout);
    pool->give_back(std::move(mesh));
  }
  model.fit(levels[0]->record, st[0], n > 1 ? &levels[1]->record : nullptr, n > 1 ? &st[1] : nullptr);
  calibrated = true;
}

level& playback_session::impl::pick_level(double value, slot& s, const triangle_mesh& into,
                                          double& predicted) {
  if (!calibrated) calibrate(value, s);
  std::vector<detail::level_cost> costs;
  for (auto& l : levels)
    costs.push_back({model.margin_for(l->record) * model.predict(l->record),
                     model.growth_seconds(l->record, into, false)});
  const detail::budget_choice c = detail::choose_level(costs, opt.frame_budget, last_level);
  last_level = c.level;
  level& l = *levels[c.level];
  const double g = costs[c.level].growth;
  predicted = model.predict(l.record) + (std::isfinite(g) ? g : 0.0);
  return l;
}

playback_result playback_session::impl::request(std::int64_t step, double value) {
  if (step < 0 || step >= steps)
    throw error("fleet: step " + std::to_string(step) + " is outside the series [0, " +
                std::to_string(steps) + ")");
  if (!std::isfinite(value)) throw error("fleet: contour values must be finite");
  std::lock_guard serial(request_mutex);
  // The direction of play: +1 after step + 1 (or a wrap from the last to the first), -1 after
  // step - 1; a jump keeps its own sign, a repeat keeps the direction.
  if (last_step >= 0 && step != last_step) {
    const std::int64_t d = step - last_step;
    int nd = d > 0 ? 1 : -1;
    if (opt.loop && d == steps - 1) nd = -1;
    if (opt.loop && d == -(steps - 1)) nd = 1;
    dir.store(nd);
  }
  playback_result res;
  res.step = step;
  res.value = value;
  slot* s = nullptr;
  {
    std::unique_lock lock(mutex);
    last_step = step;
    res.generation = ++generation;
    wishes = ahead(step);  // the prefetch retargets now: no load for the old direction starts
    changed.notify_all();
    s = acquire(step, lock, res.was_held);
    s->pinned++;
    s->used = res.generation;
  }
  struct unpin {
    impl& self;
    slot* s;
    ~unpin() {
      {
        std::lock_guard lock(self.mutex);
        s->pinned--;
      }
      self.changed.notify_all();
    }
  } unpin_guard{*this, s};

  auto mesh = pool->take();
  level* l = levels.back().get();  // k = 1
  if (opt.frame_budget > 0) l = &pick_level(value, *s, *mesh, res.predicted_seconds);
  res.rate = {l->k, l->k, l->k};
  const volume_view v = view_of(*s, l->k);
  contour_options o;
  o.values = {value};
  o.compute_normals = opt.compute_normals;
  o.compute_gradients = opt.compute_gradients;
  o.compute_scalars = opt.compute_scalars;
  o.memory_limit = opt.memory_limit;
  if (opt.skip_rows) {
    // The slot's ranges are only touched by the request that pins it (requests are serial).
    row_minmax& r = s->ranges[l->k];
    if (r.matches(v))
      o.ranges = &r;
    else
      o.build_ranges = &r;
  }
  const std::size_t before = mesh->capacity_bytes();
  try {
    res.stats = flying_edges_3d(v, o, *mesh, &l->workspace);
  } catch (...) {
    pool->give_back(std::move(mesh));
    throw;
  }
  if (opt.frame_budget > 0)
    model.learn(l->record, res.predicted_seconds, res.stats, mesh->layout,
                mesh->capacity_bytes() > before);
  res.mesh = pool->share(std::move(mesh));
  return res;
}

void playback_session::impl::prefetch_main() {
  std::unique_lock lock(mutex);
  for (;;) {
    // The nearest wished step that is not held, and a slot to load it into.
    std::int64_t next = -1;
    slot* into = nullptr;
    for (std::int64_t w : wishes) {
      bool held = false;
      for (auto& s : slots) held |= s->step == w && s->st != slot::state::free;
      if (held) continue;
      std::vector<std::int64_t> keep = wishes;
      keep.push_back(last_step);
      into = free_slot(keep);
      if (into) next = w;
      break;  // nearer steps first: a farther one never takes the slot a nearer one needs
    }
    if (stop) return;
    if (next < 0) {
      prefetch_busy = false;
      changed.notify_all();
      changed.wait(lock);
      continue;
    }
    prefetch_busy = true;
    try {
      load_into(*into, next, lock);
    } catch (...) {
      // The request that needs this step loads it itself and gets the loader's error then.
      wishes.erase(std::remove(wishes.begin(), wishes.end(), next), wishes.end());
    }
  }
}

// --- the public class forwards to its implementation -------------------------------------------

playback_session::playback_session(const volume_view& layout, std::int64_t steps, step_loader load,
                                   playback_options options)
    : impl_(std::make_unique<impl>(layout, steps, std::move(load), options)) {}

playback_session::~playback_session() = default;

playback_result playback_session::request(std::int64_t step, double value) {
  return impl_->request(step, value);
}

std::int64_t playback_session::steps() const noexcept { return impl_->steps; }

int playback_session::direction() const noexcept { return impl_->dir.load(); }

std::size_t playback_session::held_steps() const {
  std::lock_guard lock(impl_->mutex);
  std::size_t n = 0;
  for (const auto& s : impl_->slots) n += s->st != slot::state::free;
  return n;
}

std::uint64_t playback_session::held_bytes() const {
  return std::uint64_t(held_steps()) * impl_->step_bytes;
}

std::uint64_t playback_session::loads() const noexcept { return impl_->load_count.load(); }

bool playback_session::wait_prefetch(double timeout_seconds) {
  std::unique_lock lock(impl_->mutex);
  auto idle = [this] {
    if (impl_->prefetch_busy) return false;
    for (std::int64_t w : impl_->wishes) {
      bool held = false;
      for (const auto& s : impl_->slots) held |= s->step == w && s->st == slot::state::ready;
      if (!held) return false;
    }
    return true;
  };
  return impl_->changed.wait_for(lock, std::chrono::duration<double>(std::max(0.0, timeout_seconds)),
                                 idle);
}

}  // namespace fleet
