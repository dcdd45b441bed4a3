// The SocketCAN backend: a raw CAN socket on one interface (can0, vcan0), non-blocking, with
// receive filters, every error class reported, kernel receive timestamps, the kernel's drop
// counter, ENOBUFS taken as back-pressure, and error-passive and bus-off tracked from the error
// frames (the kernel restarts a bus-off controller when the interface has restart-ms set).
#pragma once

#include <cstddef>
#include <cstdint>

#include "bbip/hal/can.hpp"

namespace bbip::hal {

struct CanFilter {
  std::uint32_t id = 0, mask = 0;  // a frame passes when (frame id & mask) == (id & mask)
};

class SocketCanPort final : public CanPort {
 public:
  SocketCanPort() = default;
  SocketCanPort(const SocketCanPort&) = delete;
  SocketCanPort& operator=(const SocketCanPort&) = delete;
  ~SocketCanPort();

  // Opens `interface` with these filters (none: every frame; `receive` false: no frame at all,
  // for a port that only sends). False with errno's text in error() when the interface or AF_CAN
  // is missing.
  bool open(const char* interface, const CanFilter* filters = nullptr, std::size_t count = 0,
            bool receive = true);
  void close();
  const char* error() const { return error_; }

  SendStatus send(const CanFrame& f) override;
  SendStatus send_batch(const CanFrame* frames, int count, int* sent) override;  // sendmmsg
  bool receive(CanFrame* f) override;  // from a recvmmsg batch of up to kBatch frames
  BusState bus_state() const override { return state_; }
  const CanCounters& counters() const override { return counters_; }
  int fd() const { return fd_; }  // for poll()

 private:
  static constexpr int kBatch = 32;
  void fail(const char* what, int err);
  bool refill();
  SendStatus refused(int err);
  int fd_ = -1;
  CanFrame rx_[kBatch];
  int rx_count_ = 0, rx_next_ = 0;
  BusState state_ = BusState::kActive;
  CanCounters counters_{};
  std::uint32_t kernel_drops_ = 0;
  char error_[128] = "";
};

}  // namespace bbip::hal
