// The replay backend: a CAN port whose received frames come from a candump -L log, each when the
// clock reaches its time (the log's first frame at the clock's start), and whose sent frames go
// to another candump -L log, stamped with the clock. Host code: the board application runs from a
// recorded bus with the simulated clock, without a CAN interface.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "bbip/hal/can.hpp"
#include "bbip/hal/clock.hpp"

namespace bbip::hal {

// Every frame of a candump -L file, in order. Throws std::runtime_error naming the file and line
// of the first malformed line.
std::vector<CanFrame> read_candump_file(const std::string& path);

class ReplayPort final : public CanPort {
 public:
  // `out` (may be null) receives the sent frames as candump -L lines on `interface`.
  ReplayPort(std::vector<CanFrame> in, Clock* clock, std::FILE* out, const char* interface);
  SendStatus send(const CanFrame& f) override;
  bool receive(CanFrame* f) override;
  BusState bus_state() const override { return state_; }
  const CanCounters& counters() const override { return counters_; }
  bool finished() const { return next_ >= in_.size(); }
  // The clock time at which the log's last frame arrives.
  std::int64_t end_ns() const;

 private:
  std::vector<CanFrame> in_;
  std::size_t next_ = 0;
  Clock* clock_;
  std::int64_t offset_ns_ = 0;  // clock time minus log time
  std::FILE* out_;
  std::string interface_;
  CanCounters counters_{};
  BusState state_ = BusState::kActive;
};

}  // namespace bbip::hal
