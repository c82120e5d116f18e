// cost_model: what an extraction at each level of a progressive session is predicted to take.
#include "interactive/cost_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fleet::detail {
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

double mean_factor(sample_rate r) noexcept { return std::cbrt(double(r[0]) * r[1] * r[2]); }

void cost_model::fit(const level_record& l0, const contour_stats& s0, const level_record* l1,
                     const contour_stats* s1) {
  if (!l1 || !s1) {
    c_ = 0;
    a_ = s0.seconds_total / double(l0.samples);
    b_ = 0;
    return;
  }
  // A per-triangle cost from the generation pass; a fixed and a per-sample cost from the rest.
  b_ = s1->cells > 0 ? (s1->seconds_generate + s1->seconds_allocate) / double(s1->cells) : 0.0;
  const double r0 = std::max(0.0, s0.seconds_total - b_ * double(s0.cells));
  const double r1 = std::max(0.0, s1->seconds_total - b_ * double(s1->cells));
  a_ = std::max(0.0, (r1 - r0) / double(l1->samples - l0.samples));
  if (a_ == 0.0) a_ = r1 / double(l1->samples);
  c_ = std::max(0.0, r0 - a_ * double(l0.samples));
  tri_density_ = double(s1->cells) * mean_factor(l1->rate) * mean_factor(l1->rate);
}

double cost_model::predict(const level_record& l) const {
  const double k = mean_factor(l.rate);
  const double cells = tri_density_ / (k * k);
  const double model = c_ + a_ * double(l.samples) + b_ * cells;
  // The level's own fastest recent request, where less: a request in a frame loop pays costs of
  // its own (cold caches, workers to wake) that a model fitted on coarser levels scales wrongly.
  // The fastest rather than the last, so that one slow request does not keep the level out for
  // good; the margin covers how much slower than that requests run.
  auto at_cells = [&](const level_record::timing& r) {
    return std::max(0.5 * r.seconds, r.seconds + b_ * (cells - r.cells));
  };
  double own = model;
  for (std::size_t i = 0; i < std::min(l.seen_count, l.seen.size()); ++i)
    own = std::min(own, at_cells(l.seen[i]));
  // The warm extraction stands in for a level's first requests, which may run cold; not for
  // longer, since it ran at another value (pass 1 skips other rows there).
  if (l.seen_count < 3 && l.prepared.seconds > 0) own = std::min(own, at_cells(l.prepared));
  return own;
}

mesh_layout cost_model::predicted_layout(const level_record& l) const {
  mesh_layout out = last_layout_;
  const double k = mean_factor(l.rate);
  const double cells = std::ceil(tri_density_ / (k * k));
  out.cells = static_cast<std::int64_t>(cells);
  out.points = static_cast<std::int64_t>(std::ceil(cells * points_per_cell_));
  return out;
}

mesh_layout cost_model::roomy_layout(const level_record& l) const {
  mesh_layout out = predicted_layout(l);
  out.cells += out.cells / 4;
  out.points += out.points / 4;
  return out;
}

double cost_model::growth_seconds(const level_record& l, const triangle_mesh& into,
                                  bool growing) const {
  const mesh_layout need = predicted_layout(l);
  if (into.missing_bytes(need) == 0) return 0.0;
  if (growing) return std::numeric_limits<double>::infinity();
  // The whole surface's bytes, not only what is missing: a buffer that cannot grow in place
  // moves to a new block of fresh pages. Twice that, because the cost of fresh pages varies by
  // more than 2x from one moment to the next.
  return 2.0 * double(triangle_mesh{}.missing_bytes(need)) * fresh_seconds_per_byte_;
}

double cost_model::margin() const {
  const std::size_t n = std::min(slowdown_count_, slowdowns_.size());
  return n < 8 ? first_margin : p90_margin(slowdowns_, n);
}

double cost_model::margin_for(const level_record& l) const {
  // The level's own: a request's fixed costs are a larger part of a coarse level's time, so the
  // session's margin (inflated by short requests) would keep finer levels out.
  const std::size_t n = std::min(l.slowdown_count, l.slowdowns.size());
  if (n < 8) return first_margin;
  const double own = p90_margin(l.slowdowns, n);
  // A level kept out by its margin is not timed again: let its excess decay once it went
  // unpicked for 32 requests, halving every 32 more, so that it is tried again.
  const std::size_t unpicked = slowdown_count_ - l.last_timed;
  if (unpicked <= 32 || own <= first_margin) return own;
  return first_margin + (own - first_margin) * std::exp2(-double(unpicked - 32) / 32.0);
}

void cost_model::learn(level_record& l, double predicted, const contour_stats& st,
                       const mesh_layout& out, bool grew) {
  if (predicted > 0) {
    const double slowdown = st.seconds_total / predicted;
    slowdowns_[slowdown_count_++ % slowdowns_.size()] = slowdown;
    l.slowdowns[l.slowdown_count++ % l.slowdowns.size()] = slowdown;
    l.last_timed = slowdown_count_;
  }
  const double k = mean_factor(l.rate);
  tri_density_ = double(st.cells) * k * k;
  remember_layout(out);
  const double t = st.seconds_total;
  if (!grew) l.seen[l.seen_count++ % l.seen.size()] = {t, double(st.cells)};
  // Per-triangle cost from the generation pass, where there are enough triangles to time and
  // the mesh did not grow (the pages it faulted in are growth_seconds()'s, not the pass's).
  if (st.cells >= 20000 && !grew)
    b_ = 0.5 * b_ + 0.5 * (st.seconds_generate + st.seconds_allocate) / double(st.cells);
  // Per-sample cost from the rest, on levels large enough that the fixed cost does not dominate.
  if (l.samples >= (1 << 20)) {
    const double a = std::max(0.0, (t - c_ - b_ * double(st.cells)) / double(l.samples));
    a_ = 0.5 * a_ + 0.5 * a;
  }
}

void cost_model::learn_growth(double grown_bytes, double excess_seconds) {
  if (grown_bytes > 0 && excess_seconds > 0)
    fresh_seconds_per_byte_ = std::max(fresh_seconds_per_byte_, excess_seconds / grown_bytes);
}

void cost_model::remember_layout(const mesh_layout& out) {
  if (out.cells == 0) return;
  last_layout_ = out;
  points_per_cell_ = double(out.points) / double(out.cells);
}

}  // namespace fleet::detail
