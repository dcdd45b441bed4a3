// The board application's state machine on an in-process bus with the simulated clock, the
// default model's controller and the drive simulator's CiA 402 drives (board_rig.hpp). Its
// schedule is in timing_test.cpp; the SocketCAN backend and the programs are tested on a real
// kernel (tests/can/).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "bbip/host/replay.hpp"
#include "board_rig.hpp"

namespace {

using namespace bbip;
using namespace bbip::test;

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
