#include "bbip/hal/replay_port.hpp"

#include <fstream>
#include <stdexcept>

#include "bbip/hal/candump.hpp"

namespace bbip::hal {

std::vector<CanFrame> read_candump_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<CanFrame> frames;
  std::string line;
  for (std::size_t n = 1; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    CanFrame f;
    if (!parse_candump(line.c_str(), &f)) {
      throw std::runtime_error(path + ":" + std::to_string(n) +
                               ": not a candump -L line: " + line.substr(0, 60));
    }
    frames.push_back(f);
  }
  return frames;
}

ReplayPort::ReplayPort(std::vector<CanFrame> in, Clock* clock, std::FILE* out,
                       const char* interface)
    : in_(std::move(in)), clock_(clock), out_(out), interface_(interface) {
  offset_ns_ = in_.empty() ? 0 : clock_->now_ns() - in_.front().timestamp_ns;
}

std::int64_t ReplayPort::end_ns() const {
  return in_.empty() ? clock_->now_ns() : in_.back().timestamp_ns + offset_ns_;
}

SendStatus ReplayPort::send(const CanFrame& f) {
  if (state_ == BusState::kBusOff) {
    ++counters_.send_failures;
    return SendStatus::kDown;
  }
  ++counters_.sent;
  if (out_ != nullptr) {
    CanFrame stamped = f;
    stamped.timestamp_ns = clock_->now_ns();
    char line[kCandumpLineMax];
    const std::size_t n = format_candump(stamped, interface_.c_str(), line);
    if (n == 0 || std::fwrite(line, 1, n, out_) != n) ++counters_.send_failures;  // 0: no line
  }
  return SendStatus::kSent;
}

bool ReplayPort::receive(CanFrame* f) {
  if (next_ >= in_.size() || in_[next_].timestamp_ns + offset_ns_ > clock_->now_ns()) return false;
  *f = in_[next_++];
  f->timestamp_ns += offset_ns_;
  account_received(*f, &state_, &counters_);
  return true;
}

}  // namespace bbip::hal
