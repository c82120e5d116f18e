// playback_session: the held steps and their slots, the prefetch thread that fills them in the
// direction of play (and marks the rows that differ from a neighbouring step it holds), and each
// request's extraction, at the level the frame budget picks with the interactive mode's own cost
// model and choice (cost_model.h, budget_choice.h), into meshes of its mesh pool (mesh_pool.h),
// whole or, after the neighbouring step at the same value, from the changed rows only.
#include "fleet/playback.h"

#include "fleet/changed_rows.h"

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
  int pinned = 0;                    // requests extracting from it, or the prefetch thread's diff
  std::uint64_t used = 0;            // the generation that last asked for it
  /// The x-rows whose samples differ from step changed_from's (-1: none marked).
  std::vector<std::uint8_t> changed;
  std::int64_t changed_from = -1;
};

/// One uniform factor of the series (the same for every step), with the cost model's record of
/// it and the scratch of its extractions.
struct level {
  int k = 1;
  detail::level_record record;
  contour_workspace workspace;
  /// What the workspace holds: the last extraction at this level (step -1: none, or another
  /// call since), and its surface, which the changed-rows path copies from.
  std::int64_t last_step = -1;
  double last_value = 0.0;
  std::shared_ptr<const triangle_mesh> last_mesh;
  std::vector<std::uint8_t> changed;  // the request's copy of the rows marked, at this level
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
  const std::uint8_t* changed_rows(std::int64_t step, double value, const slot& s, level& l);
  void mark_changed(slot& loaded, std::unique_lock<std::mutex>& lock);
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
  s.changed_from = -1;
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
    levels[l]->last_step = -1;  // its workspace is about to hold another call's
    levels[l]->last_mesh.reset();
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
  const std::uint8_t* marks = changed_rows(step, value, *s, *l);
  try {
    if (marks) {
      o.build_ranges = nullptr;  // only the changed rows are read
      res.stats = flying_edges_3d_changed_rows(v, o, marks, *l->last_mesh, *mesh, l->workspace);
      res.changed_rows_only = true;
    } else {
      res.stats = flying_edges_3d(v, o, *mesh, &l->workspace);
    }
  } catch (...) {
    l->last_step = -1;
    l->last_mesh.reset();
    pool->give_back(std::move(mesh));
    throw;
  }
  // The model predicts whole extractions: a changed-rows one would teach it too little.
  if (opt.frame_budget > 0 && !marks)
    model.learn(l->record, res.predicted_seconds, res.stats, mesh->layout,
                mesh->capacity_bytes() > before);
  res.mesh = pool->share(std::move(mesh));
  l->last_step = step;
  l->last_value = value;
  l->last_mesh = res.mesh;
  return res;
}

const std::uint8_t* playback_session::impl::changed_rows(std::int64_t step, double value,
                                                        const slot& s, level& l) {
  // The rows of this step that differ from the step last extracted at this level, when that was
  // at the same value and one of the two was marked against the other on loading.
  if (!opt.changed_rows || l.last_step < 0 || l.last_step == step || !l.last_mesh ||
      l.last_value != value)
    return nullptr;
  const std::vector<std::uint8_t>* fine = nullptr;
  {
    std::lock_guard lock(mutex);
    if (s.changed_from == l.last_step) {
      fine = &s.changed;
    } else {
      for (const auto& o : slots)
        if (o->st == slot::state::ready && o->step == l.last_step && o->changed_from == step) fine = &o->changed;
    }
    if (!fine) return nullptr;
    if (l.k == 1) {
      l.changed = *fine;  // the other slot may be reloaded while this request extracts
    } else {
      // Strided level: coarse row (j, k) holds samples of fine row (j k, k k) alone.
      const auto d = strided_dims(layout.dims, {l.k, l.k, l.k});
      l.changed.resize(std::size_t(d[1] * d[2]));
      for (std::int64_t kc = 0; kc < d[2]; ++kc)
        for (std::int64_t jc = 0; jc < d[1]; ++jc)
          l.changed[std::size_t(kc * d[1] + jc)] = (*fine)[std::size_t(kc * l.k * layout.dims[1] + jc * l.k)];
    }
  }
  return l.changed.data();
}

void playback_session::impl::mark_changed(slot& loaded, std::unique_lock<std::mutex>& lock) {
  // On the prefetch thread, after loading: the rows that differ from the step before it in the
  // direction of play (else the one after), if held. Both slots stay pinned meanwhile, so neither
  // is reloaded; requests read the marks under the mutex once they are stored.
  const std::int64_t t = loaded.step;
  loaded.pinned++;  // not evicted while this waits for a neighbour or reads it
  slot* other = nullptr;
  for (const int d : {-dir.load(), dir.load()}) {
    std::int64_t n = t + d;
    if (opt.loop) n = ((n % steps) + steps) % steps;
    if (n < 0 || n >= steps || n == t) continue;
    for (auto& o : slots)
      if (o->st != slot::state::free && o->step == n) other = o.get();
    // A neighbour the requesting thread is loading (the first request's step, loaded while this
    // thread loaded the next) is waited for: it is the one the next request follows.
    if (other && other->st == slot::state::loading) {
      changed.wait(lock, [&] { return stop || other->st != slot::state::loading; });
      if (stop || other->st != slot::state::ready || other->step != n) other = nullptr;
    }
    if (other) break;
  }
  if (!other) {
    loaded.pinned--;
    changed.notify_all();
    return;
  }
  other->pinned++;
  const std::int64_t from = other->step;
  lock.unlock();
  std::vector<std::uint8_t> marks;
  try {
    marks.resize(std::size_t(layout.dims[1] * layout.dims[2]));
    // One thread: the requests' extractions have the others.
    smp::scoped_backend alone(smp::backend::sequential, 1);
    volume_view a = layout, b = layout;
    a.data = loaded.data.data();
    b.data = other->data.data();
    find_changed_rows(a, b, marks.data());
  } catch (...) {
    marks.clear();  // no marks: the step is extracted whole
  }
  lock.lock();
  if (!marks.empty()) {
    loaded.changed = std::move(marks);
    loaded.changed_from = from;
  }
  loaded.pinned--;
  other->pinned--;
  changed.notify_all();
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
      // One thread: the requests' extractions have the others.
      smp::scoped_backend alone(smp::backend::sequential, 1);
      load_into(*into, next, lock);
    } catch (...) {
      // The request that needs this step loads it itself and gets the loader's error then.
      wishes.erase(std::remove(wishes.begin(), wishes.end(), next), wishes.end());
      continue;
    }
    if (opt.changed_rows) mark_changed(*into, lock);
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
