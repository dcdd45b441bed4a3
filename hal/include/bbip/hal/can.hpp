// The CAN port: non-blocking send and receive of classic frames, the bus state from the
// controller's error frames, and counters. Backends: SocketCAN (hal/linux/socketcan.hpp), the
// candump log replay (replay_port.hpp), the in-process bus for unit tests (memory_bus.hpp).
// No OS header here: the firmware sees only this.
#pragma once

#include <cstdint>

namespace bbip::hal {

struct CanFrame {
  static constexpr std::uint8_t kExtended = 1;  // 29-bit identifier
  static constexpr std::uint8_t kRemote = 2;    // remote request (no data)
  static constexpr std::uint8_t kError = 4;     // an error frame from the controller (id: class)

  std::uint32_t id = 0;  // 11 or 29 bits (error frames: the error class bits)
  std::uint8_t dlc = 0;  // 0..8
  std::uint8_t flags = 0;
  std::uint8_t data[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  std::int64_t timestamp_ns = 0;  // receive time (the kernel's on SocketCAN); 0: unknown
};

// The error-class bits of an error frame's id and the controller bits of its data[1], as Linux
// defines them (linux/can/error.h); the replay and memory backends use the same values, so an
// error frame means one thing on every backend.
namespace error_class {
constexpr std::uint32_t kTxTimeout = 0x001, kLostArbitration = 0x002, kController = 0x004,
                        kProtocol = 0x008, kTransceiver = 0x010, kNoAck = 0x020, kBusOff = 0x040,
                        kBusError = 0x080, kRestarted = 0x100;
}  // namespace error_class
namespace error_controller {
constexpr std::uint8_t kRxOverflow = 0x01, kTxOverflow = 0x02, kRxWarning = 0x04, kTxWarning = 0x08,
                       kRxPassive = 0x10, kTxPassive = 0x20, kActive = 0x40;
}  // namespace error_controller

enum class BusState : std::uint8_t { kActive = 0, kWarning = 1, kPassive = 2, kBusOff = 3 };
const char* bus_state_name(BusState s);

enum class SendStatus : std::uint8_t {
  kSent = 0,
  kBackPressure = 1,  // the transmit queue is full (ENOBUFS): the frame was not sent
  kDown = 2,          // the interface is down or bus-off: the frame was not sent
  kError = 3,         // any other failure: the frame was not sent
};

struct CanCounters {
  std::uint32_t sent = 0, received = 0;
  std::uint32_t back_pressure = 0;  // sends refused because the queue was full
  std::uint32_t send_failures = 0;  // sends refused for any other reason
  std::uint32_t error_frames = 0;
  std::uint32_t rx_dropped = 0;  // frames the kernel dropped before we read them
  std::uint32_t bus_off = 0;     // times the controller went bus-off
  std::uint32_t restarts = 0;    // times it came back
};

// The bus state from an error frame (it keeps `s` when the frame says nothing about it).
BusState bus_state_after(BusState s, const CanFrame& error_frame);
// Every backend's bookkeeping of a received frame: the counters, and the bus state (with its
// bus-off and restart counts) from an error frame.
void account_received(const CanFrame& f, BusState* state, CanCounters* counters);

class CanPort {
 public:
  // Non-blocking: kSent, or why the frame did not go.
  virtual SendStatus send(const CanFrame& f) = 0;
  // Non-blocking, in order until one is refused: how many of `count` frames went (*sent) and
  // the first refusal's status (kSent when all went). Backends batch it into one system call
  // where they can (SocketCAN: sendmmsg).
  virtual SendStatus send_batch(const CanFrame* frames, int count, int* sent) {
    int n = 0;
    SendStatus s = SendStatus::kSent;
    for (; n < count; ++n) {
      s = send(frames[n]);
      if (s != SendStatus::kSent) break;
    }
    *sent = n;
    return s;
  }
  // Non-blocking: the next received frame (error frames included), false when none is waiting.
  virtual bool receive(CanFrame* f) = 0;
  virtual BusState bus_state() const = 0;
  virtual const CanCounters& counters() const = 0;

 protected:
  ~CanPort() = default;
};

}  // namespace bbip::hal
