// The monotonic clock with deadline waits. Backends: Linux CLOCK_MONOTONIC
// (hal/linux/linux_clock.hpp) and the simulated clock below (replay, tests).
#pragma once

#include <cstdint>

namespace bbip::hal {

class Clock {
 public:
  virtual std::int64_t now_ns() = 0;
  // Returns at `deadline_ns` or later (at once when it has passed). False: woken early (a
  // signal), the caller decides whether to wait again.
  virtual bool wait_until(std::int64_t deadline_ns) = 0;

 protected:
  ~Clock() = default;
};

// Time moves only when told: wait_until() jumps to the deadline, advance() adds time (a slow tick
// in a timing test). Never goes backwards.
class SimulatedClock final : public Clock {
 public:
  explicit SimulatedClock(std::int64_t start_ns = 0) : now_(start_ns) {}
  std::int64_t now_ns() override { return now_; }
  bool wait_until(std::int64_t deadline_ns) override {
    if (deadline_ns > now_) now_ = deadline_ns;
    return true;
  }
  void advance(std::int64_t ns) { now_ += ns > 0 ? ns : 0; }

 private:
  std::int64_t now_;
};

}  // namespace bbip::hal
