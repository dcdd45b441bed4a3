// The frame ahead, for the prior predictive evidence (FilterConfig::evidence_lookahead_ticks;
// docs/runtime.md, "One tick", step 4): y + T v, v the least-squares slope per tick over the last
// n = evidence_slope_frames used frames. Until n consecutive frames have been used (after a
// reset, a missing or a rejected frame) the frame itself is read.
#pragma once

#include "bbip/fw/filter_types.hpp"

namespace bbip::fw {

template <typename Shape, typename Scalar>
class FrameLookahead {
 public:
  // `on`: the prior predictive evidence is in use (the look-ahead is off otherwise).
  void configure(const FilterConfig& config, bool on) {
    frames_ = 0;
    if (!on || !(config.evidence_lookahead_ticks > 0.0f)) return;
    const int n = config.evidence_slope_frames < 2 ? 2
                                                   : (config.evidence_slope_frames > kMaxSlopeFrames
                                                          ? kMaxSlopeFrames
                                                          : config.evidence_slope_frames);
    // Least-squares slope over n equally spaced frames, oldest first: sum_i w_i y_i.
    const Scalar mid = static_cast<Scalar>(n - 1) / Scalar(2);
    Scalar den = Scalar(0);
    for (int i = 0; i < n; ++i)
      den += (static_cast<Scalar>(i) - mid) * (static_cast<Scalar>(i) - mid);
    for (int i = 0; i < n; ++i)
      slope_w_[i] = (static_cast<Scalar>(i) - mid) / den;
    frames_ = n;
    lookahead_ = static_cast<Scalar>(config.evidence_lookahead_ticks);
    span_ = static_cast<Scalar>(n - 1);
    gain_ = lookahead_ / span_;
  }

  void restart() {
    count_ = 0;
    next_ = 0;
    ahead_ = false;
  }

  // A tick without a used frame: the slope starts again.
  void gap() { count_ = 0; }

  // Keeps the used frame y and, once there are frames() of them in a row, the frame ahead.
  void remember(const Shape& sh, const Scalar* y) {
    ahead_ = false;
    if (frames_ == 0) return;
    for (int o = 0; o < sh.observed(); ++o)
      recent_[next_][o] = y[o];
    next_ = next_ + 1 < frames_ ? next_ + 1 : 0;
    if (count_ < frames_) ++count_;
    if (count_ < frames_) return;
    for (int o = 0; o < sh.observed(); ++o) {
      Scalar slope = Scalar(0);
      for (int i = 0; i < frames_; ++i) {  // oldest first: the ring starts at next_
        const int k = next_ + i < frames_ ? next_ + i : next_ + i - frames_;
        slope += slope_w_[i] * recent_[k][o];
      }
      ahead_y_[o] = y[o] + lookahead_ * slope;
    }
    ahead_ = true;
  }

  // This frame's look-ahead is on (remember() had enough frames in a row).
  bool ahead() const { return ahead_; }
  // The frame the evidence reads: the frame ahead when ahead(), else y itself.
  const Scalar* frame(const Scalar* y) const { return ahead_ ? ahead_y_ : y; }
  Scalar span() const { return span_; }  // k = frames - 1, ticks: the slope's span
  Scalar gain() const { return gain_; }  // T / k

 private:
  Scalar recent_[kMaxSlopeFrames][Shape::kMaxObserved] = {};  // a ring, oldest at next_ once full
  Scalar slope_w_[kMaxSlopeFrames] = {};
  Scalar ahead_y_[Shape::kMaxObserved] = {};
  Scalar lookahead_ = Scalar(0);  // T, ticks
  Scalar span_ = Scalar(0);
  Scalar gain_ = Scalar(0);
  int frames_ = 0;  // 0: no look-ahead
  int count_ = 0;
  int next_ = 0;
  bool ahead_ = false;
};

}  // namespace bbip::fw
