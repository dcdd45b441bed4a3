#include <fcntl.h>
#include <linux/watchdog.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>

#include "bbip/hal/linux/linux_clock.hpp"

namespace bbip::hal {

std::int64_t LinuxClock::now_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

bool LinuxClock::wait_until(std::int64_t deadline_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_ns / 1000000000);
  ts.tv_nsec = static_cast<long>(deadline_ns % 1000000000);
  return ::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == 0;
}

LinuxWatchdog::~LinuxWatchdog() {
  if (fd_ >= 0) ::close(fd_);  // without the magic close: the watchdog stays armed
}

bool LinuxWatchdog::open(const char* device, int timeout_s) {
  fd_ = ::open(device, O_WRONLY | O_CLOEXEC);
  if (fd_ < 0) {
    std::snprintf(error_, sizeof error_, "%s: %s", device, std::strerror(errno));
    return false;
  }
  int t = timeout_s;
  if (::ioctl(fd_, WDIOC_SETTIMEOUT, &t) != 0) {
    std::snprintf(error_, sizeof error_, "%s: WDIOC_SETTIMEOUT: %s", device, std::strerror(errno));
    t = 0;
    (void)::ioctl(fd_, WDIOC_GETTIMEOUT, &t);
  }
  timeout_s_ = t;
  kick();
  return true;
}

void LinuxWatchdog::kick() {
  if (fd_ >= 0) (void)::ioctl(fd_, WDIOC_KEEPALIVE, 0);
}

void LinuxWatchdog::disarm() {
  if (fd_ < 0) return;
  (void)::write(fd_, "V", 1);  // the magic close: the driver disarms when the file is closed
  ::close(fd_);
  fd_ = -1;
}

void StderrLog::line(const char* text) {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  std::fprintf(stderr, "[%5lld.%03ld] %s\n", static_cast<long long>(ts.tv_sec),
               ts.tv_nsec / 1000000, text);
}

}  // namespace bbip::hal
