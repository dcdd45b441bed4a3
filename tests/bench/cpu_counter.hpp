// This thread's retired user-space instructions or its user-space CPU cycles, from the CPU's
// counters (perf_event_open), for the benchmarks and the soak. Cycles count only while the thread
// runs, so a shared machine's scheduling does not enter them as it enters wall-clock time.
// Unavailable (ok() false) where the kernel or the machine does not give it
// (perf_event_paranoid, a VM without a PMU).
#pragma once

#include <linux/perf_event.h>
#include <sys/ioctl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cstdint>

namespace bbip::test {

enum class CpuEvent { kInstructions, kCycles };

class CpuCounter {
 public:
  explicit CpuCounter(CpuEvent event = CpuEvent::kInstructions) {
    perf_event_attr attr{};
    attr.size = sizeof attr;
    attr.type = PERF_TYPE_HARDWARE;
    attr.config =
        event == CpuEvent::kCycles ? PERF_COUNT_HW_CPU_CYCLES : PERF_COUNT_HW_INSTRUCTIONS;
    attr.exclude_kernel = 1;
    attr.exclude_hv = 1;
    fd_ = static_cast<int>(syscall(SYS_perf_event_open, &attr, 0, -1, -1, 0));
    if (fd_ >= 0 && ioctl(fd_, PERF_EVENT_IOC_ENABLE, 0) != 0) close_fd();
  }
  ~CpuCounter() { close_fd(); }
  CpuCounter(const CpuCounter&) = delete;
  CpuCounter& operator=(const CpuCounter&) = delete;
  bool ok() const { return fd_ >= 0; }
  std::uint64_t read_count() const {
    std::uint64_t n = 0;
    if (fd_ >= 0 && ::read(fd_, &n, sizeof n) != static_cast<ssize_t>(sizeof n)) n = 0;
    return n;
  }

 private:
  void close_fd() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  int fd_ = -1;
};

}  // namespace bbip::test
