// The input stage of a tick: an observation the filter may use, or a reason it may not. A NaN or
// Inf (a lost marker) is rejected; so is a value that is physically impossible: beyond
// max_abs_observation (a unit error, a marker far outside the room), or one that moved from the
// last usable observation faster than a hand can (a marker swap, a reconstruction glitch). A
// rejected observation never reaches the filter, and that tick is predict-only.
#pragma once

#include <cmath>
#include <cstdint>

#include "bbip/fw/filter_types.hpp"

namespace bbip::fw {

struct InputCheckConfig {
  float max_abs_observation = 10.0f;  // |y| beyond this (m) is rejected
  // A coordinate that moved from the last usable observation by more than this speed (m/s)
  // times the time since is rejected (0: no speed check). People's fastest hand motions, punches,
  // peak at about 10 m/s; the hands of a hug move several times slower.
  float max_marker_speed = 10.0f;
  // Frames refused for their speed that go on from one another this long (s) are taken: the
  // marker is there.
  float reacquire_s = 1.0f;
};

// kUpdated: usable; kPredictOnly: none given; kRejectedNonFinite (wins over implausible) or
// kRejectedImplausible (beyond max_abs_observation). The check of one observation alone.
template <typename Scalar>
TickStatus check_observation(const Scalar* y, int n, const InputCheckConfig& config) {
  if (y == nullptr) return TickStatus::kPredictOnly;
  TickStatus status = TickStatus::kUpdated;
  const auto limit = static_cast<Scalar>(config.max_abs_observation);
  for (int i = 0; i < n; ++i) {
    const Scalar v = y[i];
    if (!(v == v) || v - v != Scalar(0)) {
      status = TickStatus::kRejectedNonFinite;
    } else if (status == TickStatus::kUpdated && (v > limit || v < -limit)) {
      status = TickStatus::kRejectedImplausible;
    }
  }
  return status;
}

// The check with memory: check_observation, then the speed against the last observation the
// filter used. Its allowance grows with every tick since (a dropout, a rejection, a frame equal
// to the one before: a frozen stream), so a marker that really moved while unseen is taken again
// once a hand could have got there. A jump that
// stays (a marker swapped, an offset) is not a hand that got there: the frames that follow on
// from a frame refused for its speed, each within a tick's motion of the one before and nearer to
// it than to the last used observation, are refused with it, until they have gone on for
// reacquire_s: then that track is where the marker is. A frame within the allowance that does
// not follow on from them (the marker back where it was) is taken.
// After reset() the first observation has no speed to check. Fixed storage: `Capacity` values.
template <typename Scalar, int Capacity>
class InputCheck {
 public:
  // `tick_s`: the model's tick (s).
  void configure(const InputCheckConfig& config, int observed, double tick_s) {
    config_ = config;
    observed_ = observed < Capacity ? observed : Capacity;
    step_ = static_cast<Scalar>(static_cast<double>(config.max_marker_speed) * tick_s);
    const double ticks = static_cast<double>(config.reacquire_s) / tick_s;
    reacquire_ticks_ =
        ticks < 1.0 ? 1u
                    : (ticks > 1e6 ? 1000000u : static_cast<std::uint32_t>(std::lround(ticks)));
    reset();
  }

  void reset() {
    have_last_ = false;
    ticks_since_ = 0;
    track_ = 0;
  }

  const InputCheckConfig& config() const { return config_; }

  // This tick's verdict on `y` (null: none given). Does not change the state.
  TickStatus check(const Scalar* y) const {
    const TickStatus status = check_observation(y, observed_, config_);
    if (status != TickStatus::kUpdated || !have_last_ || config_.max_marker_speed <= 0.0f)
      return status;
    if (on_track(y, track_since_ + 1))
      return track_ + 1 >= reacquire_ticks_ ? status : TickStatus::kRejectedImplausible;
    // ticks_since_ + 1 ticks will have passed when this one is used.
    return within(y, last_, ticks_since_ + 1) ? status : TickStatus::kRejectedImplausible;
  }

  // The end of a tick: `y` the observation given (null: none), `verdict` check(y)'s, and whether
  // the filter took it.
  void end_tick(const Scalar* y, TickStatus verdict, bool used) {
    if (used) {
      // A frame equal to the last (a frozen stream, a frame sent twice) says nothing of where the
      // marker has gone since: the allowance grows on.
      const bool moved = !have_last_ || !equal(y, last_);
      copy(y, last_);
      have_last_ = true;
      if (moved) {
        ticks_since_ = 0;
      } else if (ticks_since_ < kMaxTicks) {
        ++ticks_since_;
      }
      track_ = 0;
      return;
    }
    if (ticks_since_ < kMaxTicks) ++ticks_since_;
    if (track_ > 0 && track_since_ < kMaxTicks) ++track_since_;
    if (verdict != TickStatus::kRejectedImplausible || !have_last_ ||
        check_observation(y, observed_, config_) != TickStatus::kUpdated)
      return;
    // Refused for its speed: it starts a track of its own, or goes on with the one there is.
    const bool follows = on_track(y, track_since_);
    track_ = follows ? (track_ < kMaxTicks ? track_ + 1 : track_) : 1;
    track_since_ = 0;
    copy(y, track_last_);
  }

 private:
  // Beyond this (a day at 120 Hz) every finite jump within max_abs_observation is allowed anyway.
  static constexpr std::uint32_t kMaxTicks = 10368000u;

  // Whether `y` goes on from the track of refused frames (`ticks` since its newest): within that
  // many ticks' motion of it, and nearer to it than to the last used observation (so the marker
  // back where it was, or near it, is not taken for the track).
  bool on_track(const Scalar* y, std::uint32_t ticks) const {
    return track_ > 0 && within(y, track_last_, ticks) &&
           distance(y, track_last_) < distance(y, last_);
  }
  // The largest coordinate difference.
  Scalar distance(const Scalar* a, const Scalar* b) const {
    Scalar d = Scalar(0);
    for (int i = 0; i < observed_; ++i) {
      const Scalar e = a[i] > b[i] ? a[i] - b[i] : b[i] - a[i];
      d = e > d ? e : d;
    }
    return d;
  }
  // Every coordinate of `y` within `ticks` ticks of motion of `from`.
  bool within(const Scalar* y, const Scalar* from, std::uint32_t ticks) const {
    const Scalar allowed = step_ * static_cast<Scalar>(ticks);
    bool ok = true;
    for (int i = 0; i < observed_; ++i) {
      const Scalar d = y[i] - from[i];
      ok = ok && !(d > allowed || d < -allowed);
    }
    return ok;
  }
  bool equal(const Scalar* a, const Scalar* b) const {
    bool same = true;
    for (int i = 0; i < observed_; ++i)
      same = same && a[i] == b[i];
    return same;
  }
  void copy(const Scalar* from, Scalar* to) const {
    for (int i = 0; i < observed_; ++i)
      to[i] = from[i];
  }

  InputCheckConfig config_{};
  int observed_ = 0;
  Scalar step_ = Scalar(0);
  std::uint32_t reacquire_ticks_ = 1;
  Scalar last_[Capacity] = {};
  bool have_last_ = false;
  std::uint32_t ticks_since_ = 0;
  // The track of frames refused for their speed: how many in a row, the newest, ticks since it.
  std::uint32_t track_ = 0, track_since_ = 0;
  Scalar track_last_[Capacity] = {};
};

}  // namespace bbip::fw
