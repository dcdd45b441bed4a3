// The mocap bridge's frames assembled into samples (protocol.hpp: part k of a sequence carries
// observed DoFs 3k..3k+2): a sample is complete when every part of one sequence number has
// arrived, and is given out once. Fixed storage, no heap.
#pragma once

#include <cstdint>

#include "bbip/board/protocol.hpp"
#include "bbip/hal/observation.hpp"

namespace bbip::board {

class MocapReceiver final : public hal::ObservationSource {
 public:
  static constexpr int kMaxObserved = 3 * static_cast<int>(id::kMocapParts);

  void configure(int observed) {
    observed_ = observed < kMaxObserved ? observed : kMaxObserved;
    parts_ = mocap_parts(observed_);
    all_ = parts_ >= 32 ? 0xFFFFFFFFu : ((1u << parts_) - 1u);
    have_ = 0;
    fresh_ = false;
  }

  // One mocap frame (decode() said kMocap).
  void on_frame(const CanFrame& f) {
    const int part = static_cast<int>(f.id - id::kMocapFirst);
    if (part < 0 || part >= parts_) return;  // not a part of this sample's layout
    const std::uint16_t seq = mocap_sequence(f);
    if (have_ != 0 && seq != seq_) {
      ++incomplete_;  // a newer sample started before this one was complete
      have_ = 0;
    }
    seq_ = seq;
    have_ |= 1u << part;
    for (int k = 0; k < 3; ++k) {
      const int i = 3 * part + k;
      if (i < observed_) building_[i] = mocap_value(f, k);
    }
    if (have_ == all_) {
      for (int i = 0; i < observed_; ++i)
        latest_[i] = building_[i];
      latest_seq_ = seq_;
      if (fresh_) ++overwritten_;  // the last complete one was never used
      fresh_ = true;
      ++complete_;
      have_ = 0;
    }
  }

  bool take(float* values, int count, std::uint16_t* sequence) override {
    if (!fresh_) return false;
    for (int i = 0; i < count && i < observed_; ++i)
      values[i] = latest_[i];
    *sequence = latest_seq_;
    fresh_ = false;
    return true;
  }

  std::uint32_t complete() const { return complete_; }
  std::uint32_t incomplete() const { return incomplete_; }
  std::uint32_t overwritten() const { return overwritten_; }

 private:
  int observed_ = 0, parts_ = 0;
  std::uint32_t all_ = 0, have_ = 0;
  std::uint16_t seq_ = 0, latest_seq_ = 0;
  bool fresh_ = false;
  float building_[kMaxObserved] = {};
  float latest_[kMaxObserved] = {};
  std::uint32_t complete_ = 0, incomplete_ = 0, overwritten_ = 0;
};

}  // namespace bbip::board
