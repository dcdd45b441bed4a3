// The board application's state machine on an in-process bus (hal/memory_bus.hpp) with the
// simulated clock, the default model's controller and the drive simulator's CiA 402 drives
// (host_tools/src/bus_tools.cpp). The SocketCAN backend and the programs are tested on a real
// kernel (tests/can/).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "bbip/board/board_app.hpp"
#include "bbip/fw/default_filter.hpp"
#include "bbip/hal/memory_bus.hpp"
#include "bbip/host/bus_tools.hpp"
#include "bbip/host/dataset.hpp"
#include "bbip/host/replay.hpp"
#include "bbip/model/hug_default/model_dims.hpp"

namespace {

using namespace bbip;
using board::AppState;
using hal::CanFrame;

constexpr int kDrives = 14;
const char* kDemo = BBIP_SOURCE_DIR "/tests/golden/left_high_to_right_high_s01_d01.csv";

class Log final : public hal::LogSink {
 public:
  void line(const char* text) override { lines.emplace_back(text); }
  std::vector<std::string> lines;
};

// The firmware, 14 drives and a mocap bridge on one bus.
struct Rig {
  hal::SimulatedClock clock{1000000000};
  hal::MemoryBus bus{&clock};
  hal::MemoryPort* firmware_port = bus.open();
  hal::MemoryPort* drive_port = bus.open();
  hal::MemoryPort* mocap_port = bus.open();
  std::vector<host::SimulatedDrive> drives;
  std::vector<bool> silent = std::vector<bool>(kDrives, false);
  Log log;
  board::BoardConfig config;
  fw::DefaultController& ctrl = fw::default_controller();
  board::BoardApp<fw::DefaultShape> app{&ctrl, firmware_port, &clock, nullptr, &log, config};
  std::vector<CanFrame> out;

  Rig() {
    EXPECT_EQ(ctrl.init(model::hug_default::kBlob, model::hug_default::kBlobSize, {}),
              blob::Status::kOk);
    for (int n = 1; n <= kDrives; ++n)
      drives.emplace_back(static_cast<std::uint8_t>(n), 0, 0);
    for (auto& d : drives)
      d.boot(clock.now_ns(), &out);
    send_drive_frames();
    EXPECT_TRUE(app.start());
  }

  void send_drive_frames(int from = -1) {
    if (from < 0 || !silent[static_cast<std::size_t>(from)]) {
      for (const auto& f : out)
        (void)drive_port->send(f);
    }
    out.clear();
  }

  // One firmware tick, then the drives answer what it sent.
  void tick() {
    firmware_port->drain_tx();
    app.run_once();
    CanFrame f;
    while (drive_port->receive(&f)) {
      const board::Decoded d = board::decode(f, 127);
      for (int k = 0; k < kDrives; ++k) {
        if (silent[static_cast<std::size_t>(k)]) continue;
        drives[static_cast<std::size_t>(k)].on_frame(d, clock.now_ns(), &out);
        send_drive_frames(k);
      }
    }
    for (int k = 0; k < kDrives; ++k) {
      if (silent[static_cast<std::size_t>(k)]) continue;
      drives[static_cast<std::size_t>(k)].poll(clock.now_ns(), &out);
      send_drive_frames(k);
    }
    while (mocap_port->receive(&f)) {
    }
  }

  void send_sample(const float* y, std::uint16_t seq) {
    for (int p = 0; p < board::mocap_parts(9); ++p)
      (void)mocap_port->send(board::mocap_part(seq, p, y, 9));
  }

  bool run_until(AppState s, int max_ticks) {
    for (int i = 0; i < max_ticks && app.state() != s; ++i)
      tick();
    return app.state() == s;
  }

  // The RPDOs the firmware sent in its last tick that had any (node -> controlword, target).
  std::vector<std::pair<std::uint16_t, std::int32_t>> last_rpdos() const {
    std::vector<std::pair<std::uint16_t, std::int32_t>> r(kDrives, {0xFFFF, 0});
    bool seen = false;
    const auto& frames = bus.log();
    for (auto it = frames.rbegin(); it != frames.rend(); ++it) {
      const board::Decoded d = board::decode(*it, kDrives);
      if (d.kind == board::FrameKind::kSync && seen) break;
      if (d.kind == board::FrameKind::kRpdo && r[d.node - 1u].first == 0xFFFF) {
        r[d.node - 1u] = {d.word, d.position};
        seen = true;
      }
    }
    return r;
  }
};

// The golden demo's observed DoFs, one float row per frame.
std::vector<std::vector<float>> demo_samples() {
  const host::CsvTable t = host::read_csv(kDemo);
  std::vector<std::vector<float>> rows;
  for (Eigen::Index r = 0; r < t.values.rows(); ++r) {
    std::vector<float> y;
    for (int c = 1; c <= 9; ++c)
      y.push_back(static_cast<float>(t.values(r, c)));
    rows.push_back(y);
  }
  return rows;
}

TEST(Board, StartsEveryDriveToOperationEnabled) {
  Rig rig;
  ASSERT_TRUE(rig.run_until(AppState::kReady, 120)) << board::app_state_name(rig.app.state());
  for (int j = 0; j < kDrives; ++j) {
    EXPECT_TRUE(rig.app.drive_enabled(j));
    EXPECT_EQ(rig.drives[static_cast<std::size_t>(j)].state(),
              board::DriveState::kOperationEnabled);
    EXPECT_EQ(rig.drives[static_cast<std::size_t>(j)].nmt(), board::NmtState::kOperational);
  }
  rig.tick();
  for (const auto& [cw, target] : rig.last_rpdos()) {
    EXPECT_EQ(cw, board::controlword::kEnableOperation);
    EXPECT_EQ(target, 0);  // where the drives are: no motion before a person comes
  }
}

// The hug through the board: every target is the replay's gated command in counts, when the
// replay gets the same observations and starts where the drives were.
TEST(Board, HugTargetsAreTheReplaysGatedCommands) {
  Rig rig;
  ASSERT_TRUE(rig.run_until(AppState::kReady, 120));
  const auto samples = demo_samples();
  const std::size_t n = 240;  // two seconds of the switching hug
  std::vector<std::vector<std::int32_t>> targets;
  for (std::size_t k = 0; k < n; ++k) {
    rig.send_sample(samples[k].data(), static_cast<std::uint16_t>(k));
    rig.tick();
    ASSERT_EQ(rig.app.state(), AppState::kHugging) << k;
    std::vector<std::int32_t> t;
    for (int j = 0; j < kDrives; ++j)
      t.push_back(rig.app.target_counts(j));
    targets.push_back(t);
  }
  EXPECT_EQ(rig.app.counters().samples_used, n);
  // The replay of the same observations (decoded as the firmware decoded them).
  std::vector<std::uint8_t> blob(model::hug_default::kBlob,
                                 model::hug_default::kBlob + model::hug_default::kBlobSize);
  auto engine = host::make_replay_engine(blob, {});
  engine->set_initial_joints(std::vector<float>(kDrives, 0.0f));
  host::CsvTable demo;
  demo.header = {"t"};
  for (const auto& name : engine->observed_names())
    demo.header.push_back(name);
  demo.values.resize(static_cast<Eigen::Index>(n), 10);
  for (std::size_t k = 0; k < n; ++k) {
    demo.values(static_cast<Eigen::Index>(k), 0) = static_cast<double>(k) / 120.0;
    for (int i = 0; i < 9; ++i) {
      const CanFrame f = board::mocap_part(0, i / 3, samples[k].data(), 9);
      demo.values(static_cast<Eigen::Index>(k), i + 1) = board::mocap_value(f, i % 3);
    }
  }
  const host::ReplayResult r = engine->run(demo);
  ASSERT_EQ(r.rows.size(), n);
  const double cpr = rig.config.counts_per_rad;
  int differ = 0;
  for (std::size_t k = 0; k < n; ++k) {
    for (int j = 0; j < kDrives; ++j) {
      std::int32_t want = 0;
      ASSERT_TRUE(board::to_counts(
          static_cast<float>(r.rows[k].command[static_cast<std::size_t>(j)]), cpr, &want));
      differ += want != targets[k][static_cast<std::size_t>(j)] ? 1 : 0;
    }
  }
  EXPECT_EQ(differ, 0) << "of " << n * kDrives << " targets";
}

// Common set-up: a hug under way for `ticks` ticks.
void start_hug(Rig& rig, const std::vector<std::vector<float>>& samples, std::size_t ticks) {
  ASSERT_TRUE(rig.run_until(AppState::kReady, 120));
  for (std::size_t k = 0; k < ticks; ++k) {
    rig.send_sample(samples[k].data(), static_cast<std::uint16_t>(k));
    rig.tick();
  }
  ASSERT_EQ(rig.app.state(), AppState::kHugging);
}

TEST(Board, EstopHaltsEveryDriveInTheNextTick) {
  Rig rig;
  const auto samples = demo_samples();
  start_hug(rig, samples, 60);
  (void)rig.mocap_port->send(board::estop(true, 1));
  rig.tick();
  EXPECT_EQ(rig.app.state(), AppState::kHalted);
  for (const auto& [cw, target] : rig.last_rpdos())
    EXPECT_EQ(cw, board::controlword::kQuickStop);
  rig.tick();
  for (const auto& d : rig.drives)
    EXPECT_NE(d.state(), board::DriveState::kOperationEnabled);
  // Released: the drives start again, and the robot waits for a person.
  (void)rig.mocap_port->send(board::estop(false, 2));
  EXPECT_TRUE(rig.run_until(AppState::kReady, 120));
}

TEST(Board, MocapLossHoldsAtRestAndResumes) {
  Rig rig;
  const auto samples = demo_samples();
  start_hug(rig, samples, 120);
  int ticks = 0;
  while (rig.app.state() == AppState::kHugging && ticks < 100) {
    rig.tick();
    ++ticks;
  }
  ASSERT_EQ(rig.app.state(), AppState::kHold);
  // 250 ms of no sample at 120 Hz: the 31st tick without one.
  EXPECT_EQ(ticks, 31);
  std::vector<std::int32_t> before;
  for (int k = 0; k < 120; ++k)
    rig.tick();
  for (int j = 0; j < kDrives; ++j)
    before.push_back(rig.app.target_counts(j));
  rig.tick();
  for (int j = 0; j < kDrives; ++j)
    EXPECT_EQ(rig.app.target_counts(j), before[static_cast<std::size_t>(j)]) << "at rest";
  rig.send_sample(samples[200].data(), 200);
  rig.tick();
  EXPECT_EQ(rig.app.state(), AppState::kHugging);
}

// Samples keep coming but with a marker lost (NaN on the bus): the input check turns each down,
// and the person counts as unseen: hold after the same 250 ms.
TEST(Board, LostMarkersCountAsMocapLoss) {
  Rig rig;
  const auto samples = demo_samples();
  start_hug(rig, samples, 60);
  int ticks = 0;
  while (rig.app.state() == AppState::kHugging && ticks < 100) {
    std::vector<float> y = samples[60 + static_cast<std::size_t>(ticks)];
    y[4] = __builtin_nanf("");
    rig.send_sample(y.data(), static_cast<std::uint16_t>(60 + ticks));
    rig.tick();
    ++ticks;
  }
  EXPECT_EQ(rig.app.state(), AppState::kHold);
  EXPECT_EQ(ticks, 31);
  EXPECT_GE(rig.ctrl.counters().rejected_non_finite, 30u);
}

TEST(Board, LostHeartbeatFaultsThenRecovers) {
  Rig rig;
  const auto samples = demo_samples();
  start_hug(rig, samples, 30);
  rig.silent[4] = true;  // node 5 dies
  int ticks = 0;
  while (rig.app.state() != AppState::kFault && ticks < 100) {
    rig.send_sample(samples[30 + static_cast<std::size_t>(ticks)].data(),
                    static_cast<std::uint16_t>(30 + ticks));
    rig.tick();
    ++ticks;
  }
  ASSERT_EQ(rig.app.state(), AppState::kFault);
  EXPECT_EQ(rig.app.fault(), board::Fault::kHeartbeatLost);
  EXPECT_LE(ticks, 25 + 6 + 1);  // the 200 ms timeout after the last 50 ms heartbeat
  for (const auto& [cw, target] : rig.last_rpdos())
    EXPECT_EQ(cw, board::controlword::kQuickStop);
  rig.silent[4] = false;
  EXPECT_TRUE(rig.run_until(AppState::kReady, 400));
  EXPECT_EQ(rig.app.counters().restarts, 1u);
}

TEST(Board, EmergencyFaultsAndTheFaultResetRecovers) {
  Rig rig;
  const auto samples = demo_samples();
  start_hug(rig, samples, 30);
  rig.drives[8].inject_fault(0x2310, &rig.out);
  rig.send_drive_frames(8);
  rig.tick();
  EXPECT_EQ(rig.app.state(), AppState::kFault);
  EXPECT_EQ(rig.app.fault(), board::Fault::kEmergency);
  EXPECT_TRUE(rig.run_until(AppState::kReady, 400));
  EXPECT_EQ(rig.drives[8].state(), board::DriveState::kOperationEnabled);
}

TEST(Board, BusOffFaultsAndRecoversAfterTheRestart) {
  Rig rig;
  const auto samples = demo_samples();
  start_hug(rig, samples, 30);
  CanFrame off;
  off.flags = CanFrame::kError;
  off.id = hal::error_class::kBusOff;
  off.dlc = 8;
  rig.bus.broadcast(off);
  rig.tick();
  EXPECT_EQ(rig.app.state(), AppState::kFault);
  EXPECT_EQ(rig.app.fault(), board::Fault::kBusOff);
  for (int k = 0; k < 240; ++k)
    rig.tick();
  EXPECT_EQ(rig.app.state(), AppState::kFault) << "no recovery while bus-off";
  CanFrame restarted = off;
  restarted.id = hal::error_class::kRestarted;
  rig.bus.broadcast(restarted);
  EXPECT_TRUE(rig.run_until(AppState::kReady, 400));
  EXPECT_EQ(rig.firmware_port->counters().bus_off, 1u);
  EXPECT_EQ(rig.firmware_port->counters().restarts, 1u);
}

TEST(Board, PersistentBackPressureFaults) {
  Rig rig;
  const auto samples = demo_samples();
  start_hug(rig, samples, 30);
  rig.firmware_port->limit_tx(6);  // SYNC and five RPDOs per tick get out
  int ticks = 0;
  while (rig.app.state() == AppState::kHugging && ticks < 100) {
    rig.send_sample(samples[30 + static_cast<std::size_t>(ticks)].data(),
                    static_cast<std::uint16_t>(30 + ticks));
    rig.tick();
    ++ticks;
  }
  EXPECT_EQ(rig.app.state(), AppState::kFault);
  EXPECT_EQ(rig.app.fault(), board::Fault::kBackPressure);
  EXPECT_EQ(ticks, rig.config.back_pressure_ticks);
  EXPECT_GT(rig.firmware_port->counters().back_pressure, 0u);
  EXPECT_EQ(rig.app.counters().back_pressure_ticks, static_cast<std::uint32_t>(ticks));
}

// A short back-pressure: the drives whose RPDOs were refused held their targets, the gate plans
// on from there, and no drive ever gets a step beyond its joint's speed limit.
TEST(Board, RefusedTargetsNeverMakeADriveJump) {
  Rig rig;
  const auto samples = demo_samples();
  start_hug(rig, samples, 60);
  for (int k = 60; k < 200; ++k) {
    // On 5 ticks of 10, only the SYNC and the first 7 RPDOs get out.
    rig.firmware_port->limit_tx(k % 10 < 5 ? 8 : 0);
    rig.send_sample(samples[static_cast<std::size_t>(k)].data(), static_cast<std::uint16_t>(k));
    rig.tick();
    ASSERT_EQ(rig.app.state(), AppState::kHugging) << k;
  }
  EXPECT_GT(rig.app.counters().targets_held, 0u);
  const blob::ModelView& v = rig.ctrl.filter().model();
  for (int j = 0; j < kDrives; ++j) {
    const double vmax = v.robot_joints(static_cast<std::uint32_t>(j), blob::safety::kJointVelocity);
    const double limit = vmax * rig.config.counts_per_rad / 120.0 + 1.0;  // one count of rounding
    EXPECT_LE(rig.drives[static_cast<std::size_t>(j)].largest_step(), limit) << "drive " << j + 1;
  }
}

// A slow tick, injected through the watchdog's kick (inside the tick): counted as an overrun,
// reported in the next status frame, the deadlines it missed skipped, the schedule kept.
class SlowTick final : public hal::Watchdog {
 public:
  explicit SlowTick(hal::SimulatedClock* c) : clock(c) {}
  void kick() override {
    clock->advance(delay);
    delay = 0;
  }
  void disarm() override {}
  hal::SimulatedClock* clock;
  std::int64_t delay = 0;
};

TEST(Board, OverrunIsCountedAndTheScheduleKept) {
  Rig rig;
  SlowTick slow(&rig.clock);
  board::BoardApp<fw::DefaultShape> app(&rig.ctrl, rig.firmware_port, &rig.clock, &slow, nullptr,
                                        rig.config);
  ASSERT_TRUE(app.start());
  const std::int64_t period = app.period_ns();
  const std::int64_t grid = app.next_deadline_ns();
  for (int k = 0; k < 5; ++k)
    app.run_once();
  EXPECT_EQ(app.counters().overruns, 0u);
  slow.delay = 3 * period + period / 2;  // this tick takes three and a half periods
  app.run_once();
  EXPECT_EQ(app.counters().overruns, 1u);
  EXPECT_EQ(app.counters().missed_deadlines, 2u) << "two deadlines skipped, the third ran late";
  const std::size_t before = rig.bus.log().size();
  app.run_once();  // the late one: its status says so
  bool reported = false;
  for (std::size_t i = before; i < rig.bus.log().size(); ++i) {
    const CanFrame& f = rig.bus.log()[i];
    if (f.id == board::id::kTick) reported = (f.data[6] & board::tick_flag::kOverrun) != 0;
  }
  EXPECT_TRUE(reported);
  for (int k = 0; k < 10; ++k)
    app.run_once();
  EXPECT_EQ((app.next_deadline_ns() - grid) % period, 0) << "deadlines stay on the grid";
  EXPECT_EQ(app.counters().overruns, 1u) << "the ticks after it are on time";
  EXPECT_EQ(app.counters().ticks, 17u);
}

TEST(Board, StopBringsTheArmsToRestAndShutsTheDrivesDown) {
  Rig rig;
  const auto samples = demo_samples();
  start_hug(rig, samples, 120);
  rig.app.request_stop();
  ASSERT_TRUE(rig.run_until(AppState::kStopped, 240));
  rig.tick();  // the drives latch the shutdown on its SYNC
  for (const auto& d : rig.drives) {
    EXPECT_EQ(d.state(), board::DriveState::kReadyToSwitchOn);
    EXPECT_EQ(d.nmt(), board::NmtState::kPreOperational);
  }
}

TEST(Board, StartupTimesOutOnAMissingDrive) {
  Rig rig;
  rig.silent[13] = true;
  ASSERT_TRUE(rig.run_until(AppState::kFault, 1000));
  EXPECT_EQ(rig.app.fault(), board::Fault::kStartupTimeout);
  bool named = false;
  for (const auto& l : rig.log.lines)
    named = named || l.find("node 14") != std::string::npos;
  EXPECT_TRUE(named);
}

}  // namespace
