// The host's series player (fleet-host --series): a series of volumes (a .pvd, a numbered
// pattern, a 4D NIfTI, raw steps with a sidecar) read with Fleet's series readers on a
// fleet::playback_session's prefetch thread, played at a rate with play/pause, stepping, looping
// and speed, as MooseViewer's animation controls. The session extracts each shown step's surface
// on the caller's thread (the frame loop), at full resolution or at the level a frame budget
// picks.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "fleet/playback.h"
#include "fleet/volume.h"

namespace fleet::host {

class series_player {
public:
  using clock = std::chrono::steady_clock;

  /// Opens the series at @p path and reads its first step (for the value range).
  /// @p steps_per_second > 0: the rate of play; @p budget_seconds: the session's frame budget
  /// (0: full resolution always).
  /// @throw fleet::error for a path that is not a readable series, a step of another layout
  ///        (naming it), a rate <= 0, and as fleet::playback_session's constructor.
  series_player(const std::string& path, double steps_per_second, double budget_seconds);
  ~series_player();
  series_player(const series_player&) = delete;
  series_player& operator=(const series_player&) = delete;

  /// Every step's layout and placement (no samples).
  const volume_view& layout() const noexcept;
  std::int64_t steps() const noexcept;
  /// The first step's value range and a suggested iso value (its middle).
  double lo() const noexcept { return lo_; }
  double hi() const noexcept { return hi_; }
  double suggested_iso() const noexcept { return 0.5 * (lo_ + hi_); }
  /// "g.pvd: 30 steps (pvd) of 256x256x256 float32", for the host's first line.
  const std::string& description() const noexcept { return description_; }

  // The controls (keys).
  void toggle_play() noexcept { playing_ = !playing_; }
  /// One step forward (+1) or back (-1), pausing play; wraps with looping on, stops at the ends
  /// otherwise.
  void step_by(int delta) noexcept;
  void toggle_loop() noexcept { loop_ = !loop_; }
  /// Doubles or halves the rate (1/16 to 240 steps a second).
  void faster() noexcept;
  void slower() noexcept;

  bool playing() const noexcept { return playing_; }
  bool looping() const noexcept { return loop_; }
  double rate() const noexcept { return rate_; }
  std::int64_t step() const noexcept { return step_; }

  /// The frame's step (advanced by play, at the rate, from @p now) and, when it or @p iso
  /// changed since the last surface, that step's surface at @p iso; std::nullopt otherwise.
  /// Playing without looping stops at the last step.
  /// @throw what the session's request() throws (a step that cannot be read, naming it).
  std::optional<playback_result> update(double iso, clock::time_point now);

  /// Steps advanced by play or by the keys, surfaces extracted, and the session's loads.
  std::int64_t steps_advanced() const noexcept { return advanced_; }
  std::int64_t surfaces() const noexcept { return surfaces_; }
  std::uint64_t loads() const noexcept;
  /// Requests whose step the prefetch thread had already loaded.
  std::int64_t held_hits() const noexcept { return held_hits_; }

private:
  struct impl;
  std::unique_ptr<impl> impl_;
  double lo_ = 0, hi_ = 1;
  std::string description_;
  bool playing_ = true, loop_ = true;
  double rate_ = 10;
  std::int64_t step_ = 0;
  std::int64_t shown_step_ = -1;
  double shown_iso_ = 0;
  clock::time_point last_advance_{};
  bool started_ = false;
  std::int64_t advanced_ = 0, surfaces_ = 0, held_hits_ = 0;
};

}  // namespace fleet::host
