// progressive_contour: the immediate low-resolution surface, the full surface on a background
// thread, cancellation of stale work, and the frame-budget cost model.
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/value_range.h"
#include "interactive/budget_choice.h"
#include "fleet/interactive.h"

namespace fleet {
namespace {

using clock = std::chrono::steady_clock;

double seconds_between(clock::time_point a, clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

/// The geometric mean factor: triangles scale with its square (a surface), samples with its cube.
double mean_factor(sample_rate r) { return std::cbrt(double(r[0]) * r[1] * r[2]); }

bool uniform(sample_rate r) { return r[0] == r[1] && r[1] == r[2]; }

/// The budget's margin until 8 requests were timed (at a level, or in the session).
constexpr double first_margin = 1.2;

/// The session's uniform levels (k the same on every axis: those the frame budget chooses
/// among), coarsest first.
template <class Level>
std::vector<Level*> uniform_levels(const std::vector<std::unique_ptr<Level>>& levels) {
  std::vector<Level*> order;
  for (const auto& l : levels)
    if (uniform(l->rate)) order.push_back(l.get());
  std::sort(order.begin(), order.end(),
            [](const Level* x, const Level* y) { return x->samples < y->samples; });
  return order;
}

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

}  // namespace

/// One resolution of the volume, with its metadata and the scratch of the immediate extraction.
struct progressive_contour::level {
  sample_rate rate{1, 1, 1};
  volume_view view{};
  row_minmax ranges;
  contour_workspace workspace;  // used by request() only (the worker has its own)
  std::int64_t samples = 0;
  // The last requests at this level that did not grow their mesh: seconds and triangles (a
  // ring; 0 s: none yet).
  struct seen_request {
    double seconds = 0, cells = 0;
  };
  std::array<seen_request, 8> seen{};
  std::size_t seen_count = 0;
  seen_request prepared;  // prepare_budget()'s warm extraction, until a request is timed
  // Measured over predicted seconds of the last requests at this level (a ring; margin_for).
  std::array<double, 16> slowdowns{};
  std::size_t slowdown_count = 0;
  std::size_t last_timed = 0;  // the session's slowdown_count_ after its last timed request
};

/// A background extraction: its request and its cancellation flag.
struct progressive_contour::job {
  std::uint64_t generation = 0;
  double value = 0;
  smp::Backend backend = smp::Backend::sequential;
  int threads = 0;
  std::atomic<bool> cancel{false};
  clock::time_point cancel_time{};  // guarded by the session's mutex_
};

/// The budget's choice for one request.
struct progressive_contour::pick {
  level* l = nullptr;
  double predicted = 0;  // seconds: the extraction's, and the growth of the mesh it writes into
  // A finer level whose extraction fits the budget but whose surface the mesh has no room for
  // (null when none): the worker should grow a spare for it.
  level* grow_for = nullptr;
};

/// Meshes whose memory is reused once the caller drops every copy of a result: the shared
/// pointer's deleter hands the mesh back here (under the pool's lock, so a later writer is
/// ordered after the last reader). The pool outlives the session while results are held.
struct progressive_contour::mesh_pool : std::enable_shared_from_this<mesh_pool> {
  std::mutex m;
  std::vector<std::unique_ptr<triangle_mesh>> spare;

  /// Room a mesh has (the bytes its buffers hold): a mesh with more holds a finer level's
  /// surface without growing, which would fault in new pages inside the frame.
  static std::size_t room(const triangle_mesh& t) noexcept { return t.capacity_bytes(); }
  /// The spare mesh with the most room, or a new one.
  std::unique_ptr<triangle_mesh> take() {
    std::lock_guard lock(m);
    if (spare.empty()) return std::make_unique<triangle_mesh>();
    auto best = std::max_element(spare.begin(), spare.end(),
                                 [](const auto& a, const auto& b) { return room(*a) < room(*b); });
    auto p = std::move(*best);
    spare.erase(best);
    return p;
  }
  /// A spare mesh to grow for output @p l: none (null) where two spares have room for it already;
  /// else the one with the most room of those that lack it, or a new one where that would
  /// leave no spare for the next request (it then writes a coarser surface into that one).
  std::unique_ptr<triangle_mesh> take_to_grow(const mesh_layout& l) {
    std::lock_guard lock(m);
    auto lacks = [&](const auto& p) { return p->missing_bytes(l) > 0; };
    if (std::count_if(spare.begin(), spare.end(), lacks) + 2 <= std::ptrdiff_t(spare.size()))
      return nullptr;
    if (spare.size() < 2) return std::make_unique<triangle_mesh>();
    auto best = spare.end();
    for (auto it = spare.begin(); it != spare.end(); ++it)
      if (lacks(*it) && (best == spare.end() || room(**it) > room(**best))) best = it;
    if (best == spare.end()) return std::make_unique<triangle_mesh>();
    auto p = std::move(*best);
    spare.erase(best);
    return p;
  }
  /// Whether a spare mesh has room for output @p l.
  bool has_room_for(const mesh_layout& l) {
    std::lock_guard lock(m);
    return std::any_of(spare.begin(), spare.end(),
                       [&](const auto& p) { return p->missing_bytes(l) == 0; });
  }
  /// Keeps at most two spare meshes, those with the most room.
  void give_back(std::unique_ptr<triangle_mesh> p) {
    std::lock_guard lock(m);
    if (spare.size() < 2) {
      spare.push_back(std::move(p));
      return;
    }
    auto least = std::min_element(spare.begin(), spare.end(),
                                  [](const auto& a, const auto& b) { return room(*a) < room(*b); });
    if (room(*p) > room(**least)) *least = std::move(p);
  }
  std::shared_ptr<const triangle_mesh> share(std::unique_ptr<triangle_mesh> p) {
    std::shared_ptr<mesh_pool> self = shared_from_this();
    return std::shared_ptr<const triangle_mesh>(p.release(), [self](const triangle_mesh* q) {
      self->give_back(std::unique_ptr<triangle_mesh>(const_cast<triangle_mesh*>(q)));
    });
  }
};

progressive_contour::progressive_contour(const volume_view& volume, interactive_options options)
    : full_(volume), opt_(options) {
  volume.validate();
  for (int a = 0; a < 3; ++a)
    if (volume.dims[a] < 2)
      throw error("fleet: progressive_contour needs at least 2 samples along every axis");
  if (!(opt_.frame_budget >= 0.0) || !std::isfinite(opt_.frame_budget))
    throw error("fleet: frame_budget must be a finite number of seconds >= 0");
  if (opt_.mode == downsample_mode::averaged)
    pyramid_ = std::make_unique<volume_pyramid>(volume, opt_.memory_limit);
  preview_pool_ = std::make_shared<mesh_pool>();
  full_pool_ = std::make_shared<mesh_pool>();
  full_level_ = &level_for({1, 1, 1});
  level_for(opt_.preview_rate);  // checks it
  if (opt_.frame_budget > 0)
    for (int k = 2; k <= 8; k *= 2) {
      const auto d = opt_.mode == downsample_mode::strided ? strided_dims(full_.dims, {k, k, k})
                                                           : averaged_dims(full_.dims, {k, k, k});
      if (std::min({d[0], d[1], d[2]}) >= 2) level_for({k, k, k});
    }
  uniform_order_ = uniform_levels(levels_);  // no level is added after this
  if (opt_.frame_budget > 0) {
    fresh_seconds_per_byte_ = detail::fresh_memory_seconds_per_byte();
    prepare_budget();
  }
  worker_ = std::thread([this] { worker_main(); });
  if (opt_.frame_budget > 0) grower_ = std::thread([this] { grower_main(); });
}

void progressive_contour::release_kept() {
  for (kept_extraction& k : kept_)
    if (k.mesh) preview_pool_->give_back(std::move(k.mesh));
}

void progressive_contour::prepare_budget() {
  // A level's first extraction faults in its scratch and grows a mesh to its surface: on a 768^3
  // sphere the first request to pick k = 2 took 39 to 53 ms against 7 to 12 for the next ones,
  // and the first request of the session (which calibrates on k = 8 and 4) 19 to 21 ms against
  // 1.1 to 2.2. So each level the budget may pick is extracted here, before the first frame, at
  // a value in the middle of the data, twice into one of the preview pool's meshes, coarsest
  // first, and a second mesh is given as much room (triangle_mesh::reserve), so that the pool's
  // two spares grow level by level (it hands out the one with the most room). Every level but
  // the full one (each at most 1/8 of the volume); the full one too when the finest of the
  // others took at most half the budget here (8 times its samples then take at most four
  // budgets), so that large volumes do not pay a full extraction for a level the budget will
  // not pick. (At a quarter, the wavelet 256^3's k = 2, 2.2 to 3.6 ms, left the full level
  // unprepared in half the runs; the model, fitted on the coarse levels, then put k = 1, which
  // takes 7 ms, at 10 to 38, and no request ever picked it.) The second extraction, with the
  // scratch faulted in and the mesh grown, is the level's first time for predict(). The model
  // is not fitted from these: pass 1's cost depends on the rows the value lets it skip, so the
  // first request calibrates at its own value (once per level, the levels being warm now).
  const std::vector<level*>& order = uniform_order_;
  // The middle of the coarsest level's finite values (0 when none is finite).
  const auto range = detail::value_range(order.front()->view);
  contour_options o =
      extraction_options(opt_, std::isnan(range[0]) ? 0.0 : 0.5 * (range[0] + range[1]));
  double finest_seconds = 0;
  for (level* l : order) {
    const bool full = l->rate == sample_rate{1, 1, 1};
    if (full && order.size() > 1 && finest_seconds > 0.5 * opt_.frame_budget) break;
    o.ranges = opt_.skip_rows ? &l->ranges : nullptr;
    auto a = preview_pool_->take(), b = preview_pool_->take();
    flying_edges_3d(l->view, o, *a, &l->workspace);
    const contour_stats st = flying_edges_3d(l->view, o, *a, &l->workspace);
    finest_seconds = st.seconds_total;
    l->prepared = {st.seconds_total, double(st.cells)};
    b->reserve(a->layout);
    preview_pool_->give_back(std::move(a));
    preview_pool_->give_back(std::move(b));
  }
  prepared_ = true;
}

progressive_contour::~progressive_contour() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
    pending_.reset();
    if (running_) running_->cancel.store(true);
  }
  wake_.notify_all();
  grow_wake_.notify_all();
  worker_.join();
  if (grower_.joinable()) grower_.join();
}

progressive_contour::level& progressive_contour::level_for(sample_rate rate) {
  for (auto& l : levels_)
    if (l->rate == rate) return *l;
  auto l = std::make_unique<level>();
  l->rate = rate;
  if (rate == sample_rate{1, 1, 1})
    l->view = full_;
  else if (opt_.mode == downsample_mode::strided)
    l->view = strided_view(full_, rate);
  else
    l->view = pyramid_->level(rate);
  for (int a = 0; a < 3; ++a)
    if (l->view.dims[a] < 2)
      throw error("fleet: sample rate " + std::to_string(rate[a]) + " leaves axis " +
                  std::to_string(a) + " with fewer than 2 samples");
  if (opt_.skip_rows) l->ranges = row_minmax(l->view, opt_.memory_limit);
  l->samples = l->view.sample_count();
  levels_.push_back(std::move(l));
  return *levels_.back();
}

void progressive_contour::remember_layout(const mesh_layout& out) {
  if (out.cells == 0) return;
  last_layout_ = out;
  points_per_cell_ = double(out.points) / double(out.cells);
}

mesh_layout progressive_contour::predicted_layout(const level& l) const {
  mesh_layout out = last_layout_;
  const double k = mean_factor(l.rate);
  const double cells = std::ceil(tri_density_ / (k * k));
  out.cells = static_cast<std::int64_t>(cells);
  out.points = static_cast<std::int64_t>(std::ceil(cells * points_per_cell_));
  return out;
}

mesh_layout progressive_contour::roomy_layout(const level& l) const {
  // A quarter more than predicted: the surface changes with the value.
  mesh_layout out = predicted_layout(l);
  out.cells += out.cells / 4;
  out.points += out.points / 4;
  return out;
}

double progressive_contour::growth_seconds(const level& l, const triangle_mesh& into) const {
  const mesh_layout need = predicted_layout(l);
  if (into.missing_bytes(need) == 0) return 0.0;
  // Not while the grower thread faults pages in too (or is about to): the two slow each other
  // down, and a request predicted at 9.5 ms with its growth took 14 to 19.
  if (growing_.load()) return std::numeric_limits<double>::infinity();
  // The whole surface's bytes, not what is missing: a buffer that cannot grow in place moves
  // to a new block of fresh pages (a k = 1 request on the tangle 256^3 missing 0.5 MiB took
  // 18 ms more). Freed blocks' pages, which a growing buffer takes first, are not counted:
  // what they give depends on how the blocks were cut. Twice that: the cost of fresh pages
  // here varies by more than 2x from one moment to the next (a k = 2 request on the MRI 256^3
  // predicted at 7.3 ms with its growth took 13.7).
  return 2.0 * double(triangle_mesh{}.missing_bytes(need)) * fresh_seconds_per_byte_;
}

double progressive_contour::predict(const level& l) const {
  // Triangles at this level from the last measured density (triangles times factor^2).
  const double k = mean_factor(l.rate);
  const double cells = tri_density_ / (k * k);
  const double model = cost_c_ + cost_a_ * double(l.samples) + cost_b_ * cells;
  // The level's own fastest of its last requests, for the triangles it would make now, where
  // that is less: in a frame loop each request also pays a cost of its own (caches gone cold,
  // the SMP workers to wake), which the model, fitted from the coarser levels, scales with
  // their samples. Once the tangle 256^3 had run at k = 2 in a frame loop, the model put k = 1
  // at 12 to 17 ms, which had taken 4.3 there. The fastest, not the last: one request slowed
  // by the machine would otherwise keep the level out for good (it is not picked, so not
  // timed again); the margin covers how much slower than that requests run.
  // Until 3 requests were timed at the level, its warm extraction in prepare_budget() counts
  // too: a level's first request can run cold (the wavelet 256^3's first k = 1 request took
  // 10 ms, its warm extraction 7, and the 10 alone kept k = 1 out for good). Not for longer:
  // it ran at another value, where pass 1 skips other rows (a k = 2 time kept from there ran
  // 0.8 ms against requests' 1.4, and the margin rose to 2).
  auto at_cells = [&](const level::seen_request& r) {
    return std::max(0.5 * r.seconds, r.seconds + cost_b_ * (cells - r.cells));
  };
  double own = model;
  for (std::size_t i = 0; i < std::min(l.seen_count, l.seen.size()); ++i)
    own = std::min(own, at_cells(l.seen[i]));
  if (l.seen_count < 3 && l.prepared.seconds > 0) own = std::min(own, at_cells(l.prepared));
  return own;
}

void progressive_contour::learn(level& l, const contour_stats& st, const mesh_layout& out,
                                bool grew) {
  const double k = mean_factor(l.rate);
  tri_density_ = double(st.cells) * k * k;
  remember_layout(out);
  const double t = st.seconds_total;
  if (!grew) l.seen[l.seen_count++ % l.seen.size()] = {t, double(st.cells)};
  // Per-triangle cost from the generation pass, where there are enough triangles to time and
  // the mesh did not grow (the pages it faulted in are growth_seconds()'s, not the pass's).
  if (st.cells >= 20000 && !grew)
    cost_b_ = 0.5 * cost_b_ + 0.5 * (st.seconds_generate + st.seconds_allocate) / double(st.cells);
  // Per-sample cost from the rest, on levels large enough that the fixed cost does not dominate.
  if (l.samples >= (1 << 20)) {
    const double a = std::max(0.0, (t - cost_c_ - cost_b_ * double(st.cells)) / double(l.samples));
    cost_a_ = 0.5 * cost_a_ + 0.5 * a;
  }
}

void progressive_contour::calibrate(double value) {
  // Time the two coarsest levels (cheap: 1/512 and 1/64 of the volume at k = 8 and 4), each
  // twice, keeping the faster (once where prepare_budget() has faulted them in): a fixed cost c
  // and a per-sample cost a from the two, a per-triangle cost b from the generation pass.
  const std::vector<level*>& order = uniform_order_;
  contour_options o = extraction_options(opt_, value);
  release_kept();
  // Each level's last extraction is kept: when the request that calibrates picks one of these
  // levels, its surface is already made (request()).
  auto time_level = [&](level& l, contour_stats& best, kept_extraction& keep) {
    o.ranges = opt_.skip_rows ? &l.ranges : nullptr;
    auto mesh = preview_pool_->take();
    contour_stats st;
    for (int rep = 0; rep < (prepared_ ? 1 : 2); ++rep) {
      st = flying_edges_3d(l.view, o, *mesh, &l.workspace);
      if (rep == 0 || st.seconds_total < best.seconds_total) best = st;
    }
    keep.l = &l;
    keep.value = value;
    keep.stats = st;
    keep.mesh = std::move(mesh);
  };
  contour_stats s0, s1;
  level& l0 = *order[0];
  time_level(l0, s0, kept_[0]);
  if (order.size() < 2) {
    cost_c_ = 0;
    cost_a_ = s0.seconds_total / double(l0.samples);
    cost_b_ = 0;
  } else {
    level& l1 = *order[1];
    time_level(l1, s1, kept_[1]);
    cost_b_ = s1.cells > 0 ? (s1.seconds_generate + s1.seconds_allocate) / double(s1.cells) : 0.0;
    const double r0 = std::max(0.0, s0.seconds_total - cost_b_ * double(s0.cells));
    const double r1 = std::max(0.0, s1.seconds_total - cost_b_ * double(s1.cells));
    cost_a_ = std::max(0.0, (r1 - r0) / double(l1.samples - l0.samples));
    if (cost_a_ == 0.0) cost_a_ = r1 / double(l1.samples);
    cost_c_ = std::max(0.0, r0 - cost_a_ * double(l0.samples));
    tri_density_ = double(s1.cells) * mean_factor(l1.rate) * mean_factor(l1.rate);
  }
  for (const kept_extraction& k : kept_)
    if (k.mesh) remember_layout(k.mesh->layout);
  calibrated_ = true;
}

namespace {

/// The 90th percentile of the first @p n of @p ring (the ceil(0.9 n)-th smallest), clamped to
/// [1, 2]. @pre 0 < n <= N.
template <std::size_t N>
double p90_margin(std::array<double, N> ring, std::size_t n) {
  const std::size_t q = (9 * n + 9) / 10 - 1;
  std::nth_element(ring.begin(), ring.begin() + static_cast<std::ptrdiff_t>(q),
                   ring.begin() + static_cast<std::ptrdiff_t>(n));
  return std::clamp(ring[q], 1.0, 2.0);
}

}  // namespace

double progressive_contour::margin() const {
  const std::size_t n = std::min(slowdown_count_, slowdowns_.size());
  return n < 8 ? first_margin : p90_margin(slowdowns_, n);
}

double progressive_contour::margin_for(const level& l) const {
  // A level's own once 8 requests were timed at it: in a frame loop a request pays a cost of
  // its own (caches gone cold, the SMP workers to wake) that is a larger part of a coarse
  // level's time; with the session's margin, k = 2 requests on the tangle 256^3 running 1.5 to
  // 2 times their best put k = 1 (4.4 ms, which ran at 5) out of the budget.
  // Before that, first_margin, not the session's margin: that comes from the levels
  // picked so far, and short requests run up to twice their best in a frame loop (TBB's worker
  // asleep), which kept the wavelet's k = 1 (7 ms) out behind k = 2's margin of 1.95.
  const std::size_t n = std::min(l.slowdown_count, l.slowdowns.size());
  if (n < 8) return first_margin;
  const double own = p90_margin(l.slowdowns, n);
  // A level kept out by its own margin is not timed again, so one slow spell would keep it out
  // for good (the wavelet 256^3 stayed at k = 8 for 186 of 190 requests after its k = 2 and 4
  // requests ran slow beside the grower). Once the level went unpicked for 32 requests, what
  // its margin has above first_margin halves every 32 more, and the level is tried
  // again when that fits (not the session's margin, for the reason above).
  const std::size_t unpicked = slowdown_count_ - l.last_timed;
  if (unpicked <= 32 || own <= first_margin) return own;
  return first_margin + (own - first_margin) * std::exp2(-double(unpicked - 32) / 32.0);
}

double progressive_contour::budget_margin() const {
  std::lock_guard serial(request_mutex_);
  return margin();
}

std::pair<sample_rate, double> progressive_contour::choose_rate(double budget, double value) {
  if (!std::isfinite(value)) throw error("fleet: contour values must be finite");
  std::lock_guard serial(request_mutex_);
  auto mesh = preview_pool_->take();  // the one a request would write into
  const pick p = pick_rate(budget, value, false, *mesh);
  preview_pool_->give_back(std::move(mesh));
  return {p.l->rate, p.predicted};
}

progressive_contour::pick progressive_contour::pick_rate(double budget, double value,
                                                         bool hysteresis,
                                                         const triangle_mesh& into) {
  if (!calibrated_) calibrate(value);
  const std::vector<level*>& order = uniform_order_;
  // With the margin on the extraction, not on the page faults (their cost is measured apart).
  std::vector<detail::level_cost> costs;
  std::optional<std::size_t> last;
  for (level* l : order) {
    if (hysteresis && l == last_level_) last = costs.size();
    costs.push_back({margin_for(*l) * predict(*l), growth_seconds(*l, into)});
  }
  const detail::budget_choice c = detail::choose_level(costs, budget, last);
  pick p;
  p.l = order[c.level];
  // (A level picked though it must grow while the grower is busy, the coarsest: its growth then
  // counts as nothing, so that the margin does not learn from an infinite prediction.)
  const double g = costs[c.level].growth;
  p.predicted = predict(*p.l) + (std::isfinite(g) ? g : 0.0);
  if (c.grow_for) p.grow_for = order[*c.grow_for];
  return p;
}

void progressive_contour::grow_spare(const mesh_layout& target) {
  if (opt_.memory_limit > 0 && triangle_mesh{}.missing_bytes(target) > opt_.memory_limit) return;
  std::unique_ptr<triangle_mesh> m = preview_pool_->take_to_grow(target);
  if (!m) return;
  // While a request runs the grower waits, between pages: faulting pages in beside a request's
  // extraction slowed it by up to 2.3 times even at the idle policy (a wavelet 256^3 request
  // predicted at 7.3 ms took 16.6), the host backing the fresh pages while its vCPU waits.
  // At most 20 ms at a time, so that requests back to back, with no pause between them, do
  // not keep the growth (and so the finer level) off for good.
  auto pause = [this] {
    std::unique_lock lock(mutex_);
    grow_wake_.wait_for(lock, std::chrono::milliseconds(20),
                        [this] { return stop_ || !requesting_; });
  };
  try {
    m->reserve(target, pause);
  } catch (const std::bad_alloc&) {
    // Not grown: a request that picks the level grows its mesh itself (or fails there, with
    // the error that extraction reports).
  }
  preview_pool_->give_back(std::move(m));
}

interactive_result progressive_contour::request(double value) {
  if (!std::isfinite(value)) throw error("fleet: contour values must be finite");
  std::lock_guard serial(request_mutex_);
  std::uint64_t gen;
  // Until this request returns, the grower thread waits (grow_spare).
  struct requesting {
    progressive_contour& s;
    ~requesting() {
      {
        std::lock_guard lock(s.mutex_);
        s.requesting_ = false;
      }
      s.grow_wake_.notify_all();
    }
  } requesting_guard{*this};
  {
    std::lock_guard lock(mutex_);
    requesting_ = true;
    gen = ++generation_;
    ready_.reset();
    failure_ = nullptr;
    if (pending_) {
      pending_.reset();  // never started: dropped
      cancelled_.fetch_add(1);
    }
    if (running_ && !running_->cancel.load()) {
      running_->cancel_time = clock::now();
      running_->cancel.store(true);
    }
  }

  interactive_result res;
  res.generation = gen;
  res.value = value;
  level* l = nullptr;
  std::unique_ptr<triangle_mesh> taken;  // the mesh the budget chose for (the most room)
  std::optional<mesh_layout> grow_target;  // a spare to grow, after this extraction
  if (opt_.frame_budget > 0) {
    taken = preview_pool_->take();
    const pick p = pick_rate(opt_.frame_budget, value, true, *taken);
    l = p.l;
    last_level_ = l;
    res.predicted_seconds = p.predicted;
    if (p.grow_for) grow_target = roomy_layout(*p.grow_for);
  } else {
    l = &level_for(opt_.preview_rate);
  }
  res.rate = l->rate;
  contour_options o = extraction_options(opt_, value);
  o.ranges = opt_.skip_rows ? &l->ranges : nullptr;
  std::unique_ptr<triangle_mesh> mesh;
  for (kept_extraction& k : kept_)
    if (!mesh && k.mesh && k.l == l && k.value == value) {
      mesh = std::move(k.mesh);  // this request calibrated, on the level it picked
      res.stats = k.stats;
    }
  release_kept();
  bool grew = false;
  if (mesh) {
    if (taken) preview_pool_->give_back(std::move(taken));
  } else {
    mesh = taken ? std::move(taken) : preview_pool_->take();
    const std::size_t bytes_before = mesh->capacity_bytes();
    try {
      res.stats = flying_edges_3d(l->view, o, *mesh, &l->workspace);
    } catch (...) {
      preview_pool_->give_back(std::move(mesh));
      throw;
    }
    grew = mesh->capacity_bytes() > bytes_before;
    if (grew && res.predicted_seconds > 0) {
      // What its growth cost, at most the time beyond the extraction's prediction: where that
      // is more than the measured cost of fresh memory (a probe of 4 MiB that can find the
      // host's pages warm), the budget counts it from now on.
      const double grown = double(mesh->capacity_bytes() - bytes_before);
      const double excess = res.stats.seconds_total - predict(*l);
      if (grown > 0 && excess > 0)
        fresh_seconds_per_byte_ = std::max(fresh_seconds_per_byte_, excess / grown);
    }
  }
  const mesh_layout out = mesh->layout;
  res.mesh = preview_pool_->share(std::move(mesh));
  if (res.predicted_seconds > 0) {
    // How much slower than predicted this request ran (before the model learns from it).
    const double slowdown = res.stats.seconds_total / res.predicted_seconds;
    slowdowns_[slowdown_count_++ % slowdowns_.size()] = slowdown;
    l->slowdowns[l->slowdown_count++ % l->slowdowns.size()] = slowdown;
    l->last_timed = slowdown_count_;
  }
  learn(*l, res.stats, out, grew);
  if (opt_.frame_budget > 0 && !grow_target) {
    // The next request at this level needs a spare with room for its surface too, while the
    // caller holds this result and perhaps others: without one, it would have to take a coarser
    // level, or grow its mesh inside the frame (a wavelet 256^3 session whose caller began to
    // hold two results took k = 2 and grew a mesh for it, 12 ms, then k = 8 three times).
    const mesh_layout next = roomy_layout(*l);
    if (!preview_pool_->has_room_for(next)) grow_target = next;
  }
  if (grow_target) {
    // Once this extraction is done: it would fault pages in beside it otherwise.
    bool posted = false;
    {
      std::lock_guard lock(mutex_);
      if (!growing_) {
        grow_ = std::move(grow_target);
        growing_ = true;  // from now: the next request must not grow a mesh beside the grower
        posted = true;
      }
    }
    if (posted) grow_wake_.notify_one();
  }

  if (opt_.refine && !res.full_resolution()) {
    auto j = std::make_shared<job>();
    j->generation = gen;
    j->value = value;
    j->backend = smp::current_backend();
    j->threads = smp::configured_threads();
    {
      std::lock_guard lock(mutex_);
      pending_ = std::move(j);
    }
    wake_.notify_one();
  }
  return res;
}

void progressive_contour::grower_main() {
  // Faulting in a mesh takes tens of ms of a CPU (16 MiB, about 17 ms here): at the idle
  // policy it takes only what the frame loop leaves, rather than a CPU from the next request.
  // Best effort: where the system refuses, at the lowest priority of the normal policy.
  const sched_param none{};
  if (pthread_setschedparam(pthread_self(), SCHED_IDLE, &none) != 0)
    setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 19);
  std::unique_lock lock(mutex_);
  for (;;) {
    grow_wake_.wait(lock, [this] { return stop_ || grow_; });
    if (stop_) return;
    const mesh_layout target = std::move(*grow_);
    grow_.reset();
    lock.unlock();
    grow_spare(target);
    lock.lock();
    growing_ = false;
  }
}

void progressive_contour::worker_main() {
  contour_workspace ws;  // the background extraction's own scratch
  const level& full = *full_level_;
  for (;;) {
    std::shared_ptr<job> j;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stop_ || pending_; });
      if (stop_) return;
      j = std::move(pending_);
      running_ = j;
    }
    contour_options o = extraction_options(opt_, j->value);
    o.ranges = opt_.skip_rows ? &full.ranges : nullptr;
    o.cancel = &j->cancel;
    auto mesh = full_pool_->take();
    try {
      smp::scoped_backend scope(j->backend, j->threads);
      interactive_result res;
      res.generation = j->generation;
      res.value = j->value;
      res.rate = {1, 1, 1};
      res.stats = flying_edges_3d(full.view, o, *mesh, &ws);
      res.mesh = full_pool_->share(std::move(mesh));
      std::lock_guard lock(mutex_);
      running_.reset();
      if (j->generation == generation_ && !j->cancel.load()) {
        ready_ = std::move(res);
      } else {
        cancelled_.fetch_add(1);  // finished, but a newer request came first: never delivered
      }
      done_.notify_all();
    } catch (const cancelled&) {
      if (mesh) full_pool_->give_back(std::move(mesh));
      std::lock_guard lock(mutex_);
      running_.reset();
      cancelled_.fetch_add(1);
      max_cancel_latency_ =
          std::max(max_cancel_latency_, seconds_between(j->cancel_time, clock::now()));
      done_.notify_all();
    } catch (...) {
      if (mesh) full_pool_->give_back(std::move(mesh));
      std::lock_guard lock(mutex_);
      running_.reset();
      if (j->generation == generation_) failure_ = std::current_exception();
      done_.notify_all();
    }
  }
}

std::optional<interactive_result> progressive_contour::poll() {
  std::lock_guard lock(mutex_);
  if (failure_) std::rethrow_exception(std::exchange(failure_, nullptr));
  std::optional<interactive_result> out = std::move(ready_);
  ready_.reset();
  return out;
}

std::optional<interactive_result> progressive_contour::wait(double timeout_seconds) {
  std::unique_lock lock(mutex_);
  auto scheduled = [this] {
    return pending_ || (running_ && running_->generation == generation_);
  };
  done_.wait_for(lock, std::chrono::duration<double>(std::max(0.0, timeout_seconds)),
                 [&] { return ready_ || failure_ || !scheduled(); });
  if (failure_) std::rethrow_exception(std::exchange(failure_, nullptr));
  std::optional<interactive_result> out = std::move(ready_);
  ready_.reset();
  return out;
}

double progressive_contour::max_cancel_latency() const noexcept {
  std::lock_guard lock(mutex_);
  return max_cancel_latency_;
}

}  // namespace fleet
