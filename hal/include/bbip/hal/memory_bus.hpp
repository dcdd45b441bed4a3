// An in-process CAN bus for unit tests and host runs: every frame a port sends reaches every
// other port's receive queue, stamped with the bus's clock. Host code (std containers); the
// SocketCAN backend is tested on a real kernel (tests/can/).
#pragma once

#include <cstddef>
#include <deque>
#include <memory>
#include <vector>

#include "bbip/hal/can.hpp"
#include "bbip/hal/clock.hpp"

namespace bbip::hal {

class MemoryBus;

class MemoryPort final : public CanPort {
 public:
  SendStatus send(const CanFrame& f) override;
  bool receive(CanFrame* f) override {
    if (rx_.empty()) return false;
    *f = rx_.front();
    rx_.pop_front();
    account_received(*f, &state_, &counters_);
    return true;
  }
  BusState bus_state() const override { return state_; }
  const CanCounters& counters() const override { return counters_; }

  // Sends of this port beyond `frames` per tick (until the test calls drain_tx) are refused as
  // back-pressure; 0: no limit.
  void limit_tx(std::size_t frames) { tx_limit_ = frames; }
  void drain_tx() { tx_in_flight_ = 0; }
  std::size_t waiting() const { return rx_.size(); }

 private:
  friend class MemoryBus;
  MemoryPort(MemoryBus* bus, std::size_t rx_capacity) : bus_(bus), rx_capacity_(rx_capacity) {}
  void deliver(const CanFrame& f) {
    if (rx_.size() >= rx_capacity_) {
      ++counters_.rx_dropped;
      return;
    }
    rx_.push_back(f);
  }

  MemoryBus* bus_;
  std::size_t rx_capacity_;
  std::deque<CanFrame> rx_;
  CanCounters counters_{};
  BusState state_ = BusState::kActive;
  std::size_t tx_limit_ = 0, tx_in_flight_ = 0;
};

class MemoryBus {
 public:
  explicit MemoryBus(Clock* clock) : clock_(clock) {}
  MemoryPort* open(std::size_t rx_capacity = 4096) {
    ports_.push_back(std::unique_ptr<MemoryPort>(new MemoryPort(this, rx_capacity)));
    return ports_.back().get();
  }
  // Every port receives it (an error frame as its controller would report it).
  void broadcast(CanFrame f, const MemoryPort* except = nullptr) {
    f.timestamp_ns = clock_->now_ns();
    for (auto& p : ports_)
      if (p.get() != except) p->deliver(f);
    if (except != nullptr) log_.push_back(f);
  }
  void set_down(bool down) { down_ = down; }
  bool down() const { return down_; }
  // Every data frame sent on the bus, in order (candump's view).
  const std::vector<CanFrame>& log() const { return log_; }

 private:
  Clock* clock_;
  std::vector<std::unique_ptr<MemoryPort>> ports_;
  std::vector<CanFrame> log_;
  bool down_ = false;
};

inline SendStatus MemoryPort::send(const CanFrame& f) {
  if (bus_->down() || state_ == BusState::kBusOff) {
    ++counters_.send_failures;
    return SendStatus::kDown;
  }
  if (tx_limit_ > 0 && tx_in_flight_ >= tx_limit_) {
    ++counters_.back_pressure;
    return SendStatus::kBackPressure;
  }
  ++tx_in_flight_;
  ++counters_.sent;
  bus_->broadcast(f, this);
  return SendStatus::kSent;
}

}  // namespace bbip::hal
