// The mocap bridge's frames assembled into samples (protocol.hpp: part k of a sequence carries
// observed DoFs 3k..3k+2): a sample is complete when every part of one sequence number has
// arrived (two assemble side by side), and is given out once. A complete sample is taken only when its sequence number is
// newer than the last one taken (modulo 2^16, the nearer way round): a duplicate, a late one or
// one with a spoofed older number is dropped and counted as stale. kResync stale samples in a row
// that follow one another (each the one before + 1) are the bridge counting afresh (a restart,
// or the numbers a spoofed sample jumped ahead of): the third is taken, and the count goes on
// from it. rearm() forgets the last number (a new interaction). Fixed storage, no heap.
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
    for (Partial& p : slot_)
      p.have = 0;
    fresh_ = false;
    rearm();
  }

  // The next complete sample is taken whatever its sequence number.
  void rearm() {
    taken_any_ = false;
    stale_run_ = 0;
  }

  // One mocap frame (decode() said kMocap). Two samples assemble side by side, so a second
  // sender's frames between the bridge's (or frames reordered) do not break a sample; a third
  // sample drops the one of the two that started first (counted incomplete).
  void on_frame(const CanFrame& f) {
    const int part = static_cast<int>(f.id - id::kMocapFirst);
    if (part < 0 || part >= parts_) return;  // not a part of this sample's layout
    const std::uint16_t seq = mocap_sequence(f);
    int s = -1;
    for (int k = 0; k < kSlots; ++k)
      if (slot_[k].have != 0 && slot_[k].seq == seq) s = k;
    if (s < 0) {  // a new sample: a free slot, else the one that started first
      s = 0;
      for (int k = 1; k < kSlots; ++k) {
        const bool free_k = slot_[k].have == 0, free_s = slot_[s].have == 0;
        if (!free_s && (free_k || slot_[k].started < slot_[s].started)) s = k;
      }
      if (slot_[s].have != 0) ++incomplete_;
      slot_[s].seq = seq;
      slot_[s].have = 0;
      slot_[s].started = ++started_;
    }
    Partial& p = slot_[s];
    p.have |= 1u << part;
    for (int k = 0; k < 3; ++k) {
      const int i = 3 * part + k;
      if (i < observed_) p.values[i] = mocap_value(f, k);
    }
    if (p.have == all_) {
      p.have = 0;
      if (!in_order(p.seq)) return;
      for (int i = 0; i < observed_; ++i)
        latest_[i] = p.values[i];
      latest_seq_ = p.seq;
      if (fresh_) ++overwritten_;  // the last complete one was never used
      fresh_ = true;
      ++complete_;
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
  std::uint32_t stale() const { return stale_; }
  std::uint32_t resyncs() const { return resyncs_; }

  static constexpr int kResync = 3;

 private:
  // Whether the complete sample `seq` is taken; counts it stale or a resync otherwise.
  bool in_order(std::uint16_t seq) {
    const auto ahead = static_cast<std::int16_t>(static_cast<std::uint16_t>(seq - last_taken_));
    if (!taken_any_ || ahead > 0) {
      taken_any_ = true;
      last_taken_ = seq;
      stale_run_ = 0;
      return true;
    }
    const bool follows = stale_run_ > 0 && seq == static_cast<std::uint16_t>(stale_last_ + 1u);
    stale_run_ = follows ? stale_run_ + 1 : 1;
    stale_last_ = seq;
    if (stale_run_ < kResync) {
      ++stale_;
      return false;
    }
    ++resyncs_;
    last_taken_ = seq;
    stale_run_ = 0;
    return true;
  }

  // A sample being assembled: its number, the parts that have come, when it started.
  struct Partial {
    std::uint16_t seq = 0;
    std::uint32_t have = 0;
    std::uint32_t started = 0;
    float values[kMaxObserved] = {};
  };
  static constexpr int kSlots = 2;

  int observed_ = 0, parts_ = 0;
  std::uint32_t all_ = 0, started_ = 0;
  Partial slot_[kSlots];
  std::uint16_t latest_seq_ = 0, last_taken_ = 0, stale_last_ = 0;
  int stale_run_ = 0;
  bool fresh_ = false, taken_any_ = false;
  float latest_[kMaxObserved] = {};
  std::uint32_t complete_ = 0, incomplete_ = 0, overwritten_ = 0, stale_ = 0, resyncs_ = 0;
};

}  // namespace bbip::board
