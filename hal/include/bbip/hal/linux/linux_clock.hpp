// CLOCK_MONOTONIC with absolute-deadline sleeps (clock_nanosleep TIMER_ABSTIME), and the Linux
// backends of the watchdog (/dev/watchdog) and the log (stderr).
#pragma once

#include "bbip/hal/clock.hpp"
#include "bbip/hal/log.hpp"
#include "bbip/hal/watchdog.hpp"

namespace bbip::hal {

class LinuxClock final : public Clock {
 public:
  std::int64_t now_ns() override;
  bool wait_until(std::int64_t deadline_ns) override;  // false: a signal woke it
};

// The kernel watchdog device (/dev/watchdog; softdog where the board has no hardware one).
class LinuxWatchdog final : public Watchdog {
 public:
  LinuxWatchdog() = default;
  LinuxWatchdog(const LinuxWatchdog&) = delete;
  LinuxWatchdog& operator=(const LinuxWatchdog&) = delete;
  ~LinuxWatchdog();
  // Opens and arms `device` with `timeout_s`; false with the reason in error().
  bool open(const char* device, int timeout_s);
  void kick() override;
  void disarm() override;
  const char* error() const { return error_; }
  int timeout_s() const { return timeout_s_; }

 private:
  int fd_ = -1;
  int timeout_s_ = 0;
  char error_[128] = "";
};

// Lines to stderr, each prefixed with the monotonic time.
class StderrLog final : public LogSink {
 public:
  void line(const char* text) override;
};

}  // namespace bbip::hal
