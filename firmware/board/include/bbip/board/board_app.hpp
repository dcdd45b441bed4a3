// The board application: the controller tick at the model's rate on a CAN bus of CiA 402 joint
// drives (docs/board.md). Each tick:
//   1. SYNC goes out (the drives latch the last targets and report their state);
//   2. the frames received since the last tick are handled (drive status, heartbeats, EMCY, SDO
//      answers, mocap, e-stop, the controller's error frames), a bounded number per tick;
//   3. the state machine moves, the controller ticks when hugging;
//   4. one RPDO per drive (controlword, target position) and the status and tick frames go out.
// States: init -> waiting for drives -> ready -> hugging <-> hold, and halted (e-stop), fault
// (heartbeat lost, EMCY, a drive in fault, bus-off, start-up failed), stopping -> stopped.
// Runs against the HAL only (CAN port, clock, watchdog, log): the same code on the board, in
// the unit tests (in-process bus, simulated clock) and from a recorded bus (replay port).
// No heap, no exceptions, every loop bounded.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>

#include "bbip/board/mocap_receiver.hpp"
#include "bbip/board/protocol.hpp"
#include "bbip/fw/controller.hpp"
#include "bbip/hal/can.hpp"
#include "bbip/hal/clock.hpp"
#include "bbip/hal/log.hpp"
#include "bbip/hal/watchdog.hpp"

namespace bbip::board {

enum class AppState : std::uint8_t {
  kInit = 0,
  kWaitingForDrives = 1,
  kReady = 2,     // drives enabled and holding; waiting for a person (the first mocap sample)
  kHugging = 3,   // the controller's gated command goes to the drives
  kHold = 4,      // the person's motion was lost: braking to rest, the filter runs on
  kHalted = 5,    // e-stop: the drives quick-stopped
  kFault = 6,     // a drive or the bus failed: the drives quick-stopped
  kStopping = 7,  // asked to stop: braking to rest, then the drives shut down
  kStopped = 8,
};
const char* app_state_name(AppState s);

enum class Fault : std::uint8_t {
  kNone = 0,
  kHeartbeatLost = 1,
  kEmergency = 2,   // an EMCY with an error code
  kDriveFault = 3,  // a drive left operation enabled, or NMT operational (a reboot), on its own
  kBusOff = 4,
  kStartupTimeout = 5,
  kSdoAbort = 6,
  kBackPressure = 7,  // targets could not be sent for too long
};
const char* fault_name(Fault f);

struct BoardConfig {
  std::uint8_t first_node = 1;                           // joint j is drive node first_node + j
  double counts_per_rad = 524288.0 / 6.283185307179586;  // a 19-bit encoder on the joint
  std::uint16_t heartbeat_producer_ms = 50;       // written to each drive's 0x1017 at start-up
  std::int64_t heartbeat_timeout_ns = 200000000;  // no heartbeat this long: fault
  std::int64_t mocap_timeout_ns = 250000000;      // no sample this long: hold
  std::int64_t new_interaction_ns = 2000000000;   // a hold this long ends the interaction
  std::int64_t sdo_timeout_ns = 100000000;
  int sdo_attempts = 3;
  std::int64_t boot_timeout_ns = 5000000000;  // per start-up step
  std::int64_t recovery_ns = 1000000000;      // a fault's cause gone this long: restart
  std::int64_t stop_timeout_ns = 1000000000;  // stopping: at most this long to rest
  int back_pressure_ticks = 30;               // targets refused this many ticks: fault
  int max_frames_per_tick = 1024;             // received frames handled per tick
};

// Counters since start, for the status frames and the log.
struct BoardCounters {
  std::uint32_t ticks = 0, overruns = 0, missed_deadlines = 0;
  std::uint32_t samples_used = 0, hugs = 0, holds = 0, estops = 0, faults = 0, restarts = 0;
  std::uint32_t back_pressure_ticks = 0, frames_not_sent = 0, malformed_frames = 0;
  std::uint32_t emcy = 0, rx_backlog_ticks = 0;
  std::uint32_t targets_held = 0;  // RPDOs or SYNCs refused while moving: drive and gate held
  std::int64_t tick_ns_max = 0, tick_ns_sum = 0;  // each tick's duration, deadline wait excluded
};

template <typename Shape>
class BoardApp {
 public:
  static constexpr int kMaxDrives = Shape::kMaxControlled;
  static constexpr int kMaxObserved = Shape::kMaxObserved;
  using Ctrl = fw::Controller<Shape, float>;

  // `controller` is initialised with a model that has a safety model (the board refuses an
  // ungated one: start() says so).
  BoardApp(Ctrl* controller, hal::CanPort* port, hal::Clock* clock, hal::Watchdog* watchdog,
           hal::LogSink* log, const BoardConfig& config)
      : ctrl_(controller),
        port_(port),
        clock_(clock),
        watchdog_(watchdog),
        log_(log),
        cfg_(config) {
    for (int& i : rpdo_index_)
      i = -1;
  }

  // A second bus for the mocap bridge (its mocap frames only); by default they share `port`.
  void set_mocap_port(hal::CanPort* p) { mocap_port_ = p; }

  // Checks the model and starts the schedule; false (and a log line) when it cannot run.
  bool start() {
    const blob::ModelView& v = ctrl_->filter().model();
    drives_ = static_cast<int>(v.dims.controlled);
    observed_ = static_cast<int>(v.dims.observed);
    if (!v.has_safety()) {
      logf("refusing the model: it has no safety model (train it with the robot's URDF)");
      return false;
    }
    if (drives_ < 1 || drives_ > kMaxDrives || observed_ > MocapReceiver::kMaxObserved ||
        cfg_.first_node < 1 || cfg_.first_node + drives_ - 1 > 127) {
      logf("refusing the model: %d drives from node %d do not fit the bus", drives_,
           cfg_.first_node);
      return false;
    }
    // A warm-up tick, then back to the prior: every page the tick writes is mapped before the
    // schedule starts (on Linux, with mlockall, it stays so), and a hug starts from a reset.
    (void)ctrl_->tick(nullptr, &out_);
    ctrl_->reset();
    out_ = typename Ctrl::Output{};
    period_ns_ = std::llround(1.0e9 / static_cast<double>(v.tick_rate_hz));
    mocap_.configure(observed_);
    next_ns_ = clock_->now_ns();
    start_ns_ = next_ns_;
    enter(AppState::kWaitingForDrives);
    return true;
  }

  // Asks for a clean stop (brake to rest, shut the drives down); safe from a signal handler's
  // flag, called from the loop.
  void request_stop() { stop_requested_ = true; }
  bool stopped() const { return state_ == AppState::kStopped; }

  // Waits for the next deadline and runs one tick. The schedule is fixed: deadlines are
  // start + k periods. A tick that ends after the next deadline, or starts a whole period late
  // (the process was not scheduled), is an overrun: counted, reported in the next status frame,
  // the deadlines it missed skipped (counted), and the next ones stay on the grid.
  void run_once() {
    (void)clock_->wait_until(next_ns_);
    const std::int64_t start = clock_->now_ns();
    if (start - next_ns_ >= period_ns_) overran(start);
    slot_ = (next_ns_ - start_ns_) / period_ns_;
    tick(start, overrun_pending_);
    overrun_pending_ = false;
    next_ns_ += period_ns_;
    const std::int64_t end = clock_->now_ns();
    counters_.tick_ns_sum += end - start;
    if (end - start > counters_.tick_ns_max) counters_.tick_ns_max = end - start;
    if (end > next_ns_) overran(end);
  }

  AppState state() const { return state_; }
  Fault fault() const { return fault_; }
  const BoardCounters& counters() const { return counters_; }
  std::int64_t period_ns() const { return period_ns_; }
  std::int64_t next_deadline_ns() const { return next_ns_; }
  const MocapReceiver& mocap() const { return mocap_; }
  // The last target sent to joint j (counts), and whether that drive is operation enabled.
  std::int32_t target_counts(int j) const { return target_[j]; }
  bool drive_enabled(int j) const {
    return drive_state(link_[j].statusword) == DriveState::kOperationEnabled;
  }
  const typename Ctrl::Output& last_output() const { return out_; }

 private:
  enum class Startup : std::uint8_t { kReset, kAwaitBoot, kConfigure, kStartNodes, kEnable };

  struct DriveLink {
    bool heard = false;  // a boot-up or heartbeat since the last reset
    NmtState nmt = NmtState::kBootUp;
    std::int64_t heartbeat_ns = 0;
    bool have_status = false;
    std::uint16_t statusword = 0;
    std::int32_t actual = 0;
    std::uint16_t emcy_code = 0;
    int sdo_step = 0;  // 0: 0x6060, 1: 0x1017, 2: done
    int sdo_tries = 0;
    std::int64_t sdo_sent_ns = -1;
    bool fault_reset_edge = false;
  };

  std::uint8_t node(int j) const { return static_cast<std::uint8_t>(cfg_.first_node + j); }
  int joint_of(std::uint8_t n) const {
    const int j = static_cast<int>(n) - static_cast<int>(cfg_.first_node);
    return j >= 0 && j < drives_ ? j : -1;
  }

  template <typename... A>
  void logf(const char* fmt, A... a) {
    if (log_ == nullptr) return;
    char line[160];
    if constexpr (sizeof...(A) == 0) {
      std::snprintf(line, sizeof line, "%s", fmt);
    } else {
      std::snprintf(line, sizeof line, fmt, a...);
    }
    log_->line(line);
  }

  bool at_rest() const {
    for (int j = 0; j < drives_; ++j)
      if (out_.gate.velocity[static_cast<std::size_t>(j)] != 0.0f) return false;
    return true;
  }

  // The drives shut down (operation disabled, brakes on) and back to pre-operational.
  void finish_stop() {
    all_controlwords(controlword::kShutdown);
    if (drives_ready_once()) {
      send_targets();
      send(sync());  // the drives latch the shutdown on a SYNC
    }
    send(nmt(NmtCommand::kPreOperational, 0));
    logf("stopped: drives shut down");
    enter(AppState::kStopped);
  }

  void enter(AppState s) {
    if (s != state_) logf("state %s -> %s", app_state_name(state_), app_state_name(s));
    state_ = s;
    since_ns_ = now_;
    if (s == AppState::kReady) mocap_.rearm();  // the next person's samples: any sequence
    if (s == AppState::kWaitingForDrives) {
      startup_ = Startup::kReset;
      step_since_ns_ = now_;
    }
  }

  void fail(Fault f, int joint) {
    if (state_ == AppState::kFault) return;
    fault_ = f;
    ++counters_.faults;
    if (joint >= 0)
      logf("fault: %s (drive node %d)", fault_name(f), node(joint));
    else
      logf("fault: %s", fault_name(f));
    enter(AppState::kFault);
    clear_since_ns_ = -1;
  }

  // 2. The received frames.
  void receive() {
    hal::CanFrame f;
    int n = 0;
    for (; n < cfg_.max_frames_per_tick && port_->receive(&f); ++n)
      handle(f);
    rx_backlog_ = n == cfg_.max_frames_per_tick;
    if (rx_backlog_) ++counters_.rx_backlog_ticks;
    for (n = 0; mocap_port_ != nullptr && n < cfg_.max_frames_per_tick && mocap_port_->receive(&f);
         ++n) {
      const Decoded d = decode(f, 0);
      if (d.kind == FrameKind::kMocap) mocap_.on_frame(f);
    }
  }

  void handle(const hal::CanFrame& f) {
    const Decoded d = decode(f, static_cast<std::uint8_t>(cfg_.first_node + drives_ - 1));
    const int j = joint_of(d.node);
    switch (d.kind) {
      case FrameKind::kMalformed:
        ++counters_.malformed_frames;
        break;
      case FrameKind::kEstop:
        if (d.byte != 0 && !estop_) {
          ++counters_.estops;
          logf("e-stop engaged");
        }
        if (d.byte == 0 && estop_) logf("e-stop released");
        estop_ = d.byte != 0;
        break;
      case FrameKind::kMocap:
        mocap_.on_frame(f);
        break;
      case FrameKind::kHeartbeat:
        if (j < 0) break;
        link_[j].heard = true;
        link_[j].nmt = static_cast<NmtState>(d.byte);
        link_[j].heartbeat_ns = now_;
        break;
      case FrameKind::kTpdo:
        if (j < 0) break;
        link_[j].have_status = true;
        link_[j].statusword = d.word;
        link_[j].actual = d.position;
        break;
      case FrameKind::kEmcy:
        if (j < 0) break;
        link_[j].emcy_code = d.word;
        if (d.word != 0) {
          ++counters_.emcy;
          logf("EMCY from node %d: code 0x%04X register 0x%02X", d.node, d.word, d.byte);
        }
        break;
      case FrameKind::kSdoResponse:
        if (j < 0 || link_[j].sdo_sent_ns < 0) break;
        if (d.byte == 0x60) {
          link_[j].sdo_sent_ns = -1;
          link_[j].sdo_tries = 0;
          ++link_[j].sdo_step;
        } else if (d.byte == 0x80) {
          logf("SDO abort from node %d: 0x%04X:%d code 0x%08X", d.node, d.word, d.sub,
               static_cast<unsigned>(d.value));
          fail(Fault::kSdoAbort, j);
        }
        break;
      default:
        break;  // our own frames, other nodes' traffic: not ours to act on
    }
  }

  bool bus_off() const { return port_->bus_state() == hal::BusState::kBusOff; }

  // The run-time checks of every drive: a missing heartbeat, an EMCY, a drive out of operation
  // (its statusword, or its NMT state after a reboot).
  // A heartbeat counts as heard when the firmware reads it; after a tick of its own that overran,
  // or while frames are still queued, the heartbeats may be waiting unread: no verdict then.
  void watch_drives(bool judge_heartbeats) {
    if (bus_off()) {
      fail(Fault::kBusOff, -1);
      return;
    }
    for (int j = 0; j < drives_; ++j) {
      const DriveLink& l = link_[j];
      if (judge_heartbeats && now_ - l.heartbeat_ns > cfg_.heartbeat_timeout_ns)
        return fail(Fault::kHeartbeatLost, j);
      if (l.emcy_code != 0) return fail(Fault::kEmergency, j);
      if (drive_state(l.statusword) != DriveState::kOperationEnabled)
        return fail(Fault::kDriveFault, j);
      // A drive that rebooted says so in its boot-up message and heartbeats (pre-operational):
      // it takes no PDOs, and its last statusword is stale.
      if (l.nmt != NmtState::kOperational) return fail(Fault::kDriveFault, j);
    }
  }

  // The start-up sequence, one step per tick: NMT reset communication, every drive's boot-up,
  // its SDO configuration (CSP mode, heartbeat period), NMT start, then the CiA 402 state
  // machine to operation enabled with each target at the drive's actual position.
  void startup() {
    const bool step_timed_out = now_ - step_since_ns_ > cfg_.boot_timeout_ns;
    switch (startup_) {
      case Startup::kReset:
        for (int j = 0; j < drives_; ++j)
          link_[j] = DriveLink{};
        send(nmt(NmtCommand::kResetCommunication, 0));
        next_step(Startup::kAwaitBoot);
        break;
      case Startup::kAwaitBoot: {
        int heard = 0;
        for (int j = 0; j < drives_; ++j)
          heard += link_[j].heard ? 1 : 0;
        if (heard == drives_) {
          next_step(Startup::kConfigure);
        } else if (step_timed_out) {
          for (int j = 0; j < drives_; ++j)
            if (!link_[j].heard) return fail(Fault::kStartupTimeout, j);
        }
        break;
      }
      case Startup::kConfigure: {
        int done = 0;
        for (int j = 0; j < drives_; ++j) {
          DriveLink& l = link_[j];
          if (l.sdo_step >= 2) {
            ++done;
            continue;
          }
          if (l.sdo_sent_ns >= 0 && now_ - l.sdo_sent_ns < cfg_.sdo_timeout_ns) continue;
          if (l.sdo_tries >= cfg_.sdo_attempts) return fail(Fault::kStartupTimeout, j);
          ++l.sdo_tries;
          l.sdo_sent_ns = now_;
          if (l.sdo_step == 0) {
            send(sdo_download(node(j), object::kModesOfOperation, 0,
                              static_cast<std::uint8_t>(object::kCyclicSynchronousPosition), 1));
          } else {
            send(sdo_download(node(j), object::kHeartbeatProducer, 0, cfg_.heartbeat_producer_ms,
                              2));
          }
        }
        if (done == drives_) {
          send(nmt(NmtCommand::kStart, 0));
          next_step(Startup::kStartNodes);
        }
        break;
      }
      case Startup::kStartNodes: {
        int up = 0;
        for (int j = 0; j < drives_; ++j)
          up += link_[j].nmt == NmtState::kOperational && link_[j].have_status ? 1 : 0;
        if (up == drives_) {
          next_step(Startup::kEnable);
        } else if (step_timed_out) {
          for (int j = 0; j < drives_; ++j)
            if (link_[j].nmt != NmtState::kOperational) return fail(Fault::kStartupTimeout, j);
        }
        break;
      }
      case Startup::kEnable: {
        int enabled = 0;
        for (int j = 0; j < drives_; ++j) {
          DriveLink& l = link_[j];
          std::uint16_t cw = controlword::kShutdown;
          switch (drive_state(l.statusword)) {
            case DriveState::kFault:
            case DriveState::kFaultReactionActive:
              // A rising edge of bit 7: 0 on one tick, the reset on the next.
              cw = l.fault_reset_edge ? controlword::kFaultReset : controlword::kDisableVoltage;
              l.fault_reset_edge = !l.fault_reset_edge;
              break;
            case DriveState::kReadyToSwitchOn:
              cw = controlword::kSwitchOn;
              break;
            case DriveState::kSwitchedOn:
            case DriveState::kOperationEnabled:
              cw = controlword::kEnableOperation;
              break;
            default:
              cw = controlword::kShutdown;
              break;
          }
          enabled += drive_state(l.statusword) == DriveState::kOperationEnabled ? 1 : 0;
          controlword_[j] = cw;
          target_[j] = l.actual;  // no motion until every drive is enabled
          delivered_[j] = latched_[j] = l.actual;
        }
        if (enabled == drives_) {
          for (int j = 0; j < drives_; ++j)
            link_[j].emcy_code = 0;  // cleared by the fault reset
          fault_ = Fault::kNone;
          enter(AppState::kReady);  // this tick's targets go out as ready's
          break;
        }
        send_targets();
        if (step_timed_out) {
          for (int j = 0; j < drives_; ++j)
            if (!drive_enabled(j)) return fail(Fault::kStartupTimeout, j);
        }
        break;
      }
    }
  }

  void next_step(Startup s) {
    startup_ = s;
    step_since_ns_ = now_;
  }

  // The gate's command into drive targets (every joint, or none when one is not representable).
  void command_targets(const float* q) {
    std::int32_t c[kMaxDrives];
    for (int j = 0; j < drives_; ++j)
      if (!to_counts(q[j], cfg_.counts_per_rad, &c[j])) return fail(Fault::kDriveFault, j);
    for (int j = 0; j < drives_; ++j) {
      target_[j] = c[j];
      controlword_[j] = controlword::kEnableOperation;
    }
  }

  // Every drive's actual position (rad): where the gate starts.
  void actual_positions(float* q) const {
    for (int j = 0; j < drives_; ++j)
      q[j] = to_radians(link_[j].actual, cfg_.counts_per_rad);
  }

  void all_controlwords(std::uint16_t cw) {
    for (int j = 0; j < drives_; ++j)
      controlword_[j] = cw;
  }

  // 3. The state machine and the controller.
  void run_state() {
    switch (state_) {
      case AppState::kInit:
        break;
      case AppState::kWaitingForDrives:
        startup();
        break;
      case AppState::kReady: {
        all_controlwords(controlword::kEnableOperation);  // targets stay where they are
        std::uint16_t seq = 0;
        // A hug starts from a reset: no earlier sample to judge this one's speed by.
        if (mocap_.take(obs_, observed_, &seq) &&
            fw::check_observation(obs_, observed_, ctrl_->config().input) ==
                fw::TickStatus::kUpdated) {
          float q[kMaxDrives];
          actual_positions(q);
          ctrl_->reset(q);
          ++counters_.hugs;
          flags_ |= tick_flag::kResetThisTick;
          logf("hug %u starts (mocap sequence %u)", counters_.hugs, seq);
          enter(AppState::kHugging);
          follow(obs_, seq);
        }
        break;
      }
      case AppState::kHugging: {
        std::uint16_t seq = 0;
        const bool got = mocap_.take(obs_, observed_, &seq);
        if (got && usable(obs_)) {
          follow(obs_, seq);
        } else if (now_ - last_sample_ns_ > cfg_.mocap_timeout_ns) {
          ++counters_.holds;
          logf("mocap lost for %lld ms: hold",
               static_cast<long long>((now_ - last_sample_ns_) / 1000000));
          ctrl_->begin_hold(rest_);
          enter(AppState::kHold);
          hold();
        } else {
          follow(got ? obs_ : nullptr, got ? seq : kNoSequence);  // predict-only
        }
        break;
      }
      case AppState::kHold: {
        std::uint16_t seq = 0;
        if (mocap_.take(obs_, observed_, &seq) && usable(obs_)) {
          logf("mocap back after %lld ms: hugging",
               static_cast<long long>((now_ - last_sample_ns_) / 1000000));
          enter(AppState::kHugging);
          follow(obs_, seq);
        } else {
          hold();
          if (now_ - since_ns_ > cfg_.new_interaction_ns && at_rest()) {
            logf("interaction over");
            enter(AppState::kReady);
          }
        }
        break;
      }
      case AppState::kHalted:
        all_controlwords(controlword::kQuickStop);
        if (!estop_) {
          ++counters_.restarts;
          enter(AppState::kWaitingForDrives);
        }
        break;
      case AppState::kFault: {
        all_controlwords(controlword::kQuickStop);
        // The cause gone (bus back, every heartbeat fresh) for recovery_ns: start again.
        bool clear = !bus_off();
        for (int j = 0; j < drives_ && clear; ++j)
          clear = now_ - link_[j].heartbeat_ns <= cfg_.heartbeat_timeout_ns;
        if (!clear) {
          clear_since_ns_ = -1;
        } else if (clear_since_ns_ < 0) {
          clear_since_ns_ = now_;
        } else if (now_ - clear_since_ns_ >= cfg_.recovery_ns) {
          ++counters_.restarts;
          logf("fault cleared for %lld ms: restarting the drives",
               static_cast<long long>(cfg_.recovery_ns / 1000000));
          enter(AppState::kWaitingForDrives);
        }
        break;
      }
      case AppState::kStopping: {
        bool resting = true;
        if (ctrl_->gate().has_state()) {
          hold();
          resting = at_rest();
        }
        if (resting || now_ - since_ns_ > cfg_.stop_timeout_ns) finish_stop();
        break;
      }
      case AppState::kStopped:
        break;
    }
  }

  // Whether the controller's input check takes this sample now. Only such a sample counts as the
  // person seen: a stream of lost or implausible markers runs into the mocap timeout.
  bool usable(const float* y) const { return ctrl_->usable(y); }

  // One controller tick on a new sample (or none).
  void follow(const float* observation, std::uint16_t seq) {
    if (observation != nullptr) {
      seq_used_ = seq;
      ++counters_.samples_used;
      flags_ |= tick_flag::kObservationUsed;
    }
    const fw::TickStatus st = ctrl_->tick(observation, &out_);
    if (observation != nullptr && st == fw::TickStatus::kUpdated) last_sample_ns_ = now_;
    command_targets(out_.gate.command.data());
  }

  void hold() {
    (void)ctrl_->tick_hold(rest_, &out_);
    flags_ |= tick_flag::kHolding;
    command_targets(out_.gate.command.data());
  }

  // Frames go out in order, in batches (one system call on SocketCAN): send() queues, flush()
  // sends what is queued. A frame the transmit queue refuses is dropped with those after it, not
  // kept for later (the next tick's targets supersede them).
  void send(const hal::CanFrame& f) {
    if (pending_count_ < kMaxPending) pending_[pending_count_++] = f;
  }
  bool flush() {
    int sent = 0;
    const hal::SendStatus s = port_->send_batch(pending_, pending_count_, &sent);
    counters_.frames_not_sent += static_cast<std::uint32_t>(pending_count_ - sent);
    account_delivery(sent);
    pending_count_ = 0;
    if (s == hal::SendStatus::kBackPressure) flags_ |= tick_flag::kBackPressure;
    return s == hal::SendStatus::kSent;
  }

  // 4. One RPDO per drive; a frame the queue refuses is dropped, not queued (the next tick's
  // target supersedes it).
  void send_targets() {
    for (int j = 0; j < drives_; ++j) {
      rpdo_index_[j] = pending_count_;
      send(rpdo(node(j), controlword_[j], target_[j]));
    }
  }

  // After the tick's last flush: a drive whose RPDO the queue refused holds its last target, so
  // the gate plans on from there (no step beyond the limits when the next one goes through).
  void account_delivery(int sent) {
    for (int j = 0; j < drives_; ++j) {
      if (rpdo_index_[j] < 0) continue;
      if (rpdo_index_[j] < sent) {
        delivered_[j] = target_[j];
      } else if (state_ == AppState::kHugging || state_ == AppState::kHold ||
                 state_ == AppState::kStopping) {
        ctrl_->drive_held(j, to_radians(delivered_[j], cfg_.counts_per_rad));
        target_[j] = delivered_[j];
        ++counters_.targets_held;
      }
      rpdo_index_[j] = -1;
    }
  }

  void send_status(bool overrun) {
    StatusFrame s;
    s.app_state = static_cast<std::uint8_t>(state_);
    s.gate_state = static_cast<std::uint8_t>(out_.gate.state);
    const float ph = out_.prediction.phase;
    s.phase = static_cast<std::uint16_t>(ph > 0.0f ? (ph < 1.0f ? ph * 65535.0f + 0.5f : 65535.0f)
                                                   : 0.0f);
    for (int c = 0; c < 3 && c < Shape::kMaxClasses; ++c) {
      const float p = out_.prediction.class_probability[static_cast<std::size_t>(c)];
      s.class_probability[c] =
          static_cast<std::uint8_t>(p > 0.0f ? (p < 1.0f ? p * 255.0f + 0.5f : 255.0f) : 0.0f);
    }
    s.overruns = static_cast<std::uint8_t>(counters_.overruns < 255 ? counters_.overruns : 255);
    if (overrun) flags_ |= tick_flag::kOverrun;
    if (estop_) flags_ |= tick_flag::kEstop;
    int enabled = 0;
    for (int j = 0; j < drives_; ++j)
      enabled += drive_enabled(j) ? 1 : 0;
    send(status_frame(s));
    send(tick_frame(static_cast<std::uint32_t>(slot_), seq_used_, flags_,
                    static_cast<std::uint8_t>(enabled)));
  }

  void tick(std::int64_t now, bool overrun) {
    now_ = now;
    flags_ = 0;
    seq_used_ = kNoSequence;
    if (watchdog_ != nullptr) watchdog_->kick();
    // 1. SYNC. The drives latch the targets delivered before it; when it is refused, they keep
    // the ones latched at the last SYNC for another period, and the gate plans on from there.
    send(sync());
    const bool sync_sent = flush();
    const bool moving =
        state_ == AppState::kHugging || state_ == AppState::kHold || state_ == AppState::kStopping;
    for (int j = 0; j < drives_; ++j) {
      if (sync_sent) {
        latched_[j] = delivered_[j];
      } else if (moving) {
        ctrl_->drive_held(j, to_radians(latched_[j], cfg_.counts_per_rad));
        delivered_[j] = target_[j] = latched_[j];
        ++counters_.targets_held;
      }
    }
    // 2. What arrived.
    receive();
    // The overriding inputs: e-stop first, then a stop request, then the drives' health.
    if (estop_ && state_ != AppState::kHalted && state_ != AppState::kStopped) {
      enter(AppState::kHalted);
    } else if (stop_requested_ && state_ != AppState::kStopping && state_ != AppState::kStopped) {
      if (state_ == AppState::kHugging || state_ == AppState::kHold) {
        ctrl_->begin_hold(rest_);
        enter(AppState::kStopping);
      } else {
        finish_stop();
      }
    } else if (state_ == AppState::kReady || state_ == AppState::kHugging ||
               state_ == AppState::kHold) {
      watch_drives(!overrun && !rx_backlog_);
    } else if (state_ == AppState::kWaitingForDrives && bus_off()) {
      fail(Fault::kBusOff, -1);
    }
    // 3. The state machine.
    run_state();
    // 4. The targets (startup sends its own while enabling) and the status.
    if (state_ != AppState::kWaitingForDrives && state_ != AppState::kInit &&
        state_ != AppState::kStopped && drives_ready_once())
      send_targets();
    send_status(overrun);
    const bool all_sent = flush() && sync_sent;
    back_pressure_run_ = all_sent ? 0 : back_pressure_run_ + 1;
    if (!all_sent) ++counters_.back_pressure_ticks;
    if (back_pressure_run_ >= cfg_.back_pressure_ticks && state_ != AppState::kFault &&
        state_ != AppState::kStopped) {
      fail(Fault::kBackPressure, -1);
      back_pressure_run_ = 0;
    }
    ++counters_.ticks;
  }

  // Targets go out once every drive has reported a position (before that, only SYNC).
  bool drives_ready_once() const {
    for (int j = 0; j < drives_; ++j)
      if (!link_[j].have_status) return false;
    return true;
  }

  void overran(std::int64_t now) {
    const std::int64_t missed = (now - next_ns_) / period_ns_;
    next_ns_ += missed * period_ns_;
    counters_.missed_deadlines += static_cast<std::uint32_t>(missed);
    ++counters_.overruns;
    overrun_pending_ = true;
  }

  Ctrl* ctrl_;
  hal::CanPort* port_;
  hal::CanPort* mocap_port_ = nullptr;
  hal::Clock* clock_;
  hal::Watchdog* watchdog_;
  hal::LogSink* log_;
  BoardConfig cfg_;
  int drives_ = 0, observed_ = 0;
  std::int64_t period_ns_ = 1, next_ns_ = 0, now_ = 0, since_ns_ = 0, step_since_ns_ = 0;
  std::int64_t last_sample_ns_ = 0, clear_since_ns_ = -1;
  std::int64_t start_ns_ = 0, slot_ = 0;  // the schedule's origin; this tick's deadline number
  AppState state_ = AppState::kInit;
  Startup startup_ = Startup::kReset;
  Fault fault_ = Fault::kNone;
  bool estop_ = false, stop_requested_ = false, overrun_pending_ = false, rx_backlog_ = false;
  int back_pressure_run_ = 0;
  std::uint8_t flags_ = 0;
  std::uint16_t seq_used_ = kNoSequence;
  static constexpr int kMaxPending = 2 * kMaxDrives + 8;  // SDOs or RPDOs, NMT, status, tick
  hal::CanFrame pending_[kMaxPending];
  int pending_count_ = 0;
  DriveLink link_[kMaxDrives];
  std::int32_t target_[kMaxDrives] = {};
  std::int32_t delivered_[kMaxDrives] = {};  // the last target each drive got
  std::int32_t latched_[kMaxDrives] = {};    // the target each drive latched at the last SYNC
  int rpdo_index_[kMaxDrives] = {};          // this tick's RPDO in pending_ (-1: none)
  std::uint16_t controlword_[kMaxDrives] = {};
  float obs_[kMaxObserved > 0 ? kMaxObserved : 1] = {};
  float rest_[kMaxDrives] = {};
  MocapReceiver mocap_;
  typename Ctrl::Output out_{};
  BoardCounters counters_{};
};

inline const char* app_state_name(AppState s) {
  switch (s) {
    case AppState::kInit:
      return "init";
    case AppState::kWaitingForDrives:
      return "waiting for drives";
    case AppState::kReady:
      return "ready";
    case AppState::kHugging:
      return "hugging";
    case AppState::kHold:
      return "hold";
    case AppState::kHalted:
      return "halted";
    case AppState::kFault:
      return "fault";
    case AppState::kStopping:
      return "stopping";
    case AppState::kStopped:
      return "stopped";
  }
  return "?";
}

inline const char* fault_name(Fault f) {
  switch (f) {
    case Fault::kNone:
      return "none";
    case Fault::kHeartbeatLost:
      return "drive heartbeat lost";
    case Fault::kEmergency:
      return "drive emergency (EMCY)";
    case Fault::kDriveFault:
      return "drive left operation (enabled, or NMT operational)";
    case Fault::kBusOff:
      return "bus-off";
    case Fault::kStartupTimeout:
      return "drive start-up timed out";
    case Fault::kSdoAbort:
      return "drive refused its configuration (SDO abort)";
    case Fault::kBackPressure:
      return "targets refused by the transmit queue";
  }
  return "?";
}

}  // namespace bbip::board
