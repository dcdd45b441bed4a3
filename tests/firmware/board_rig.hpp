// The board application's test rig: the firmware, 14 simulated CiA 402 drives (the drive
// simulator's, host_tools/src/bus_tools.cpp) and a mocap bridge on one in-process bus
// (hal/memory_bus.hpp), on the simulated clock, with the default model's controller. Used by
// board_test.cpp (the state machine) and timing_test.cpp (the schedule).
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "bbip/board/board_app.hpp"
#include "bbip/fw/default_filter.hpp"
#include "bbip/hal/memory_bus.hpp"
#include "bbip/host/bus_tools.hpp"
#include "bbip/host/dataset.hpp"
#include "bbip/model/hug_default/model_dims.hpp"

namespace bbip::test {

using board::AppState;
using hal::CanFrame;

inline constexpr int kDrives = 14;
inline const char* const kDemo =
    BBIP_SOURCE_DIR "/tests/golden/left_high_to_right_high_s01_d01.csv";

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
inline std::vector<std::vector<float>> demo_samples() {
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

// Common set-up: a hug under way for `ticks` ticks of `samples`.
inline void start_hug(Rig& rig, const std::vector<std::vector<float>>& samples, std::size_t ticks) {
  ASSERT_TRUE(rig.run_until(AppState::kReady, 120));
  for (std::size_t k = 0; k < ticks; ++k) {
    rig.send_sample(samples[k].data(), static_cast<std::uint16_t>(k));
    rig.tick();
  }
  ASSERT_EQ(rig.app.state(), AppState::kHugging);
}

}  // namespace bbip::test
