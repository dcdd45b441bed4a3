#include "bbip/host/bus_tools.hpp"

#include <poll.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <stdexcept>

#include "bbip/hal/linux/linux_clock.hpp"
#include "bbip/hal/linux/socketcan.hpp"
#include "bbip/host/dataset.hpp"
#include "bbip/host/model.hpp"
#include "bbip/model/hug_default/model_dims.hpp"

namespace bbip::host {

namespace b = board;
using hal::CanFrame;

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) {
  g_stop = 1;
}

std::int64_t seconds_ns(double s) {
  return static_cast<std::int64_t>(s * 1e9);
}

// SDO abort codes (CiA 301).
constexpr std::uint32_t kNoObject = 0x06020000, kValueRange = 0x06090030, kWrongState = 0x08000022;

}  // namespace

SimulatedDrive::SimulatedDrive(std::uint8_t node, std::int32_t initial_counts,
                               std::int32_t max_step_counts)
    : node_(node), target_(initial_counts), actual_(initial_counts), max_step_(max_step_counts) {}

void SimulatedDrive::boot(std::int64_t now, std::vector<CanFrame>* out) {
  nmt_ = b::NmtState::kPreOperational;
  state_ = b::DriveState::kSwitchOnDisabled;
  have_rpdo_ = false;
  out->push_back(b::heartbeat(node_, b::NmtState::kBootUp));
  next_heartbeat_ = now + static_cast<std::int64_t>(heartbeat_ms_) * 1000000;
}

void SimulatedDrive::inject_fault(std::uint16_t code, std::vector<CanFrame>* out) {
  state_ = b::DriveState::kFault;
  out->push_back(b::emcy(node_, code, 0x01));
}

void SimulatedDrive::apply_controlword(std::uint16_t cw, std::vector<CanFrame>* out) {
  using S = b::DriveState;
  const bool reset_edge = (cw & 0x80) != 0 && (last_controlword_ & 0x80) == 0;
  last_controlword_ = cw;
  if (state_ == S::kFault) {
    if (reset_edge) {
      state_ = S::kSwitchOnDisabled;
      out->push_back(b::emcy(node_, 0x0000, 0x00));  // error reset
    }
    return;
  }
  if ((cw & 0x82) == 0x00) {  // disable voltage
    state_ = S::kSwitchOnDisabled;
  } else if ((cw & 0x86) == 0x02) {  // quick stop
    state_ = state_ == S::kOperationEnabled ? S::kQuickStopActive : S::kSwitchOnDisabled;
  } else if ((cw & 0x87) == 0x06) {  // shutdown
    if (state_ == S::kSwitchOnDisabled || state_ == S::kSwitchedOn ||
        state_ == S::kOperationEnabled)
      state_ = S::kReadyToSwitchOn;
  } else if ((cw & 0x8F) == 0x07) {  // switch on (or disable operation)
    if (state_ == S::kReadyToSwitchOn || state_ == S::kOperationEnabled) state_ = S::kSwitchedOn;
  } else if ((cw & 0x8F) == 0x0F) {  // enable operation
    if (state_ == S::kSwitchedOn) state_ = S::kOperationEnabled;
  }
  if (state_ == S::kQuickStopActive && (cw & 0x86) != 0x02) state_ = S::kSwitchOnDisabled;
}

void SimulatedDrive::on_frame(const b::Decoded& d, std::int64_t now, std::vector<CanFrame>* out) {
  switch (d.kind) {
    case b::FrameKind::kNmt:
      if (d.sub != 0 && d.sub != node_) break;
      switch (static_cast<b::NmtCommand>(d.byte)) {
        case b::NmtCommand::kStart:
          nmt_ = b::NmtState::kOperational;
          break;
        case b::NmtCommand::kStop:
          nmt_ = b::NmtState::kStopped;
          break;
        case b::NmtCommand::kPreOperational:
          nmt_ = b::NmtState::kPreOperational;
          break;
        case b::NmtCommand::kResetNode:
          heartbeat_ms_ = 0;
          mode_ = 0;
          boot(now, out);
          break;
        case b::NmtCommand::kResetCommunication:
          // The communication objects reset; the application (the drive state) does not.
          nmt_ = b::NmtState::kPreOperational;
          have_rpdo_ = false;
          out->push_back(b::heartbeat(node_, b::NmtState::kBootUp));
          break;
      }
      break;
    case b::FrameKind::kSdoRequest: {
      if (d.node != node_ || nmt_ == b::NmtState::kStopped) break;
      const std::uint8_t cmd = d.byte;
      if ((cmd & 0xE0) != 0x20) {
        out->push_back(b::sdo_abort(node_, d.word, d.sub, 0x05040001));  // command not valid
        break;
      }
      if (d.word == b::object::kModesOfOperation && d.sub == 0) {
        const auto mode = static_cast<std::int8_t>(d.value & 0xFF);
        if (mode != b::object::kCyclicSynchronousPosition) {
          out->push_back(b::sdo_abort(node_, d.word, d.sub, kValueRange));
        } else if (state_ == b::DriveState::kOperationEnabled) {
          out->push_back(b::sdo_abort(node_, d.word, d.sub, kWrongState));
        } else {
          mode_ = mode;
          out->push_back(b::sdo_download_ok(node_, d.word, d.sub));
        }
      } else if (d.word == b::object::kHeartbeatProducer && d.sub == 0) {
        heartbeat_ms_ = static_cast<std::uint16_t>(d.value & 0xFFFF);
        next_heartbeat_ = now + static_cast<std::int64_t>(heartbeat_ms_) * 1000000;
        out->push_back(b::sdo_download_ok(node_, d.word, d.sub));
      } else {
        out->push_back(b::sdo_abort(node_, d.word, d.sub, kNoObject));
      }
      break;
    }
    case b::FrameKind::kRpdo:
      if (d.node != node_ || nmt_ != b::NmtState::kOperational) break;
      controlword_ = d.word;
      target_ = d.position;
      have_rpdo_ = true;
      break;
    case b::FrameKind::kSync: {
      if (nmt_ != b::NmtState::kOperational) break;
      ++syncs_;
      // Synchronous: the RPDO received before this SYNC takes effect now.
      if (have_rpdo_) {
        apply_controlword(controlword_, out);
        if (state_ == b::DriveState::kOperationEnabled && mode_ == 8) {
          const std::int64_t step = static_cast<std::int64_t>(target_) - actual_;
          const auto astep = static_cast<std::int32_t>(step < 0 ? -step : step);
          largest_step_ = astep > largest_step_ ? astep : largest_step_;
          if (max_step_ > 0 && astep > max_step_) {
            inject_fault(0x8611, out);  // following error
          } else {
            actual_ = target_;
            ++applied_;
          }
        }
      }
      out->push_back(b::tpdo(node_, b::statusword_of(state_), actual_));
      break;
    }
    default:
      break;
  }
}

void SimulatedDrive::poll(std::int64_t now, std::vector<CanFrame>* out) {
  if (heartbeat_ms_ == 0 || now < next_heartbeat_) return;
  out->push_back(b::heartbeat(node_, nmt_));
  next_heartbeat_ += static_cast<std::int64_t>(heartbeat_ms_) * 1000000;
  if (next_heartbeat_ < now) next_heartbeat_ = now;  // after a stall: no burst
}

std::int64_t SimulatedDrive::next_heartbeat_ns() const {
  return heartbeat_ms_ == 0 ? INT64_MAX : next_heartbeat_;
}

DriveEvent parse_drive_event(const std::string& what, const std::string& spec) {
  DriveEvent e;
  e.what = what == "fault"
               ? DriveEvent::What::kFault
               : (what == "silence" ? DriveEvent::What::kSilence : DriveEvent::What::kReboot);
  const auto at = spec.find('@');
  if (at == std::string::npos)
    throw std::runtime_error("--" + what + " " + spec + ": want NODE@SECONDS");
  try {
    e.node = std::stoi(spec.substr(0, at));
    const auto colon = spec.find(':', at);
    e.at_s = std::stod(
        spec.substr(at + 1, colon == std::string::npos ? std::string::npos : colon - at - 1));
    if (colon != std::string::npos) e.for_s = std::stod(spec.substr(colon + 1));
  } catch (const std::exception&) {
    throw std::runtime_error("--" + what + " " + spec + ": want NODE@SECONDS[:SECONDS]");
  }
  return e;
}

int run_drive_sim(const DriveSimArgs& a) {
  int first = 0, last = 0;
  try {
    const auto dash = a.nodes.find('-');
    std::size_t end1 = 0, end2 = 0;
    first = std::stoi(a.nodes.substr(0, dash), &end1);
    last = std::stoi(a.nodes.substr(dash + 1), &end2);
    if (dash == std::string::npos || end1 != dash || end2 != a.nodes.size() - dash - 1) first = 0;
  } catch (const std::exception&) {
    first = 0;
  }
  if (first < 1 || last > 127 || last < first)
    throw std::runtime_error("--nodes " + a.nodes + ": want FIRST-LAST within 1-127");
  std::vector<DriveEvent> events;
  for (const auto& s : a.faults)
    events.push_back(parse_drive_event("fault", s));
  for (const auto& s : a.silences)
    events.push_back(parse_drive_event("silence", s));
  for (const auto& s : a.reboots)
    events.push_back(parse_drive_event("reboot", s));
  for (const auto& e : events)
    if (e.node < first || e.node > last)
      throw std::runtime_error("an event names a node not simulated");
  const double counts_per_rad = a.counts_per_rev / (2.0 * M_PI);
  const auto max_step = static_cast<std::int32_t>(a.max_speed * counts_per_rad / a.tick_hz);
  // The drives hear only what is for drives: NMT, SYNC, RPDOs and SDO requests.
  const hal::CanFilter filters[] = {{board::id::kNmt, 0x7FF},
                                    {board::id::kSync, 0x7FF},
                                    {board::id::kRpdo1, 0x780},
                                    {board::id::kSdoRx, 0x780}};
  hal::SocketCanPort port;
  if (!port.open(a.can.c_str(), filters, 4))
    throw std::runtime_error("drive-sim: " + std::string(port.error()));
  hal::LinuxClock clock;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::vector<SimulatedDrive> drives;
  for (int n = first; n <= last; ++n)
    drives.emplace_back(static_cast<std::uint8_t>(n), a.initial_counts, max_step);
  std::vector<CanFrame> out;
  const std::int64_t t0 = clock.now_ns();
  for (auto& d : drives)
    d.boot(t0, &out);
  std::vector<bool> done(events.size(), false), silent(drives.size(), false);
  std::vector<std::int64_t> silent_until(drives.size(), -1);
  std::uint32_t sent = 0, refused = 0;
  std::printf("drive-sim: %zu CiA 402 drives, nodes %d-%d on %s\n", drives.size(), first, last,
              a.can.c_str());
  std::fflush(stdout);
  // A drive's answers join the batch (unless it is silent); the batch goes out in one call.
  std::vector<CanFrame> batch;
  auto keep = [&](std::size_t from_drive) {
    for (const auto& f : out)
      if (from_drive >= drives.size() || !silent[from_drive]) batch.push_back(f);
    out.clear();
  };
  auto send_all = [&] {
    if (batch.empty()) return;
    int n = 0;
    (void)port.send_batch(batch.data(), static_cast<int>(batch.size()), &n);
    sent += static_cast<std::uint32_t>(n);
    refused += static_cast<std::uint32_t>(batch.size()) - static_cast<std::uint32_t>(n);
    batch.clear();
  };
  keep(drives.size());
  send_all();
  while (g_stop == 0) {
    const std::int64_t now = clock.now_ns();
    if (a.duration_s > 0 && now - t0 > seconds_ns(a.duration_s)) break;
    for (std::size_t i = 0; i < events.size(); ++i) {
      if (done[i] || now - t0 < seconds_ns(events[i].at_s)) continue;
      done[i] = true;
      const auto k = static_cast<std::size_t>(events[i].node - first);
      switch (events[i].what) {
        case DriveEvent::What::kFault:
          std::printf("drive-sim: node %d faults (EMCY 0x2310)\n", events[i].node);
          drives[k].inject_fault(0x2310, &out);
          break;
        case DriveEvent::What::kSilence:
          std::printf("drive-sim: node %d goes silent\n", events[i].node);
          silent[k] = true;
          silent_until[k] = events[i].for_s < 0 ? -1 : now + seconds_ns(events[i].for_s);
          break;
        case DriveEvent::What::kReboot:
          std::printf("drive-sim: node %d reboots\n", events[i].node);
          drives[k].boot(now, &out);
          break;
      }
      std::fflush(stdout);
      keep(k);
    }
    for (std::size_t k = 0; k < drives.size(); ++k) {
      if (silent[k] && silent_until[k] >= 0 && now >= silent_until[k]) {
        silent[k] = false;
        std::printf("drive-sim: node %d speaks again\n", first + static_cast<int>(k));
        std::fflush(stdout);
      }
      drives[k].poll(now, &out);
      keep(k);
    }
    send_all();
    // Sleep until a frame comes or the next heartbeat or event is due (at most 50 ms): a system
    // call is dear in an emulated kernel, so the loop does not spin.
    std::int64_t due = now + 50000000;
    for (const auto& d : drives)
      due = std::min(due, d.next_heartbeat_ns());
    for (std::size_t i = 0; i < events.size(); ++i)
      if (!done[i]) due = std::min(due, t0 + seconds_ns(events[i].at_s));
    for (std::size_t k = 0; k < drives.size(); ++k)
      if (silent[k] && silent_until[k] >= 0) due = std::min(due, silent_until[k]);
    const auto wait_ms =
        static_cast<int>(std::max<std::int64_t>(0, (due - now + 999999) / 1000000));
    pollfd p{port.fd(), POLLIN, 0};
    (void)::poll(&p, 1, wait_ms);
    CanFrame f;
    const std::int64_t heard = clock.now_ns();
    for (int n = 0; n < 1024 && port.receive(&f); ++n) {
      const b::Decoded d = b::decode(f, 127);
      for (std::size_t k = 0; k < drives.size(); ++k) {
        if (silent[k]) continue;  // a dead node neither hears nor answers
        drives[k].on_frame(d, heard, &out);
        keep(k);
      }
      // Answer each SYNC before reading on (the drives report right after it).
      if (f.id == board::id::kSync && (f.flags & CanFrame::kError) == 0) send_all();
    }
    send_all();
  }
  std::int32_t largest = 0;
  std::uint32_t syncs = 0;
  for (const auto& d : drives) {
    largest = d.largest_step() > largest ? d.largest_step() : largest;
    syncs = d.syncs() > syncs ? d.syncs() : syncs;
  }
  std::printf("drive-sim: %u SYNCs, %u frames sent, %u refused; largest target step %d counts\n",
              syncs, sent, refused, largest);
  for (const auto& d : drives) {
    if (d.state() != b::DriveState::kSwitchOnDisabled &&
        d.state() != b::DriveState::kReadyToSwitchOn)
      std::printf("drive-sim: node %d ends in %s\n", d.node(), b::drive_state_name(d.state()));
  }
  return 0;
}

int run_mocap_play(const MocapPlayArgs& a) {
  const std::vector<std::uint8_t> bytes =
      a.model.empty()
          ? std::vector<std::uint8_t>(model::hug_default::kBlob,
                                      model::hug_default::kBlob + model::hug_default::kBlobSize)
          : read_file_bytes(a.model);
  const blob::ModelView v = verify_or_throw(bytes, a.model.empty() ? "default model" : a.model);
  std::vector<std::string> names;
  for (std::uint32_t i = 0; i < v.dims.observed; ++i)
    names.emplace_back(v.dof_names.at(i));
  const CsvTable table = read_csv(a.demo);
  const Demo d = select_columns(table, {names, {}}, "");
  // It only sends: a filter that passes nothing keeps the bus's frames out of its queue.
  hal::SocketCanPort port;
  if (!port.open(a.can.c_str(), nullptr, 0, /*receive=*/false))
    throw std::runtime_error("mocap-play: " + std::string(port.error()));
  hal::LinuxClock clock;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const int no = static_cast<int>(names.size());
  const int parts = b::mocap_parts(no);
  std::vector<float> y(names.size());
  const std::int64_t start = clock.now_ns() + seconds_ns(a.start_delay_s);
  const double t0 = d.t(0);
  std::uint32_t samples = 0, refused = 0, lost_values = 0, paused = 0;
  for (Eigen::Index k = 0; k < d.t.size() && g_stop == 0; ++k) {
    const double t = d.t(k) - t0;
    if (a.pause_at_s >= 0 && t >= a.pause_at_s && t < a.pause_at_s + a.pause_for_s) {
      ++paused;
      continue;
    }
    while (!clock.wait_until(start + seconds_ns(t)) && g_stop == 0) {
    }
    for (int i = 0; i < no; ++i) {
      y[static_cast<std::size_t>(i)] = static_cast<float>(d.observed(k, i));
      lost_values += b::mocap_raw(y[static_cast<std::size_t>(i)]) == b::kMocapLost ? 1u : 0u;
    }
    const auto seq = static_cast<std::uint16_t>(a.first_sequence + static_cast<std::uint32_t>(k));
    std::vector<CanFrame> sample;
    for (int p = 0; p < parts; ++p)
      sample.push_back(b::mocap_part(seq, p, y.data(), no));
    int sent = 0;
    (void)port.send_batch(sample.data(), parts, &sent);  // one system call per sample
    refused += static_cast<std::uint32_t>(parts - sent);
    ++samples;
  }
  std::printf(
      "mocap-play: %u samples of %d DoFs (%d frames each) from %s at %.1f Hz; %u frames "
      "refused, %u values out of range sent as lost, %u samples left out (pause)\n",
      samples, no, parts, a.demo.c_str(),
      d.t.size() > 1 ? static_cast<double>(d.t.size() - 1) / (d.t(d.t.size() - 1) - t0) : 0.0,
      refused, lost_values, paused);
  return refused == 0 ? 0 : 1;
}

}  // namespace bbip::host
