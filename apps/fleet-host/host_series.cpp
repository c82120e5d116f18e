#include "host_series.h"

#include <algorithm>
#include <cmath>

#include "io/series.h"
#include "io/volume_reader.h"

namespace fleet::host {

struct series_player::impl {
  io::series series;
  std::unique_ptr<playback_session> session;
};

series_player::series_player(const std::string& path, double steps_per_second,
                             double budget_seconds)
    : impl_(std::make_unique<impl>()), rate_(steps_per_second) {
  if (!(steps_per_second > 0) || !std::isfinite(steps_per_second))
    throw error("fleet-host: the series rate must be > 0 steps a second");
  // The session's prefetch thread reads a step while the last one is freed: without this every
  // step of a .vti series faulted in fresh memory (a 256^3 step 240 ms, not 10).
  io::keep_step_memory_warm();
  impl_->series = io::open_series(path);
  const io::series& s = impl_->series;
  {
    const io::volume first = io::read_step(s, 0);
    const auto r = io::value_range(first.view);
    if (std::isfinite(r[0]) && std::isfinite(r[1])) {
      lo_ = r[0];
      hi_ = r[1] > r[0] ? r[1] : r[0] + 1;
    }
  }
  playback_options po;
  po.frame_budget = budget_seconds;
  po.prefetch = 2;
  po.loop = true;
  // Steps are read by Fleet's series readers on the session's prefetch thread (or on the frame
  // loop's, for a step not loaded yet), each checked against the first step's layout.
  const io::series* sp = &impl_->series;
  impl_->session = std::make_unique<playback_session>(
      s.layout, s.steps(),
      [sp](std::int64_t step, void* samples, std::size_t bytes) {
        io::read_step_into(*sp, step, samples, bytes);
      },
      po);
  const volume_view& l = s.layout;
  description_ = path + ": " + std::to_string(s.steps()) + " steps (" +
                 io::series_format_name(s.format) + ") of " + std::to_string(l.dims[0]) + "x" +
                 std::to_string(l.dims[1]) + "x" + std::to_string(l.dims[2]) + " " +
                 scalar_type_name(l.type);
}

series_player::~series_player() = default;

const volume_view& series_player::layout() const noexcept { return impl_->series.layout; }
std::int64_t series_player::steps() const noexcept { return impl_->series.steps(); }
std::uint64_t series_player::loads() const noexcept { return impl_->session->loads(); }

void series_player::step_by(int delta) noexcept {
  playing_ = false;
  const std::int64_t n = steps();
  std::int64_t s = step_ + delta;
  if (loop_)
    s = ((s % n) + n) % n;
  else
    s = std::clamp<std::int64_t>(s, 0, n - 1);
  if (s != step_) ++advanced_;
  step_ = s;
}

void series_player::faster() noexcept { rate_ = std::min(rate_ * 2, 240.0); }
void series_player::slower() noexcept { rate_ = std::max(rate_ / 2, 1.0 / 16); }

std::optional<playback_result> series_player::update(double iso, clock::time_point now) {
  if (!started_) {
    started_ = true;
    last_advance_ = now;
  }
  if (playing_) {
    const double period = 1.0 / rate_;
    // Whole periods since the last advance; a slow frame skips no step (one step a frame at most).
    if (std::chrono::duration<double>(now - last_advance_).count() >= period) {
      last_advance_ = now;
      const std::int64_t n = steps();
      if (step_ + 1 < n) {
        ++step_;
        ++advanced_;
      } else if (loop_ && n > 1) {
        step_ = 0;
        ++advanced_;
      } else {
        playing_ = false;  // the end, without looping
      }
    }
  } else {
    last_advance_ = now;
  }
  if (step_ == shown_step_ && iso == shown_iso_) return std::nullopt;
  playback_result r = impl_->session->request(step_, iso);
  shown_step_ = step_;
  shown_iso_ = iso;
  ++surfaces_;
  if (r.was_held) ++held_hits_;
  return r;
}

}  // namespace fleet::host
